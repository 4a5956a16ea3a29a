"""A multi-objective run's front: task fitness against each cost, and its designs in hardware units.

The front is of every design the run evaluated (generations.csv), by its objectives (codesign.objectives:
the fitness, then costs; all minimised), as the run's pareto.csv. The figure draws each design's return
(success filled, failure hollow) against each cost, so that a fitness with a success bonus stays readable;
the front's designs are numbered, and the table lists each with its parts. The original design is marked
where some run of the report evaluated it (a fixed run, or the search itself).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from eacorl.design.hardware import hardware_values
from eacorl.evolution.pareto import non_dominated
from eacorl.report.runs import Run, method_color, method_label
from eacorl.report.success import SUCCEEDS
from eacorl.utils.atomic import atomic_save_figure


def front_order(run: Run) -> np.ndarray:
    """The rows of the run's generations.csv that no other row dominates in its objectives, by fitness:
    the front's numbering in the figure and the table."""
    columns = ["fitness", *(f"cost_{name}" for name in run.cfg.codesign.objectives[1:])]
    front = np.flatnonzero(non_dominated(np.column_stack([run.table[c] for c in columns])))
    return front[np.argsort(run.table["fitness"][front], kind="stable")]


def pareto_section(runs: list[Run], figures: Path, image: Callable[[Path, str], str]) -> list[str]:
    """Figure and table of each multi-objective run's front; [] when no run is multi-objective.

    image(path, alt): the markdown that shows the figure at `path`."""
    lines: list[str] = []
    original = _original_evaluations(runs)
    for run in runs:
        if not run.cfg.codesign.multi_objective or not run.table:
            continue
        name = f"{run.method}_seed_{run.seed}"
        order = front_order(run)
        path = front_figure(run, order, original, figures / f"pareto_{name}.png")
        lines += [
            f"{method_label(run.method)} seed {run.seed}: {len(run.table['fitness'])} designs evaluated, "
            f"objectives {', '.join(run.cfg.codesign.objectives)} (all minimised).",
            "",
            image(path, f"Pareto front of {method_label(run.method)} seed {run.seed}"),
            "",
            front_table(run, order),
            "",
        ]
    return lines


def front_figure(run: Run, order: np.ndarray, original: float | None, path: Path) -> Path:
    """One panel per cost: every evaluated design's return against the cost, the front (rows `order`)
    numbered."""
    costs = list(run.cfg.codesign.objectives[1:])
    table = run.table
    succeeded = table["success"] >= SUCCEEDS
    fig = Figure(figsize=(5.6 * len(costs) + 0.4, 4.6), layout="constrained")
    axes = fig.subplots(1, len(costs), squeeze=False)[0]
    color = method_color(run.method)
    for ax, cost in zip(axes, costs, strict=True):
        x, y = table[f"cost_{cost}"], table["return"]
        for mask, face, label in ((succeeded, "0.6", "succeeds"), (~succeeded, "none", "fails")):
            ax.scatter(x[mask], y[mask], s=18, facecolors=face, edgecolors="0.5", label=f"evaluated, {label}")
        by_cost = order[np.argsort(x[order], kind="stable")]
        ax.plot(x[by_cost], y[by_cost], color=color, linestyle="--", linewidth=1.0)
        ax.scatter(
            x[order],
            y[order],
            s=50,
            facecolors=np.where(succeeded[order], color, "none").tolist(),
            edgecolors=color,
            linewidths=1.5,
            label="front",
            zorder=3,
        )
        for number, k in enumerate(order, start=1):
            ax.annotate(str(number), (x[k], y[k]), textcoords="offset points", xytext=(4, 4), fontsize=8)
        original_cost = float(run.space.cost_values(run.space.original())[cost][0])
        if original is None:
            ax.axvline(original_cost, color="black", linestyle=":", label="original design's cost")
        else:
            ax.scatter([original_cost], [original], marker="*", s=160, color="black", label="original design")
        ax.set_xlabel(f"cost: {cost} (lower is better)")
        ax.set_ylabel("mean episode return (higher is better)")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    objectives = ", ".join(run.cfg.codesign.objectives)
    fig.suptitle(
        f"{method_label(run.method)} seed {run.seed}: Pareto front of {objectives}\n"
        f"(fitness {run.fitness_definition}; filled: success ≥ {SUCCEEDS})",
        fontsize=10,
    )
    atomic_save_figure(fig, path, dpi=110)
    return path


def front_table(run: Run, order: np.ndarray) -> str:
    """Markdown: the front's designs (rows `order`), with the objectives, return, success and every part."""
    table, space = run.table, run.space
    costs = list(run.cfg.codesign.objectives[1:])
    items = hardware_values(space, space.original())
    # J where it reads; a fitness of tiers is read by the return and success beside it (Fitness.readable).
    fitness = ["fitness"] if "fitness" in run.readable else []
    header = ["#", "generation", *fitness, "return", "success", *costs]
    header += [f"{v.actuator} ({v.unit})" for v in items]
    lines = ["| " + " | ".join(header) + " |", "|" + " --- |" * len(header)]
    original = ["original", "", *([""] * len(fitness)), "", ""]
    original += [f"{space.cost_values(space.original())[c][0]:g}" for c in costs]
    original += [v.format(v.original) for v in items]
    lines.append("| " + " | ".join(original) + " |")
    for number, k in enumerate(order, start=1):
        design = np.array([table[name][k] for name in space.names])
        cells = [str(number), f"{int(table['generation'][k])}"]
        cells += [f"{table['fitness'][k]:.3f}"] * len(fitness)
        cells += [f"{table['return'][k]:.1f}", f"{table['success'][k]:.0%}"]
        cells += [f"{table[f'cost_{c}'][k]:g}" for c in costs]
        cells += [v.format(v.designed) for v in hardware_values(space, design)]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _original_evaluations(runs: list[Run]) -> float | None:
    """The median return over every row of the runs that evaluated the original design; None: none did."""
    returns = []
    for run in runs:
        if not run.table:
            continue
        designs = np.column_stack([run.table[name] for name in run.space.names])
        at_original = np.all(np.isclose(designs, run.space.original()), axis=1)
        returns += run.table["return"][at_original].tolist()
    return float(np.median(returns)) if returns else None
