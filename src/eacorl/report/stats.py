"""The final figures of each method over its seeds, and the tests between methods.

Per method: the median and quartiles over seeds of J*, or of the figures its fitness is read by where J has
tiers (Fitness.readable: success-then-return's success and return), the specialists of its best designs
where `eacorl verify` trained some (each distinct design once: their J, their success rate with a Wilson
interval), and the distance of the best designs to the task's known optimum where it has an oracle. Per pair
of methods: a two-sided Mann-Whitney U test of J*, Holm-corrected for the pairs tested, the Vargha-Delaney A
with a bootstrap interval, and for a pair that is not significant, the seeds per method at which the measured
effect would be; the specialists' J and success are tested per design, in families of their own.
Rank-based throughout: a handful of seeds says nothing about normality. Every resampling is seeded, so that
the same run folders give the same report. The report says what each figure is in the *_DEFINITION(S)
strings.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from scipy import stats

from eacorl.config import resolve_task
from eacorl.design.design_space import DesignSpace
from eacorl.report.runs import Run, column_name, method_label, read_table, readable_columns
from eacorl.report.success import CONFIDENCE, SUCCEEDS, fisher_floor, success_rate, wilson_interval
from eacorl.report.verify import summary_path

MIN_SEEDS = 3  # below this per method, no rank test can separate two methods at any usual level
ALPHA = 0.05
POWER = 0.8
POWER_SEEDS = range(6, 51, 2)  # seeds per method tried by the power estimate
POWER_DRAWS = 1000  # resampled experiments per number of seeds
BOOTSTRAP_RESAMPLES = 9999
RESAMPLING_SEED = 0
# TaskDef.oracle's best_fitness is minus the return of its best episode (gearlift's), the original's J.
ORACLE_FITNESS = "mean-return"

SPREAD_DEFINITION = (
    "J* of a seed is the fitness of its best design (the lowest of its run). Median and quartiles [Q1, Q3] "
    "are over a method's seeds (linear interpolation between order statistics); the interquartile range is "
    "Q3 − Q1."
)
READABLE_DEFINITION = (
    "Where a fitness ranks by tiers (success-then-return: every design that does the task above every one "
    "that does not, then by return), its J adds an offset between the tiers that no one reads; the tables "
    "then give the figures it ranks by, each seed's best design's success and return, and the tests stay on "
    "J, whose ranks are those figures' order."
)
SPECIALIST_DEFINITION = (
    "A specialist is a fresh policy trained for a seed's best design alone (`eacorl verify RUN`, its "
    "verify/verify.csv). Each distinct design counts once, however many of a method's seeds found it (the "
    "original design of all of `fixed`'s seeds is one design): designs verified is their number; the "
    "specialists' J (or return) is the median over designs of each design's median over its specialists."
)
SPECIALIST_TEST_DEFINITION = (
    "The pairs of the specialists' J are tested as those of J*, one value per verified design (its "
    "specialists' median), with Holm's correction over their own m pairs: a second family of tests."
)
TEST_DEFINITIONS = (
    f"Every pair of methods with at least {MIN_SEEDS} seeds each and finite J* is tested: a two-sided "
    "Mann-Whitney U test of J* (exact where there are no ties and one method has at most 8 seeds, else the "
    "normal approximation with tie correction), U the first method's statistic, its p-value adjusted for the "
    "m pairs tested by Holm's step-down method (the i-th smallest p times m − i + 1, made non-decreasing, at "
    f"most 1); significant: Holm's p < {ALPHA}. A = U / (n_a n_b), the Vargha-Delaney effect size: the "
    "probability that a seed of the first method has a higher (worse) J* than one of the second, ties "
    "counted half; 0.5 is no effect, below 0.5 the first method is better. Its 95 % interval is a percentile "
    f"bootstrap, seeds resampled within each method ({BOOTSTRAP_RESAMPLES} resamples, seed "
    f"{RESAMPLING_SEED}). Seeds for {POWER * 100:.0f} % power, for a pair that is not significant: "
    f"{POWER_SEEDS[0]}, {POWER_SEEDS[1]}, ... {POWER_SEEDS[-1]} seeds per method drawn with replacement from "
    f"each method's J*, {POWER_DRAWS} times each (seed {RESAMPLING_SEED}); the smallest number at which at "
    f"least {POWER * 100:.0f} % of the Mann-Whitney tests of those draws reach p < {ALPHA} / m, Holm's "
    "threshold for the pair with the smallest p and the most it ever asks, so the estimate errs high; "
    f"'> {POWER_SEEDS[-1]}' when none does. It takes the observed seeds for the methods' distributions: from "
    "a few seeds, a rough guide."
)
OPTIMUM_DEFINITIONS = (
    "Distance to the optimum: the Euclidean distance between a seed's best design and the task oracle's "
    "optimum in the normalised design space [0, 1]^G (each factor as its fraction of its group's bounds; "
    "at most √G). Fitness gap: J* − J_opt, J_opt the oracle's fitness at its optimum, from its own "
    "controller on the noise-free start, not a trained policy's evaluation: a gap below 0 is possible. "
    "Both are medians over seeds."
)


@dataclass(frozen=True)
class DesignSpecialists:
    """The specialists of one verified best design of a method, however many of its seeds found it."""

    design: str  # verify.csv's label of the design
    seeds: tuple[int, ...]  # the method's seeds whose best design it is
    fitness: np.ndarray  # each specialist's J
    returns: np.ndarray  # each specialist's mean return
    success: np.ndarray  # each specialist's success rate (NaN: the task reports none)

    @property
    def specialists(self) -> int:
        return len(self.fitness)

    @property
    def succeeding(self) -> int:
        """Specialists that do the task: a success rate of at least SUCCEEDS."""
        return int(np.sum(self.success >= SUCCEEDS))

    @property
    def reports_success(self) -> bool:
        return bool(self.specialists) and bool(np.isfinite(self.success).all())

    def values(self, column: str) -> np.ndarray:
        """Each specialist's figure of a readable column (NaN for one verify.csv does not keep)."""
        known = {"fitness": self.fitness, "return": self.returns, "success": self.success}
        return known.get(column, np.full(self.specialists, math.nan))


