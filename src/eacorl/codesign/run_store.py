"""The run folder: crash-safe checkpoints and the human-readable views derived from them.

A generation is committed as one directory, checkpoints/gen_NNNN, written under a temporary name and
renamed into place: a run killed at any moment (even `kill -9` mid-write) has either the whole generation
or none of it. Everything else in the folder (generations.csv, learning_curve.csv, best.json,
policy.onnx) is a view rewritten, atomically, from the latest commit, so a resumed run neither loses nor
duplicates a row.
"""

from __future__ import annotations

import csv
import io
import json
import os
import shutil
from pathlib import Path
from typing import Any

from eacorl.codesign.trainer import Policy, PolicyTrainer
from eacorl.evolution.cmaes_driver import CmaesDriver
from eacorl.utils.atomic import atomic_write_json, atomic_write_text

KEEP_CHECKPOINTS = 2


class RunStore:
    def __init__(self, root: str | Path) -> None:
        self.root = Path(root)
        self.checkpoints = self.root / "checkpoints"
        self.config_path = self.root / "config.yaml"
        self.table_path = self.root / "generations.csv"
        self.curve_path = self.root / "learning_curve.csv"
        self.best_path = self.root / "best.json"
        self.onnx_path = self.root / "policy.onnx"
        self.tensorboard = self.root / "tensorboard"

    def sweep_path(self, groups: tuple[str, str]) -> Path:
        return self.root / "sweeps" / f"{groups[0]}__{groups[1]}.npz"

    def latest_checkpoint(self) -> Path | None:
        if not self.checkpoints.is_dir():
            return None
        done = sorted(p for p in self.checkpoints.iterdir() if p.is_dir() and p.name.startswith("gen_"))
        return done[-1] if done else None

    def completed_generations(self) -> int:
        """Generations of the latest commit (0: none yet, or PT-FT's pre-training only)."""
        checkpoint = self.latest_checkpoint()
        if checkpoint is None:
            return 0
        return int(json.loads((checkpoint / "loop.json").read_text())["generation"])

    def commit(
        self,
        generation: int,
        loop_state: dict[str, Any],
        policies: dict[str, Policy],
        trainer: PolicyTrainer,
        driver: CmaesDriver | None,
    ) -> Path:
        """Write one completed generation (0: pre-training only) as a single atomic directory."""
        final = self.checkpoints / f"gen_{generation:04d}"
        tmp = self.checkpoints / f".gen_{generation:04d}.tmp{os.getpid()}"
        shutil.rmtree(tmp, ignore_errors=True)
        tmp.mkdir(parents=True)
        for name, policy in policies.items():
            trainer.save(policy, tmp / f"{name}.pt")
        if driver is not None:
            driver.save(tmp / "cmaes.pkl")
        atomic_write_json(tmp / "loop.json", loop_state)
        if final.exists():
            shutil.rmtree(final)
        os.replace(tmp, final)
        _fsync_dir(self.checkpoints)
        self._prune(final)
        return final

    def restore(
        self, checkpoint: Path, trainer: PolicyTrainer
    ) -> tuple[dict[str, Any], dict[str, Policy], CmaesDriver | None]:
        loop_state = json.loads((checkpoint / "loop.json").read_text())
        policies = {p.stem: trainer.load(p) for p in sorted(checkpoint.glob("*.pt"))}
        cmaes = checkpoint / "cmaes.pkl"
        driver = CmaesDriver.load(cmaes) if cmaes.exists() else None
        return loop_state, policies, driver

    def write_views(self, loop_state: dict[str, Any], best: dict[str, Any] | None) -> None:
        records = loop_state["records"]
        if records:
            atomic_write_text(self.table_path, _csv(records))
        curve = loop_state["curve"]
        if curve:
            atomic_write_text(self.curve_path, _csv(curve))
        if best is not None:
            atomic_write_json(self.best_path, best)

    def _prune(self, keep: Path) -> None:
        done = sorted(p for p in self.checkpoints.iterdir() if p.is_dir() and p.name.startswith("gen_"))
        for old in done[:-KEEP_CHECKPOINTS]:
            if old != keep:
                shutil.rmtree(old, ignore_errors=True)
        for stale in self.checkpoints.glob(".gen_*.tmp*"):
            shutil.rmtree(stale, ignore_errors=True)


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
