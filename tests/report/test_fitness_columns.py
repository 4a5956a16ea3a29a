"""The report says which fitness ranked a run's designs, beside their return and success; a fitness of
tiers (success-then-return) is read by its success and return, in the console line and the report's tables
and figures, never by its offset of 10^6; old run folders, whose generations.csv has a fitness column only,
read as ranked by the original's minus mean return."""

from __future__ import annotations

import contextlib
import csv
import io
import json
import re
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml
from matplotlib import image
from tiny_runs import ONE_GENERATION

from eacorl.cli.main import main
from eacorl.report.curves import best_so_far, fitness_figure
from eacorl.report.runs import by_method, find_runs, load_run
from eacorl.report.write import write_report

NEW_COLUMNS = ("fitness_definition", "return")


# Success so loose that every design does the task: every J is in the upper tier, about -10^6 - return.
EVERY_DESIGN_SUCCEEDS = ["task_cfg.success_angle=10", "task_cfg.success_speed=1000"]
OFFSET = re.compile(r"\d{6}")  # a figure of 10^5 or more: gear-lift's returns are a few units


def _codesign(out: Path, *overrides: str) -> str:
    """A tiny gear-lift co-design through the command line; what it printed."""
    args = ["codesign", "--task", "gearlift", "--preset", "default", "--out", str(out), *ONE_GENERATION]
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        assert main([*args, *overrides]) == 0
    return printed.getvalue()


@pytest.fixture(scope="module")
def tiered(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, str]:
    run = tmp_path_factory.mktemp("fitness") / "run"
    return run, _codesign(run, "codesign.fitness=success-then-return", *EVERY_DESIGN_SUCCEEDS)


@pytest.fixture(scope="module")
def run(tiered: tuple[Path, str]) -> Path:
    return tiered[0]


def _as_before_codesign_fitness(run: Path, old: Path) -> None:
    """The run folder as an eacorl without codesign.fitness wrote it: ranked by minus the return."""
    shutil.copytree(run, old)
    with (old / "generations.csv").open() as f:
        rows = list(csv.DictReader(f))
    for row in rows:
        row["fitness"] = str(-float(row["return"]))
        for name in NEW_COLUMNS:
            del row[name]
    with (old / "generations.csv").open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    config = yaml.safe_load((old / "config.yaml").read_text())
    for name in ("fitness", "fitness_metric", "fitness_metric_better"):
        del config["codesign"][name]
    (old / "config.yaml").write_text(yaml.safe_dump(config, sort_keys=False))
    best = json.loads((old / "best.json").read_text())
    del best["fitness_definition"]
    best["fitness"] = min(float(row["fitness"]) for row in rows)
    (old / "best.json").write_text(json.dumps(best))


def test_the_report_names_the_fitness_and_reads_it_by_success_and_return(run: Path) -> None:
    loaded = load_run(run)
    assert loaded.fitness_definition == "success-then-return"
    assert loaded.fitness_label == "−(mean return + 10⁶ · [success ≥ 50 %])"
    assert loaded.readable == ("success", "return")
    assert loaded.best_fitness < -0.9e6  # J* is in the upper tier: the offset is in the data
    text = write_report(run).read_text()
    best = int(np.argmin(loaded.table["fitness"]))
    success, returns = loaded.table["success"][best], loaded.table["return"][best]
    # The runs table: the best design's success and return in place of J*.
    assert "| fitness | success of best design | return of best design | folder |" in text
    assert f"| `success-then-return` | {success:.2f} | {returns:.3f} |" in text
    # The results table: no J* columns, the best design's return and success.
    assert "| method | seeds | return of best design | success of best design |" in text
    assert f"| EA-CoRL | 1 | {returns:.3f} | {success:.2f} |" in text
    assert "Fitness J (lower is better): −(mean return + 10⁶ · [success ≥ 50 %]). J ranks by tiers" in text
    # The statistics: the figures J ranks by, each seed's best design's.
    assert "| success of best design median [Q1, Q3] | return of best design median [Q1, Q3] |" in text
    # Nowhere in what people read is the offset: no figure of 10^5 or more, no J*.
    readable = text[: text.index("## Missing")]
    assert not OFFSET.search(readable), OFFSET.findall(readable)
    assert "J* median [Q1, Q3] |" not in readable and "| lowest J* |" not in readable


def test_the_console_line_reads_a_fitness_of_tiers_by_success_and_return(tiered: tuple[Path, str]) -> None:
    run, printed = tiered
    best = json.loads((run / "best.json").read_text())
    assert best["fitness"] < -0.9e6  # best.json keeps the raw J
    lines = [line for line in printed.splitlines() if line.startswith(("[generation", "best design"))]
    assert len(lines) == 2
    returns = -best["fitness"] - 1e6
    assert (
        f"best: success 100%, return {returns:.3f} | this generation's best: success 100%, return" in lines[0]
    )
    assert lines[1].endswith(f"; success 100%, return {returns:.3f}")
    for line in lines:
        assert "J" not in line and not OFFSET.search(line), line


def test_the_console_line_gives_a_plain_fitness_as_j(tmp_path: Path) -> None:
    printed = _codesign(tmp_path / "run")
    best = json.loads((tmp_path / "run" / "best.json").read_text())
    (line,) = [line for line in printed.splitlines() if line.startswith("[generation")]
    assert f"best: J* = {best['fitness']:.3f} | this generation's best: J = " in line
    assert " (return " in line and ", success " in line
    assert printed.splitlines()[-2].endswith(f"; J* = {best['fitness']:.3f}")


def test_the_fitness_figure_draws_a_fitness_of_tiers_by_its_parts(run: Path, tmp_path: Path) -> None:
    """One panel per part, success and return, and none of J."""
    path = fitness_figure(by_method(find_runs(run)), tmp_path / "fitness.png")
    assert path.stat().st_size > 10_000
    pixels = image.imread(path)
    assert pixels.shape[1] > 2 * pixels.shape[0]  # two panels side by side (one, of J: 7.5 x 4.6 in)
    evaluated, success = best_so_far(load_run(run).table, "success")
    assert list(evaluated) == [2] and list(success) == [1.0]


def test_a_run_folder_from_before_codesign_fitness_reads_as_ranked_by_minus_its_return(
    run: Path, tmp_path: Path
) -> None:
    old = tmp_path / "old"
    _as_before_codesign_fitness(run, old)
    assert not set(NEW_COLUMNS) & set(next(csv.reader((old / "generations.csv").open())))
    loaded = load_run(old)
    assert loaded.fitness_definition == "mean-return" and loaded.fitness_label == "−mean return"
    assert loaded.table["fitness_definition"].tolist() == ["mean-return"] * 2
    np.testing.assert_array_equal(loaded.table["return"], load_run(run).table["return"])
    text = write_report(old).read_text()
    assert "| fitness | J* | folder |" in text and "| `mean-return` |" in text
    assert "| best fitness J* median [Q1, Q3] | lowest J* |" in text
    assert "Fitness J (lower is better): −mean return. The best design" in text


def test_runs_ranked_by_different_definitions_are_said_not_to_compare(run: Path, tmp_path: Path) -> None:
    _as_before_codesign_fitness(run, tmp_path / "cmp" / "old")
    shutil.copytree(run, tmp_path / "cmp" / "new")
    text = write_report(tmp_path / "cmp").read_text()
    assert "different fitness definitions (mean-return, success-then-return); their J* do not compare" in text