@dataclass
class MethodSummary:
    method: str
    seeds: int
    best_fitness: np.ndarray  # J* of each seed
    best_return: np.ndarray  # mean return of each seed's best design (what J* is, for mean-return)
    best_success: np.ndarray  # `success` of each seed's best design (NaN: the task has none)
    final_success: np.ndarray  # mean `success` of each seed's final generation
    best_design: np.ndarray | None = None  # [seeds, G] factors of each seed's best design
    # Each distinct verified best design's specialists, in the order of the seeds that found them.
    specialists: list[DesignSpecialists] = field(default_factory=list)
    readable: tuple[str, ...] = ("fitness",)  # the columns its J is read by (Fitness.readable)
    best_values: dict[str, np.ndarray] = field(default_factory=dict)  # each readable column's, per seed

    @property
    def label(self) -> str:
        return method_label(self.method)

    def best(self, column: str) -> np.ndarray:
        """Each seed's best design's figure of a readable column."""
        known = {"fitness": self.best_fitness, "return": self.best_return, "success": self.best_success}
        return known[column] if column in known else self.best_values[column]

    def specialist_medians(self, column: str) -> np.ndarray:
        """Each verified design's median over its specialists of a readable column."""
        return np.array([np.median(d.values(column)) for d in self.specialists])

    def specialist_figures(self, column: str) -> np.ndarray:
        """Each verified design's figure of a readable column: the share of its specialists that succeed
        for `success`, its specialists' median of any other."""
        if column == "success":
            return np.array([d.succeeding / d.specialists for d in self.specialists if d.reports_success])
        return self.specialist_medians(column)

    def specialist_success(self) -> tuple[int, int] | None:
        """(succeeding, specialists) over the distinct verified designs; None where none reports success."""
        counted = [d for d in self.specialists if d.reports_success]
        if not counted:
            return None
        return sum(d.succeeding for d in counted), sum(d.specialists for d in counted)


@dataclass(frozen=True)
class KnownOptimum:
    """The task oracle's optimum in factors, and its fitness where it compares with the runs' J*."""

    design: np.ndarray  # [G]
    fitness: float | None


