"""Run a suite: every task's comparison in DIR/<name>, their runs on one packed job runner.

Each task is planned exactly as `eacorl compare` plans it, so DIR/<name> is a comparison folder (`eacorl
report DIR/<name>` reads it, `eacorl compare` continues it). All tasks' unfinished runs go to the job runner
together, so that the cores stay busy across tasks; where a task verifies, a run's job goes on, once the run
is finished, to train the specialists of its best design (eacorl.specialists), so that each finished job
leaves a seed complete. As soon as a task's last job has finished, its comparison is run, which finds its
runs finished and adds the sweeps, filmstrips and report, and DIR/summary.md is rewritten over every task
reported so far: a suite that runs for days lands its results task by task. A task that was finished and
reported before the benchmark began keeps its report (`eacorl report DIR/<name>` rewrites it). Statuses are
read from the folders, so a killed benchmark continues where it was and never repeats a finished run or
specialist.
"""

from __future__ import annotations

import dataclasses
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from eacorl.benchmark.suite import SpecialistBudget, SuiteTask
from eacorl.benchmark.summary import write_summary
from eacorl.compare.jobs import Job, JobsFailed, execute_run, run_job, run_jobs_packed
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
    summary_tasks: list[str] | None = None,
) -> BenchmarkResult:
    """Run `tasks` into out/<name>; DIR/summary.md covers those of `summary_tasks` (default: `tasks`) that
    have a report, rewritten after each task's report."""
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
    pending = [
        (name, spec)
        for name, specs in plans.items()
        for spec in specs
        if statuses[spec.folder] != "done"
        or any(status != "done" for status in verified.get(spec.folder, {}).values())
    ]
    summarised = summary_tasks if summary_tasks is not None else list(plans)
    reports: dict[str, Path] = {}
    written: list[str] = []  # tasks reported by this call
    report_failures: list[tuple[str, BaseException]] = []

    def report_file(name: str) -> Path:
        return out / name / "report.md"

    def summarise() -> None:
        write_summary(out, [t for t in summarised if report_file(t).is_file()])

    def report(name: str) -> None:
        """The task's sweeps, filmstrips and report (its comparison, whose runs are all finished), then
        the summary. A failure is reported with the others at the end, so that the other tasks go on."""
        print(f"benchmark: {name}: sweeps and report", flush=True)
        try:
            compared = run_compare(plans[name], out / name, ray_address, sweep_resolution, filmstrips)
            reports[name] = compared.report
            summarise()
            written.append(name)
        except Exception as err:  # any error of the task's sweeps or report, raised below
            print(f"benchmark: {name}: the report FAILED: {err}", flush=True)
            report_failures.append((name, err))

    # A task is reported as soon as its last job has finished, while other tasks' jobs go on.
    jobs_left = Counter(name for name, _ in pending)

    def job_done(n: int) -> None:
        name = pending[n][0]
        jobs_left[name] -= 1
        if jobs_left[name] == 0:
            report(name)

    task_runs = {name: [s.folder for s in specs] for name, specs in plans.items()}
    jobs = [_job(name, spec, budgets[name], task_runs[name]) for name, spec in pending]
    run_jobs_packed(jobs, ray_address, prefix="benchmark", cores=cores, on_done=job_done)
    for name in plans:
        if name in jobs_left:
            continue
        kept = report_file(name)
        if kept.is_file():
            # Written when its runs finished, from folders that may since have lost their checkpoints to an
            # export: rewriting it from those would drop what needs a policy (demand, speed checks).
            print(f"benchmark: {name}: every run was finished and reported: {kept} kept", flush=True)
            reports[name] = kept
        else:
            report(name)
    if report_failures:
        raise JobsFailed("benchmark reports", report_failures)
    summary = out / "summary.md"
    if not written:  # else the last report wrote it, over every task reported by then
        summarise()
    print(f"benchmark: summary of every task: {summary}", flush=True)
    specialists = {folder: status for run in verified.values() for folder, status in run.items()}
    return BenchmarkResult(statuses, specialists, reports, summary)


def run_and_verify(spec: RunSpec, budget: SpecialistBudget | None, task_runs: Sequence[Path] = ()) -> Status:
    """A suite's job: one run to its last generation, then, where its task verifies, the specialists of its
    best design one after another in the same worker (their threads are the run's), each copied instead
    where another of the task's runs (`task_runs`) has finished one of its config: the `fixed` method's
    seeds share one design."""
    status = execute_run(spec)
    if budget is not None:
        verify_best_here(spec.folder, budget.iterations, budget.seeds, task_runs)
    return status


def _job(name: str, spec: RunSpec, budget: SpecialistBudget | None, task_runs: list[Path]) -> Job:
    job = run_job(spec)
    label = f"{name} {job.label}" + (" and its specialists" if budget is not None else "")
    return dataclasses.replace(job, label=label, fn=run_and_verify, args=(spec, budget, task_runs))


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
