"""End to end: `eacorl codesign --task gearlift codesign.optimizer=optuna-tpe` (default preset) finds the
oracle's optimum within 10 %, as CMA-ES does in tests/tasks/gearlift/test_gearlift_codesign.py. About 2
minutes on 2 cores (1.6 measured)."""

from __future__ import annotations

import json

import pytest

from eacorl.cli.main import main


@pytest.mark.slow
def test_tpe_codesign_finds_the_oracle_optimum(tmp_path, capsys):
    assert main(["sweep", "--task", "gearlift", "--oracle"]) == 0
    line = capsys.readouterr().out.strip().splitlines()[-1]
    pairs = (item.split("=") for item in line.removeprefix("optimum: ").split(","))
    optimum = {name: float(value) for name, value in pairs}

    run = tmp_path / "run"
    args = [
        "codesign",
        "--task",
        "gearlift",
        "--seed",
        "3",
        "--out",
        str(run),
        "codesign.optimizer=optuna-tpe",
    ]
    assert main(args) == 0
    found = json.loads((run / "best.json").read_text())["design"]
    assert set(found) == set(optimum)
    for name, value in optimum.items():
        assert abs(found[name] - value) <= 0.1 * value, (found, optimum)
