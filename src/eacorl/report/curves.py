"""Figures over the course of the runs: best-so-far fitness per design evaluated, and PPO learning curves.

Figures are bare matplotlib Figures (no pyplot): files only, no window and no global state.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.ticker import PercentFormatter

from eacorl.report.runs import (
    Run,
    Table,
    best_run,
    fitness_labels,
    method_color,
    method_label,
    method_shown,
    readable_columns,
)
from eacorl.utils.atomic import atomic_save_figure


def best_so_far(table: Table, column: str = "fitness") -> tuple[np.ndarray, np.ndarray]:
    """(designs evaluated by the end of each generation, `column` of the lowest-fitness design among them),
    one entry per generation: the best-so-far fitness J*, or another figure of J*'s design.

    A generation's designs are evaluated together, so the curve steps once per generation.
    """
    generation, fitness = table["generation"], table["fitness"]
    gens = np.unique(generation)
    evaluated = np.array([np.sum(generation <= g) for g in gens])
    # The first row of the lowest fitness so far, as J* keeps it.
    best = [int(np.argmin(np.where(generation <= g, fitness, np.inf))) for g in gens]
    return evaluated, table[column][best]


def fitness_figure(groups: dict[str, list[Run]], path: Path) -> Path:
    """Best-so-far J* over designs evaluated; where the runs' fitness has tiers (Fitness.readable), a
    panel for each figure it ranks by, of J*'s design, in place of J* and the offset between the tiers."""
    runs = [r for runs in groups.values() for r in runs if r.table]
    columns = [c for c in readable_columns(runs) if all(c in r.table for r in runs)] or ["fitness"]
    fig = Figure(figsize=(7.5 if len(columns) == 1 else 6.0 * len(columns), 4.6), layout="constrained")
    axes = fig.subplots(1, len(columns), squeeze=False)[0]
    for ax, column in zip(axes, columns, strict=True):
        for k, (method, method_runs) in enumerate(groups.items()):
            # Each later method's line thinner: one that runs on another's (two methods at 100 %, or the
            # same runs seed for seed) leaves it visible.
            width = 2.0 + 1.0 * (len(groups) - 1 - k)
            _plot_best_so_far(ax, method, [r for r in method_runs if r.table], column, width)
        ax.set_xlabel("designs evaluated (cumulative)")
        ax.grid(alpha=0.3)
        if column == "fitness":
            labels = fitness_labels(runs)
            ax.set_ylabel(f"best-so-far fitness J*, lower is better\n({'; '.join(labels)})")
        else:
            ax.set_ylabel(f"{column} of the best-so-far design (J*'s)")
            if column == "success":
                ax.set_ylim(-0.05, 1.05)
                ax.yaxis.set_major_formatter(PercentFormatter(1.0))
    axes[0].legend()
    title = "Best fitness found vs designs evaluated (median, band Q1 to Q3 over seeds)"
    if columns != ["fitness"]:
        title = (
            f"Best design found vs designs evaluated, by what its fitness ranks ({', '.join(columns)}): "
            "median, band Q1 to Q3 over seeds"
        )
    fig.suptitle(title)
    atomic_save_figure(fig, path, dpi=120)
    return path


def _plot_best_so_far(ax: Axes, method: str, runs: list[Run], column: str, width: float) -> None:
    curves = [best_so_far(r.table, column) for r in runs]
    if not curves:
        return
    # Unfinished seeds are cut to the generations every seed has done, so the band is over all seeds.
    n = min(len(c[0]) for c in curves)
    x = curves[0][0][:n]
    ys = np.array([c[1][:n] for c in curves])
    # Median and quartiles, not mean and std: a handful of seeds, and of a success rate, often at 0 or 1.
    q1, median, q3 = np.percentile(ys, [25, 50, 75], axis=0)
    label = f"{method_label(method)} ({len(curves)} seed{'s' if len(curves) > 1 else ''})"
    ax.step(x, median, where="post", color=method_color(method), label=label, linewidth=width)
    if len(curves) > 1:
        ax.fill_between(x, q1, q3, step="post", color=method_color(method), alpha=0.2)


