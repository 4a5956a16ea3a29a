"""Specialist re-evaluation in the report: where a run keeps it, and its table.

`eacorl verify RUN` (eacorl.verify) trains a fresh policy on each design alone, its specialist, as the
`fixed` run folder RUN/verify/<design>_s<seed>, and writes one row per design and specialist seed to
RUN/verify/verify.csv. The file's place is named here, in the lowest layer that reads it: eacorl.verify,
which writes it, sits above the report.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from eacorl.report.runs import Run, Table, best_run, by_method, method_label, read_table
from eacorl.report.success import CONFIDENCE, SUCCEEDS, success_rate, wilson_interval

VERIFY_DIR = "verify"
EVALUATION_SEED = "seed·100003 + 1"  # the loop's seed of generation 1, in words (eacorl.codesign.loop)


def verify_dir(run: Path) -> Path:
    return run / VERIFY_DIR


def summary_path(run: Path) -> Path:
    return verify_dir(run) / "verify.csv"


def summary_table(table: Table, run: Run) -> list[str]:
    """Markdown lines of a run's verify.csv: one row per design, best specialist median first. Its figures
    are those the run's fitness is read by (Fitness.readable: J, or success and return where J has tiers),
    and each design's specialists succeeding with their Wilson interval, where the task reports success."""
    cfg = run.cfg
    readable = run.readable
    codesign = [*readable, *(["success"] if "success" not in readable else [])]
    medians = [c for c in readable if c != "success"]
    seeds = sorted({int(s) for s in table["seed"]})
    entries = []
    for design in dict.fromkeys(table["design"]):
        rows = table["design"] == design
        first = int(np.flatnonzero(rows)[0])
        entries.append((float(np.median(table["fitness"][rows])), design, first, rows))
    entries.sort(key=lambda e: e[0])
    parts = "" if readable == ("fitness",) else f" ({', '.join(readable)})"
    header = [
        "design",
        "role",
        *(f"co-design {c}" for c in codesign),
        *(f"specialist seed {s}{parts}" for s in seeds),
        *(f"specialist median{'' if c == 'fitness' else ' ' + c}" for c in medians),
        f"specialists succeeding [Wilson {CONFIDENCE * 100:.0f} % CI]",
    ]
    lines = ["| " + " | ".join(header) + " |", "|" + " --- |" * len(header)]
    for _, design, first, rows in entries:
        by_seed = {int(s): k for s, k in zip(table["seed"][rows], np.flatnonzero(rows), strict=True)}
        per_seed = [
            ", ".join(_figure(c, table[c][by_seed[s]]) for c in readable) if s in by_seed else "—"
            for s in seeds
        ]
        success = table["success"][rows]
        rate = (
            success_rate(int(np.sum(success >= SUCCEEDS)), len(success))
            if np.isfinite(success).all()
            else "n/a"
        )
        cells = [
            design,
            table["role"][first],
            *(_figure(c, _codesign_value(run, table, first, c)) for c in codesign),
            *per_seed,
            *(_figure(c, float(np.median(table[c][rows]))) for c in medians),
            rate,
        ]
        lines.append("| " + " | ".join(str(c) for c in cells) + " |")
    iterations = int(table["iterations"][0])
    population = cfg.evolution.population_size
    lines += [
        "",
        f"Each specialist is a fresh policy trained on its design alone for {iterations} PPO iterations "
        f"({iterations * cfg.env.num_envs * cfg.ppo.num_steps_per_env:,} env steps of training) at the "
        f"run's own settings (a `fixed` run in `{VERIFY_DIR}/<design>_s<seed>`), then evaluated as the "
        f"co-design evaluates a design (`{table['fitness_definition'][0]}`, lower is better): its fitness is "
        f"the mean of {population} evaluations of {cfg.env.num_envs // population} episodes each, its "
        "success theirs. "
        f"Specialist seeds {', '.join(map(str, seeds))}; each evaluates with seed {EVALUATION_SEED}. "
        "Co-design figures: those of the lowest fitness the run recorded for that exact design (J* for its "
        "best design), — where it never evaluated it. "
        f"A specialist succeeds at a success rate of at least {SUCCEEDS}; the interval is Wilson's "
        f"({CONFIDENCE * 100:.0f} %): with {len(seeds)} specialists, all succeeding reads "
        f"[{wilson_interval(len(seeds), len(seeds))[0]:.2f}, 1.00].",
    ]
    return lines


def _codesign_value(run: Run, table: Table, row: int, column: str) -> float:
    """A figure of the co-design's own evaluation of a verified design: verify.csv keeps its fitness and
    success; any other is that of the run's generations.csv row of that fitness (NaN: never evaluated)."""
    if column in ("fitness", "success"):
        return float(table[f"codesign_{column}"][row])
    fitness = table["codesign_fitness"][row]
    same = np.flatnonzero(run.table["fitness"] == fitness) if run.table and column in run.table else []
    return float(run.table[column][same[0]]) if len(same) else math.nan


def _figure(column: str, value: float) -> str:
    if column == "success":
        return _success(value)
    return _fitness(value)


def verify_section(runs: list[Run], missing: list[str]) -> list[str]:
    """A table for each run that has been verified; each method's best run that has not is missing."""
    lines = []
    for run in runs:
        path = summary_path(run.folder)
        if path.exists():
            table = read_table(path)
            lines += [f"{method_label(run.method)} seed {run.seed} (`{run.folder}`):", ""]
            lines += [*summary_table(table, run), ""] if table else ["No specialist has finished.", ""]
    for method, group in by_method(runs).items():
        best = best_run(group)
        if best is not None and not summary_path(best.folder).exists():
            missing.append(
                f"no specialist re-evaluation of {method_label(method)}'s best run: "
                f"`eacorl verify {best.folder}`"
            )
    return lines or ["No specialist re-evaluation (see Missing).", ""]


def _fitness(value: float) -> str:
    return "—" if math.isnan(value) else f"{value:.3f}"


def _success(value: float) -> str:
    return "n/a" if math.isnan(value) else f"{value:.0%}"