@dataclass(frozen=True)
class PairTest:
    a: MethodSummary
    b: MethodSummary
    n: tuple[int, int]  # the seeds of a and of b with the figure tested
    u: float  # a's Mann-Whitney statistic; NaN: not tested
    p: float
    p_holm: float
    effect: float  # Vargha-Delaney A of a against b
    effect_ci: tuple[float, float]
    # Seeds per method for POWER, estimated for a tested pair that is not significant; None: more than
    # POWER_SEEDS holds, or not estimated.
    seeds_for_power: int | None

    @property
    def tested(self) -> bool:
        return bool(np.isfinite(self.p))

    @property
    def significant(self) -> bool:
        return bool(self.p_holm < ALPHA)


def summarise(method: str, runs: list[Run]) -> MethodSummary:
    done = [r for r in runs if r.table]
    readable = readable_columns(done)
    best, best_return, best_success, final_success, designs = [], [], [], [], []
    values: dict[str, list[float]] = {c: [] for c in readable}
    verified: dict[str, DesignSpecialists] = {}
    for run in done:
        fitness, success, generation = run.table["fitness"], run.table["success"], run.table["generation"]
        k = int(np.argmin(fitness))
        best.append(float(fitness[k]))
        best_return.append(float(run.table["return"][k]))
        best_success.append(float(success[k]))
        for column in readable:
            values[column].append(float(run.table[column][k]) if column in run.table else math.nan)
        last = generation == generation.max()
        final_success.append(float(np.mean(success[last])))
        designs.append([float(run.table[name][k]) for name in run.space.names])
        found = best_design_specialists(run)
        if found is not None:
            seen = verified.get(found.design)
            seeds = (*seen.seeds, run.seed) if seen is not None else found.seeds
            verified[found.design] = dataclasses.replace(seen or found, seeds=seeds)
    return MethodSummary(
        method,
        len(done),
        np.array(best),
        np.array(best_return),
        np.array(best_success),
        np.array(final_success),
        np.array(designs),
        list(verified.values()),
        readable,
        {c: np.array(v) for c, v in values.items()},
    )


def best_design_specialists(run: Run) -> DesignSpecialists | None:
    """The specialists `eacorl verify` trained for the run's best design (verify.csv's rows of role
    'best'); None where there are none."""
    table = read_table(summary_path(run.folder))
    if not table:
        return None
    best = np.array(["best" in role.split(", ") for role in table["role"]])
    if not best.any():
        return None
    return DesignSpecialists(
        str(table["design"][best][0]),
        (run.seed,),
        table["fitness"][best],
        table["return"][best],
        table["success"][best],
    )


def mean_std(values: np.ndarray, digits: int = 3) -> str:
    """'m ± s' over seeds; 'm' alone for one seed, 'n/a' for none or all NaN."""
    values = values[np.isfinite(values)]
    if not len(values):
        return "n/a"
    if len(values) == 1:
        return f"{values[0]:.{digits}f}"
    return f"{values.mean():.{digits}f} ± {values.std(ddof=1):.{digits}f}"


def median_quartiles(values: np.ndarray, digits: int = 3) -> str:
    """'median [Q1, Q3]' over seeds; the median alone for one seed, 'n/a' for none or all NaN."""
    values = values[np.isfinite(values)]
    if not len(values):
        return "n/a"
    q1, median, q3 = np.percentile(values, [25, 50, 75])
    if len(values) == 1:
        return f"{median:.{digits}f}"
    return f"{median:.{digits}f} [{q1:.{digits}f}, {q3:.{digits}f}]"


def holm(p: np.ndarray) -> np.ndarray:
    """Holm's step-down adjusted p-values (their order kept): the i-th smallest times m - i + 1, made
    non-decreasing, at most 1. Written here because SciPy has no Holm (false_discovery_control is
    Benjamini-Hochberg's) and statsmodels is no dependency of eacorl."""
    p = np.asarray(p, dtype=float)
    order = np.argsort(p)
    steps = np.maximum.accumulate((len(p) - np.arange(len(p))) * p[order])
    adjusted = np.empty_like(p)
    adjusted[order] = np.minimum(steps, 1.0)
    return adjusted


def vargha_delaney(x: np.ndarray, y: np.ndarray, axis: int = -1) -> np.ndarray:
    """A = U / (n_x n_y): P(x > y) + P(x = y) / 2, from the Mann-Whitney U of x (vectorised along axis)."""
    # The U statistic does not depend on how the p-value is computed: the cheap method for bootstraps.
    u = stats.mannwhitneyu(x, y, axis=axis, method="asymptotic").statistic
    return u / (x.shape[axis] * y.shape[axis])


