"""Task chinup-weak: the chin-up with RH5's torque limits x 0.5, and nothing else changed."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
import yaml
from tiny_runs import ONE_GENERATION

from eacorl.cli.main import main
from eacorl.config import ConfigError, load_config, load_run_config
from eacorl.config.loader import config_to_dict
from eacorl.design.design_map import design_map_of
from eacorl.envs.robot import Robot
from eacorl.tasks.chinup_weak import TASK as CHINUP_WEAK

NO_RAMP = ["codesign.penalty_curriculum_iterations=0"]  # the quick preset's ramp outlasts the tiny run


@pytest.mark.parametrize("preset", ["quick", "paper"])
def test_its_config_is_the_chinups_with_the_torque_limits_scaled(preset: str) -> None:
    weak, chinup = (
        config_to_dict(load_config("chinup-weak", preset)),
        config_to_dict(load_config("chinup", preset)),
    )
    assert weak["design"]["torque_limit_scale"] == 0.5
    assert chinup["design"]["torque_limit_scale"] == 1.0
    weak["design"]["torque_limit_scale"] = 1.0
    assert weak == {**chinup, "task": "chinup-weak"}
    # An override still wins over the task's own default.
    assert (
        load_config(
            "chinup-weak", preset, overrides=["design.torque_limit_scale=1"]
        ).design.torque_limit_scale
        == 1
    )


def test_eacorl_config_says_the_variant_is_not_the_original_studys(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["config", "--task", "chinup-weak"]) == 0
    out = capsys.readouterr().out
    assert "not the original study's" in out and "x 0.5" in out
    assert yaml.safe_load(out)["design"]["torque_limit_scale"] == 0.5  # the comment keeps it a config file


def test_a_tiny_codesign_saves_the_scale_and_its_config_builds_the_weaker_robot(tmp_path: Path) -> None:
    run = tmp_path / "run"
    assert main(["codesign", "--task", "chinup-weak", "--out", str(run), *ONE_GENERATION, *NO_RAMP]) == 0
    saved = load_run_config(run / "config.yaml")  # what `eacorl resume` builds the run from
    assert saved.task == "chinup-weak" and saved.design.torque_limit_scale == 0.5
    design_map = design_map_of(saved)
    robot = Robot(design_map)
    np.testing.assert_allclose(robot.torque, 0.5 * design_map.torque)
    assert (run / "best.json").is_file()


def test_a_tasks_defaults_must_be_config_sections() -> None:
    with pytest.raises(ConfigError, match=r"task 'bad': defaults must map config sections to their fields"):
        dataclasses.replace(CHINUP_WEAK, name="bad", defaults={"design": 0.7})
