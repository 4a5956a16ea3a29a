"""A benchmark folder's finished results, exported in one of two forms (`eacorl benchmark --export`).

Both hold, of each task, its report and figures and every finished run and finished specialist with its
config, tables, best.json, sweeps and filmstrips; left out are unfinished runs and specialists, TensorBoard
logs and locks. A finished run without checkpoints is still finished (eacorl.compare.plan), so the suite
continued from either form repeats nothing it holds.

- A results folder (DEST, a folder), small enough to keep in git: no checkpoints, no ONNX files, no
  optimizer state, but each method's best run's best policy, RUN/best_policy/best.pt (taken from its newest
  checkpoint), which play, the sweeps, filmstrips and actuator demand run (a run whose folder has none
  still has the ONNX file it was copied with). Each task's folder in DEST is replaced whole, by a rename,
  once its new copy is complete: an export killed midway leaves DEST's older copy of that task.
  DEST/summary.md covers the tasks whose runs and specialists have all finished.
- An archive (FILE.tar.gz or .tgz), what another machine needs to continue the study: every finished run
  and specialist whole, with its ONNX file and its newest intact checkpoint (the one a resume, `eacorl
  play` or `eacorl verify` reads). Written under a temporary name and renamed into place, so an export
  killed midway leaves the older archive; `eacorl benchmark SUITE --out DIR --import FILE` unpacks it
  (`import_archive`) and continues the suite.

Neither replaces an earlier export that records a run further than the benchmark folder does.
"""

from __future__ import annotations

import csv
import io
import os
import shutil
import tarfile
from dataclasses import dataclass
from pathlib import Path

from eacorl.benchmark.runner import plan_task, specialist_statuses
from eacorl.benchmark.suite import SuiteTask
from eacorl.benchmark.summary import write_summary
from eacorl.codesign.run_store import RunStore
from eacorl.compare.pipeline import best_runs
from eacorl.compare.plan import run_status
from eacorl.config.schema import ConfigError
from eacorl.utils.folder_lock import LOCK_FILE

LEFT_OUT = ("tensorboard", LOCK_FILE)
ARCHIVE_SUFFIXES = (".tar.gz", ".tgz")
BEST_POLICY = "best.pt"  # the file play and the sweeps load (eacorl.play.session, eacorl.runs.api)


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


Files = dict[Path, Path]  # a file's path in the export, relative to its task's folder -> the file copied


def is_archive(path: Path) -> bool:
    return path.name.endswith(ARCHIVE_SUFFIXES)


def export_benchmark(tasks: list[SuiteTask], out: Path, dest: Path) -> list[TaskExport]:
    """The finished results of each task that has a folder in `out`, as an archive where `dest` is named
    as one (is_archive), else copied to the results folder dest/<name>."""
    if dest.resolve() == out.resolve():
        raise ConfigError(f"--export: the destination '{dest}' is the benchmark folder itself")
    present = [entry for entry in tasks if (out / entry.name).is_dir()]
    if is_archive(dest):
        return _export_archive(present, out, dest)
    dest.mkdir(parents=True, exist_ok=True)
    exports = []
    for entry in present:
        _check_nothing_lost(dest / entry.name, out / entry.name)
        export, files = _task_files(entry, out, whole=False)
        _write_folder(files, dest, entry.name)
        exports.append(export)
    exported = {e.name: e for e in exports}
    reported = [t.name for t in tasks if (dest / t.name / "report.md").exists()]
    complete = [name for name in reported if name not in exported or exported[name].complete]
    if complete:
        write_summary(dest, complete)
    return exports


def import_archive(archive: Path, out: Path, tasks: list[SuiteTask]) -> list[str]:
    """Unpack an archive of `export_benchmark` into out/<task> for each task it holds, all of them tasks of
    the suite (`tasks`) that `out` does not hold yet; the names of those tasks."""
    if not archive.is_file():
        raise ConfigError(f"--import: no archive '{archive}'")
    names = {entry.name for entry in tasks}
    try:
        with tarfile.open(archive, "r:*") as tar:
            held = sorted({Path(member.name).parts[0] for member in tar.getmembers()})
            unknown = [name for name in held if name not in names]
            if unknown or not held:
                raise ConfigError(
                    f"--import: '{archive}' holds {unknown or 'nothing'}, not the folders of this suite's "
                    f"tasks ({', '.join(sorted(names))})"
                )
            there = [name for name in held if (out / name).exists()]
            if there:
                raise ConfigError(
                    f"--import: '{out}' already holds {', '.join(there)}: import into a fresh --out, or move "
                    "those folders away"
                )
            out.mkdir(parents=True, exist_ok=True)
            for stale in out.glob(".import*"):  # an earlier import's, killed while unpacking
                shutil.rmtree(stale)
            staging = out / f".import{os.getpid()}"
            try:
                tar.extractall(staging, filter="data")  # refuses a path outside staging, links out of it
            except BaseException:
                shutil.rmtree(staging, ignore_errors=True)
                raise
    except (tarfile.TarError, OSError) as err:
        raise ConfigError(f"--import: cannot unpack '{archive}': {err}") from None
    for name in held:
        os.replace(staging / name, out / name)
    shutil.rmtree(staging)
    return held