def vargha_delaney_interval(x: np.ndarray, y: np.ndarray, confidence: float = 0.95) -> tuple[float, float]:
    """A's percentile bootstrap interval, seeds resampled within each sample.

    Percentile, not SciPy's default BCa: fully separated samples give A = 1 in every resample, where BCa's
    acceleration is undefined (NaN); the percentile interval is then [1, 1].
    """
    result = stats.bootstrap(
        (x, y),
        vargha_delaney,
        paired=False,
        vectorized=True,
        n_resamples=BOOTSTRAP_RESAMPLES,
        confidence_level=confidence,
        method="percentile",
        rng=np.random.default_rng(RESAMPLING_SEED),
    )
    interval = result.confidence_interval
    return float(interval.low), float(interval.high)


def seeds_for_power(x: np.ndarray, y: np.ndarray, tests: int) -> int | None:
    """The smallest seeds per method (of POWER_SEEDS) at which POWER of the experiments resampled from x and
    y reach p < ALPHA / tests in the two-sided Mann-Whitney test; None: none of POWER_SEEDS does."""
    rng = np.random.default_rng(RESAMPLING_SEED)
    for n in POWER_SEEDS:
        draws_x = rng.choice(x, (POWER_DRAWS, n))
        draws_y = rng.choice(y, (POWER_DRAWS, n))
        p = stats.mannwhitneyu(draws_x, draws_y, axis=1, alternative="two-sided").pvalue
        if np.mean(p < ALPHA / tests) >= POWER:
            return n
    return None


def best_fitness(summary: MethodSummary) -> np.ndarray:
    """Each seed's J*, the figure the pairs are tested on by default."""
    return summary.best_fitness


def verified_specialist_fitness(summary: MethodSummary) -> np.ndarray:
    """Each verified design's specialists' median J, a design once however many seeds found it."""
    return summary.specialist_medians("fitness")


def pair_tests(
    summaries: list[MethodSummary], sample: Callable[[MethodSummary], np.ndarray] = best_fitness
) -> list[PairTest]:
    """Every pair of methods in the summaries' order, tested on `sample` of each (J* by default). A pair is
    tested where both samples have MIN_SEEDS values and every one is finite."""
    samples = [sample(s) for s in summaries]
    pairs = list(itertools.combinations(range(len(summaries)), 2))
    testable = [
        min(len(samples[i]), len(samples[j])) >= MIN_SEEDS
        and np.all(np.isfinite(samples[i]))
        and np.all(np.isfinite(samples[j]))
        for i, j in pairs
    ]
    results = [
        stats.mannwhitneyu(samples[i], samples[j], alternative="two-sided") if ok else None
        for (i, j), ok in zip(pairs, testable, strict=True)
    ]
    p = np.array([float(r.pvalue) for r in results if r is not None])
    adjusted = iter(holm(p))
    tests = []
    for (i, j), result in zip(pairs, results, strict=True):
        a, b, x, y = summaries[i], summaries[j], samples[i], samples[j]
        if result is None:
            nan = math.nan
            tests.append(PairTest(a, b, (len(x), len(y)), nan, nan, nan, nan, (nan, nan), None))
            continue
        u, p_holm = float(result.statistic), float(next(adjusted))
        needed = seeds_for_power(x, y, len(p)) if p_holm >= ALPHA else None
        effect = u / (len(x) * len(y))  # Vargha-Delaney A from the test's own U
        interval = vargha_delaney_interval(x, y)
        tests.append(
            PairTest(a, b, (len(x), len(y)), u, float(result.pvalue), p_holm, effect, interval, needed)
        )
    return tests


def distances_to_optimum(summary: MethodSummary, space: DesignSpace, optimum: KnownOptimum) -> np.ndarray:
    """Each seed's best design's Euclidean distance to the optimum in the normalised space [0, 1]^G."""
    if summary.best_design is None:
        return np.full(summary.seeds, math.nan)
    offsets = space.to_normalised(summary.best_design) - space.to_normalised(optimum.design)
    return np.linalg.norm(offsets, axis=1)


