"""Each chin-up term, termination and the success measure on frames built from the home pose."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

import numpy as np
import pytest
import torch

from eacorl.config.schema import ConfigError
from eacorl.envs.task import Frame
from eacorl.envs.vec_env import CodesignVecEnv
from eacorl.tasks.chinup.config import ChinupCfg, ChinupRewardWeights
from eacorl.tasks.chinup.task import ChinupTask, projected_gravity

Build = Callable[..., CodesignVecEnv]


@pytest.fixture
def home(chinup_env: Build) -> tuple[ChinupTask, Frame]:
    env = chinup_env(num_envs=2, designs=2, init_joint_noise=0.0)
    return env.task, env._frame()  # type: ignore[return-value]


def _joint(task: ChinupTask, name: str) -> int:
    return task.robot.space.joints.index(name)


def test_home_frame_costs_nothing(home: tuple[ChinupTask, Frame]) -> None:
    task, frame = home
    terms = task.reward_terms(frame)
    assert set(terms) == set(ChinupRewardWeights().names())
    for name in sorted(set(terms) - {"chin_up"}):  # at rest, at home, hands in the band: nothing else is paid
        np.testing.assert_allclose(terms[name], 0.0, atol=1e-9, err_msg=name)
    # head 0.48 m below and 0.17 m behind the bar, goal 0.15 m above it
    assert 0.6 < terms["chin_up"][0] < 0.7
    assert not task.terminated(frame).any() and not task.success(frame).any()


def test_joint_regularisation_uses_the_mirror_sign(home: tuple[ChinupTask, Frame]) -> None:
    task, frame = home
    q = frame.q.clone()
    q[0, [_joint(task, "ALWristPitch"), _joint(task, "ARWristPitch")]] = torch.tensor([0.4, -0.4]).to(
        q
    )  # mirror
    q[0, [_joint(task, "ALElbow"), _joint(task, "ARElbow")]] = -1.0
    q[1, [_joint(task, "ALWristPitch"), _joint(task, "ARWristPitch")]] = 0.4  # asymmetric
    reg = task.reward_terms(replace(frame, q=q))["joint_regularisation"]
    assert reg[0] == pytest.approx(0.0, abs=1e-12)
    assert reg[1] == pytest.approx(1.0 - np.exp(-(0.8**2)))
    assert task.reward_weights["joint_regularisation"] < 0  # a penalty


def test_torque_limit_term_fires_on_the_pd_torque_before_clipping(home: tuple[ChinupTask, Frame]) -> None:
    task, frame = home
    elbow = _joint(task, "ALElbow")
    pd = torch.zeros_like(frame.pd_torque)
    pd[0, elbow] = 0.9 * frame.tau_max[0, elbow] + 0.5  # above the soft limit, below tau_max
    pd[1, elbow] = 3.0 * frame.tau_max[1, elbow]  # way above: the applied torque is clipped at tau_max
    torque = torch.clamp(pd, -frame.tau_max, frame.tau_max)
    terms = task.reward_terms(replace(frame, pd_torque=pd, torque=torque))
    np.testing.assert_allclose(terms["joint_torque_limit"], [0.5, 1.0])
    np.testing.assert_allclose(terms["torque"], [pd[0, elbow] ** 2, frame.tau_max[1, elbow] ** 2])


def test_limit_and_smoothness_terms(home: tuple[ChinupTask, Frame]) -> None:
    task, frame = home
    knee = _joint(task, "LLKnee")
    q, qd = frame.q.clone(), frame.qd.clone()
    q[0, knee] = -0.1  # 0.1 rad below the knee's lower limit 0
    qd[1, knee] = frame.qd_max[1, knee] + 0.3
    actions = frame.actions.clone()
    actions[1, 0] = 2.0
    terms = task.reward_terms(replace(frame, q=q, qd=qd, actions=actions))
    np.testing.assert_allclose(terms["joint_position_limit"], [0.1, 0.0], atol=1e-12)
    np.testing.assert_allclose(terms["joint_velocity_limit"], [0.0, 0.3], atol=1e-12)
    np.testing.assert_allclose(terms["action_rate"], [0.0, 4.0])
    np.testing.assert_allclose(
        terms["joint_acceleration"][1], (frame.qd_max[1, knee] + 0.3) ** 2 / frame.dt**2
    )


def test_cylinder_base_and_orientation_terms(home: tuple[ChinupTask, Frame]) -> None:
    task, frame = home
    sites = frame.site_pos.clone()
    sites[1, 3, 1] += 0.3  # hands 0.93 m apart: outside (0.5, 0.8)
    qpos = frame.qpos.clone()
    qpos[1, 0] = task.bar[0] + 0.1  # base in front of the bar ...
    qpos[1, 2] = task.bar[2] + 0.1  # ... and above it
    tilt = np.pi / 6
    qpos[1, 3:7] = torch.tensor([np.cos(tilt / 2), np.sin(tilt / 2), 0.0, 0.0])  # rolled by 30 degrees
    terms = task.reward_terms(replace(frame, site_pos=sites, qpos=qpos))
    np.testing.assert_allclose(terms["hollow_cylinder"], [0.0, 10.0])
    np.testing.assert_allclose(terms["base_position"], [0.0, 20.0])
    np.testing.assert_allclose(terms["orientation"], [0.0, np.sin(tilt) ** 2], atol=1e-12)
    np.testing.assert_allclose(projected_gravity(qpos[:1, 3:7]), [[0.0, 0.0, -1.0]])


def test_head_height_is_the_rise_above_home(home: tuple[ChinupTask, Frame]) -> None:
    task, frame = home
    sites = frame.site_pos.clone()
    sites[0, 0, 2] += 0.3  # head 0.3 m above its home height
    sites[1, 0, 2] -= 0.2  # head lower than at home: no reward, no penalty
    np.testing.assert_allclose(task.reward_terms(replace(frame, site_pos=sites))["head_height"], [0.3, 0.0])
    assert task.reward_weights["head_height"] == 0.0  # not a term of the original reward


def test_terminations_and_success(home: tuple[ChinupTask, Frame]) -> None:
    task, frame = home
    qpos = frame.qpos.clone()
    qpos[0, 2] -= 0.5  # base far below its start
    sites = frame.site_pos.clone()
    sites[1, 4, 2] -= 0.3  # right hand off the bar
    np.testing.assert_array_equal(task.terminated(replace(frame, qpos=qpos, site_pos=sites)), [True, True])
    up = frame.site_pos.clone()
    up[:, 0, 2] = task.bar[2] + 0.05  # head above the bar
    up[0, 1:3, 2] = 0.1  # env 0: both feet off the floor; env 1 still standing
    np.testing.assert_array_equal(task.success(replace(frame, site_pos=up)), [True, False])
    np.testing.assert_allclose(task.episode_metrics(replace(frame, site_pos=up))["head_above_bar"], 0.05)


@pytest.mark.parametrize(
    ("tolerance", "expected"), [(None, [True, True]), (0.02, [False, True]), (0.1, [True, True])]
)
def test_a_joint_pressed_past_its_range_end_is_no_success_under_the_range_rule(
    chinup_env: Build, tolerance: float | None, expected: list[bool]
) -> None:
    env = chinup_env(num_envs=2, designs=2, init_joint_noise=0.0, success_range_tolerance=tolerance)
    task, frame = env.task, env._frame()
    up = frame.site_pos.clone()
    up[:, 0, 2] = (
        task.bar[2] + 0.05
    )  # head above the bar, both feet off the floor: a chin-up by the default rule
    up[:, 1:3, 2] = 0.1
    q = frame.q.clone()
    q[0, _joint(task, "LLKnee")] = task.q_lo[_joint(task, "LLKnee")] - 0.05  # pressed 0.05 rad into its stop
    pressed = replace(frame, site_pos=up, q=q)
    np.testing.assert_array_equal(task.success(pressed), expected)
    chin_up = task.reward_terms(pressed)["chin_up"]
    assert (chin_up[0] > 0) == expected[0] and chin_up[1] > 0  # no chin-up term where it is no success


def test_a_negative_range_tolerance_is_refused_by_name() -> None:
    with pytest.raises(ConfigError, match="success_range_tolerance"):
        ChinupCfg(success_range_tolerance=-0.01)


def test_weights_default_to_the_original_and_are_overridable(chinup_env: Build) -> None:
    env = chinup_env(num_envs=2, designs=2, rewards=ChinupRewardWeights(chin_up=1.0))
    assert env.task.reward_weights["chin_up"] == pytest.approx(1.0 * env.dt)
    assert env.task.reward_weights["torque"] == pytest.approx(-1e-5 * env.dt)
    raw = ChinupTask(ChinupCfg(scale_rewards_by_dt=False), env.robot, env.dt)
    assert raw.reward_weights["hollow_cylinder"] == -2.0
