"""How does eacorl stand SIGKILL at random moments? Kills many tiny co-designs and a small benchmark.

    python benchmarks/random_kills.py [--runs 4] [--kills 3] [--benchmark-runs 1] [--seed 35]

Co-design: --runs tiny gear-lift co-designs (tests/faults/faults.py: 3 generations of 2 designs), each
killed --kills times with SIGKILL at seeded random moments (a generation's training, its evaluation, its
checkpoint write) and resumed after each kill, then resumed to its end and compared with one run never
killed: generations.csv, learning_curve.csv, best.json and policy.onnx identical or not. Benchmark:
--benchmark-runs times a one-task suite (the same gear lift, ea-corl and fixed, one seed each, its sweeps
and report) killed --kills times at seeded random times within its uninterrupted duration, each time with
every process of the command, then run again to its end with the same command; its run folders' tables are
compared with the uninterrupted benchmark's. Prints the figures: kills, processes killed (the others had
ended by themselves), tracebacks seen, runs identical or not.
"""

from __future__ import annotations

import argparse
import os
import random
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "faults"))

from faults import TINY, Moment, codesign, eacorl, run_killed, run_to_end, views

BENCHMARK_SUITE = {
    "methods": ["ea-corl", "fixed"],
    "seeds": 1,
    "tasks": [{"task": "gearlift", "overrides": TINY[6:]}],  # TINY less --task/--preset/--seed
}


def codesign_kills(root: Path, runs: int, kills: int, rng: random.Random) -> dict[str, int]:
    reference = root / "reference"
    subprocess.run(codesign(reference), check=True, capture_output=True)
    figures = {"kills": 0, "killed": 0, "tracebacks": 0, "identical": 0, "different": 0}
    seen: dict[str, int] = {}
    for r in range(runs):
        run = root / f"killed_{r}"
        moments = sorted((Moment.draw(rng, 3) for _ in range(kills)), key=lambda m: m.generation)
        for moment in moments:
            kill = run_killed(codesign(run), run, moment)
            figures["kills"] += 1
            figures["killed"] += kill.killed
            figures["tracebacks"] += kill.traceback
            seen[f"{moment.kind}: {kill.seen or 'ended first'}"] = (
                seen.get(f"{moment.kind}: {kill.seen}", 0) + 1
            )
        end = run_to_end(codesign(run), run)
        figures["tracebacks"] += "Traceback" in end.stderr
        same = end.returncode == 0 and views(run) == views(reference)
        same = same and (run / "policy.onnx").read_bytes() == (reference / "policy.onnx").read_bytes()
        figures["identical" if same else "different"] += 1
        print(f"co-design run {r + 1}/{runs}: {[(m.kind, m.generation) for m in moments]} -> "
              f"{'identical' if same else 'DIFFERENT'}", flush=True)  # fmt: skip
    for what, count in sorted(seen.items()):
        print(f"  kill moment {what}: {count}")
    return figures


def _tables(out: Path) -> dict[str, str]:
    return {str(p.relative_to(out)): p.read_text() for p in sorted(out.rglob("generations.csv"))}


def benchmark_kills(root: Path, runs: int, kills: int, rng: random.Random) -> dict[str, int]:
    suite = root / "suite.yaml"
    suite.write_text(yaml.safe_dump(BENCHMARK_SUITE))

    def command(out: Path) -> list[str]:
        return eacorl("benchmark", str(suite), "--out", str(out), "--cores", "1", "--no-filmstrip")

    reference = root / "bench_reference"
    started = time.monotonic()
    subprocess.run(command(reference), check=True, capture_output=True)
    duration = time.monotonic() - started
    figures = {"kills": 0, "killed": 0, "tracebacks": 0, "identical": 0, "different": 0}
    for r in range(runs):
        out = root / f"bench_killed_{r}"
        # Each killed process resumes the last one's work, so each lives a share of the whole run: the kills
        # then fall across it, not after it has ended.
        for delay in (rng.uniform(0.2, 1.0) * duration / (kills + 1) for _ in range(kills)):
            proc = subprocess.Popen(
                command(out),
                stdout=subprocess.DEVNULL,
                stderr=subprocess.PIPE,
                text=True,
                start_new_session=True,
            )
            try:
                proc.wait(timeout=delay)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                figures["killed"] += 1
            stderr = proc.communicate()[1]
            figures["kills"] += 1
            figures["tracebacks"] += "Traceback" in stderr
        end = subprocess.run(command(out), capture_output=True, text=True)
        figures["tracebacks"] += "Traceback" in end.stderr
        same = end.returncode == 0 and _tables(out) == _tables(reference)
        figures["identical" if same else "different"] += 1
        verdict = "identical" if same else "DIFFERENT"
        print(f"benchmark {r + 1}/{runs}: {verdict} (uninterrupted: {duration:.0f} s)", flush=True)
    return figures


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--runs", type=int, default=4, help="co-designs killed (default 4)")
    parser.add_argument("--kills", type=int, default=3, help="kills per run (default 3)")
    parser.add_argument("--benchmark-runs", type=int, default=1, help="benchmarks killed (default 1)")
    parser.add_argument("--seed", type=int, default=35)
    args = parser.parse_args()
    rng = random.Random(args.seed)
    with tempfile.TemporaryDirectory(prefix="eacorl-random-kills-") as folder:
        root = Path(folder)
        studies = {
            "co-design": (codesign_kills, args.runs),
            "benchmark": (benchmark_kills, args.benchmark_runs),
        }
        for name, (kill, runs) in studies.items():
            if not runs:
                continue
            figures = kill(root, runs, args.kills, rng)
            print(
                f"{name}: kills {figures['kills']}, processes killed {figures['killed']}, tracebacks seen "
                f"{figures['tracebacks']}, resumed runs identical {figures['identical']}, different "
                f"{figures['different']}",
                flush=True,
            )


if __name__ == "__main__":
    main()
