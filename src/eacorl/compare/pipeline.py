"""`eacorl compare`: every method x seed, then heat-map sweeps and filmstrips of each method's best run, then
the report. Every step skips what the folder already holds, so a killed comparison continues where it was.
"""

from __future__ import annotations

import json
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

from eacorl.codesign.run_store import RunStore
from eacorl.compare.jobs import missing_sweeps, run_job, run_jobs, sweep_job
from eacorl.compare.plan import RunSpec, Status, run_status


@dataclass
class CompareResult:
    statuses: dict[Path, Status]  # what each run needed when the comparison began
    best_runs: dict[str, Path]  # method -> its run with the lowest J*
    report: Path


def run_compare(
    specs: list[RunSpec],
    out: Path,
    ray_address: str | None = None,
    sweep_resolution: int = 5,
    filmstrips: bool = True,
    gpus_per_run: float = 1.0,
) -> CompareResult:
    # Every folder is checked before any work starts, so a config clash fails at once, not hours in.
    statuses = {spec.folder: run_status(spec) for spec in specs}
    counts = Counter(statuses.values())
    print(
        f"compare: {len(specs)} runs in {out}: {counts['done']} finished, {counts['resume']} to resume, "
        f"{counts['start']} to start",
        flush=True,
    )
    run_jobs([run_job(s, gpus_per_run) for s in specs if statuses[s.folder] != "done"], ray_address)

    best = best_runs(specs)
    if sweep_resolution > 0:
        sweeps = [(folder, missing_sweeps(folder)) for folder in best.values()]
        sweep_jobs = [sweep_job(f, pairs, sweep_resolution, gpus_per_run) for f, pairs in sweeps if pairs]
        run_jobs(sweep_jobs, ray_address)
    if filmstrips:
        _render_filmstrips(best)

    from eacorl.report.write import write_report

    report = write_report(out)
    print(f"compare: report -> {report}", flush=True)
    return CompareResult(statuses, best, report)


def best_runs(specs: list[RunSpec]) -> dict[str, Path]:
    """For each method, the run folder whose best.json has the lowest fitness J*."""
    best: dict[str, tuple[float, Path]] = {}
    for spec in specs:
        path = RunStore(spec.folder).best_path
        if not path.exists():
            continue
        fitness = float(json.loads(path.read_text())["fitness"])
        if spec.method not in best or fitness < best[spec.method][0]:
            best[spec.method] = (fitness, spec.folder)
    return {method: folder for method, (_, folder) in best.items()}


def _render_filmstrips(best: dict[str, Path]) -> None:
    from eacorl.play.offscreen import write_best_filmstrip
    from eacorl.play.paths import filmstrip_path
    from eacorl.play.render import RenderError

    for folder in best.values():
        if filmstrip_path(folder).exists():
            continue
        try:
            write_best_filmstrip(folder)
        except RenderError as err:
            # A machine without offscreen OpenGL still gets its report, which says the filmstrip is missing.
            print(f"compare: no filmstrip of {folder}: {err}", flush=True)
            return
