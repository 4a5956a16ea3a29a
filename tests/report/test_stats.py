"""The report's statistics on hand-made samples whose answers are known."""

from __future__ import annotations

import dataclasses
import re

import numpy as np
import pytest
from scipy import stats

from eacorl.design.design_space import DesignGroup, DesignSpace
from eacorl.report.stats import (
    POWER_SEEDS,
    DesignSpecialists,
    KnownOptimum,
    MethodSummary,
    distances_to_optimum,
    holm,
    median_quartiles,
    pair_tests,
    seeds_for_power,
    statistics_section,
    vargha_delaney,
    vargha_delaney_interval,
    verified_specialist_fitness,
)
from eacorl.report.success import wilson_interval

SPACE = DesignSpace([DesignGroup("a", ("a",), 0.5, 4.0), DesignGroup("b", ("b",), 1.0, 3.0)])


def _summary(method: str, fitness: list[float], designs: list[list[float]] | None = None) -> MethodSummary:
    nan = np.full(len(fitness), np.nan)
    return MethodSummary(
        method,
        len(fitness),
        np.array(fitness),
        -np.array(fitness),
        nan,
        nan,
        None if designs is None else np.array(designs),
    )


def _specialists(design: str, seeds: tuple[int, ...], fitness: list[float], success: list[float]):
    return DesignSpecialists(design, seeds, np.array(fitness), -np.array(fitness), np.array(success))


def test_holm_on_a_known_p_vector() -> None:
    # Sorted 0.005, 0.01, 0.03, 0.04 times 4, 3, 2, 1: 0.02, 0.03, 0.06, 0.04; made non-decreasing.
    np.testing.assert_allclose(holm(np.array([0.01, 0.04, 0.03, 0.005])), [0.03, 0.06, 0.06, 0.02])
    np.testing.assert_allclose(holm(np.array([0.5, 0.9])), [1.0, 1.0])  # 2 * 0.5, capped
    np.testing.assert_allclose(holm(np.array([0.2])), [0.2])  # one test: nothing to correct
    assert holm(np.array([])).shape == (0,)


def test_vargha_delaney_a_of_separated_identical_and_overlapping_samples() -> None:
    low, high = np.array([1.0, 2.0, 3.0]), np.array([4.0, 5.0, 6.0])
    assert vargha_delaney(high, low) == 1.0
    assert vargha_delaney(low, high) == 0.0
    assert vargha_delaney(low, low.copy()) == 0.5
    # 1 > 0, 1 = 1 (half), 3 > 0, 3 > 1: 3.5 of 4 pairs.
    assert vargha_delaney(np.array([1.0, 3.0]), np.array([0.0, 1.0])) == 3.5 / 4


def test_the_bootstrap_interval_holds_the_estimate_and_repeats() -> None:
    x, y = np.array([1.0, 2.0, 3.0, 4.5, 0.2]), np.array([1.5, 4.0, 5.0, 6.0, 2.5])
    low, high = vargha_delaney_interval(x, y)
    assert 0.0 <= low <= vargha_delaney(x, y) <= high <= 1.0 and low < high
    assert vargha_delaney_interval(x, y) == (low, high)  # seeded: the same report twice
    assert vargha_delaney_interval(y + 10, y) == (1.0, 1.0)  # fully separated in every resample


def test_the_power_estimate_needs_fewer_seeds_for_a_larger_effect() -> None:
    base = np.array([0.0, 1.0, 2.0, 3.0])
    large = seeds_for_power(base, base + 2.0, tests=1)
    small = seeds_for_power(base, base + 1.0, tests=1)
    assert large is not None and small is not None and large < small
    # More pairs in Holm's family: a stricter threshold, more seeds.
    assert seeds_for_power(base, base + 1.0, tests=3) > small
    assert seeds_for_power(base, base.copy(), tests=1) is None  # no effect: none of POWER_SEEDS
    assert seeds_for_power(base, base + 100.0, tests=1) == POWER_SEEDS[0]