def known_optimum(runs: list[Run]) -> KnownOptimum | None:
    """The oracle's optimum of the runs' task (TaskDef.oracle), on the first run's config; None where the task
    has none or the runs are of several tasks or design spaces. Its fitness only where every run ranks by
    the oracle's definition."""
    from eacorl.runs import oracle  # the oracle simulates: MuJoCo and torch only when there is one

    first = runs[0]
    if resolve_task(first.cfg.task).oracle is None:
        return None
    if any(r.cfg.task != first.cfg.task or r.space.names != first.space.names for r in runs):
        return None
    result = oracle(first.cfg)
    fitness = getattr(result, "best_fitness", None)
    comparable = fitness is not None and {r.fitness_definition for r in runs} == {ORACLE_FITNESS}
    return KnownOptimum(first.space.from_dict(result.design), float(fitness) if comparable else None)


def statistics_section(
    summaries: list[MethodSummary], space: DesignSpace, optimum: KnownOptimum | None
) -> list[str]:
    """The report's statistics: the per-method table, the pairs' tables, and what each figure is."""
    readable = tuple(dict.fromkeys(c for s in summaries for c in s.readable))
    verified = any(s.specialists for s in summaries)
    rated = any(s.specialist_success() is not None for s in summaries)
    header = ["method", "seeds", *(f"{best_name(c)} median [Q1, Q3]" for c in readable)]
    specialist_columns = [c for c in readable if c != "success"] if verified else []
    if verified:
        header += [
            "designs verified",
            *(f"specialists' {column_name(c)} median [Q1, Q3]" for c in specialist_columns),
        ]
        header += [f"specialists succeeding [Wilson {CONFIDENCE * 100:.0f} % CI]"] if rated else []
    if optimum is not None:
        header += ["distance to optimum (median)"]
        header += ["J* − J_opt (median)"] if optimum.fitness is not None else []
    lines = [markdown_row(header), markdown_row(["---"] * len(header))]
    for s in summaries:
        cells = [s.label, str(s.seeds)]
        cells += [median_quartiles(s.best(c), digits(c)) for c in readable]
        if verified:
            cells.append(str(len(s.specialists)))
            cells += [median_quartiles(s.specialist_medians(c)) for c in specialist_columns]
        if rated:
            counted = s.specialist_success()
            cells.append("n/a" if counted is None else success_rate(*counted))
        if optimum is not None:
            cells.append(_median(distances_to_optimum(s, space, optimum)))
            if optimum.fitness is not None:
                cells.append(_median(s.best_fitness - optimum.fitness))
        lines.append(markdown_row(cells))
    definitions = [SPREAD_DEFINITION, *([READABLE_DEFINITION] if "fitness" not in readable else [])]
    definitions += [SPECIALIST_DEFINITION] if verified else []
    if optimum is not None:
        where = ", ".join(f"{n} = {v:.3f}" for n, v in space.as_dict(optimum.design).items())
        known = f"; J_opt = {optimum.fitness:.3f}" if optimum.fitness is not None else ""
        lines += ["", f"The task's optimum by its oracle: {where}{known}."]
        definitions.append(OPTIMUM_DEFINITIONS)
    tests = pair_tests(summaries)
    if tests:
        lines += _pairs_table(tests, "J*", "seed")
        definitions.append(TEST_DEFINITIONS)
    if verified:
        specialist_tests = pair_tests(summaries, verified_specialist_fitness)
        if specialist_tests:
            lines += _pairs_table(
                specialist_tests, "the specialists' J, one value per verified design", "design"
            )
            definitions.append(SPECIALIST_TEST_DEFINITION)
    if rated:
        lines += specialist_success_section(summaries)
        definitions.append(specialist_success_definition(summaries))
    return [*lines, "", "Definitions. " + " ".join(definitions), ""]


def best_name(column: str) -> str:
    """A readable column as a table of best designs names it: J* itself, or the figure of J*'s design."""
    return "J*" if column == "fitness" else f"{column} of best design"


@dataclass(frozen=True)
class SuccessTest:
    a: MethodSummary
    b: MethodSummary
    counts: tuple[tuple[int, int], tuple[int, int]]  # (succeeding, specialists) of a and of b
    p: float  # Fisher's exact test, two-sided
    p_holm: float


