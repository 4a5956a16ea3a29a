"""The final figures of each method over its seeds, and the tests between methods.

Per method: the median and quartiles of J* over seeds (and of the specialist's fitness, where `eacorl verify`
left one), and the distance of the best designs to the task's known optimum where it has an oracle. Per pair
of methods: a two-sided Mann-Whitney U test of J*, Holm-corrected for the pairs tested, the Vargha-Delaney A
with a bootstrap interval, and for a pair that is not significant, the seeds per method at which the measured
effect would be. Rank-based throughout: a handful of seeds says nothing about normality. Every resampling is
seeded, so that the same run folders give the same report. The report says what each figure is in the
*_DEFINITION(S) strings.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy import stats

from eacorl.config import resolve_task
from eacorl.design.design_space import DesignSpace
from eacorl.report.runs import Run, method_label, read_table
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
SPECIALIST_DEFINITION = (
    "A seed's specialist's J is the median over specialist seeds of the fitness of a fresh policy trained "
    "for its best design alone (`eacorl verify RUN`, its verify/verify.csv)."
)
SPECIALIST_TEST_DEFINITION = (
    "The pairs of the specialist's J are tested as those of J*, over the seeds whose best design was "
    "verified, with Holm's correction over their own m pairs: a second family of tests."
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


@dataclass
class MethodSummary:
    method: str
    seeds: int
    best_fitness: np.ndarray  # J* of each seed
    best_return: np.ndarray  # mean return of each seed's best design (what J* is, for mean-return)
    best_success: np.ndarray  # `success` of each seed's best design (NaN: the task has none)
    final_success: np.ndarray  # mean `success` of each seed's final generation
    best_design: np.ndarray | None = None  # [seeds, G] factors of each seed's best design
    specialist_fitness: np.ndarray | None = None  # each seed's specialist J (NaN: not verified)

    @property
    def label(self) -> str:
        return method_label(self.method)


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
    best, best_return, best_success, final_success, designs, specialist = [], [], [], [], [], []
    for run in done:
        fitness, success, generation = run.table["fitness"], run.table["success"], run.table["generation"]
        k = int(np.argmin(fitness))
        best.append(float(fitness[k]))
        best_return.append(float(run.table["return"][k]))
        best_success.append(float(success[k]))
        last = generation == generation.max()
        final_success.append(float(np.mean(success[last])))
        designs.append([float(run.table[name][k]) for name in run.space.names])
        specialist.append(specialist_fitness(run))
    return MethodSummary(
        method,
        len(done),
        np.array(best),
        np.array(best_return),
        np.array(best_success),
        np.array(final_success),
        np.array(designs),
        np.array(specialist),
    )


def specialist_fitness(run: Run) -> float:
    """The median over specialist seeds of the fitness of the specialists `eacorl verify` trained for the
    run's best design (verify.csv's rows of role 'best'); NaN where there are none."""
    table = read_table(summary_path(run.folder))
    if not table:
        return math.nan
    best = np.array(["best" in role.split(", ") for role in table["role"]])
    return float(np.median(table["fitness"][best])) if best.any() else math.nan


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
    """Each verified seed's specialist's J (the seeds whose best design has no specialist left out)."""
    values = summary.specialist_fitness
    return np.array([]) if values is None else values[~np.isnan(values)]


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
    """The report's statistics: the per-method table, the pairs' table, and what each figure is."""
    specialist = any(
        s.specialist_fitness is not None and np.isfinite(s.specialist_fitness).any() for s in summaries
    )
    header = ["method", "seeds", "J* median [Q1, Q3]"]
    header += ["specialist's J median [Q1, Q3]"] if specialist else []
    if optimum is not None:
        header += ["distance to optimum (median)"]
        header += ["J* − J_opt (median)"] if optimum.fitness is not None else []
    lines = [markdown_row(header), markdown_row(["---"] * len(header))]
    for s in summaries:
        cells = [s.label, str(s.seeds), median_quartiles(s.best_fitness)]
        if specialist:
            assert s.specialist_fitness is not None  # summarise fills it
            cells.append(median_quartiles(s.specialist_fitness))
        if optimum is not None:
            cells.append(_median(distances_to_optimum(s, space, optimum)))
            if optimum.fitness is not None:
                cells.append(_median(s.best_fitness - optimum.fitness))
        lines.append(markdown_row(cells))
    definitions = [SPREAD_DEFINITION, *([SPECIALIST_DEFINITION] if specialist else [])]
    if optimum is not None:
        where = ", ".join(f"{n} = {v:.3f}" for n, v in space.as_dict(optimum.design).items())
        known = f"; J_opt = {optimum.fitness:.3f}" if optimum.fitness is not None else ""
        lines += ["", f"The task's optimum by its oracle: {where}{known}."]
        definitions.append(OPTIMUM_DEFINITIONS)
    tests = pair_tests(summaries)
    if tests:
        lines += _pairs_table(tests, "J*")
        definitions.append(TEST_DEFINITIONS)
    if specialist:
        verified = pair_tests(summaries, verified_specialist_fitness)
        if any(t.tested for t in verified):
            lines += _pairs_table(verified, "the specialist's J")
            lines += _one_design_caveats(summaries)
            definitions.append(SPECIALIST_TEST_DEFINITION)
    return [*lines, "", "Definitions. " + " ".join(definitions), ""]


def _one_design_caveats(summaries: list[MethodSummary]) -> list[str]:
    """A line per method whose verified seeds all have one and the same best design (the original design's
    `fixed`): their specialists are the same runs (same design, same specialist seeds), so the method's
    specialist's J is one value repeated, and a test against it takes that one value for every seed."""
    lines = []
    for s in summaries:
        if s.best_design is None or s.specialist_fitness is None:
            continue
        verified = ~np.isnan(s.specialist_fitness)
        designs = s.best_design[verified]
        if len(designs) >= 2 and np.all(designs == designs[0]):
            lines.append(
                f"{s.label}: its {len(designs)} verified seeds share one best design, so their specialists "
                f"are the same runs and its specialist's J is one value repeated; a pair's test against it "
                f"counts that value {len(designs)} times, so its p is smaller than one design's specialists "
                "warrant."
            )
    return ["", *lines] if lines else []


