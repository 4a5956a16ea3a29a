"""What the fault tests share: a tiny gear-lift co-design run as a second process, the views a resumed run
must end with, and a disk that fills up under a running process (tests/faults/test_*.py,
benchmarks/random_kills.py)."""

from __future__ import annotations

import contextlib
import dataclasses
import os
import queue
import random
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Iterator
from pathlib import Path

# 3 generations of 2 designs of the gear lift: about 10 s of training on a free core.
TINY = [
    "--task", "gearlift", "--preset", "default", "--seed", "3",
    "evolution.generations=3", "evolution.population_size=2", "evolution.parents=1", "env.num_envs=2",
    "env.num_threads=1", "env.episode_length_s=0.4", "codesign.base_iterations=2",
    "codesign.adaptation_iterations=1", "ppo.num_steps_per_env=8", "ppo.actor_hidden_dims=[16]",
    "ppo.critic_hidden_dims=[16]", "ppo.update_torch_threads=1",
]  # fmt: skip
VIEWS = ("generations.csv", "learning_curve.csv", "best.json")


def eacorl(*args: str) -> list[str]:
    return [sys.executable, "-m", "eacorl.cli.main", *args]


def codesign(out: Path) -> list[str]:
    return eacorl("codesign", "--out", str(out), *TINY)


def views(run: Path) -> dict[str, str | None]:
    return {name: (run / name).read_text() if (run / name).is_file() else None for name in VIEWS}


def ignore_sigxfsz() -> None:
    """In the child: a write past RLIMIT_FSIZE raises EFBIG instead of killing the process."""
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)


def wait_for(path: Path, proc: subprocess.Popen, timeout: float = 300) -> None:
    deadline = time.monotonic() + timeout
    while not path.exists():
        if proc.poll() is not None:
            raise AssertionError(f"the run ended (exit code {proc.returncode}) before {path} appeared")
        if time.monotonic() > deadline:
            proc.kill()
            raise AssertionError(f"{path} did not appear in {timeout} s")
        time.sleep(0.01)


class FullDisk:
    """A folder whose file system can be filled up under a running process, then freed.

    A real ENOSPC where this process may mount a tmpfs (root on Linux); else a file-size limit
    (RLIMIT_FSIZE, set on the running process with prlimit) that makes its writes fail with EFBIG.
    """

    SIZE = "256m"  # rsl_rl stores the repository's git diff in every run folder: room for a large one

    def __init__(self, root: Path) -> None:
        self.root = root
        self.folder = root / "disk"
        self.folder.mkdir()
        mounted = subprocess.run(
            ["mount", "-t", "tmpfs", "-o", f"size={self.SIZE}", "tmpfs", str(self.folder)],
            capture_output=True,
        )
        self.tmpfs = mounted.returncode == 0
        self.filler = self.folder / "filler"
        self.limited: list[int] = []

    @property
    def how(self) -> str:
        return "tmpfs (ENOSPC)" if self.tmpfs else "RLIMIT_FSIZE (EFBIG)"

    def fill(self, proc: subprocess.Popen | None = None) -> None:
        """No more space for the folder (for `proc`, under a file-size limit)."""
        if self.tmpfs:
            with self.filler.open("wb") as f, contextlib.suppress(OSError):
                while True:
                    f.write(b"\0" * (1 << 20))
                    f.flush()
        elif proc is not None:
            resource.prlimit(proc.pid, resource.RLIMIT_FSIZE, (0, resource.RLIM_INFINITY))
            self.limited.append(proc.pid)

    def popen(self, argv: list[str]) -> subprocess.Popen:
        """`argv` started on the folder, to be filled up under it (fill)."""
        return subprocess.Popen(
            argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
            preexec_fn=None if self.tmpfs else ignore_sigxfsz,
        )  # fmt: skip

    def run_full(self, argv: list[str]) -> subprocess.CompletedProcess:
        """`argv` run on the folder while it is full."""
        self.fill()

        def limited() -> None:
            ignore_sigxfsz()
            resource.setrlimit(resource.RLIMIT_FSIZE, (0, resource.RLIM_INFINITY))

        return subprocess.run(
            argv, capture_output=True, text=True, timeout=600, preexec_fn=None if self.tmpfs else limited
        )

    def free(self) -> None:
        self.filler.unlink(missing_ok=True)

    def close(self) -> None:
        if self.tmpfs:
            subprocess.run(["umount", "-l", str(self.folder)], check=False)


