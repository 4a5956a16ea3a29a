"""Figures over the course of the runs: best-so-far fitness per design evaluated, and PPO learning curves.

Figures are bare matplotlib Figures (no pyplot): files only, no window and no global state.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from eacorl.report.runs import Run, Table, best_run, fitness_labels, method_color, method_label, method_shown
from eacorl.utils.atomic import atomic_save_figure


def best_so_far(table: Table) -> tuple[np.ndarray, np.ndarray]:
    """(designs evaluated by the end of each generation, lowest fitness among them), one entry per generation.

    A generation's designs are evaluated together, so the curve steps once per generation.
    """
    generation, fitness = table["generation"], table["fitness"]
    gens = np.unique(generation)
    evaluated = np.array([np.sum(generation <= g) for g in gens])
    best = np.array([fitness[generation <= g].min() for g in gens])
    return evaluated, best


def fitness_figure(groups: dict[str, list[Run]], path: Path) -> Path:
    fig = Figure(figsize=(7.5, 4.6), layout="constrained")
    ax = fig.subplots()
    for method, runs in groups.items():
        curves = [best_so_far(r.table) for r in runs if r.table]
        if not curves:
            continue
        # Unfinished seeds are cut to the generations every seed has done, so the band is over all seeds.
        n = min(len(c[0]) for c in curves)
        x = curves[0][0][:n]
        ys = np.array([c[1][:n] for c in curves])
        # Median and quartiles, not mean and std: a fitness that ranks success first (success-then-return)
        # puts seeds a million apart, and a mean between them is no seed's curve.
        q1, median, q3 = np.percentile(ys, [25, 50, 75], axis=0)
        label = f"{method_label(method)} ({len(curves)} seed{'s' if len(curves) > 1 else ''})"
        ax.step(x, median, where="post", color=method_color(method), label=label, linewidth=2)
        if len(curves) > 1:
            ax.fill_between(x, q1, q3, step="post", color=method_color(method), alpha=0.2)
    ax.set_title("Best fitness found vs designs evaluated (median, band Q1 to Q3 over seeds)")
    ax.set_xlabel("designs evaluated (cumulative)")
    labels = fitness_labels([r for runs in groups.values() for r in runs if r.table])
    ax.set_ylabel(f"best-so-far fitness J*, lower is better\n({'; '.join(labels)})")
    ax.grid(alpha=0.3)
    ax.legend()
    atomic_save_figure(fig, path, dpi=120)
    return path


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