def specialist_success_tests(summaries: list[MethodSummary]) -> list[SuccessTest]:
    """Every pair of methods whose verified designs' specialists report success: Fisher's exact test of
    their succeeding and failing specialists, each distinct design's once, Holm-corrected over the pairs."""
    rated = [(s, counted) for s in summaries if (counted := s.specialist_success()) is not None]
    pairs = list(itertools.combinations(rated, 2))
    p = np.array(
        [stats.fisher_exact([[ka, na - ka], [kb, nb - kb]]).pvalue for (_, (ka, na)), (_, (kb, nb)) in pairs]
    )
    return [
        SuccessTest(a, b, (ca, cb), float(p_pair), float(p_holm))
        for ((a, ca), (b, cb)), p_pair, p_holm in zip(pairs, p, holm(p), strict=True)
    ]


def specialist_success_section(summaries: list[MethodSummary]) -> list[str]:
    """Each method's verified designs with their specialists' success, and every pair's test of it."""
    readable = [c for c in dict.fromkeys(c for s in summaries for c in s.readable) if c != "success"]
    header = ["method", "design", "seeds", f"specialists succeeding [Wilson {CONFIDENCE * 100:.0f} % CI]"]
    header += [f"specialists' {column_name(c)} (median)" for c in readable]
    lines = ["", "The specialists of each verified design:", "", markdown_row(header)]
    lines.append(markdown_row(["---"] * len(header)))
    for s in summaries:
        for d in s.specialists:
            rate = success_rate(d.succeeding, d.specialists) if d.reports_success else "n/a"
            seeds = ", ".join(map(str, d.seeds))
            medians = [f"{np.median(d.values(c)):.3f}" for c in readable]
            lines.append(markdown_row([s.label, d.design, seeds, rate, *medians]))
    tests = specialist_success_tests(summaries)
    if tests:
        header = ["pair", "succeeding", "Fisher's p", "Holm's p", "verdict"]
        lines += [
            "",
            f"Every pair of methods, the specialists' success (each verified design once); Holm's correction "
            f"over the m = {len(tests)} pair{'s' * (len(tests) != 1)} tested:",
            "",
            markdown_row(header),
            markdown_row(["---"] * len(header)),
        ]
        for t in tests:
            (ka, na), (kb, nb) = t.counts
            verdict = "no significant difference"
            if t.p_holm < ALPHA:
                verdict = f"{t.a.label if ka / na > kb / nb else t.b.label}'s specialists succeed more often"
            elif t.p >= ALPHA and fisher_floor(na, nb) >= ALPHA:
                verdict = f"too few specialists to decide (smallest possible p {fisher_floor(na, nb):.3g})"
            pair = f"{t.a.label} vs {t.b.label}"
            counts = f"{ka}/{na} vs {kb}/{nb}"
            lines.append(markdown_row([pair, counts, f"{t.p:.3g}", f"{t.p_holm:.3g}", verdict]))
    return lines


def specialist_success_definition(summaries: list[MethodSummary]) -> str:
    """What the specialists' success is, and what their number can resolve."""
    counts = sorted({d.specialists for s in summaries for d in s.specialists if d.reports_success})
    n = counts[0]
    all_low, _ = wilson_interval(n, n)
    _, none_high = wilson_interval(0, n)
    per = f"{n}" if len(counts) == 1 else f"{counts[0]} to {counts[-1]}"
    return (
        f"A specialist succeeds when its success rate is at least {SUCCEEDS}; a design's specialists "
        f"succeeding are k of its n, with the Wilson score interval ({CONFIDENCE * 100:.0f} %, "
        "scipy.stats.binomtest); a method's are summed over its distinct verified designs. Fisher's exact "
        "test (two-sided) of every pair of methods' succeeding and failing specialists, each design's once "
        f"(not once a seed that found it), its p adjusted over the pairs by Holm's method; significant: "
        f"Holm's p < {ALPHA}. How to read it: here a design has {per} specialists. With {n}, all of them "
        f"succeeding reads [{all_low:.2f}, 1.00] and none [0.00, {none_high:.2f}]: one design's rate is "
        f"known to within those bounds, no closer; two single designs of {n} specialists each differ "
        f"significantly only when one's all succeed and the other's all fail (Fisher's p "
        f"{fisher_floor(n, n):.3g}, the smallest there is)"
        + (", so one design against another never decides." if fisher_floor(n, n) >= ALPHA else ".")
    )


