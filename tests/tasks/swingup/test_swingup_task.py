"""The swing-up env: its contract, its shaping's sum, its success region; a tiny co-design runs."""

from __future__ import annotations

import json
import math

import numpy as np
import torch

from eacorl.cli.main import main
from eacorl.config import load_config, resolve_task
from eacorl.design.design_map import design_map_of
from eacorl.tasks.swingup.env import make_env
from eacorl.tasks.swingup.task import angle_from_upright


def small_env(n: int = 8):
    cfg = load_config(
        "swingup",
        "default",
        overrides=[
            f"env.num_envs={n}",
            f"evolution.population_size={n}",
            "evolution.parents=1",
            "env.num_threads=1",
        ],
    )
    env = make_env(cfg, design_map_of(cfg))
    env.set_designs(np.linspace(0.5, 4.0, n)[:, None])
    return cfg, env


def test_env_contract_and_start(swingup_cfg):
    cfg, env = small_env()
    obs = env.get_observations()
    assert env.num_actions == 2
    assert obs["policy"].shape == (8, 1 + 2 + 1 + 2) and obs["privileged"].shape == (8, 1)
    q = env.sim.qpos[:, 0].numpy()
    assert np.all(np.abs(q) <= cfg.task_cfg.init_joint_noise)
    assert env.max_episode_length == 250  # 5 s of 20 ms steps
    _, reward, dones, extras = env.step(torch.zeros(8, 2))
    assert torch.isfinite(reward).all() and not dones.any()
    assert not extras["episode_success"].any()  # hanging is far from upright


def test_energy_shaping_adds_up_to_the_energy_gained():
    """The shaping's sum over steps is Phi(end) - Phi(start) (the potential-based claim of the fitness)."""
    _, env = small_env()
    task = env.task
    generator = torch.Generator().manual_seed(0)
    start = task.energy_potential(env.sim.qpos[:, :1], env.sim.qvel[:, :1]).squeeze(1)
    total = torch.zeros(8, dtype=torch.float64)
    for _ in range(100):  # 2 s of random bang-bang pumping
        actions = torch.zeros(8, 2, dtype=torch.float64)
        actions[:, 0] = env.sim.qpos[:, 0] + torch.sign(
            torch.randn(8, generator=generator, dtype=torch.float64)
        )
        _, reward, _, extras = env.step(actions)
        total += reward.double() / task.cfg.rewards.energy  # the upright term pays nothing down here
    assert not extras["episode_success"].any()
    end = task.energy_potential(env.sim.qpos[:, :1], env.sim.qvel[:, :1]).squeeze(1)
    assert (end - start).abs().max() > 0.05  # the swings gained energy
    torch.testing.assert_close(total, end - start, atol=0.02, rtol=0)


def test_success_region_wraps_around_upright():
    q = torch.tensor([[math.pi], [-math.pi], [3 * math.pi + 0.1], [0.0]], dtype=torch.float64)
    torch.testing.assert_close(
        angle_from_upright(q).squeeze(1), torch.tensor([0.0, 0.0, 0.1, math.pi], dtype=torch.float64)
    )


def test_tiny_codesign_runs(tmp_path):
    out = tmp_path / "run"
    args = [
        "codesign", "--task", "swingup", "--out", str(out), "evolution.generations=2",
        "evolution.population_size=4", "evolution.parents=2", "env.num_envs=8", "env.episode_length_s=0.4",
        "codesign.base_iterations=2", "codesign.adaptation_iterations=1", "ppo.num_steps_per_env=8",
        "ppo.actor_hidden_dims=[16]", "ppo.critic_hidden_dims=[16]", "env.num_threads=1",
    ]  # fmt: skip
    assert main(args) == 0
    best = json.loads((out / "best.json").read_text())["design"]
    assert set(best) == {"hinge"} and 0.5 <= best["hinge"] <= 4.0


def test_oracle_suite_holds_both_oracle_tasks():
    from eacorl.benchmark.suite import load_suite

    tasks = {t.name: t for t in load_suite("oracle").tasks}
    assert sorted(tasks) == ["circle", "swingup"]
    for entry in tasks.values():
        assert entry.seeds == 10 and set(entry.methods) == {"ea-corl", "pt-ft", "fixed", "random-search"}
        assert resolve_task(entry.task).oracle is not None and entry.verify is not None
