"""Run a suite: every task's comparison in DIR/<name>, their runs on one packed job runner.

Each task is planned exactly as `eacorl compare` plans it, so DIR/<name> is a comparison folder (`eacorl
report DIR/<name>` reads it, `eacorl compare` continues it). All tasks' unfinished runs go to the job runner
together, so that the cores stay busy across tasks; where a task verifies, a run's job goes on, once the run
is finished, to train the specialists of its best design (eacorl.specialists), so that each finished job
leaves a seed complete. Then each task's comparison is run, which finds its runs finished and adds the
sweeps, filmstrips and report; last, DIR/summary.md over all tasks. Statuses are read from the folders, so a
killed benchmark continues where it was and never repeats a finished run or specialist.
"""

from __future__ import annotations

import dataclasses
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

from eacorl.benchmark.suite import SpecialistBudget, SuiteTask
from eacorl.benchmark.summary import write_summary
from eacorl.compare.jobs import Job, execute_run, run_job, run_jobs_packed
from eacorl.compare.pipeline import run_compare
from eacorl.compare.plan import RunSpec, Status, plan_runs, run_status
from eacorl.config.schema import ConfigError
from eacorl.specialists.api import best_design_specialists, verify_best_here


@dataclass
class BenchmarkResult:
    statuses: dict[Path, Status]  # what each run needed when the benchmark began
    specialists: dict[Path, Status]  # what each specialist of a finished run needed then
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
    budgets = {entry.name: entry.verify for entry in tasks}
    # Every folder of every task is checked before any work starts, so a config clash fails at once.
    statuses = {spec.folder: run_status(spec) for specs in plans.values() for spec in specs}
    # Per finished run of a verifying task, what each specialist of its best design needs.
    verified = {
        spec.folder: specialist_statuses(spec.folder, budgets[name])
        for name, specs in plans.items()
        if budgets[name] is not None
        for spec in specs
        if statuses[spec.folder] == "done"
    }
    for name, specs in plans.items():
        counts = Counter(statuses[s.folder] for s in specs)
        print(
            f"benchmark: {name}: {len(specs)} runs: {counts['done']} finished, {counts['resume']} to resume, "
            f"{counts['start']} to start{_specialists_line(specs, budgets[name], verified)}",
            flush=True,
        )
    jobs = [
        _job(name, spec, budgets[name])
        for name, specs in plans.items()
        for spec in specs
        if statuses[spec.folder] != "done"
        or any(status != "done" for status in verified.get(spec.folder, {}).values())
    ]
    run_jobs_packed(jobs, ray_address, prefix="benchmark", cores=cores)
    reports = {}
    for name, specs in plans.items():
        print(f"benchmark: {name}: sweeps and report", flush=True)
        result = run_compare(specs, out / name, ray_address, sweep_resolution, filmstrips)
        reports[name] = result.report
    summary = write_summary(out, list(plans))
    print(f"benchmark: summary of every task: {summary}", flush=True)
    specialists = {folder: status for run in verified.values() for folder, status in run.items()}
    return BenchmarkResult(statuses, specialists, reports, summary)


def run_and_verify(spec: RunSpec, budget: SpecialistBudget | None) -> Status:
    """A suite's job: one run to its last generation, then, where its task verifies, the specialists of its
    best design one after another in the same worker (their threads are the run's)."""
    status = execute_run(spec)
    if budget is not None:
        verify_best_here(spec.folder, budget.iterations, budget.seeds)
    return status


def _job(name: str, spec: RunSpec, budget: SpecialistBudget | None) -> Job:
    job = run_job(spec)
    label = f"{name} {job.label}" + (" and its specialists" if budget is not None else "")
    return dataclasses.replace(job, label=label, fn=run_and_verify, args=(spec, budget))


def specialist_statuses(run: Path, budget: SpecialistBudget) -> dict[Path, Status]:
    """What each specialist of a finished run's best design needs, by its folder."""
    _, specs = best_design_specialists(run, budget.iterations, budget.seeds)
    return {s.folder: run_status(s) for s in specs}


def _specialists_line(
    specs: list[RunSpec], budget: SpecialistBudget | None, verified: dict[Path, dict[Path, Status]]
) -> str:
    if budget is None:
        return ""
    done = sum(status == "done" for s in specs for status in verified.get(s.folder, {}).values())
    return f"; specialists of the best designs: {done} of {len(specs) * budget.seeds} finished"
