"""Figures and tables of designs: radar chart, fitness heat-maps, gear ratios in hardware units."""

from __future__ import annotations

import math
from itertools import combinations
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from eacorl.codesign.methods import method_names
from eacorl.codesign.sweep import FitnessGrid
from eacorl.design.design_space import DesignSpace
from eacorl.design.hardware import hardware_values
from eacorl.report.runs import method_color, method_label, method_shown
from eacorl.utils.atomic import atomic_save_figure


def radar_figure(space: DesignSpace, designs: dict[str, np.ndarray], path: Path) -> Path:
    """Each method's best design against the original (all factors 1), one spoke per design group.

    A radar needs three spokes; with fewer groups the same data is drawn as grouped bars.
    """
    entries = [("original (all factors 1)", space.original(), "black", "--")]
    entries += [(f"{method_label(m)} best", d, method_color(m), "-") for m, d in designs.items()]
    names = list(space.names)
    top = float(space.upper.max())
    laws = {g.law for g in space.groups}
    # What the factor scales: one law's name (gear ratio, link length...), or "design" for a mix.
    factor = f"{next(iter(laws)).replace('_', ' ')} factor d" if len(laws) == 1 else "design factor d"
    factor = factor.replace("gear ratio", "gear-ratio")
    if len(names) >= 3:
        fig = Figure(figsize=(6.4, 6.8), layout="constrained")
        ax = fig.add_subplot(projection="polar")
        angles = np.linspace(0, 2 * np.pi, len(names), endpoint=False)
        closed = np.append(angles, angles[0])
        for label, design, color, style in entries:
            values = np.append(design, design[0])
            ax.plot(closed, values, color=color, linestyle=style, linewidth=2, label=label)
            ax.fill(closed, values, color=color, alpha=0.08)
        ax.set_xticks(angles, [f"{n}" for n in names], fontsize=11)
        ax.set_ylim(0, top)
        ax.set_rlabel_position(90 / len(names))
        ax.set_title(
            f"Best designs: {factor} per group (radius; bounds {space.lower.min():g}–{top:g})",
            pad=14,
        )
        fig.legend(loc="outside lower center", ncol=len(entries), fontsize=9)
    else:
        fig = Figure(figsize=(6.4, 4.4), layout="constrained")
        ax = fig.subplots()
        width = 0.8 / len(entries)
        x = np.arange(len(names))
        for n, (label, design, color, _) in enumerate(entries):
            ax.bar(x + (n - (len(entries) - 1) / 2) * width, design, width, color=color, label=label)
        ax.set_xticks(x, names)
        ax.set_ylabel(f"{factor} (1 = original)")
        ax.set_xlabel("design group")
        ax.set_ylim(0, top)
        ax.set_title(f"Best designs: {factor} per group")
        ax.legend(fontsize=9)
    atomic_save_figure(fig, path, dpi=120)
    return path


def heatmap_figure(
    method: str, grids: list[FitnessGrid], space: DesignSpace, designs: dict[str, np.ndarray], path: Path
) -> Path:
    """Fitness of `method`'s best policy over each swept pair of groups, every method's best design marked.

    The groups not on a map's axes are held at the sweep's base design (the method's best).
    """
    # In the order of the design space's pairs (leg x shoulder, leg x elbow, ...), not of the file names.
    order = {pair: n for n, pair in enumerate(combinations(space.names, 2))}
    grids = sorted(grids, key=lambda g: order.get(g.groups, len(order)))
    cols = min(3, len(grids))
    rows = math.ceil(len(grids) / cols)
    fig = Figure(figsize=(max(4.6 * cols, 7.0), 4.0 * rows + 0.8), layout="constrained")
    axes = np.atleast_1d(fig.subplots(rows, cols, squeeze=False)).ravel()
    low = min(float(np.nanmin(g.fitness)) for g in grids)
    high = max(float(np.nanmax(g.fitness)) for g in grids)
    image = None
    for ax, grid in zip(axes, grids, strict=False):
        a, b = grid.groups
        i, j = space.names.index(a), space.names.index(b)
        # Shared colour scale over all maps, so the panels compare; reversed so the best (lowest) is bright.
        # The grid runs through the base design, so cells are not all one size: pcolormesh, not imshow.
        image = ax.pcolormesh(
            cell_edges(grid.axes[1], space.lower[j], space.upper[j]),
            cell_edges(grid.axes[0], space.lower[i], space.upper[i]),
            grid.fitness,
            cmap="viridis_r",
            vmin=low,
            vmax=high,
        )
        ax.plot(1.0, 1.0, "P", color="white", markeredgecolor="black", markersize=9, label="original")
        # The first registered method (EA-CoRL's star) last, on top: methods often land on one design.
        for m, design in sorted(designs.items(), key=lambda item: -_registry_rank(item[0])):
            shown = method_shown(m)
            size = 13 if shown.marker == "*" else 10  # a star is small for its marker size
            ax.plot(
                design[j],
                design[i],
                shown.marker,
                color=method_color(m),
                markeredgecolor="black",
                markersize=size,
                label=f"{method_label(m)} best",
                clip_on=False,  # a design on a bound sits on the frame
            )
        ax.set_xlim(space.lower[j], space.upper[j])
        ax.set_ylim(space.lower[i], space.upper[i])
        ax.set_xlabel(f"{b} factor d")
        ax.set_ylabel(f"{a} factor d")
        ax.set_title(f"{a} × {b}")
    for ax in axes[len(grids) :]:
        ax.set_axis_off()
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=len(labels), fontsize=9)
    assert image is not None
    fig.colorbar(image, ax=list(axes[: len(grids)]), label="fitness J (−mean return; lower is better)")
    fig.suptitle(
        f"Fitness of {method_label(method)}'s best policy over pairs of design groups\n"
        "(groups not on the axes held at its best design)"
    )
    atomic_save_figure(fig, path, dpi=110)
    return path


def _registry_rank(method: str) -> int:
    names = method_names()
    return names.index(method) if method in names else len(names)


def cell_edges(axis: np.ndarray, lower: float, upper: float) -> np.ndarray:
    """Edges halfway between grid points, the outer ones at the bounds: each cell holds the designs
    nearer to its grid point than to any other, and the map stops at the bounds."""
    middle = (axis[1:] + axis[:-1]) / 2
    return np.concatenate([[min(lower, axis[0])], middle, [max(upper, axis[-1])]])


def hardware_table(space: DesignSpace, designs: dict[str, np.ndarray]) -> str:
    """Markdown: each actuator's original ratio or pitch beside each method's best."""
    methods = list(designs)
    rows = {m: hardware_values(space, d) for m, d in designs.items()}
    header = ["actuator", "group", "unit", "original", *(f"{method_label(m)} best (factor)" for m in methods)]
    lines = ["| " + " | ".join(header) + " |", "|" + " --- |" * len(header)]
    for k, value in enumerate(hardware_values(space, space.original())):
        cells = [value.actuator, value.group, value.unit, value.format(value.original)]
        cells += [f"{rows[m][k].format(rows[m][k].designed)} ({rows[m][k].factor:.2f})" for m in methods]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)
