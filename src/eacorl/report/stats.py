"""The final figures of each method over its seeds, and the test of EA-CoRL against PT-FT."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import stats

from eacorl.report.runs import Run, method_label

MIN_SEEDS = 3  # below this per method, no rank test can separate two methods at any usual level


@dataclass
class MethodSummary:
    method: str
    seeds: int
    best_fitness: np.ndarray  # J* of each seed
    best_success: np.ndarray  # `success` of each seed's best design (NaN: the task has none)
    final_success: np.ndarray  # mean `success` of each seed's final generation

    @property
    def label(self) -> str:
        return method_label(self.method)


def summarise(method: str, runs: list[Run]) -> MethodSummary:
    done = [r for r in runs if r.table]
    best, best_success, final_success = [], [], []
    for run in done:
        fitness, success, generation = run.table["fitness"], run.table["success"], run.table["generation"]
        k = int(np.argmin(fitness))
        best.append(float(fitness[k]))
        best_success.append(float(success[k]))
        last = generation == generation.max()
        final_success.append(float(np.mean(success[last])))
    return MethodSummary(method, len(done), np.array(best), np.array(best_success), np.array(final_success))


def mean_std(values: np.ndarray, digits: int = 3) -> str:
    """'m ± s' over seeds; 'm' alone for one seed, 'n/a' for none or all NaN."""
    values = values[np.isfinite(values)]
    if not len(values):
        return "n/a"
    if len(values) == 1:
        return f"{values[0]:.{digits}f}"
    return f"{values.mean():.{digits}f} ± {values.std(ddof=1):.{digits}f}"


def compare_methods(a: MethodSummary | None, b: MethodSummary | None) -> str:
    """One sentence: the two-sided Mann-Whitney U test of the final J* of a (EA-CoRL) and b (PT-FT).

    Rank-based, as a handful of seeds says nothing about normality.
    """
    if a is None or b is None:
        missing = " and ".join(method_label(m) for m, s in (("ea-corl", a), ("pt-ft", b)) if s is None)
        return f"No test of EA-CoRL against PT-FT: no finished run of {missing}."
    x, y = a.best_fitness, b.best_fitness
    head = (
        f"{a.label} vs {b.label}, final best fitness J* (lower is better), two-sided Mann-Whitney U test, "
        f"n = {len(x)} and {len(y)} seeds: "
    )
    if min(len(x), len(y)) < MIN_SEEDS:
        return head + (
            f"too few seeds to decide (need at least {MIN_SEEDS} per method); "
            f"medians {np.median(x):.3f} and {np.median(y):.3f}."
        )
    result = stats.mannwhitneyu(x, y, alternative="two-sided")
    p = float(result.pvalue)
    if not np.isfinite(p):
        return head + "p undefined (a fitness value is not finite); the test cannot decide."
    lower = a.label if np.median(x) < np.median(y) else b.label
    # The exact test's smallest two-sided p: the samples fully separated, 2 of C(n + m, n) rank orders.
    floor = 2 / math.comb(len(x) + len(y), len(x))
    if p < 0.05:
        verdict = f"{lower} is lower (better) at the 5 % level"
    elif floor >= 0.05:
        verdict = f"too few seeds to decide: with these n the smallest possible p is {floor:.3g}"
    else:
        verdict = "no significant difference at the 5 % level"
    medians = f"medians {np.median(x):.3f}, {np.median(y):.3f}"
    return head + f"U = {result.statistic:.1f}, p = {p:.3g}: {verdict} ({medians})."