def test_every_pair_is_tested_and_holm_corrected() -> None:
    a = _summary("ea-corl", [-4.0, -3.5, -3.0, -2.5, -2.0])
    b = _summary("pt-ft", [-1.0, 0.0, 1.0, 2.0, 3.0])
    c = _summary("random-search", [-2.2, -0.5, 0.5, 1.5, 2.5])
    single = _summary("fixed", [0.0])
    tests = pair_tests([a, b, c, single])
    assert [(t.a.method, t.b.method) for t in tests] == [
        ("ea-corl", "pt-ft"),
        ("ea-corl", "random-search"),
        ("ea-corl", "fixed"),
        ("pt-ft", "random-search"),
        ("pt-ft", "fixed"),
        ("random-search", "fixed"),
    ]
    tested = [t for t in tests if t.tested]
    assert len(tested) == 3  # fixed has one seed
    np.testing.assert_allclose([t.p_holm for t in tested], holm(np.array([t.p for t in tested])))
    first = tested[0]
    assert first.u == 0.0 and first.effect == 0.0 and first.p == pytest.approx(2 / 252)
    assert first.significant and first.seeds_for_power is None  # significant: not estimated
    assert not tested[2].significant and tested[2].seeds_for_power is None  # A = 0.6: more than 50 seeds
    text = "\n".join(statistics_section([a, b, c, single], SPACE, None))
    assert "| PT-FT vs random search | 5, 5 | 15.0 | 0.69 | 0.69 | 0.60 [0.20, 0.92] | " in text
    assert "| no significant difference | > 50 |" in text
    assert "| EA-CoRL vs fixed (original design) | 5, 1 |  |  |  |  | not tested: fixed" in text


def test_the_distance_to_the_optimum_is_in_the_normalised_space() -> None:
    summary = _summary("ea-corl", [1.0, 2.0], designs=[[0.5, 1.0], [4.0, 2.0]])
    optimum = KnownOptimum(np.array([0.5, 3.0]), 0.5)
    # (0, 0) to (0, 1): 1; (1, 0.5) to (0, 1): sqrt(1.25).
    np.testing.assert_allclose(distances_to_optimum(summary, SPACE, optimum), [1.0, np.sqrt(1.25)])


def test_median_and_quartiles() -> None:
    assert median_quartiles(np.array([1.0, 2.0, 3.0, 4.0, 5.0])) == "3.000 [2.000, 4.000]"
    assert median_quartiles(np.array([2.0, np.nan])) == "2.000"
    assert median_quartiles(np.array([np.nan])) == "n/a"


def test_the_section_on_hand_made_methods() -> None:
    space = DesignSpace([DesignGroup("a", ("a",), 0.5, 4.0)])
    a = _summary("ea-corl", [1.0, 2.0, 3.0], designs=[[1.0], [1.2], [1.4]])
    b = _summary("pt-ft", [1.5, 2.5, 3.5], designs=[[2.0], [2.2], [2.4]])
    text = "\n".join(statistics_section([a, b], space, KnownOptimum(np.array([1.0]), 0.5)))
    assert "| EA-CoRL | 3 | 2.000 [1.500, 2.500] | 0.057 | 1.500 |" in text
    assert "Holm's correction over the m = 1 pair tested" in text
    assert "| EA-CoRL vs PT-FT | 3, 3 | 3.0 | 0.7 | 0.7 | 0.33 [" in text
    assert "too few seeds to decide (smallest possible p 0.1)" in text
    assert "specialist" not in text  # no run was verified
    without_oracle = "\n".join(statistics_section([a, b], space, None))
    assert "distance to optimum" not in without_oracle and "Distance to the optimum" not in without_oracle


def test_the_specialists_pairs_take_each_verified_design_once_in_their_own_holm_family() -> None:
    """Each verified design is one value of the specialists' test, its specialists' median J; a seed without
    specialists adds none; the two families are corrected apart."""
    a = dataclasses.replace(
        _summary("ea-corl", [1.0, 2.0, 3.0, 4.0]),
        specialists=[
            _specialists(f"d{k}", (k,), [v, v + 0.5], [0.0, 0.0]) for k, v in enumerate((0.1, 0.2, 0.3))
        ],
    )
    b = dataclasses.replace(
        _summary("pt-ft", [1.5, 2.5, 3.5, 4.5]),
        specialists=[_specialists(f"e{k}", (k,), [v], [0.0]) for k, v in enumerate((0.6, 0.7, 0.8, 0.9))],
    )
    (test,) = pair_tests([a, b], verified_specialist_fitness)
    expected = stats.mannwhitneyu([0.35, 0.45, 0.55], [0.6, 0.7, 0.8, 0.9], alternative="two-sided")
    assert test.n == (3, 4) and test.u == expected.statistic == 0.0
    assert test.p == pytest.approx(expected.pvalue) and test.p_holm == test.p  # one pair: its own family
    text = "\n".join(statistics_section([a, b], SPACE, None))
    assert (
        "Every pair of methods, the specialists' J, one value per verified design (lower is better)" in text
    )
    assert "| pair | designs | U |" in text and "| EA-CoRL vs PT-FT | 3, 4 | 0.0 |" in text
    # J* is tested on all four seeds each.
    assert "| EA-CoRL vs PT-FT | 4, 4 |" in text


