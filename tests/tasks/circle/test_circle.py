"""Circle tracking: the closed-form optimum is the least loss, and what the physics gives; the env's
contract; a tiny co-design runs."""

from __future__ import annotations

import json
import math

import numpy as np
import torch
from scipy.optimize import minimize_scalar

from eacorl.cli.main import main
from eacorl.config import load_config
from eacorl.design.design_map import design_map_of
from eacorl.envs.robot import Robot
from eacorl.tasks.circle.env import make_env
from eacorl.tasks.circle.oracle import SAMPLES, joint_loads, oracle_optimum
from eacorl.tasks.circle.task import SITES, circle_joints


def circle_cfg(n: int, *overrides: str):
    return load_config(
        "circle",
        "default",
        overrides=[
            f"env.num_envs={n}",
            f"evolution.population_size={n}",
            "evolution.parents=1",
            "env.num_threads=1",
            *overrides,
        ],
    )


def test_closed_form_is_the_least_loss():
    cfg = circle_cfg(8)
    result = oracle_optimum(cfg, resolution=71)
    loads = joint_loads(cfg, Robot(design_map_of(cfg), sites=SITES))
    for j, name in enumerate(("shoulder", "elbow")):
        searched = minimize_scalar(
            lambda d, load=loads[j]: float(load.loss(d)), bounds=(0.5, 4.0), method="bounded"
        )
        assert abs(searched.x - result.design[name]) < 1e-3, (name, searched.x, result.design)
        assert 0.6 < result.design[name] < 3.9 and result.feasible[name].all()
    assert abs(result.design["shoulder"] - result.design["elbow"]) > 0.5  # distinct optima
    assert result.fitness.shape == (71, 71) and result.best_fitness <= result.fitness.min() + 1e-12


def test_scripted_tracker_at_the_optimum_loses_least_in_mujoco():
    """A computed-torque tracker (the load torque plus the rotor's, fed forward, and the PD) run through the
    env at d* and at each joint's factor times 0.8 and 1.2: d* earns the best return, on target."""
    cfg = circle_cfg(5, "env.decimation=1", "task_cfg.init_joint_noise=0")
    optimum = oracle_optimum(cfg, resolution=11).design
    d_star = np.array([optimum["shoulder"], optimum["elbow"]])
    designs = np.tile(d_star, (5, 1))
    designs[1:3, 0] *= (0.8, 1.2)
    designs[3:5, 1] *= (0.8, 1.2)
    env = make_env(cfg, design_map_of(cfg))
    env.set_designs(designs)
    task, robot = env.task, env.robot
    loads = joint_loads(cfg, Robot(design_map_of(cfg), sites=SITES))
    phase_adr = task.phase_qpos
    armature = np.array([load.armature for load in loads]) * designs**2
    total = np.zeros(5)
    for _ in range(round(cfg.task_cfg.period / env.dt)):  # one turn
        phase = env.sim.qpos[:, phase_adr] + 0.5 * env.dt * task.rate  # the step's mid-point
        q_ref, qd_ref = (x.numpy() for x in circle_joints(task.geometry, phase, task.rate))
        k = np.round(np.remainder(phase.numpy(), 2 * math.pi) / (2 * math.pi) * SAMPLES).astype(int) % SAMPLES
        feedforward = np.stack([ld.torque[k] for ld in loads], 1) + armature * np.stack(
            [ld.acceleration[k] for ld in loads], 1
        )
        q_target = q_ref + feedforward / robot.kp
        actions = torch.as_tensor(
            np.concatenate(
                [(q_target - robot.home_q) / task.action_scale, qd_ref / task.velocity_scale], axis=1
            )
        )
        _, reward, _, extras = env.step(actions)
        total += reward.numpy()
    assert extras["episode_metrics"]["tracking_error"].max() < 0.005  # on target all the way round
    assert np.all(total[0] > total[1:]), total


def test_env_starts_on_the_circle_moving_with_the_target():
    cfg = circle_cfg(8, "task_cfg.init_joint_noise=0")
    env = make_env(cfg, design_map_of(cfg))
    env.set_designs(np.array([[2.0, 1.3]]))
    obs = env.get_observations()
    assert env.num_actions == 4 and obs["policy"].shape == (8, 2 + 2 + 2 + 2 + 4)
    tip, target = env.sim.site_pos[:, 0], env.sim.site_pos[:, 1]
    assert torch.linalg.vector_norm(tip - target, dim=1).max() < 1e-6
    for _ in range(5):  # coasting with the target's velocity, the tip stays near it a few steps
        _, reward, dones, _ = env.step(torch.zeros(8, 4))
    assert torch.isfinite(reward).all() and not dones.any()


def test_tiny_codesign_runs(tmp_path):
    out = tmp_path / "run"
    args = [
        "codesign", "--task", "circle", "--out", str(out), "evolution.generations=2",
        "evolution.population_size=4", "evolution.parents=2", "env.num_envs=8", "env.episode_length_s=0.4",
        "codesign.base_iterations=2", "codesign.adaptation_iterations=1", "ppo.num_steps_per_env=8",
        "ppo.actor_hidden_dims=[16]", "ppo.critic_hidden_dims=[16]", "env.num_threads=1",
    ]  # fmt: skip
    assert main(args) == 0
    assert set(json.loads((out / "best.json").read_text())["design"]) == {"shoulder", "elbow"}