def _pairs_table(tests: list[PairTest], figure: str, unit: str) -> list[str]:
    tested = sum(t.tested for t in tests)
    power = f"{unit}s for {POWER * 100:.0f} % power"
    return [
        "",
        f"Every pair of methods, {figure} (lower is better); Holm's correction over the m = {tested} "
        f"pair{'s' * (tested != 1)} tested:",
        "",
        markdown_row(["pair", f"{unit}s", "U", "p", "Holm's p", "A [95 % CI]", "verdict", power]),
        markdown_row(["---"] * 8),
        *(_pair_row(t, unit) for t in tests),
    ]


def _pair_row(t: PairTest, unit: str) -> str:
    pair = f"{t.a.label} vs {t.b.label}"
    seeds = f"{t.n[0]}, {t.n[1]}"
    if not t.tested:
        few = [(s, n) for s, n in zip((t.a, t.b), t.n, strict=True) if n < MIN_SEEDS]
        untested = (
            f"not tested: {few[0][0].label} has {few[0][1]} {unit}{'s' * (few[0][1] != 1)} (a test needs "
            f"{MIN_SEEDS})"
            if few
            else "not tested: a value is not finite"
        )
        return markdown_row([pair, seeds, "", "", "", "", untested, ""])
    floor = smallest_p(*t.n)
    power = ""
    if t.significant:
        verdict = f"{t.a.label if t.effect < 0.5 else t.b.label} lower (better)"
    else:
        verdict = "no significant difference"
        if floor >= ALPHA:
            verdict = f"too few {unit}s to decide (smallest possible p {floor:.3g})"
        power = str(t.seeds_for_power) if t.seeds_for_power is not None else f"> {POWER_SEEDS[-1]}"
    effect = f"{t.effect:.2f} [{t.effect_ci[0]:.2f}, {t.effect_ci[1]:.2f}]"
    return markdown_row([pair, seeds, f"{t.u:.1f}", f"{t.p:.3g}", f"{t.p_holm:.3g}", effect, verdict, power])


def smallest_p(n: int, m: int) -> float:
    """The exact two-sided test's smallest p: the samples fully separated, 2 of C(n + m, n) rank orders."""
    return 2 / math.comb(n + m, n)


def _median(values: np.ndarray) -> str:
    values = values[np.isfinite(values)]
    return f"{np.median(values):.3f}" if len(values) else "n/a"


def markdown_row(cells: list[str]) -> str:
    return "| " + " | ".join(cells) + " |"


def compare_methods(a: MethodSummary | None, b: MethodSummary | None) -> str:
    """One sentence: the two-sided Mann-Whitney U test of the final J* of a (EA-CoRL) and b (PT-FT), the
    study's own question, uncorrected (statistics_section tests every pair, Holm-corrected)."""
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
            f"too few seeds to decide (need at least {MIN_SEEDS} per method); {readable_medians(a, b)}."
        )
    result = stats.mannwhitneyu(x, y, alternative="two-sided")
    p = float(result.pvalue)
    if not np.isfinite(p):
        return head + "p undefined (a fitness value is not finite); the test cannot decide."
    lower = a.label if np.median(x) < np.median(y) else b.label
    floor = smallest_p(len(x), len(y))
    if p < 0.05:
        verdict = f"{lower} is lower (better) at the 5 % level"
    elif floor >= 0.05:
        verdict = f"too few seeds to decide: with these n the smallest possible p is {floor:.3g}"
    else:
        verdict = "no significant difference at the 5 % level"
    return head + (
        f"U = {result.statistic:.1f}, p = {p:.3g}: {verdict} ({readable_medians(a, b)}); this pair's p "
        "alone, uncorrected (Statistics: every pair, Holm-corrected)."
    )


def readable_medians(*summaries: MethodSummary) -> str:
    """The medians over seeds of what each method's J is read by: 'EA-CoRL, median 1.200' of J*, or,
    for a fitness of tiers, 'EA-CoRL, its best designs' median success 1.00, return 233.265'."""
    texts = []
    for s in summaries:
        if s.readable == ("fitness",):
            texts.append(f"{s.label}, median {np.median(s.best_fitness):.3f}")
            continue
        parts = ", ".join(f"{column_name(c)} {np.median(s.best(c)):.{digits(c)}f}" for c in s.readable)
        texts.append(f"{s.label}, its best designs' median {parts}")
    return "; ".join(texts)


def digits(column: str) -> int:
    """Decimals a readable column is shown to: a success rate to 2, any other figure to 3."""
    return 2 if column == "success" else 3
