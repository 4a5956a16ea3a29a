"""The run folder: crash-safe checkpoints and the human-readable views derived from them.

A generation is committed as one directory, checkpoints/gen_NNNN, written under a temporary name and
renamed into place: a run killed at any moment (even `kill -9` mid-write) has either the whole generation
or none of it. Everything else in the folder (generations.csv, learning_curve.csv, best.json,
policy.onnx) is a view rewritten, atomically, from the latest commit, so a resumed run neither loses nor
duplicates a row.

A checkpoint holds data in a versioned format (eacorl.utils.checkpoint): loop.json, the policies as the
trainer saves them, the optimizer's state (optimizer.json and its library's files) and a manifest of them
all. A checkpoint that cannot be read is named in the error, and a resumed run continues from the newest
intact one it keeps (it says so). One process at a time writes a folder (`writing`).
"""

from __future__ import annotations

import contextlib
import csv
import io
import logging
import os
import shutil
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

from eacorl.codesign.state import LoopState
from eacorl.config.schema import ConfigError
from eacorl.evolution.legacy import load_format0
from eacorl.evolution.optimizer import STATE_FILE, DesignSearch
from eacorl.rl.types import Policy, PolicyTrainer
from eacorl.utils.atomic import atomic_write_json, atomic_write_text
from eacorl.utils.checkpoint import (
    FORMAT,
    CheckpointError,
    RunFolderError,
    read_json,
    verify_checkpoint,
    write_manifest,
)
from eacorl.utils.folder_lock import FolderLock

KEEP_CHECKPOINTS = 2
log = logging.getLogger(__name__)
Restored = tuple[LoopState, dict[str, Policy], DesignSearch | None]