def _pairs_table(tests: list[PairTest], figure: str) -> list[str]:
    tested = sum(t.tested for t in tests)
    power = f"seeds for {POWER * 100:.0f} % power"
    return [
        "",
        f"Every pair of methods, {figure} (lower is better); Holm's correction over the m = {tested} "
        f"pair{'s' * (tested != 1)} tested:",
        "",
        markdown_row(["pair", "seeds", "U", "p", "Holm's p", "A [95 % CI]", "verdict", power]),
        markdown_row(["---"] * 8),
        *(_pair_row(t) for t in tests),
    ]


def _pair_row(t: PairTest) -> str:
    pair = f"{t.a.label} vs {t.b.label}"
    seeds = f"{t.n[0]}, {t.n[1]}"
    if not t.tested:
        few = [(s, n) for s, n in zip((t.a, t.b), t.n, strict=True) if n < MIN_SEEDS]
        untested = (
            f"not tested: {few[0][0].label} has {few[0][1]} seed{'s' * (few[0][1] != 1)} (a test needs "
            f"{MIN_SEEDS})"
            if few
            else "not tested: a J* is not finite"
        )
        return markdown_row([pair, seeds, "", "", "", "", untested, ""])
    floor = smallest_p(*t.n)
    power = ""
    if t.significant:
        verdict = f"{t.a.label if t.effect < 0.5 else t.b.label} lower (better)"
    else:
        verdict = "no significant difference"
        if floor >= ALPHA:
            verdict = f"too few seeds to decide (smallest possible p {floor:.3g})"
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
            f"too few seeds to decide (need at least {MIN_SEEDS} per method); "
            f"medians {np.median(x):.3f} and {np.median(y):.3f}."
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
    medians = f"medians {np.median(x):.3f}, {np.median(y):.3f}"
    return head + (
        f"U = {result.statistic:.1f}, p = {p:.3g}: {verdict} ({medians}); this pair's p alone, uncorrected "
        "(Statistics: every pair, Holm-corrected)."
    )
