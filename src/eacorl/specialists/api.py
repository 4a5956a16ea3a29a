"""`eacorl verify RUN`: every design judged by a policy of its own, not by the co-design's shared one.

The shared policy rewards the designs it happens to know. Here each design (the run's best, the original,
any given) gets specialists: fresh policies trained on it alone, one per seed 0..K-1, with one budget for
every design (default: the co-design's whole, eacorl.specialists.plan), each scored by the run's own
fitness. They are `fixed` run folders under RUN/verify, run through compare's job runner (here, or in
parallel on Ray), so a finished specialist is never repeated and a killed one resumes as `eacorl resume`
does; RUN/verify/verify.csv sums them up.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from eacorl.codesign.run_store import RunStore
from eacorl.compare.jobs import Job, execute_run, resources, run_jobs
from eacorl.compare.plan import RunSpec, Status, run_status
from eacorl.config import load_run_config
from eacorl.config.loader import config_to_yaml
from eacorl.config.schema import ConfigError
from eacorl.design.design_space import DesignError
from eacorl.report.runs import Run, Table, load_run, read_table
from eacorl.report.verify import verify_dir
from eacorl.specialists.defaults import DEFAULT_SEEDS
from eacorl.specialists.plan import (
    Design,
    chosen_designs,
    default_iterations,
    design_label,
    specialist_cfg,
    specialist_specs,
)
from eacorl.specialists.reuse import copy_finished_twin
from eacorl.specialists.summary import specialist_design, specialists, summary_rows, write_summary


@dataclass
class VerifyResult:
    run: Run  # the verified run
    statuses: dict[Path, Status]  # what each specialist of this call needed when it began
    summary: Path  # RUN/verify/verify.csv
    table: Table  # its columns: every finished specialist of the run


def verify(
    run: str | Path,
    designs: Sequence[Design] = (),
    iterations: int | None = None,
    seeds: int = DEFAULT_SEEDS,
    ray_address: str | None = None,
    gpus_per_run: float = 1.0,
) -> VerifyResult:
    """Train and evaluate the specialists of the run folder `run`: its best design, the original and
    `designs`, `seeds` seeds each, `iterations` PPO iterations each (None: the co-design's whole budget)."""
    # Absolute, because Ray workers do not run in this directory.
    folder = Path(run).resolve()
    if not (folder / "config.yaml").is_file():
        raise ConfigError(f"verify: '{run}' is not a run folder (no config.yaml)")
    source = load_run(folder)
    budget = default_iterations(source.cfg) if iterations is None else iterations
    if budget < 1:
        raise ConfigError(f"verify --iterations: a specialist trains at least 1 PPO iteration, got {budget}")
    check_seeds(seeds)
    chosen = chosen_designs(source, designs)
    _check_specialists(source, budget)
    specs = specialist_specs(source, chosen, seeds, budget)
    statuses = {spec.folder: run_status(spec) for spec in specs}
    counts = Counter(statuses.values())
    print(
        f"verify: {len(specs)} specialists ({len(chosen)} designs x {seeds} seeds, {budget} PPO iterations "
        f"each) in {verify_dir(folder)}: {counts['done']} finished, {counts['resume']} to resume, "
        f"{counts['start']} to start",
        flush=True,
    )
    jobs = [_job(source, spec, gpus_per_run) for spec in specs if statuses[spec.folder] != "done"]
    run_jobs(jobs, ray_address, prefix="verify")
    summary = write_summary(source, summary_rows(source))
    return VerifyResult(source, statuses, summary, read_table(summary))


def best_design_specialists(run: str | Path, iterations: int | None, seeds: int) -> tuple[Run, list[RunSpec]]:
    """The specialists of a run's best design alone, checked against those already below RUN/verify: a
    benchmark's, where the `fixed` method's own runs verify the original design."""
    check_seeds(seeds)
    source = load_run(Path(run).resolve())
    budget = default_iterations(source.cfg) if iterations is None else iterations
    _check_specialists(source, budget)
    return source, specialist_specs(source, chosen_designs(source, [], original=False), seeds, budget)


def verify_best_here(
    run: str | Path, iterations: int | None, seeds: int, twins_in: Sequence[Path] = ()
) -> Path:
    """Train the specialists of a finished run's best design one after another in this process (a
    benchmark job's second half), skipping finished ones and copying those that a run of `twins_in` has
    already trained (eacorl.specialists.reuse); RUN/verify/verify.csv."""
    source, specs = best_design_specialists(run, iterations, seeds)
    for spec in specs:
        twin = copy_finished_twin(spec, twins_in)
        if twin is None:
            execute_run(spec)
        else:
            print(f"verify: {spec.folder}: copied from {twin}, finished with its config", flush=True)
    return write_summary(source, summary_rows(source))


def check_seeds(seeds: int) -> None:
    """A design needs at least one specialist: with none, it has no figure to report."""
    if seeds < 1:
        raise ConfigError(f"verify --seeds: need at least 1 seed (one specialist per design), got {seeds}")


def _job(run: Run, spec: RunSpec, gpus_per_run: float) -> Job:
    label = f"specialist {design_label(run.space, specialist_design(run.space, spec.cfg))} seed {spec.seed}"
    return Job(label, execute_run, (spec,), *resources(spec.cfg, gpus_per_run), spec.folder)


def _check_specialists(run: Run, budget: int) -> None:
    """Every folder already below RUN/verify is a specialist of this run's config at this budget: designs
    compare only at one budget, and a folder of another run must not be continued as this one's."""
    for folder in specialists(run.folder):
        saved = load_run_config(RunStore(folder).config_path)
        try:
            design = specialist_design(run.space, saved)
        except DesignError as err:
            raise ConfigError(f"verify: '{folder}' is no specialist of run '{run.folder}': {err}") from None
        done = saved.codesign.base_iterations
        expected = specialist_cfg(run.cfg, run.space, design, saved.seed, done)
        if config_to_yaml(saved) != config_to_yaml(expected):
            raise ConfigError(
                f"verify: '{folder}' is no specialist of run '{run.folder}' (its config is not the run's "
                "with a specialist's method, design, budget and seed); move it away"
            )
        if done != budget:
            raise ConfigError(
                f"verify: '{verify_dir(run.folder)}' holds specialists of {done} PPO iterations; verify at "
                f"that budget (--iterations {done}) so that the designs compare, or move the folder away"
            )