class RunStore:
    def __init__(self, root: str | Path) -> None:
        self.root = Path(root)
        self.checkpoints = self.root / "checkpoints"
        self.config_path = self.root / "config.yaml"
        self.table_path = self.root / "generations.csv"
        self.curve_path = self.root / "learning_curve.csv"
        self.best_path = self.root / "best.json"
        self.onnx_path = self.root / "policy.onnx"
        # A results folder's copy of the best policy, its checkpoints left out (eacorl.benchmark.export).
        self.kept_policy = self.root / "best_policy"
        self.tensorboard = self.root / "tensorboard"
        # Where each Ray job that worked on the run ran, one row per job (eacorl.compare.jobs).
        self.nodes_path = self.root / "nodes.csv"
        self._lock = FolderLock(self.root)

    @contextlib.contextmanager
    def writing(self) -> Iterator[RunStore]:
        """Hold the folder for this process while it writes (RunLockedError if another one does)."""
        self._lock.acquire()
        try:
            yield self
        finally:
            self._lock.release()

    def sweep_path(self, groups: tuple[str, str]) -> Path:
        return self.root / "sweeps" / f"{groups[0]}__{groups[1]}.npz"

    def committed(self) -> list[Path]:
        """The committed generations' checkpoints, oldest first."""
        if not self.checkpoints.is_dir():
            return []
        return sorted(p for p in self.checkpoints.iterdir() if p.is_dir() and p.name.startswith("gen_"))

    def latest_checkpoint(self) -> Path | None:
        done = self.committed()
        return done[-1] if done else None

    def best_policy_checkpoint(self, command: str) -> Path:
        """The folder of the best policy (best.pt) beside best.json: the newest checkpoint, or in a results
        folder without checkpoints the copy kept of a method's best run (best_policy/); else a ConfigError
        for `command` that tells a run that has none yet from one whose policy was left out (an export)."""
        checkpoint = self.latest_checkpoint()
        if checkpoint is not None and (checkpoint / "best.pt").exists() and self.best_path.exists():
            return checkpoint
        if checkpoint is None and (self.kept_policy / "best.pt").exists() and self.best_path.exists():
            return self.kept_policy
        if checkpoint is None and self.best_path.exists():
            raise ConfigError(
                f"{command}: run '{self.root}' has its results (best.json) but no checkpoints, so no policy "
                "to run: a results folder keeps the policy of each method's best run only (best_policy/); "
                "use that run, or this one from the study's archive (eacorl benchmark --export FILE.tar.gz)"
            )
        raise ConfigError(f"{command}: run '{self.root}' has no completed generation with a best policy yet")

    def completed_generations(self) -> int:
        """Generations of the checkpoint a resumed run continues from (0: none yet, or PT-FT's pre-training
        only): the newest intact one."""
        checkpoint = self.newest_intact_checkpoint()
        return 0 if checkpoint is None else int(read_json(checkpoint / "loop.json")["generation"])

    def newest_intact_checkpoint(self) -> Path | None:
        for checkpoint in reversed(self.committed()):
            try:
                verify_checkpoint(checkpoint, STATE_FILE)
                return checkpoint
            except CheckpointError:
                continue
        return None

    def recorded_generations(self) -> int:
        """Generations the folder's views record (generations.csv, with best.json): what a results folder
        whose checkpoints were left out (eacorl.benchmark.export) still says of its run."""
        if not self.best_path.exists() or not self.table_path.exists():
            return 0
        with self.table_path.open(newline="") as table:
            return max((int(row["generation"]) for row in csv.DictReader(table)), default=0)

    def commit(
        self,
        generation: int,
        loop_state: LoopState,
        policies: dict[str, Policy],
        trainer: PolicyTrainer,
        search: DesignSearch | None,
    ) -> Path:
        """Write one completed generation (0: pre-training only) as a single atomic directory."""
        final = self.checkpoints / f"gen_{generation:04d}"
        tmp = self.checkpoints / f".gen_{generation:04d}.tmp{os.getpid()}"
        shutil.rmtree(tmp, ignore_errors=True)
        tmp.mkdir(parents=True)
        for name, policy in policies.items():
            trainer.save(policy, tmp / f"{name}.pt")
        if search is not None:
            search.save(tmp)
        atomic_write_json(tmp / "loop.json", loop_state.to_json())
        write_manifest(tmp)
        if final.exists():
            shutil.rmtree(final)
        os.replace(tmp, final)
        _fsync_dir(self.checkpoints)
        self._prune(final)
        return final

    def restore(
        self, checkpoint: Path, trainer: PolicyTrainer, new_search: Callable[[], DesignSearch] | None
    ) -> Restored:
        """Loop state, policies and (built by `new_search`, None for the fixed design) the optimizer."""
        version = verify_checkpoint(checkpoint, STATE_FILE)
        loop_state = LoopState.from_json(read_json(checkpoint / "loop.json"))
        policies = {p.stem: _load_policy(trainer, p) for p in sorted(checkpoint.glob("*.pt"))}
        search = None
        if new_search is not None:
            search = new_search()
            if version == 0:
                load_format0(checkpoint, search)
            else:
                search.load(checkpoint)
        if version == 0:
            log.warning(
                "eacorl: checkpoint %s has format 0 (before checkpoint versions): read as such; this eacorl "
                "writes format %d",
                checkpoint,
                FORMAT,
            )
        return loop_state, policies, search

    def restore_latest(
        self, trainer: PolicyTrainer, new_search: Callable[[], DesignSearch] | None
    ) -> Restored | None:
        """`restore` of the newest checkpoint that can be read (None: no checkpoint yet)."""
        damaged: list[CheckpointError] = []
        for checkpoint in reversed(self.committed()):
            try:
                restored = self.restore(checkpoint, trainer, new_search)
            except CheckpointError as err:
                damaged.append(err)
                continue
            for err in damaged:
                log.warning("eacorl: %s; continuing from %s, the newest intact checkpoint", err, checkpoint)
            return restored
        if damaged:
            reasons = "; ".join(map(str, damaged))
            raise RunFolderError(f"run folder '{self.root}' has no checkpoint that can be read: {reasons}")
        recorded = self.recorded_generations()
        if recorded:
            # Starting over would overwrite the results that are all that is left of this run.
            raise RunFolderError(
                f"run folder '{self.root}' holds results up to generation {recorded} but no checkpoint "
                "to continue from (they were left out); choose another folder"
            )
        return None

    def write_views(self, loop_state: LoopState, best: dict[str, Any] | None) -> None:
        if loop_state.records:
            atomic_write_text(self.table_path, _csv(loop_state.records))
        if loop_state.curve:
            atomic_write_text(self.curve_path, _csv(loop_state.curve))
        if best is not None:
            atomic_write_json(self.best_path, best)

    def _prune(self, keep: Path) -> None:
        for old in self.committed()[:-KEEP_CHECKPOINTS]:
            if old != keep:
                shutil.rmtree(old, ignore_errors=True)
        for stale in self.checkpoints.glob(".gen_*.tmp*"):
            shutil.rmtree(stale, ignore_errors=True)


def _load_policy(trainer: PolicyTrainer, path: Path) -> Policy:
    try:
        return trainer.load(path)
    except CheckpointError:
        raise
    except Exception as err:  # whatever the trainer's deserialiser raises for a damaged file
        raise CheckpointError(path, f"{type(err).__name__}: {err}") from err


def _csv(rows: list[dict[str, Any]]) -> str:
    out = io.StringIO()
    writer = csv.DictWriter(out, fieldnames=list(rows[0]), lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    return out.getvalue()


def _fsync_dir(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)