def _export_archive(tasks: list[SuiteTask], out: Path, archive: Path) -> list[TaskExport]:
    _check_archive_nothing_lost(archive, out, {entry.name for entry in tasks})
    exports, members = [], {}
    for entry in tasks:
        export, files = _task_files(entry, out, whole=True)
        exports.append(export)
        members.update({Path(entry.name) / path: source for path, source in files.items()})
    archive.parent.mkdir(parents=True, exist_ok=True)
    partial = archive.with_name(f".{archive.name}.tmp{os.getpid()}")
    try:
        with tarfile.open(partial, "w:gz") as tar:
            for name, source in sorted(members.items()):
                tar.add(source, arcname=name.as_posix(), recursive=False)
        with partial.open("rb") as written:
            os.fsync(written.fileno())
        os.replace(partial, archive)
    finally:
        partial.unlink(missing_ok=True)
    return exports


def _task_files(entry: SuiteTask, out: Path, whole: bool) -> tuple[TaskExport, Files]:
    """What an export holds of a task (`whole`: an archive's, with checkpoints and ONNX files)."""
    source = out / entry.name
    specs = plan_task(entry, out)
    finished = [s for s in specs if run_status(s) == "done"]
    methods = {s.method for s in specs}
    files: Files = {}
    for item in sorted(source.iterdir()):
        if item.name not in methods and item.name not in LEFT_OUT and not item.name.startswith("."):
            files.update(_files(item, source, frozenset(), whole))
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
        files.update(_files(spec.folder, source, frozenset(left_out), whole))
    if not whole:
        for folder in best_runs(finished).values():
            files.update(_best_policy(RunStore(folder), source))
    export = TaskExport(entry.name, len(specs), len(finished), planned_specialists, finished_specialists)
    return export, files


def _files(path: Path, root: Path, left_out: frozenset[Path], whole: bool) -> Files:
    """The files below `path` an export keeps: of each run folder (a run's, a specialist's) in an archive
    its newest intact checkpoint alone, in a results folder no checkpoint, ONNX file or kept policy."""
    if path.is_file():
        return {path.relative_to(root): path}
    store = RunStore(path)
    files: Files = {}
    for item in sorted(path.iterdir()):
        if item.name in LEFT_OUT or item.name.startswith(".") or item.resolve() in left_out:
            continue
        if item == store.checkpoints:
            checkpoint = store.newest_intact_checkpoint() if whole else None
            if checkpoint is not None:
                files.update(_files(checkpoint, root, left_out, whole))
        elif whole or item not in (store.onnx_path, store.kept_policy):
            files.update(_files(item, root, left_out, whole))
    return files


def _best_policy(store: RunStore, root: Path) -> Files:
    """A method's best run's best policy for a results folder: best_policy/best.pt from the checkpoint play
    loads, else (a run copied without it) its ONNX file."""
    try:
        policy = store.best_policy_checkpoint("export") / BEST_POLICY
    except ConfigError:
        return {store.onnx_path.relative_to(root): store.onnx_path} if store.onnx_path.exists() else {}
    return {(store.kept_policy / BEST_POLICY).relative_to(root): policy}


def _write_folder(files: Files, dest: Path, name: str) -> None:
    for stale in dest.glob(f".{name}.export*"):  # an earlier export's, killed while copying
        shutil.rmtree(stale)
    staging = dest / f".{name}.export{os.getpid()}"
    staging.mkdir(parents=True)
    for path, source in files.items():
        (staging / path).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(source, staging / path)
    _replace(staging, dest / name)


def _check_nothing_lost(kept: Path, source: Path) -> None:
    """Every run and specialist that the kept copy records is in the source at least as far."""
    for best in sorted(kept.rglob("best.json")) if kept.is_dir() else []:
        run = best.parent
        _check_run(str(run), RunStore(run).recorded_generations(), source / run.relative_to(kept))


def _check_archive_nothing_lost(archive: Path, out: Path, exported: set[str]) -> None:
    """Every run and specialist an earlier archive records is in a task exported now, at least as far."""
    if not archive.exists():
        return
    try:
        with tarfile.open(archive, "r:*") as tar:
            names = set(tar.getnames())
            for name in sorted(names):
                run = Path(name).parent
                if Path(name).name != "generations.csv" or (run / "best.json").as_posix() not in names:
                    continue
                if run.parts[0] not in exported:
                    raise ConfigError(
                        f"--export: '{archive}' holds the task {run.parts[0]}, which this export does not: "
                        "exporting would lose it; export every task it holds, or to another file"
                    )
                reader = tar.extractfile(name)
                rows = csv.DictReader(io.TextIOWrapper(reader, newline="")) if reader is not None else []
                generations = max((int(row["generation"]) for row in rows), default=0)
                _check_run(f"{archive}: {run.as_posix()}", generations, out / run)
    except ConfigError:
        raise
    except (tarfile.TarError, OSError, KeyError, ValueError) as err:  # ValueError: a row not a number
        raise ConfigError(
            f"--export: '{archive}' exists but cannot be read ({err}): choose another name"
        ) from None


def _check_run(kept: str, generations: int, source: Path) -> None:
    if RunStore(source).recorded_generations() < generations:
        raise ConfigError(
            f"--export: '{kept}' records {generations} generations that '{source}' does not hold: "
            "exporting would lose them; continue the benchmark from a copy of the export instead"
        )


def _replace(staging: Path, target: Path) -> None:
    """target becomes staging; the old target (or one an export killed here left) is removed only once the
    new one is in its place."""
    if target.exists():
        os.replace(target, target.with_name(f".{target.name}.old{os.getpid()}"))
    os.replace(staging, target)
    for old in target.parent.glob(f".{target.name}.old*"):
        shutil.rmtree(old)
