"""When a design or a specialist does the task, and what a count of them says: a Wilson interval.

Rates of a few trials (a design's 5 specialists, a method's 6 seeds) are binomial: their interval is the
Wilson score interval (SciPy's binomtest), which stays inside [0, 1] and is not empty at 0/n or n/n.
"""

from __future__ import annotations

from scipy import stats

from eacorl.codesign.fitness.success_then_return import SuccessThenReturn

# A design, or a specialist, succeeds at the success rate at which success-then-return counts it done.
SUCCEEDS = SuccessThenReturn.THRESHOLD
CONFIDENCE = 0.95  # of the success intervals


def wilson_interval(succeeding: int, trials: int) -> tuple[float, float]:
    """The Wilson score interval (CONFIDENCE) of a success rate of `succeeding` in `trials`."""
    interval = stats.binomtest(succeeding, trials).proportion_ci(CONFIDENCE, method="wilson")
    return float(interval.low), float(interval.high)


def success_rate(succeeding: int, trials: int) -> str:
    """'k/n [low, high]': a success count and its Wilson interval."""
    low, high = wilson_interval(succeeding, trials)
    return f"{succeeding}/{trials} [{low:.2f}, {high:.2f}]"


def fisher_floor(n_a: int, n_b: int) -> float:
    """The smallest two-sided p of Fisher's exact test between n_a and n_b trials: all of one succeeding,
    none of the other."""
    return float(stats.fisher_exact([[n_a, 0], [0, n_b]]).pvalue)
