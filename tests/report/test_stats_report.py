"""The report's statistics section on the run folders of a real (tiny) gear-lift comparison."""

from __future__ import annotations

import csv
import shutil
from pathlib import Path

import numpy as np
import pytest
from scipy import stats
from tiny_runs import TINY_OVERRIDES

from eacorl.compare.pipeline import run_compare
from eacorl.compare.plan import plan_runs
from eacorl.report.runs import by_method, find_runs
from eacorl.report.stats import distances_to_optimum, known_optimum, median_quartiles, pair_tests, summarise
from eacorl.report.verify import summary_path
from eacorl.report.write import write_report


@pytest.fixture(scope="module")
def comparison(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """EA-CoRL and random search with 3 seeds each (enough for a test), as in tests/report/test_report.py."""
    out = tmp_path_factory.mktemp("cmp")
    specs = plan_runs("gearlift", ["ea-corl", "random-search"], 3, "default", out, TINY_OVERRIDES)
    run_compare(specs, out, sweep_resolution=0, filmstrips=False)
    return out


def _section(text: str) -> str:
    return text[text.index("## Statistics") : text.index("## Fitness over design evaluations")]


def test_the_statistics_of_a_comparison(comparison: Path) -> None:
    text = _section(write_report(comparison).read_text())
    runs = find_runs(comparison)
    summaries = {m: summarise(m, rs) for m, rs in by_method(runs).items()}
    for method, label in (("ea-corl", "EA-CoRL"), ("random-search", "random search")):
        # J* of each seed is its table's lowest fitness.
        lowest = [float(np.min(r.table["fitness"])) for r in runs if r.method == method]
        np.testing.assert_allclose(summaries[method].best_fitness, lowest)
        assert f"| {label} | 3 | {median_quartiles(summaries[method].best_fitness)} | " in text
    # gearlift has an oracle, and its runs rank by the oracle's fitness (mean-return): distance and gap.
    assert "distance to optimum (median) | J* − J_opt (median) |" in text
    assert "The task's optimum by its oracle: left = " in text
    (test,) = pair_tests(list(summaries.values()))
    assert test.p_holm == test.p  # one pair: Holm changes nothing
    assert test.effect == test.u / 9 and test.effect_ci[0] <= test.effect <= test.effect_ci[1]
    assert f"| EA-CoRL vs random search | 3, 3 | {test.u:.1f} | {test.p:.3g} | {test.p:.3g} | " in text
    assert "Holm's correction over the m = 1 pair tested" in text
    assert "specialist" not in text  # no run was verified
    assert write_report(comparison).read_text().count("## Statistics") == 1


def test_the_distance_to_the_optimum_is_each_best_designs(comparison: Path) -> None:
    runs = find_runs(comparison)
    optimum = known_optimum(runs)
    assert optimum is not None and optimum.fitness is not None  # gearlift's oracle; the runs rank by -R
    space = runs[0].space
    for method, group in by_method(runs).items():
        # best.json's design (d*) against the oracle's, each group's offset over its bounds' width.
        width = space.upper - space.lower
        expected = [np.linalg.norm((r.best_design() - optimum.design) / width) for r in group]
        np.testing.assert_allclose(distances_to_optimum(summarise(method, group), space, optimum), expected)


def test_a_verified_run_adds_the_specialists_fitness(comparison: Path, tmp_path: Path) -> None:
    copy = tmp_path / "cmp"
    shutil.copytree(comparison, copy)
    run = next(r for r in find_runs(copy) if r.method == "ea-corl")
    path = summary_path(run.folder)
    path.parent.mkdir()
    best = run.best_design()
    assert best is not None
    # verify.csv as `eacorl verify` writes it: one row per design and specialist seed.
    rows = [
        {"design": "best", "role": "best", **run.space.as_dict(best), "seed": seed, "fitness": fitness}
        for seed, fitness in enumerate((1.5, 1.7, 1.6))  # the best design's specialists: median 1.6
    ]
    rows.append({"design": "original", "role": "original", **run.space.as_dict(run.space.original())})
    rows[-1].update(seed=0, fitness=9.0)  # not the best design's: left out
    for row in rows:
        row.update(
            iterations=3,
            evaluation_seed=1,
            success=0.0,
            fitness_definition="mean-return",
            codesign_fitness=row["fitness"],
            codesign_success=0.0,
            folder="x",
        )
        row["return"] = -row["fitness"]
    with path.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    text = _section(write_report(copy).read_text())
    assert (
        "| designs verified | specialists' J median [Q1, Q3] | specialists succeeding [Wilson 95 % CI] |"
        in text
    )
    # One verified design: its specialists' median alone, none of its 3 succeeding, and Wilson's 0/3.
    low, high = stats.binomtest(0, 3).proportion_ci(0.95, method="wilson")
    assert f" | 1 | 1.600 | 0/3 [{low:.2f}, {high:.2f}] |" in text and "| random search | 3 | " in text
    assert "Each distinct design counts once, however many of a method's seeds found it" in text
    assert "| EA-CoRL | best | 0 | 0/3 [0.00, 0.56] | 1.600 |" in text  # the design, the seed that found it
    # One design cannot be tested against the other method's none.
    assert "Every pair of methods, the specialists' success" not in text
