"""A specialist already trained elsewhere, copied instead of trained again.

A specialist is a function of its config alone (design, seed, budget, the task's settings): two runs whose
best designs agree plan specialists of one config, which train to the same bits (the `fixed` method's 10
seeds of docs/results/benchmark_cpu/strider held one ONNX file per specialist seed, byte for byte, at
commit d444b2a). So a
benchmark job, before it trains a specialist, looks for a finished one of the same folder name and config
below another run of its task and copies it, recording in COPIED_FROM where from (relative to the copy).

Only a finished folder that no process is writing is copied (its lock is held while copying), and the copy
is renamed into place whole, so a killed copy leaves either the whole specialist or none of it.
"""

from __future__ import annotations

import os
import shutil
from collections.abc import Sequence
from pathlib import Path

from eacorl.compare.plan import RunSpec, run_status
from eacorl.config.schema import ConfigError
from eacorl.report.verify import verify_dir
from eacorl.utils.atomic import atomic_write_text
from eacorl.utils.folder_lock import LOCK_FILE, FolderLock, RunLockedError

COPIED_FROM = "copied_from.txt"
STAGING_PREFIX = ".copy-"  # a copy under way: verify/.copy-<name>.<pid> (eacorl.specialists.summary skips it)


def copy_finished_twin(spec: RunSpec, runs: Sequence[Path]) -> Path | None:
    """Copy into spec.folder a finished specialist of spec's config below another of `runs`' verify
    folders; the folder copied, or None where there is none (or spec.folder is already begun)."""
    if spec.folder.exists() and any(spec.folder.iterdir()):
        return None
    for run in runs:
        twin = verify_dir(run) / spec.folder.name
        try:  # run_status compares the twin's saved config with spec's, and raises where they differ
            if run_status(RunSpec(spec.method, spec.seed, twin, spec.cfg)) != "done":
                continue
        except ConfigError:  # another config, or one this version cannot read: no twin
            continue
        lock = FolderLock(twin)
        try:
            lock.acquire()
        except RunLockedError:  # still being written (its views may lag its last checkpoint)
            continue
        try:
            _copy_whole(twin, spec.folder)
        finally:
            lock.release()
        return twin
    return None


def _copy_whole(source: Path, target: Path) -> None:
    for stale in target.parent.glob(f"{STAGING_PREFIX}{target.name}.*"):  # a killed copy's
        shutil.rmtree(stale)
    staging = target.parent / f"{STAGING_PREFIX}{target.name}.{os.getpid()}"
    shutil.copytree(source, staging, ignore=shutil.ignore_patterns(LOCK_FILE))
    atomic_write_text(staging / COPIED_FROM, os.path.relpath(source.resolve(), target.resolve()) + "\n")
    if target.exists():  # empty (checked by the caller): a rename replaces an empty folder
        target.rmdir()
    os.replace(staging, target)
