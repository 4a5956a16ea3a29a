"""The oracle's optimum is what the physics gives, and what it cannot solve it names."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch

from eacorl.cli.main import main
from eacorl.config import load_config
from eacorl.design.design_map import design_map_of
from eacorl.tasks.swingup.env import make_env
from eacorl.tasks.swingup.oracle import (
    MinimumTimeSwingup,
    drives,
    held_fitness,
    motor_robot,
    oracle_optimum,
)
from eacorl.tasks.swingup.task import pendulum_figures

pytest.importorskip("casadi")

# The oracle's optimum on the default preset (`eacorl sweep --task swingup --oracle`, 71 designs refined):
# the tests check that the physics agrees with it, not that the sweep finds it again (that takes minutes).
D_STAR = 1.66


def replay(factors, swingups, seconds: float) -> np.ndarray:
    """Each design's oracle voltage profile played through the task's own env (2 ms policy steps, the
    noise-free start); the first time each env is in the success region, s (NaN: not within `seconds`)."""
    n = len(factors)
    cfg = load_config(
        "swingup",
        "default",
        overrides=[
            "env.decimation=1",
            f"env.num_envs={n}",
            f"evolution.population_size={n}",
            "evolution.parents=1",
            "task_cfg.init_joint_noise=0",
            "env.num_threads=1",
        ],
    )
    env = make_env(cfg, design_map_of(cfg))
    env.set_designs(np.asarray(factors)[:, None])
    grid = drives(env.robot, np.asarray(factors))
    tau = np.array([d.torque for d in grid])
    speed = np.array([d.speed for d in grid])
    kp, kd, dt = env.robot.kp[0], env.robot.kd[0], env.dt
    first = np.full(n, np.nan)
    steps = seconds / dt
    for k in range(round(steps)):
        q, qd = env.sim.qpos[:, 0].numpy(), env.sim.qvel[:, 0].numpy()
        u = np.array([s.voltage_at((k + 0.5) * dt) for s in swingups])
        # The drive delivers its PD torque while the voltage allows: ask for tau_max (u - qd / qdot_max),
        # the torque at voltage u, from the step's mid-point position.
        q_target = q + qd * dt / 2 + (tau * (u - qd / speed) + kd * qd) / kp
        actions = torch.zeros(n, env.num_actions, dtype=torch.float64)
        actions[:, 0] = torch.as_tensor(q_target / cfg.task_cfg.action_scale)
        _, _, _, extras = env.step(actions)
        reached = extras["episode_success"].numpy() > 0
        first = np.where(np.isnan(first) & reached, (k + 1) * dt, first)
    return first


def test_the_optimum_swings_up_faster_than_its_neighbours_in_mujoco(swingup_cfg):
    """d* and d* (1 +- 0.2): the oracle's profiles, replayed in MuJoCo, reach upright when the oracle says,
    and d*'s first."""
    factors = np.array([D_STAR, 0.8 * D_STAR, 1.2 * D_STAR])
    robot = motor_robot(swingup_cfg)
    problem = MinimumTimeSwingup(pendulum_figures(robot), swingup_cfg.task_cfg)
    swingups = [
        problem.solve(float(d), drive) for d, drive in zip(factors, drives(robot, factors), strict=True)
    ]
    assert all(s.solved for s in swingups), [s.status for s in swingups]
    times = np.array([s.time for s in swingups])
    assert times[0] < 0.97 * times[1:].min(), times
    measured = replay(factors, swingups, seconds=1.1 * times.max())
    np.testing.assert_allclose(measured, times, atol=0.05)
    assert measured[0] < measured[1:].min(), measured
    # Bang-bang: the fastest swing-up drives at full voltage nearly throughout (Pontryagin: u enters the
    # dynamics linearly), so no slack in the drive is left for a controller to use.
    assert np.mean(np.abs(swingups[0].voltage) > 0.99) > 0.8


def test_oracle_grid_refined_to_the_optimum():
    cfg = load_config("swingup", "default", overrides=["design.bounds=[1.4,2.0]"])
    result = oracle_optimum(cfg, resolution=3)
    assert result.statuses == ("Solve_Succeeded",) * 3
    assert 1.4 < result.design["hinge"] < 2.0
    assert abs(result.design["hinge"] - D_STAR) < 0.05 * D_STAR
    assert result.swingup_time <= np.nanmin(result.times) + 1e-6
    assert result.best_fitness == pytest.approx(held_fitness(cfg, result.swingup_time))
    # Among designs that swing up and hold, the fitness is the time to upright less a constant.
    np.testing.assert_allclose(np.diff(result.fitness), np.diff(result.times))
    lines = result.surface_lines()
    assert len(lines) == 5 and lines[-1].startswith("fastest swing-up")


def test_unsolved_designs_are_named_by_their_status(capsys):
    """A bound on the swing-up's time that some designs cannot meet: those are reported by IPOPT's status;
    where none can, one line."""
    overrides = ["design.bounds=[1.0,2.5]", "task_cfg.oracle_max_time=2.8", "task_cfg.oracle_intervals=60"]
    result = oracle_optimum(load_config("swingup", "default", overrides=overrides), resolution=3)
    assert result.failures == [
        "Infeasible_Problem_Detected at d=1.00",
        "Infeasible_Problem_Detected at d=2.50",
    ]
    assert math.isnan(result.times[0]) and math.isnan(result.fitness[2])
    assert "not solved: Infeasible_Problem_Detected" in result.surface_lines()[1]
    assert (
        main(
            [
                "sweep",
                "--oracle",
                "--task",
                "swingup",
                "--resolution",
                "3",
                "task_cfg.oracle_max_time=0.3",
                "task_cfg.oracle_intervals=40",
            ]
        )
        == 2
    )
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "Infeasible_Problem_Detected at d=" in err[0]


def test_oracle_refuses_other_actuator_models(capsys):
    assert main(["sweep", "--oracle", "--task", "swingup", "design.actuator_model=limits"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [
        "eacorl sweep: error: swingup oracle: models design.actuator_model motor (the dcmotor's "
        "torque-speed line), got 'limits'"
    ]
