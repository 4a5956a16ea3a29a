from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

from eacorl.design.design_map import load_design_map
from eacorl.design.design_space import DesignError
from eacorl.envs.robot import Robot


def test_pd_actuator_applies_position_and_velocity_targets(arm_map: Path) -> None:
    robot = Robot(load_design_map(str(arm_map)), sites=("tip",))
    m = robot.model
    np.testing.assert_allclose(m.actuator_forcerange[robot.actuator_ids], [[-4.0, 4.0], [-1.0, 1.0]])
    d = mujoco.MjData(m)
    d.qpos[:] = [0.0, 0.01]
    d.qvel[:] = [0.0, 0.1]
    d.ctrl[:] = robot.control(np.array([0.0, 0.05]), np.array([0.0, 0.3]))
    mujoco.mj_forward(m, d)
    expected = 20.0 * (0.05 - 0.01) + 0.5 * (0.3 - 0.1)  # kp (q* - q) + kd (qd* - qd), below the 1 N·m limit
    assert d.actuator_force[1] == pytest.approx(expected)
    d.ctrl[:] = robot.control(np.array([2.0, 0.0]), np.zeros(2))
    mujoco.mj_forward(m, d)
    assert d.actuator_force[0] == pytest.approx(4.0)  # clipped at tau_default


def test_unknown_joint_names_it_and_lists_the_models_joints(arm_map: Path) -> None:
    arm_map.write_text(
        arm_map.read_text().replace("joints: [elbow]", "joints: [wrist]").replace("  elbow:", "  wrist:")
    )
    with pytest.raises(DesignError, match=r"'wrist' is not in model .*shoulder, elbow"):
        Robot(load_design_map(str(arm_map)))


def test_joint_in_two_groups(arm_map: Path) -> None:
    arm_map.write_text(arm_map.read_text().replace("joints: [elbow]", "joints: [elbow, shoulder]"))
    with pytest.raises(DesignError, match="'shoulder' is in two design groups"):
        load_design_map(str(arm_map))


def test_missing_model_file(arm_map: Path) -> None:
    with pytest.raises(DesignError, match="does not exist"):
        Robot(load_design_map(str(arm_map), model=str(arm_map.parent / "nope.xml")))


def test_model_mujoco_rejects(arm_map: Path) -> None:
    broken = arm_map.parent / "broken.xml"
    broken.write_text("<mujoco><worldbody><body><joint type='hinge'/></worldbody></mujoco>")
    with pytest.raises(DesignError, match=r"MuJoCo cannot load model file '.*broken.xml'"):
        Robot(load_design_map(str(arm_map), model=str(broken)))


def test_zero_kp_is_rejected(arm_map: Path) -> None:
    arm_map.write_text(arm_map.read_text().replace("kp: 20.0", "kp: 0.0"))
    with pytest.raises(DesignError, match="'elbow' has kp = 0"):
        Robot(load_design_map(str(arm_map)))


def test_unknown_site(arm_map: Path) -> None:
    with pytest.raises(DesignError, match="no site 'hand'"):
        Robot(load_design_map(str(arm_map)), sites=("hand",))
