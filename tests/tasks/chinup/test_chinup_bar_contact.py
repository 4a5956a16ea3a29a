"""The hands lift the robot: a pose that rests the robot on the bar with its head is no chin-up.

The bar's load on the robot is measured by MuJoCo's contact sensors in real contact (no forces written by
hand): the head resting on top of the bar carries about the robot's weight, the same pose 5 cm higher none.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

import mujoco
import numpy as np
import pytest
import torch

from eacorl.envs.task import Frame
from eacorl.envs.vec_env import CodesignVecEnv
from eacorl.tasks.chinup.task import ChinupTask

Build = Callable[..., CodesignVecEnv]
HEAD_RADIUS, BAR_RADIUS = 0.11, 0.016


def _head_over_bar(env: CodesignVecEnv, clearance: float) -> Frame:
    """The robot with arms down and feet in the air, its head `clearance` m above touching the bar (2 mm
    into it at clearance 0), grip constraints off; the frame after MuJoCo's forward pass of that state."""
    task: ChinupTask = env.task  # type: ignore[assignment]
    robot = env.robot
    m = robot.model
    d = mujoco.MjData(m)
    d.qpos[:] = robot.home_qpos
    for joint in ("ALShoulder1", "ARShoulder1"):  # arms down: the upper arms clear the bar
        d.qpos[m.joint(joint).qposadr[0]] = 0.0
    d.eq_active[:] = 0
    mujoco.mj_kinematics(m, d)
    head = d.site_xpos[robot.site_ids[0]].copy()
    d.qpos[:3] += task.bar.numpy() + np.array([0.0, 0.0, HEAD_RADIUS + BAR_RADIUS - 0.002 + clearance]) - head
    mujoco.mj_forward(m, d)

    def batch(values: np.ndarray) -> torch.Tensor:
        return torch.tensor(values).expand(env.num_envs, *values.shape).clone()

    columns = np.arange(3)
    return replace(
        env._frame(),
        qpos=batch(d.qpos),
        site_pos=batch(d.sensordata[robot.site_sensor_adr[:, None] + columns]),
        contact_force=batch(d.sensordata[robot.contact_sensor_adr[:, None] + columns]),
    )


def test_head_resting_on_the_bar_is_no_success_and_earns_no_chin_up(chinup_env: Build) -> None:
    env = chinup_env(num_envs=2, designs=2, init_joint_noise=0.0)
    task: ChinupTask = env.task  # type: ignore[assignment]
    resting, clear = _head_over_bar(env, 0.0), _head_over_bar(env, 0.05)
    for frame in (resting, clear):  # both: head over the bar axis, feet far off the floor
        assert (frame.site_pos[:, 0, 2] > task.bar[2] + 0.1).all()
        assert (frame.site_pos[:, 1:3, 2] > 0.5).all()

    load = task.body_bar_load(resting)
    assert (load > 0.5).all()  # the bar holds the robot up by its head
    assert not task.success(resting).any()
    terms = task.reward_terms(resting)
    np.testing.assert_array_equal(terms["chin_up"], 0.0)
    np.testing.assert_array_equal(terms["head_height"], 0.0)
    np.testing.assert_allclose(terms["body_bar_load"], load)
    assert task.reward_weights["body_bar_load"] < 0
    metrics = task.episode_metrics(resting)
    np.testing.assert_allclose(metrics["head_above_bar"], task.home_head_height - float(task.bar[2]))

    np.testing.assert_array_equal(task.body_bar_load(clear), 0.0)
    assert task.success(clear).all()
    clear_terms = task.reward_terms(clear)
    assert (clear_terms["chin_up"] > 0.9).all() and (clear_terms["head_height"] > 0.5).all()
    np.testing.assert_array_equal(clear_terms["body_bar_load"], 0.0)


def test_a_light_touch_below_the_threshold_still_counts(chinup_env: Build) -> None:
    env = chinup_env(num_envs=2, designs=2, init_joint_noise=0.0, max_body_bar_load=0.05)
    task: ChinupTask = env.task  # type: ignore[assignment]
    clear = _head_over_bar(env, 0.05)
    touch = clear.contact_force.clone()
    touch[0, 0, 2] = 0.04 * task.weight  # 4 % of the weight on the head: allowed
    touch[1, 0, 2] = 0.06 * task.weight  # 6 %: the bar carries the robot
    np.testing.assert_array_equal(task.success(replace(clear, contact_force=touch)), [True, False])


def test_hands_that_carry_the_robot_are_not_body_load(chinup_env: Build) -> None:
    """Ring model: the hands hang in their hollow cylinders, so the bar carries the robot through them."""
    env = chinup_env(num_envs=2, designs=2, init_joint_noise=0.0, grip="ring")
    task: ChinupTask = env.task  # type: ignore[assignment]
    joints = env.robot.space.joints
    actions = torch.zeros(env.num_envs, env.num_actions)
    for joint, angle in (("LLKnee", 1.5), ("LRKnee", 1.5), ("LLHip3", -1.0), ("LRHip3", -1.0)):
        actions[:, joints.index(joint)] = angle / task.action_scale  # fold the legs up
    for _ in range(30):
        env.step(actions)
    frame = env._frame()
    assert (frame.site_pos[:, 1:3, 2] > 0.1).all()  # hanging
    on_robot = frame.contact_force[:, 0]
    assert on_robot[:, 2].numpy() == pytest.approx(task.weight, rel=0.2)  # the bar holds the robot up
    assert (task.body_bar_load(frame) < 0.01).all()  # all through the hands
