"""Run a suite: every task's comparison in DIR/<name>, their runs on one packed job runner.

Each task is planned exactly as `eacorl compare` plans it, so DIR/<name> is a comparison folder (`eacorl
report DIR/<name>` reads it, `eacorl compare` continues it). All tasks' unfinished runs go to the job runner
together, so that the cores stay busy across tasks; then each task's comparison is run, which finds its runs
finished and adds the sweeps, filmstrips and report; last, DIR/summary.md over all tasks. Statuses are read
from the folders, so a killed benchmark continues where it was and never repeats a finished run.
"""

from __future__ import annotations

import dataclasses
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

from eacorl.benchmark.suite import SuiteTask
from eacorl.benchmark.summary import write_summary
from eacorl.compare.jobs import run_job, run_jobs_packed
from eacorl.compare.pipeline import run_compare
from eacorl.compare.plan import RunSpec, Status, plan_runs, run_status
from eacorl.config.schema import ConfigError


@dataclass
class BenchmarkResult:
    statuses: dict[Path, Status]  # what each run needed when the benchmark began
    reports: dict[str, Path]  # task name -> its report.md
    summary: Path  # DIR/summary.md over all tasks (eacorl.benchmark.summary)


def plan_task(entry: SuiteTask, out: Path) -> list[RunSpec]:
    """The runs of one suite task in its comparison folder out/<name>."""
    try:
        return plan_runs(
            entry.task, entry.methods, entry.seeds, entry.preset, out / entry.name, entry.overrides
        )
    except ConfigError as err:
        raise ConfigError(f"suite task '{entry.name}': {err}") from None


def run_benchmark(
    tasks: list[SuiteTask],
    out: Path,
    ray_address: str | None = None,
    sweep_resolution: int = 5,
    filmstrips: bool = True,
    cores: int | None = None,
) -> BenchmarkResult:
    plans = {entry.name: plan_task(entry, out) for entry in tasks}
    # Every folder of every task is checked before any work starts, so a config clash fails at once.
    statuses = {spec.folder: run_status(spec) for specs in plans.values() for spec in specs}
    for name, specs in plans.items():
        counts = Counter(statuses[s.folder] for s in specs)
        print(
            f"benchmark: {name}: {len(specs)} runs: {counts['done']} finished, {counts['resume']} to resume, "
            f"{counts['start']} to start",
            flush=True,
        )
    jobs = [
        dataclasses.replace(job, label=f"{name} {job.label}")
        for name, specs in plans.items()
        for job in (run_job(s) for s in specs if statuses[s.folder] != "done")
    ]
    run_jobs_packed(jobs, ray_address, prefix="benchmark", cores=cores)
    reports = {}
    for name, specs in plans.items():
        print(f"benchmark: {name}: sweeps and report", flush=True)
        result = run_compare(specs, out / name, ray_address, sweep_resolution, filmstrips)
        reports[name] = result.report
    summary = write_summary(out, list(plans))
    print(f"benchmark: summary of every task: {summary}", flush=True)
    return BenchmarkResult(statuses, reports, summary)