@contextlib.contextmanager
def full_disk() -> Iterator[FullDisk]:
    root = Path(tempfile.mkdtemp(prefix="eacorl-full-disk-"))
    disk = FullDisk(root)
    try:
        yield disk
    finally:
        disk.close()
        shutil.rmtree(root, ignore_errors=True)


def one_line_error(stderr: str) -> str:
    """The one error line a failed eacorl command ends with (warnings may come before it)."""
    assert "Traceback" not in stderr, stderr
    lines = [line for line in stderr.splitlines() if line.strip()]
    assert lines and ": error: " in lines[-1], stderr
    assert sum(": error: " in line for line in lines) == 1, stderr
    return lines[-1]


# --- killed at chosen moments ------------------------------------------------------------------------------

MOMENTS = ("training", "evaluation", "checkpoint write")


@dataclasses.dataclass(frozen=True)
class Moment:
    """When to kill: during generation `generation`'s training (`delay` s after the previous generation's
    checkpoint), its evaluation (`delay` s after its PPO iterations are printed), or its checkpoint write
    (as soon as the checkpoint's temporary folder is seen)."""

    kind: str
    generation: int
    delay: float

    @classmethod
    def draw(cls, rng: random.Random, generations: int) -> Moment:
        kind = rng.choice(MOMENTS)
        return cls(kind, rng.randint(1, generations), rng.uniform(0.0, 0.3 if kind == "training" else 0.05))


@dataclasses.dataclass(frozen=True)
class Kill:
    moment: Moment
    killed: bool  # False: the process ended by itself before the moment came
    seen: str  # what was seen when it was killed: the moment's sign, or where the run had got to
    exit_code: int | None
    traceback: bool  # a traceback on the process's stderr


def _command(run: Path, start: list[str]) -> list[str]:
    # Killed before its config.yaml was written, a run starts again; else it is resumed.
    return eacorl("resume", str(run)) if (run / "config.yaml").is_file() else start


def run_killed(start: list[str], run: Path, moment: Moment, checkpoints: Path | None = None) -> Kill:
    """`start` (or `eacorl resume RUN` once the run has a config.yaml) killed with SIGKILL, with every
    process of its session, at `moment`. `checkpoints`: the checkpoint folder to watch (default
    RUN/checkpoints)."""
    checkpoints = checkpoints or run / "checkpoints"
    lines: queue.Queue[str] = queue.Queue()
    errors: list[str] = []
    proc = subprocess.Popen(
        _command(run, start),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
    )
    threading.Thread(target=lambda: [lines.put(line) for line in proc.stdout], daemon=True).start()
    threading.Thread(target=lambda: errors.extend(proc.stderr), daemon=True).start()
    g = moment.generation
    previous = checkpoints / f"gen_{g - 1:04d}"
    printed = 0  # PPO iteration lines printed since the previous checkpoint appeared
    seen = ""
    deadline = time.monotonic() + 600
    while proc.poll() is None and time.monotonic() < deadline:
        while not lines.empty():
            printed += "PPO iteration" in lines.get() and (g == 1 or previous.exists())
        if moment.kind == "checkpoint write":
            names = os.listdir(checkpoints) if checkpoints.is_dir() else []
            if any(n.startswith(f".gen_{g:04d}.tmp") for n in names) or f"gen_{g:04d}" in names:
                seen = "its temporary folder" if f"gen_{g:04d}" not in names else "it committed"
                break
        elif moment.kind == "training" and ((g == 1 and (run / "config.yaml").exists()) or previous.exists()):
            time.sleep(moment.delay)
            seen = "training"
            break
        elif moment.kind == "evaluation" and printed:
            time.sleep(moment.delay)
            seen = "its PPO iterations printed"
            break
        time.sleep(0.0005 if moment.kind == "checkpoint write" else 0.005)
    killed = proc.poll() is None
    if killed:
        os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    time.sleep(0.05)  # the reader threads take the last lines
    stderr = "".join(errors)
    return Kill(moment, killed, seen, proc.returncode, "Traceback" in stderr)


def run_to_end(start: list[str], run: Path) -> subprocess.CompletedProcess:
    """`start`, or `eacorl resume RUN`, to the run's end."""
    return subprocess.run(_command(run, start), capture_output=True, text=True, timeout=900)
