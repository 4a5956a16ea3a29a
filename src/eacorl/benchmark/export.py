"""A benchmark folder's finished results, copied to a folder that can be kept (in git) and continued.

What is copied of each task: its report and figures, and every finished run and finished specialist with its
tables, best.json, policy.onnx, sweeps and filmstrips; left out are unfinished runs and specialists,
TensorBoard logs, locks and checkpoints, but for the newest checkpoint of each method's best run, which the
sweeps, filmstrips and actuator demand of a later session need (a method's best run over more seeds is
either that one or a new run). A finished run without checkpoints is still finished (eacorl.compare.plan),
so `eacorl benchmark SUITE --out COPY` on a copy of DEST continues the suite, repeating nothing it holds.

Each task's folder in DEST is replaced whole, by a rename, once its new copy is complete: an export killed
midway leaves DEST's older copy of that task. DEST/summary.md covers the tasks whose runs and specialists
have all finished.
"""

from __future__ import annotations

import os
import shutil
from dataclasses import dataclass
from pathlib import Path

from eacorl.benchmark.runner import plan_task, specialist_statuses
from eacorl.benchmark.suite import SuiteTask
from eacorl.benchmark.summary import write_summary
from eacorl.codesign.run_store import RunStore
from eacorl.compare.pipeline import best_runs
from eacorl.compare.plan import run_status
from eacorl.config.schema import ConfigError

LEFT_OUT = ("checkpoints", "tensorboard", ".lock")


@dataclass(frozen=True)
class TaskExport:
    name: str
    runs: int  # runs the task plans
    finished: int  # of them, copied
    specialists: int  # specialists the finished runs plan (0: the task does not verify)
    specialists_finished: int  # of them, copied

    @property
    def complete(self) -> bool:
        return self.finished == self.runs and self.specialists_finished == self.specialists

    def line(self) -> str:
        text = f"export: {self.name}: {self.finished} of {self.runs} runs finished"
        if self.specialists:
            text += f", {self.specialists_finished} of {self.specialists} specialists"
        return text + (" (complete)" if self.complete else "; the rest left out")


def export_benchmark(tasks: list[SuiteTask], out: Path, dest: Path) -> list[TaskExport]:
    """Copy the finished results of each task that has a folder in `out` to dest/<name>."""
    if dest.resolve() == out.resolve():
        raise ConfigError(f"--export: the destination '{dest}' is the benchmark folder itself")
    dest.mkdir(parents=True, exist_ok=True)
    exports = [_export_task(entry, out, dest) for entry in tasks if (out / entry.name).is_dir()]
    exported = {e.name: e for e in exports}
    reported = [t.name for t in tasks if (dest / t.name / "report.md").exists()]
    complete = [name for name in reported if name not in exported or exported[name].complete]
    if complete:
        write_summary(dest, complete)
    return exports


def _export_task(entry: SuiteTask, out: Path, dest: Path) -> TaskExport:
    source = out / entry.name
    _check_nothing_lost(dest / entry.name, source)
    specs = plan_task(entry, out)
    finished = [s for s in specs if run_status(s) == "done"]
    for stale in dest.glob(f".{entry.name}.export*"):  # an earlier export's, killed while copying
        shutil.rmtree(stale)
    staging = dest / f".{entry.name}.export{os.getpid()}"
    methods = {s.method for s in specs}
    for item in source.iterdir():
        if item.name in methods or item.name in LEFT_OUT or item.name.startswith("."):
            continue
        _copy(item, staging / item.name)
    planned_specialists = finished_specialists = 0
    for spec in finished:
        left_out = set()
        if entry.verify is not None:
            statuses = specialist_statuses(spec.folder, entry.verify)
            left_out = {folder.resolve() for folder, status in statuses.items() if status != "done"}
            planned_specialists += len(statuses)
            finished_specialists += len(statuses) - len(left_out)
            if left_out:  # its table of the specialists is of a set that is not all kept
                left_out.add((spec.folder / "verify" / "verify.csv").resolve())
        _copy(spec.folder, staging / spec.folder.relative_to(source), left_out)
    for folder in best_runs(finished).values():
        _keep_newest_checkpoint(folder, staging / folder.relative_to(source))
    _replace(staging, dest / entry.name)
    return TaskExport(entry.name, len(specs), len(finished), planned_specialists, finished_specialists)


def _check_nothing_lost(kept: Path, source: Path) -> None:
    """Every run and specialist that the kept copy records is in the source at least as far."""
    for best in sorted(kept.rglob("best.json")) if kept.is_dir() else []:
        run = best.parent
        generations = RunStore(run).recorded_generations()
        if RunStore(source / run.relative_to(kept)).recorded_generations() < generations:
            raise ConfigError(
                f"--export: '{run}' records {generations} generations that '{source}' does not hold: "
                "exporting would lose them; continue the benchmark from a copy of the export instead"
            )


def _copy(source: Path, target: Path, left_out: set[Path] | frozenset[Path] = frozenset()) -> None:
    if source.is_file():
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(source, target)
        return

    def ignored(folder: str, names: list[str]) -> list[str]:
        return [n for n in names if n in LEFT_OUT or (Path(folder) / n).resolve() in left_out]

    shutil.copytree(source, target, ignore=ignored)


def _keep_newest_checkpoint(run: Path, copy: Path) -> None:
    checkpoint = RunStore(run).newest_intact_checkpoint()
    if checkpoint is not None:
        shutil.copytree(checkpoint, copy / "checkpoints" / checkpoint.name)


def _replace(staging: Path, target: Path) -> None:
    """target becomes staging; the old target (or one an export killed here left) is removed only once the
    new one is in its place."""
    staging.mkdir(parents=True, exist_ok=True)
    if target.exists():
        os.replace(target, target.with_name(f".{target.name}.old{os.getpid()}"))
    os.replace(staging, target)
    for old in target.parent.glob(f".{target.name}.old*"):
        shutil.rmtree(old)
