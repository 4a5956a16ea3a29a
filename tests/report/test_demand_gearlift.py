"""Actuator demand of a real (tiny) gear-lift run: `eacorl play --demand` and the report's section.

Below its stall factor d_tau = m g L / tau0 (1.50 left, 2.61 right) a lift arm cannot reach its stop at
horizontal, so the drive pushes at its limit all episode long: the original design (all factors 1) is
below both.
"""

from __future__ import annotations

import csv
import re
from pathlib import Path

import numpy as np
import pytest
from matplotlib import image
from tiny_runs import ONE_GENERATION

from eacorl.cli.main import main
from eacorl.play.demand import record_demand
from eacorl.report.demand import joint_demand
from eacorl.report.write import write_report


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    run = tmp_path_factory.mktemp("demand") / "run"
    assert (
        main(["codesign", "--task", "gearlift", "--preset", "default", "--out", str(run), *ONE_GENERATION])
        == 0
    )
    return run


def _assert_real_png(path: Path) -> None:
    pixels = image.imread(path)
    assert pixels.shape[0] > 200 and pixels.shape[1] > 200
    assert pixels[..., :3].std() > 0.05, f"{path} is nearly blank"


def test_below_the_stall_factor_the_lift_sits_at_its_torque_limit(
    run: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "demand"
    # Both designs below both stall factors: 0.8 and 1.2 against d_tau = 1.50 and 2.61.
    assert main(["play", str(run), "--demand", "--design", "left=0.8,right=1.2", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "| joint | group | peak τ (original) | peak τ (given) |" in printed
    assert re.search(r"\| left_lift \| left \| 1\.00 \| 1\.00 \|", printed), printed
    for name in ("design_demand_torque_speed.png", "design_demand_timeline.png"):
        assert f"wrote {out / name}" in printed
        _assert_real_png(out / name)

    rows = {(r["design"], r["joint"]): r for r in csv.DictReader((out / "design_demand.csv").open())}
    assert {design for design, _ in rows} == {"original", "given"}
    for design, left, right in (("original", 1.0, 1.0), ("given", 0.8, 1.2)):
        for joint, factor in (("left_lift", left), ("right_lift", right)):
            row = rows[design, joint]
            assert float(row["factor"]) == pytest.approx(factor)
            assert float(row["tau_max"]) == pytest.approx(2.0 * factor)  # tau0 = 2 N m
            assert float(row["peak_torque"]) == pytest.approx(1.0)
            assert float(row["at_torque_limit"]) >= 0.95, (design, joint, row)


def test_the_report_shows_the_demand_of_the_best_policy(run: Path) -> None:
    report = write_report(run)
    text = report.read_text()
    section = text[text.index("## Actuator demand") :]
    assert section.startswith("## Actuator demand\n\nEA-CoRL, best run (seed 0): ")
    assert "| left_lift | left |" in section and "at the torque limit when |τ| ≥ 98%" in section
    for name in ("demand_ea-corl_torque_speed.png", "demand_ea-corl_timeline.png"):
        assert f"(figures/{name})" in section
        _assert_real_png(run / "figures" / name)


def test_the_peak_speed_is_over_the_physics_substeps(run: Path) -> None:
    (record,) = record_demand(run, original=False)
    steps, episodes, substeps, joints = record.qd_substeps.shape
    assert (steps, episodes, joints) == record.qd.shape and substeps > 1
    # The last substep is the state the policy step ends in; the ones before it are the motion between.
    assert np.array_equal(record.qd_substeps[:, :, -1], record.qd)
    assert not np.allclose(record.qd_substeps[:, :, 0], record.qd)
    at_steps = np.where(record.valid[..., None], np.abs(record.qd), 0.0).max(axis=(0, 1)) / record.qd_max
    assert np.all(joint_demand(record).peak_speed >= at_steps)
