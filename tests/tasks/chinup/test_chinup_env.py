"""CodesignVecEnv on the RH5 chin-up: the rsl_rl contract and behaviour on the real model."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest
import torch
from tensordict import TensorDict

from eacorl.envs.vec_env import CodesignVecEnv

Build = Callable[..., CodesignVecEnv]


def test_vec_env_contract(chinup_env: Build) -> None:
    env = chinup_env(num_envs=4, designs=2, episode_length_s=0.2)
    assert (env.num_envs, env.num_actions, env.max_episode_length) == (4, 34, 10)  # 0.2 s / (5 ms * 4)
    obs = env.get_observations()
    assert isinstance(obs, TensorDict) and obs.batch_size == torch.Size([4])
    assert {k: tuple(v.shape) for k, v in obs.items()} == {
        "policy": (4, 77),
        "privileged": (4, 30),
        "design": (4, 4),
    }
    assert all(v.dtype == torch.float32 for v in obs.values())
    assert env.episode_length_buf.dtype == torch.long
    returns = torch.zeros(4)
    for t in range(10):
        obs, rewards, dones, extras = env.step(torch.zeros(4, 34))
        returns += rewards
        assert rewards.shape == (4,) and rewards.dtype == torch.float32 and torch.isfinite(rewards).all()
        assert dones.shape == (4,) and extras["time_outs"].shape == (4,)
        assert extras["episode_success"].shape == (4,)
        assert dones.any().item() == (t == 9)
    assert extras["time_outs"].all() and dones.all()
    assert "Metrics/nan_resets" in extras["log"]
    log = env.episode_log()  # the 4 episodes that just timed out
    assert {
        "Episode_Reward/chin_up",
        "Episode_Reward/joint_torque_limit",
        "Episode_Metric/success_rate",
        "Episode_Metric/head_above_bar_max",
        "Episode_Termination/time_out",
    } <= set(log)
    assert log["Episode_Reward/chin_up"] > 0 and log["Episode_Metric/head_above_bar_max"] < 0
    assert log["Episode_Termination/time_out"] == 1.0 and log["Episode_Termination/terminated"] == 0.0
    # The terms' episode sums, averaged over the 4 episodes, add up to their mean return.
    terms = sum(v for k, v in log.items() if k.startswith("Episode_Reward/"))
    assert terms == pytest.approx(returns.mean().item(), rel=1e-5)
    assert env.episode_log() == {}  # read once: the sums start anew
    assert (env.episode_length_buf == 0).all()  # auto-reset
    # Episodes that ended before a full reset (set_designs) are not counted after it.
    for _ in range(10):
        env.step(torch.zeros(4, 34))
    env.set_designs(np.ones((2, 4)))
    assert env.episode_log() == {}


def test_set_designs_expands_to_envs(chinup_env: Build) -> None:
    env = chinup_env(num_envs=6, designs=3)
    designs = np.array([[1.0, 2.0, 3.0, 4.0], [0.5, 1.0, 1.0, 1.0], [4.0, 4.0, 4.0, 4.0]])
    env.set_designs(designs)
    np.testing.assert_array_equal(env.design_index, [0, 0, 1, 1, 2, 2])
    np.testing.assert_allclose(env.get_observations()["design"].numpy(), designs[env.design_index])
    np.testing.assert_allclose(env.sim.tau_max[4, 0], 400.0 * 4)  # BodyPitch at d_leg = 4


def test_pd_holds_home_for_one_second(chinup_env: Build) -> None:
    env = chinup_env(num_envs=2, designs=2, init_joint_noise=0.0)  # the zero action's targets are home
    head0 = env.sim.site_pos[:, 0].clone()
    for _ in range(50):
        _, _, dones, _ = env.step(torch.zeros(2, 34))
        assert not dones.any()
    np.testing.assert_allclose(env.sim.site_pos[:, 0], head0, atol=0.02)


def test_scripted_pull_raises_the_head(chinup_env: Build) -> None:
    """Env 0 flexes both elbows (targets moving to -1.7 rad over 0.8 s); env 1 hangs at home."""
    env = chinup_env(num_envs=2, designs=2, init_joint_noise=0.0)
    env.set_designs(np.full((1, 4), 4.0))
    joints = env.robot.space.joints
    elbows = [joints.index("ALElbow"), joints.index("ARElbow")]
    home = env.robot.home_q[elbows]
    for t in range(50):
        actions = torch.zeros(2, 34)
        actions[0, elbows] = torch.tensor(
            min(1.0, t / 40) * (-1.7 - home) / env.task.action_scale, dtype=torch.float32
        )
        env.step(actions)
    head = env.sim.site_pos[:, 0, 2]
    assert head[0] > head[1] + 0.05
    chin_up = env.task.reward_terms(env._frame())["chin_up"]
    assert chin_up[0] > chin_up[1] + 0.05


def test_blow_up_resets_that_env_and_is_counted(chinup_env: Build) -> None:
    env = chinup_env(num_envs=4, designs=2)
    env.step(torch.zeros(4, 34))
    env.sim.qvel[2, 0] = np.nan  # a diverged simulation
    actions = torch.zeros(4, 34)
    actions[1] = float("nan")  # and a policy emitting NaN, which must not diverge anything
    obs, rewards, dones, extras = env.step(actions)
    np.testing.assert_array_equal(dones.numpy(), [False, False, True, False])
    assert not extras["time_outs"].any()
    assert extras["log"]["Metrics/nan_resets"] == 1.0 and env.nan_resets == 1
    assert rewards[2] == 0.0 and torch.isfinite(rewards).all()
    assert all(torch.isfinite(v).all() for v in obs.values())
    assert env.episode_length_buf[2] == 0 and np.isfinite(env.sim.state).all()
    obs, rewards, dones, extras = env.step(torch.zeros(4, 34))
    assert not dones.any() and extras["log"]["Metrics/nan_resets"] == 0.0


def test_same_seed_same_observations(chinup_env: Build) -> None:
    actions = torch.from_numpy(np.random.default_rng(3).normal(0, 0.5, (15, 4, 34)).astype(np.float32))

    def run(seed: int) -> torch.Tensor:
        env = chinup_env(num_envs=4, designs=2, episode_length_s=0.1)  # resets every 5 steps: noise matters
        env.seed(seed)
        env.set_designs(np.array([[1.0, 1.0, 1.0, 1.0], [2.0, 3.0, 1.5, 4.0]]))
        for a in actions:
            obs, _, _, _ = env.step(a)
        return obs["policy"]

    first = run(7)
    assert torch.equal(first, run(7))
    assert not torch.equal(first, run(8))


def test_penalty_ramp_scales_only_the_penalty_terms(chinup_env: Build) -> None:
    env = chinup_env(num_envs=4, designs=2)
    task = env.task
    actions = torch.from_numpy(np.random.default_rng(0).normal(0, 1.0, (6, 4, 34)).astype(np.float32))
    env.set_penalty_ramp(0, 4)
    scales = []
    for k in range(6):
        _, rewards, _, extras = env.step(actions[k])
        scales.append(extras["log"]["Metrics/penalty_scale"])
        terms = task.reward_terms(env._frame())
        scale = min(1.0, k / 4)
        expected = sum(
            w * (scale if name in task.penalty_terms else 1.0) * terms[name]
            for name, w in task.reward_weights.items()
        )
        np.testing.assert_allclose(rewards.numpy(), expected, rtol=1e-5, atol=1e-6)
    assert scales == [0.0, 0.25, 0.5, 0.75, 1.0, 1.0]
    assert sum(task.reward_weights[name] * terms[name] for name in task.penalty_terms).min() < 0
    assert {"hollow_cylinder", "base_position", "chin_up"}.isdisjoint(task.penalty_terms)
    env.set_penalty_ramp(0, 0)
    assert env.step(actions[0])[3]["log"]["Metrics/penalty_scale"] == 1.0
