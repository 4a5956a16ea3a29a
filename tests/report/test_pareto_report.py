"""The report of a multi-objective run, end to end: a real (tiny) chin-up co-design over RH5's catalogs
with the 'parts changed' cost on Optuna's multi-objective TPE, then `eacorl report`: the front figure, and
the front's table in the run's pareto.csv order with every design's parts."""

from __future__ import annotations

import csv
import re

from matplotlib import image
from tiny_runs import ONE_GENERATION

from eacorl.cli.main import main


def test_the_report_draws_and_lists_a_multi_objective_runs_front(tmp_path):
    run = tmp_path / "run"
    overrides = [
        "design.robot=rh5/catalog",
        "design.costs=[parts-changed]",
        "codesign.objectives=[fitness,parts-changed]",
        "codesign.optimizer=optuna-motpe",
        "codesign.penalty_curriculum_iterations=1",
        *ONE_GENERATION,
        "evolution.generations=3",
        "evolution.population_size=4",
        "evolution.parents=2",
        "env.num_envs=4",
        "codesign.adaptation_iterations=1",
    ]
    assert main(["codesign", "--task", "chinup", "--preset", "quick", "--out", str(run), *overrides]) == 0
    assert main(["report", str(run)]) == 0
    text = (run / "report.md").read_text()
    section = text.split("## Pareto fronts", 1)[1].split("\n## ", 1)[0]
    assert "12 designs evaluated, objectives fitness, parts-changed" in section
    figure = run / re.search(r"!\[[^]]*\]\(([^)]+)\)", section).group(1)
    pixels = image.imread(figure)
    assert pixels.shape[0] > 300 and pixels[..., :3].std() > 0.05
    with open(run / "pareto.csv") as f:
        front = list(csv.DictReader(f))
    rows = [line for line in section.splitlines() if re.match(r"\| \d+ \|", line)]
    assert len(rows) == len(front) >= 1
    # The chin-up's fitness has tiers (success-then-return): the table reads it by return and success.
    assert "| # | generation | return | success | parts-changed |" in section
    for row, expected in zip(rows, front, strict=True):
        cells = row.strip("| ").split(" | ")
        assert float(cells[2]) == round(float(expected["return"]), 1)
        assert cells[3] == f"{float(expected['success']):.0%}"
        assert float(cells[4]) == float(expected["cost_parts-changed"])
        assert "Harmonic Drive CSF" in cells[8] and "ball screw" in cells[5]
    original = next(line for line in section.splitlines() if line.startswith("| original |"))
    assert "| 0 | 5 mm (ball screw) | 10 mm (ball screw) |" in original
