"""design.torque_limit_scale weakens the robot in the motion, through the env and simulators the runs use.

Every default torque limit is multiplied by the scale before the design's factor: tau_max(d) = s tau0 d.
On the gear-lift rig a lift reaches its stop only while tau_max(d) > m g L (3.00 N·m left, 5.21 right,
tau0 = 2 N·m): the design (2, 3) does at s = 1 (4 and 6 N·m) and stalls short at s = 0.6 (2.4 and 3.6 N·m).
On the chin-up, RH5's elbows at full command lift the body less at s = 0.7 than at s = 1.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
import stock_robots as sr
import torch

from eacorl.config import ConfigError, load_config
from eacorl.design.design_map import design_map_of, load_design_map
from eacorl.design.design_space import DesignError
from eacorl.envs import make_env
from eacorl.envs.robot import Robot

SMALL = ["env.num_envs=2", "evolution.population_size=2", "evolution.parents=1", "env.num_threads=1"]
STOP = np.pi / 2  # the lifts' hard stop (gearlift.xml)


def _env(task: str, preset: str, scale: float, *overrides: str):
    cfg = load_config(task, preset, overrides=[*SMALL, f"design.torque_limit_scale={scale}", *overrides])
    return make_env(cfg, design_map_of(cfg))


@pytest.mark.parametrize(
    ("backend", "model"), [("cpu", "motor"), ("cpu", "limits"), ("cpu", "physical"), ("warp", "physical")]
)
def test_a_lift_that_reaches_its_stop_stalls_short_of_it_with_the_torque_limits_scaled(
    backend: str, model: str
) -> None:
    if backend == "warp":
        pytest.importorskip("mujoco_warp")
    reached = {}
    for scale in (1.0, 0.6):
        env = _env("gearlift", "default", scale, f"sim.backend={backend}", f"design.actuator_model={model}")
        env.set_designs(np.array([[2.0, 3.0]]))
        torch.testing.assert_close(
            env.sim.tau_max[0].double(), scale * 2.0 * torch.tensor([2.0, 2.0, 3.0, 3.0], dtype=torch.float64)
        )
        lifts = env.robot.qpos_adr[[0, 2]]  # left_lift, right_lift
        for _ in range(50):  # 1 s; the zero action drives each lift into its stop at full torque
            env.step(torch.zeros(2, env.num_actions))
        reached[scale] = env.sim.qpos[:, lifts].double().numpy()
    assert np.all(reached[1.0] > STOP - 0.02), reached  # both lifts at the stop (measured 1.571)
    assert np.all(reached[0.6] < STOP - 0.1), reached  # stalled (measured 0.95, 0.78; limits 0.52, 0.33)


def test_rh5s_elbows_lift_the_body_less_at_0_7_of_its_torque_limits() -> None:
    rise, speed = {}, {}
    for scale in (1.0, 0.7):
        env = _env("chinup", "quick", scale)
        env.set_designs(np.array([[1.0, 1.0, 1.0, 1.0]]))
        joints = env.robot.space.joints
        root_z = int(env.robot.model.joint("root").qposadr[0]) + 2
        elbow = env.robot.dof_adr[joints.index("ALElbow")]
        action = torch.zeros(2, env.num_actions)
        for name in ("ALElbow", "ARElbow"):
            action[:, joints.index(name)] = -10.0  # position action clipped at full flexion
        start = env.sim.qpos[:, root_z].clone()
        peak = 0.0
        for _ in range(15):  # 0.3 s
            _, _, dones, _ = env.step(action)
            assert not dones.any()
            peak = max(peak, float(env.sim.qvel[:, elbow].abs().max()))
        rise[scale], speed[scale] = float((env.sim.qpos[:, root_z] - start).mean()), peak
    assert rise[1.0] > 0.03, rise  # measured 0.050 m at 1, 0.030 m at 0.7
    assert rise[0.7] < 0.75 * rise[1.0], rise
    assert speed[0.7] < speed[1.0], speed  # measured 5.8 and 5.4 rad/s


def test_a_torque_limit_the_models_actuator_gives_is_scaled_too(tmp_path: Path) -> None:
    folder = sr.write(tmp_path, {"ant.xml": sr.ANT_XML, "use.yaml": sr.ANT_USE_MAP})
    design_map = load_design_map(str(folder / "use.yaml"))
    robot = Robot(dataclasses.replace(design_map, torque_limit_scale=0.5))
    np.testing.assert_allclose(robot.torque, 75.0)  # the motors' 150 N·m (gear x control range), halved


@pytest.mark.parametrize("value", ["0", "-0.5", "nan", ".inf", "strong", "[0.7]"])
def test_a_scale_that_is_no_positive_number_is_refused_by_name(value: str) -> None:
    with pytest.raises(ConfigError, match=r"^design\.torque_limit_scale: ") as err:
        load_config("chinup", "quick", overrides=[f"design.torque_limit_scale={value}"])
    assert "\n" not in str(err.value)


def test_a_design_map_refuses_a_scale_that_is_no_positive_number(tmp_path: Path) -> None:
    folder = sr.write(tmp_path, {"ant.xml": sr.ANT_XML, "use.yaml": sr.ANT_USE_MAP})
    with pytest.raises(DesignError, match=r"torque_limit_scale = 0\.0 must be a positive number"):
        dataclasses.replace(load_design_map(str(folder / "use.yaml")), torque_limit_scale=0.0)
