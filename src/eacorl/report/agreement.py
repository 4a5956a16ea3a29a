"""Do a method's seeds recommend the same design, and how many of them do the task?

Per method and design group: the median and quartiles of the seeds' best factors, their range, and how
many seeds put the factor at a bound (a design that runs to its bounds says more about the model than the
robot). Per method: the seeds whose best design succeeds; per pair of methods, Fisher's exact test of those
counts, Holm-corrected over the pairs (eacorl.report.stats.holm).
"""

from __future__ import annotations

import itertools

import numpy as np
from scipy import stats

from eacorl.design.design_space import DesignSpace
from eacorl.report.stats import ALPHA, MethodSummary, holm, markdown_row, median_quartiles
from eacorl.report.success import SUCCEEDS

AT_BOUND = 0.02  # a factor within 2 % of its bounds' span of a bound is at that bound

SPREAD_DEFINITION = (
    "Each cell is over a method's seeds, the factor of each seed's best design (its lowest J*): median "
    "[Q1, Q3]; the range; and, where there are any, the seeds with the factor within "
    f"{AT_BOUND:.0%} of its group's bounds' span of its lower or upper bound."
)
SUCCESS_DEFINITION = (
    f"A seed succeeds when its best design's success rate is at least {SUCCEEDS}. Fisher's exact test "
    "(two-sided) of the 2×2 table (succeeding and failing seeds of each method), its p adjusted over the "
    f"pairs tested by Holm's method; significant: Holm's p < {ALPHA}."
)


def design_spread_section(summaries: list[MethodSummary], space: DesignSpace) -> list[str]:
    """A table of each method's best factors over seeds, one column per group."""
    shown = [s for s in summaries if s.best_design is not None and len(s.best_design)]
    if not shown:
        return []
    lines = [markdown_row(["method", "seeds", *space.names]), markdown_row(["---"] * (space.dim + 2))]
    span = space.upper - space.lower
    for s in shown:
        cells = [s.label, str(s.seeds)]
        for k in range(space.dim):
            factors = s.best_design[:, k]
            low = int(np.sum(factors <= space.lower[k] + AT_BOUND * span[k]))
            high = int(np.sum(factors >= space.upper[k] - AT_BOUND * span[k]))
            at = [f"{n} at {side}" for n, side in ((low, "lower"), (high, "upper")) if n]
            spread = f"{factors.min():.2f}–{factors.max():.2f}"
            cells.append("; ".join([median_quartiles(factors), spread, *at]))
        lines.append(markdown_row(cells))
    return [*lines, "", SPREAD_DEFINITION, ""]


def success_section(summaries: list[MethodSummary]) -> list[str]:
    """Succeeding seeds per method and Fisher's test of every pair; nothing where the task has no success."""
    counted = [s for s in summaries if s.seeds and np.isfinite(s.best_success).all()]
    if not counted:
        return []
    succeeding = {s.method: int(np.sum(s.best_success >= SUCCEEDS)) for s in counted}
    lines = [markdown_row(["method", "seeds", "seeds succeeding"]), markdown_row(["---"] * 3)]
    lines += [markdown_row([s.label, str(s.seeds), str(succeeding[s.method])]) for s in counted]
    pairs = list(itertools.combinations(counted, 2))
    if pairs:
        p = np.array(
            [
                stats.fisher_exact(
                    [
                        [succeeding[a.method], a.seeds - succeeding[a.method]],
                        [succeeding[b.method], b.seeds - succeeding[b.method]],
                    ]
                ).pvalue
                for a, b in pairs
            ]
        )
        adjusted = holm(p)
        header = ["pair", "succeeding", "Fisher's p", "Holm's p", "verdict"]
        lines += ["", markdown_row(header), markdown_row(["---"] * len(header))]
        for (a, b), p_pair, p_holm in zip(pairs, p, adjusted, strict=True):
            verdict = "no significant difference"
            if p_holm < ALPHA:
                rate_a, rate_b = (succeeding[s.method] / s.seeds for s in (a, b))
                verdict = f"{a.label if rate_a > rate_b else b.label} succeeds more often"
            counts = f"{succeeding[a.method]}/{a.seeds} vs {succeeding[b.method]}/{b.seeds}"
            pair = f"{a.label} vs {b.label}"
            lines.append(markdown_row([pair, counts, f"{p_pair:.3g}", f"{p_holm:.3g}", verdict]))
    return [*lines, "", SUCCESS_DEFINITION, ""]
