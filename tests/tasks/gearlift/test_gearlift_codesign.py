"""End to end: `eacorl codesign --task gearlift` (default preset) finds the oracle's optimum within 10%.

The issue's headline check, run as a user would: the CLI writes best.json, and its design is compared with
the optimum that `eacorl sweep --task gearlift --oracle` prints. About 1.5 minutes on 2 cores.
"""

from __future__ import annotations

import json

import pytest

from eacorl.cli.main import main


@pytest.mark.slow
def test_codesign_finds_the_oracle_optimum(tmp_path, capsys):
    assert main(["sweep", "--task", "gearlift", "--oracle"]) == 0
    line = capsys.readouterr().out.strip().splitlines()[-1]
    assert line.startswith("optimum: ")
    pairs = (item.split("=") for item in line.removeprefix("optimum: ").split(","))
    optimum = {name: float(value) for name, value in pairs}

    assert main(["codesign", "--task", "gearlift", "--seed", "3", "--out", str(tmp_path / "run")]) == 0
    found = json.loads((tmp_path / "run" / "best.json").read_text())["design"]
    assert set(found) == set(optimum)
    for name, value in optimum.items():
        assert abs(found[name] - value) <= 0.1 * value, (found, optimum)