def _smooth(values: np.ndarray, window: int) -> np.ndarray:
    """Running mean over `window` iterations that skips iterations where no episode ended (NaN)."""
    valid = np.isfinite(values)
    kernel = np.ones(window)
    sums = np.convolve(np.where(valid, values, 0.0), kernel, mode="same")
    counts = np.convolve(valid.astype(float), kernel, mode="same")
    return np.divide(sums, counts, out=np.full(len(values), np.nan), where=counts > 0)


def _window(n: int) -> int:
    return max(1, n // 40)


def _base_phase(curve: Table) -> np.ndarray:
    """Rows of the base policy's training: EA-CoRL's and fixed's first generation, PT-FT's pre-training."""
    return np.isin(curve["phase"], ("base", "pretrain"))


def learning_figure(groups: dict[str, list[Run]], path: Path) -> Path:
    fig = Figure(figsize=(12, 4.6), layout="constrained")
    base_ax, run_ax = fig.subplots(1, 2)
    for method, runs in groups.items():
        curves = [r.curve for r in runs if r.curve]
        if curves:
            _plot_base(base_ax, method, curves)
        best = best_run(runs)
        if best is not None and best.curve:
            _plot_run(run_ax, method, best)
    base_ax.set_title("Base policy: PPO from scratch (mean ± std over seeds)")
    base_ax.set_xlabel("PPO iteration")
    base_ax.set_ylabel("mean episode return")
    run_ax.set_title("Whole run of each method's best seed (● generation of J*)")
    run_ax.set_xlabel("environment steps (cumulative)")
    run_ax.set_ylabel("mean episode return")
    for ax in (base_ax, run_ax):
        ax.grid(alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=9)
    atomic_save_figure(fig, path, dpi=120)
    return path


def _plot_base(ax: Axes, method: str, curves: list[Table]) -> None:
    rewards = [c["mean_reward"][_base_phase(c)] for c in curves]
    n = min(len(r) for r in rewards)
    if n == 0:
        return
    ys = np.array([_smooth(r[:n], _window(n)) for r in rewards])
    x = np.arange(1, n + 1)
    phase = method_shown(method).first_phase
    color = method_color(method)
    with warnings.catch_warnings():  # iterations where no seed had an episode end stay NaN
        warnings.simplefilter("ignore", RuntimeWarning)
        mean = np.nanmean(ys, axis=0)
        ax.plot(x, mean, color=color, linewidth=2, label=f"{method_label(method)}: {phase}")
        if len(ys) > 1:
            std = np.nanstd(ys, axis=0, ddof=1)
            ax.fill_between(x, mean - std, mean + std, color=color, alpha=0.2)


def _plot_run(ax: Axes, method: str, run: Run) -> None:
    curve = run.curve
    steps = curve["env_steps"]
    reward = _smooth(curve["mean_reward"], _window(len(steps)))
    color = method_color(method)
    base = _base_phase(curve)
    ax.plot(
        steps[base],
        reward[base],
        color=color,
        linewidth=1.5,
        linestyle="--",
        alpha=0.8,
        label=f"{method_label(method)} seed {run.seed}: base policy",
    )
    # Each generation's adaptation restarts from π* (EA-CoRL) or π0 (PT-FT); drawn end to end in run order.
    adapt = ~base
    ax.plot(
        np.where(adapt, steps, np.nan),
        np.where(adapt, reward, np.nan),
        color=color,
        linewidth=1.5,
        label=f"{method_label(method)} seed {run.seed}: adaptation",
    )
    if run.best is not None:
        in_best = curve["generation"] == run.best["generation"]
        if in_best.any():
            k = np.flatnonzero(in_best)[-1]
            ax.plot(steps[k], reward[k], "o", color=color, markersize=7, markeredgecolor="black")