def test_a_design_many_seeds_found_counts_once() -> None:
    """The original design of all of fixed's seeds is one design: one value of the specialists' J, its
    specialists counted once in their success, so fixed is not tested on the specialists' J at all."""
    original = _specialists("a=1,b=1", (0,), [1.5, 1.4, 1.6, 1.5, 1.5], [1.0] * 5)
    fixed = dataclasses.replace(_summary("fixed", [2.0, 2.1, 2.2], [[1.0, 1.0]] * 3), specialists=[original])
    assert fixed.specialist_success() == (5, 5)
    found = dataclasses.replace(
        _summary("ea-corl", [1.0, 1.1, 1.2], [[2.0, 1.5], [2.1, 1.4], [2.0, 1.5]]),
        specialists=[
            _specialists("a=2,b=1.5", (0, 2), [0.9] * 5, [0.0] * 5),
            _specialists("a=2.1,b=1.4", (1,), [1.0] * 5, [0.0, 0.0, 0.0, 1.0, 0.0]),
        ],
    )
    assert found.specialist_success() == (1, 10)
    (test,) = pair_tests([found, fixed], verified_specialist_fitness)
    assert test.n == (2, 1) and not test.tested
    text = "\n".join(statistics_section([found, fixed], SPACE, None))
    assert (
        "| EA-CoRL vs fixed (original design) | 2, 1 |" in text
        and "not tested: EA-CoRL has 2 designs (a test needs 3)" in text
    )
    # The success of the specialists: per design with its Wilson interval, and Fisher's test on 1/10 vs 5/5.
    low, high = stats.binomtest(1, 10).proportion_ci(0.95, method="wilson")
    assert (
        f"| EA-CoRL | 3 | 1.100 [1.050, 1.150] | 2 | 0.950 [0.925, 0.975] | 1/10 [{low:.2f}, {high:.2f}] |"
        in text
    )
    assert "| fixed (original design) | a=1,b=1 | 0 | 5/5 [0.57, 1.00] | 1.500 |" in text
    assert "| EA-CoRL | a=2,b=1.5 | 0, 2 | 0/5 [0.00, 0.43] | 0.900 |" in text
    p = stats.fisher_exact([[1, 9], [5, 0]]).pvalue
    assert (
        f"| EA-CoRL vs fixed (original design) | 1/10 vs 5/5 | {p:.3g} | {p:.3g} | fixed (original design)'s"
        in text
    )
    assert "With 5, all of them succeeding reads [0.57, 1.00] and none [0.00, 0.43]" in text
    # Without specialists there are no specialists' tests.
    bare = "\n".join(
        statistics_section([_summary("ea-corl", [1.0, 1.1, 1.2]), _summary("fixed", [2.0] * 3)], SPACE, None)
    )
    assert "specialist" not in bare


def test_the_wilson_interval_of_a_few_specialists() -> None:
    assert wilson_interval(5, 5) == pytest.approx((0.5655, 1.0), abs=1e-4)
    assert wilson_interval(0, 2) == pytest.approx((0.0, 0.6576), abs=1e-4)
    low, high = wilson_interval(3, 5)
    assert 0.0 < low < 0.6 < high < 1.0


def test_a_fitness_of_tiers_is_read_by_success_and_return_not_by_its_offset() -> None:
    """success-then-return's J of seeds in both tiers (about -10^6 and -150): the table gives each seed's
    best design's success and return, and the pairs are still tested on J."""
    fitness = np.array([-1_000_233.0, -1_000_220.0, -150.0, -1_000_210.0])
    tiered = dataclasses.replace(
        _summary("ea-corl", list(fitness)),
        best_return=np.array([233.0, 220.0, 150.0, 210.0]),
        best_success=np.array([1.0, 1.0, 0.0, 0.75]),
        readable=("success", "return"),
    )
    plain = dataclasses.replace(
        _summary("pt-ft", [-180.0, -190.0, -170.0, -160.0]),
        best_return=np.array([180.0, 190.0, 170.0, 160.0]),
        best_success=np.array([0.0, 0.25, 0.0, 0.0]),
        readable=("success", "return"),
    )
    text = "\n".join(statistics_section([tiered, plain], SPACE, None))
    assert (
        "| method | seeds | success of best design median [Q1, Q3] | return of best design median [Q1, Q3] |"
        in text
    )
    assert "| EA-CoRL | 4 | 0.88 [0.56, 1.00] | 215.000 [195.000, 223.250] |" in text
    assert not re.search(r"\d{6}", text) and "J* median" not in text  # no offset of 10^6 anywhere
    assert "| EA-CoRL vs PT-FT | 4, 4 |" in text  # tested on J
    assert "its J adds an offset between the tiers that no one reads" in text
