"""A suite's summary: DIR/summary.md and DIR/figures/suite.png over every task's comparison folder.

One panel per task, methods side by side: each seed's J* (the co-design's own fitness of its best design),
their median, and, where `eacorl verify` trained specialists for a seed's best design, its specialists'
beside it; a task whose fitness has tiers (success-then-return) gets a panel per figure it ranks by (its
success and its return) in place of J*, whose offset between the tiers no one reads. Per task, the
statistics of its report (eacorl.report.stats: medians and quartiles, distance to the known optimum,
every pair of methods with Holm-corrected Mann-Whitney tests and effect sizes, the specialists' success),
and a link to the task's own report.md.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import PercentFormatter

from eacorl.config.schema import ConfigError
from eacorl.report.runs import by_method, find_runs, method_color
from eacorl.report.stats import (
    MethodSummary,
    known_optimum,
    readable_medians,
    statistics_section,
    summarise,
)
from eacorl.utils.atomic import atomic_save_figure, atomic_write_text


def task_summaries(folder: Path) -> tuple[list[MethodSummary], list[str], float | None]:
    """The per-method summaries of one task's comparison folder, its statistics section, and the fitness
    of the task's known optimum where it compares with the runs' J* (None: no oracle)."""
    runs = [r for r in find_runs(folder) if r.table]
    groups = by_method(runs)
    summaries = [summarise(m, rs) for m, rs in groups.items()]
    try:
        optimum = known_optimum(runs)
    except ConfigError:
        optimum = None
    fitness = optimum.fitness if optimum is not None else None
    return summaries, statistics_section(summaries, runs[0].space, optimum), fitness


PANELS_PER_ROW = 4


def suite_figure(tasks: dict[str, list[MethodSummary]], optima: dict[str, float | None], path: Path) -> Path:
    """One panel per task, or, where its fitness has tiers (Fitness.readable: success-then-return), one
    per figure it ranks by: each method's seeds' best designs (dots), their median (bar), the specialists of
    each distinct verified design (rings), and the known optimum's fitness (a dashed line) where the task
    has one."""
    panels = [
        (name, column, summaries)
        for name, summaries in tasks.items()
        for column in dict.fromkeys(c for s in summaries for c in s.readable)
    ]
    columns = min(len(panels), PANELS_PER_ROW)
    rows = -(-len(panels) // columns)
    fig = Figure(figsize=(4.2 * columns + 0.6, 4.4 * rows), layout="constrained")
    grid = fig.subplots(rows, columns, squeeze=False).ravel()
    for spare in grid[len(panels) :]:
        spare.set_visible(False)
    axes = grid[: len(panels)]
    jitter = np.random.default_rng(0)  # fixed, so that the same folders draw the same figure
    for ax, (name, column, summaries) in zip(axes, panels, strict=True):
        for x, s in enumerate(summaries):
            color = method_color(s.method)
            values = s.best(column)
            ax.scatter(x - 0.15 + jitter.uniform(-0.12, 0.12, s.seeds), values, s=18, color=color, alpha=0.8)
            ax.hlines(np.median(values), x - 0.35, x + 0.05, color=color, linewidth=2.5)
            specialist = s.specialist_figures(column)
            if np.isfinite(specialist).any():
                offsets = jitter.uniform(-0.12, 0.12, len(specialist))
                ax.scatter(
                    x + 0.2 + offsets, specialist, s=24, facecolors="none", edgecolors=color, linewidths=1.2
                )
        if column == "fitness" and optima.get(name) is not None:
            ax.axhline(optima[name], color="black", linestyle="--", linewidth=1.0, label="known optimum")
            ax.legend(fontsize=8)
        ax.set_xticks(range(len(summaries)), [s.label for s in summaries], rotation=20, ha="right")
        ax.grid(alpha=0.3, axis="y")
        if column == "fitness":
            ax.set_title(name)
            ax.set_ylabel("J* of each seed (lower is better)")
        else:
            ax.set_title(f"{name}: {column}")
            ax.set_ylabel(f"{column} of each seed's best design (higher is better)")
        if column == "success":
            ax.set_ylim(-0.05, 1.05)
            ax.yaxis.set_major_formatter(PercentFormatter(1.0))
    # Two lines, so that a one-task figure holds the title too.
    fig.suptitle(
        "Each seed's best design (dots, bar: median; J*, or the figures a fitness of tiers ranks by);\n"
        "rings: the specialists of each verified design (median; success: the share that succeed)"
    )
    atomic_save_figure(fig, path, dpi=110)
    return path


def write_summary(out: Path, names: list[str]) -> Path:
    """out/summary.md and out/figures/suite.png for the tasks `names` (their folders out/<name>)."""
    tasks, optima, sections = {}, {}, []
    for name in names:
        folder = out / name
        if not any(r.table for r in find_runs(folder)):
            sections += [f"## {name}", "", "No run has finished a generation yet.", ""]
            continue
        summaries, statistics, optima[name] = task_summaries(folder)
        tasks[name] = summaries
        report = Path(os.path.relpath(folder / "report.md", out)).as_posix()
        sections += [f"## {name}", "", f"Its report: [{report}]({report}).", "", *statistics]
    lines = [f"# Benchmark: {', '.join(names)}", ""]
    if tasks:
        figures = out / "figures"
        figures.mkdir(exist_ok=True)
        figure = suite_figure(tasks, optima, figures / "suite.png")
        lines += [f"![J* per task and method]({Path(os.path.relpath(figure, out)).as_posix()})", ""]
        lines += [_winners(tasks), ""]
    path = out / "summary.md"
    atomic_write_text(path, "\n".join([*lines, *sections]) + "\n")
    return path


def _winners(tasks: dict[str, list[MethodSummary]]) -> str:
    """One line per task: the method with the lowest median J*, and what its best designs read."""
    best = []
    for name, summaries in tasks.items():
        lowest = min(summaries, key=lambda s: np.median(s.best_fitness))
        best.append(f"{name}: {readable_medians(lowest)}")
    return "Lowest median J* (whether it is significant: each task's pairs below): " + "; ".join(best) + "."
