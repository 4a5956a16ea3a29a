"""`eacorl report` on the run folders of a real (tiny) gear-lift comparison, and when pieces are missing."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import numpy as np
import pytest
from matplotlib import image
from tiny_runs import TINY_OVERRIDES

from eacorl.compare.pipeline import run_compare
from eacorl.compare.plan import plan_runs
from eacorl.play.paths import filmstrip_path
from eacorl.report.runs import find_runs
from eacorl.report.stats import MethodSummary, compare_methods
from eacorl.report.write import write_report

TINY = TINY_OVERRIDES


@pytest.fixture(scope="module")
def comparison(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """EA-CoRL and PT-FT with 3 seeds each (enough for the test to run), fixed with 1; sweeps of the best."""
    out = tmp_path_factory.mktemp("cmp")
    specs = plan_runs("gearlift", ["ea-corl", "pt-ft"], 3, "default", out, TINY)
    specs += plan_runs("gearlift", ["fixed"], 1, "default", out, TINY)
    run_compare(specs, out, sweep_resolution=3, filmstrips=False)
    return out


def _images(report: Path) -> list[Path]:
    return [report.parent / link for link in re.findall(r"!\[[^]]*\]\(([^)]+)\)", report.read_text())]


def _assert_real_png(path: Path) -> None:
    assert path.stat().st_size > 10_000, path
    pixels = image.imread(path)
    assert pixels.shape[0] > 200 and pixels.shape[1] > 200
    assert pixels[..., :3].std() > 0.05, f"{path} is nearly blank"


def test_report_of_a_comparison(comparison: Path) -> None:
    report = write_report(comparison)
    text = report.read_text()
    names = {p.name for p in _images(report)}
    assert {"fitness.png", "learning_curves.png", "designs.png", "heatmaps_ea-corl.png"} <= names
    assert {"heatmaps_pt-ft.png", "heatmaps_fixed.png"} <= names
    for path in _images(report):
        _assert_real_png(path)
    assert "two-sided Mann-Whitney U test, n = 3 and 3 seeds: U = " in text
    assert "smallest possible p is 0.1" in text or "at the 5 % level" in text
    assert "| left gearboxes | left | ratio 1:N | 1:50 |" in text
    assert "Grid of EA-CoRL's maps: 3 evenly spaced factors per group over its bounds" in text
    # Every finished seed's best policy against its speed limits: one row each, its groups' peaks.
    rows = re.findall(r"^\| (EA-CoRL|PT-FT|fixed \(original design\)) seed (\d) \| (.*) \|$", text, re.M)
    assert sorted((m, int(k)) for m, k, _ in rows) == sorted(
        [("EA-CoRL", k) for k in range(3)]
        + [("PT-FT", k) for k in range(3)]
        + [("fixed (original design)", 0)]
    )
    for _, _, cells in rows:
        left, right, within = cells.split(" | ")
        peaks = [float(c.split(";")[0]) for c in (left, right)]
        assert within == ("yes" if max(peaks) <= 1.1 else "**no**")
    # The results table gives each method's J* as its seeds' median and quartiles (a mean of a fitness
    # that ranks success first would be no seed's value).
    for method, label in (("ea-corl", "EA-CoRL"), ("pt-ft", "PT-FT")):
        best = [r.best_fitness for r in find_runs(comparison) if r.method == method]
        q1, median, q3 = np.percentile(best, [25, 50, 75])
        assert f"| {label} | 3 | {median:.3f} [{q1:.3f}, {q3:.3f}] | {min(best):.3f} | " in text
    # Without filmstrips the report says what is missing, and how to make it.
    assert "no filmstrip of EA-CoRL's best run: `eacorl play" in text


def test_report_of_one_run_folder_says_what_is_missing(comparison: Path, tmp_path: Path) -> None:
    runs = {(r.method, r.seed): r for r in find_runs(comparison)}
    # A seed that is not its method's best has no sweeps.
    swept = [k for k, r in runs.items() if (r.folder / "sweeps").exists()]
    seed = next(k for k in runs if k[0] == "ea-corl" and k not in swept)
    run = tmp_path / "run"
    shutil.copytree(runs[seed].folder, run)
    filmstrip_path(run).parent.mkdir()
    shutil.copy(comparison / "figures" / "designs.png", filmstrip_path(run))  # stands in for a rendering

    text = write_report(run).read_text()
    assert "No test of EA-CoRL against PT-FT: no finished run of PT-FT." in text
    assert "no PT-FT runs" in text
    assert "no sweeps of EA-CoRL's best run: `eacorl sweep" in text
    assert "(play/best_filmstrip.png)" in text
    for path in _images(run / "report.md"):
        assert path.exists()


def test_report_of_runs_that_have_not_finished_a_generation(comparison: Path, tmp_path: Path) -> None:
    run = tmp_path / "cmp" / "ea-corl" / "seed_0"
    run.mkdir(parents=True)
    shutil.copy(comparison / "ea-corl" / "seed_0" / "config.yaml", run / "config.yaml")
    text = write_report(tmp_path / "cmp").read_text()
    assert "0/2" in text and "no run has finished a generation yet" in text


def _summary(method: str, fitness: list[float]) -> MethodSummary:
    nan = np.full(len(fitness), np.nan)
    return MethodSummary(method, len(fitness), np.array(fitness), -np.array(fitness), nan, nan)


def test_the_test_of_ea_corl_against_pt_ft() -> None:
    few = compare_methods(_summary("ea-corl", [-3.0, -2.0]), _summary("pt-ft", [-1.0, 0.0, 1.0]))
    assert "too few seeds to decide (need at least 3 per method)" in few
    separated = compare_methods(
        _summary("ea-corl", [-4.0, -3.5, -3.0, -2.5]), _summary("pt-ft", [-1.0, 0, 1, 2])
    )
    assert "p = 0.0286: EA-CoRL is lower (better) at the 5 % level" in separated
    undefined = compare_methods(_summary("ea-corl", [np.nan, -1, -2]), _summary("pt-ft", [-1.0, 0, 1]))
    assert "p undefined" in undefined
