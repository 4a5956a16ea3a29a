"""`eacorl inspect`: any robot's model + design map; clear one-line errors with exit code 2."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from eacorl.cli.main import main
from eacorl.design.design_map import shipped_robot

RH5_MODEL = str(shipped_robot("rh5").with_name("chinup_grip.xml"))


def test_inspect_shipped_rh5(capsys: pytest.CaptureFixture[str]) -> None:
    assert (
        main(["inspect", RH5_MODEL, "--design-map", "rh5", "--design", "leg=2,shoulder=1,elbow=1,wrist=3"])
        == 0
    )
    out = capsys.readouterr().out
    assert "leg: bounds [0.5, 4]" in out and "grip_slide_l" in out
    assert "BodyPitch" in out and "400 -> 800" in out and "3.1416 -> 1.5708" in out


def test_inspect_a_robot_that_is_not_shipped(arm_map: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert (
        main(["inspect", str(arm_map.parent / "arm.xml"), "--design-map", str(arm_map), "--design", "2,1"])
        == 0
    )
    out = capsys.readouterr().out
    assert "nq=2" in out and "shoulder" in out and "4 -> 8" in out and "10 -> 5" in out


@pytest.mark.parametrize(
    ("edit", "model", "message"),
    [
        (("elbow", "wrist"), "arm.xml", "design joint 'wrist' is not in model"),
        (
            ("joints: [elbow]", "joints: [elbow, shoulder]"),
            "arm.xml",
            "joint 'shoulder' is in two design groups",
        ),
        (None, "missing.xml", "model file '.*missing.xml' does not exist"),
        (None, "broken.xml", "MuJoCo cannot load model file '.*broken.xml'"),
    ],
)
def test_inspect_errors_exit_2_with_the_problem(
    arm_map: Path, capsys: pytest.CaptureFixture[str], edit: tuple[str, str] | None, model: str, message: str
) -> None:
    if edit:
        arm_map.write_text(arm_map.read_text().replace(*edit))
    (arm_map.parent / "broken.xml").write_text(
        "<mujoco><worldbody><geom type='nonsense'/></worldbody></mujoco>"
    )
    assert main(["inspect", str(arm_map.parent / model), "--design-map", str(arm_map)]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert err.startswith("eacorl inspect: error: ")
    assert re.search(message, err)
