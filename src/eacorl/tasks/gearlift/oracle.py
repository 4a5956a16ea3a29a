"""The gear-lift optimum by an independent method: a dense sweep with a scripted best-effort controller.

No learning: every design factor on a dense grid runs a bang-bang lift, the time-optimal control shape
for a torque-bounded joint: full drive up (position target at the top of the joint range) until the arm
is within `lead * qd` of the target, full drive down (brake) until it stops or reaches the target, then
a PD hold at the target offset by gravity / kp, so that the drive holds it with zero static error. The
brake lead is swept too and the best is kept for each factor. Each episode starts from the noise-free
hanging pose and is scored with the task's own reward terms (joint_reward_terms), over the same number
of policy steps, so the oracle's fitness is -(the best return a controller of this family gets).

The arms are independent (no shared body, no contact), and the return is a sum over the arms, so the
fitness of a design is a sum of one curve per group: simulating every group at the same grid index at
once gives every group's curve from one batch of R * L environments, and the full grid is their outer
sum. Everything runs batched in BatchedSim; the only Python loop is over time steps.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import mujoco
import numpy as np

from eacorl.config.schema import RunCfg
from eacorl.design.design_map import design_map_for
from eacorl.envs.batched_sim import BatchedSim
from eacorl.envs.robot import Robot
from eacorl.tasks.gearlift.env import make_task
from eacorl.tasks.gearlift.task import joint_reward_terms

BRAKE_LEADS = np.linspace(0.0, 0.3, 16)  # s: braking starts when target - q <= lead * qd
_PUSH, _BRAKE, _HOLD = 0, 1, 2


@dataclass(frozen=True)
class OracleResult:
    design: dict[str, float]  # the optimum: group -> factor
    best_fitness: float  # fitness at the optimum
    grid_axes: dict[str, np.ndarray]  # group -> its [R] grid factors
    fitness: np.ndarray  # [R] * G: fitness (-return) of each grid design, axes in DesignSpace.names order
    group_fitness: dict[str, np.ndarray]  # group -> [R] its share; `fitness` is the groups' outer sum
    final_error: dict[str, np.ndarray]  # group -> [R] largest |q - target| (rad) of its arms at the end

    def line(self) -> str:
        return "optimum: " + ",".join(f"{name}={value:.2f}" for name, value in self.design.items())


def oracle_optimum(cfg: RunCfg, resolution: int = 141) -> OracleResult:
    """Sweep `resolution` factors per group over the run's design bounds and return the best design."""
    if resolution < 3:
        raise ValueError(f"resolution must be at least 3, got {resolution}")
    design_map = design_map_for(cfg.design.robot, cfg.design.bounds, cfg.design.actuator_model)
    space = design_map.space
    axes = np.linspace(space.lower, space.upper, resolution)  # [R, G]: row i is every group's i-th factor
    returns, final_error = scripted_returns(cfg, axes)
    per_group = [returns[:, :, space.joint_group == g].sum(axis=2) for g in range(space.dim)]
    group_returns = np.stack(per_group, axis=2)  # [R, L, G]
    best_lead = group_returns.argmax(axis=1)  # [R, G]: each group keeps its own best brake lead
    rows = np.arange(resolution)[:, None]
    curves = -group_returns[rows, best_lead, np.arange(space.dim)]  # [R, G]
    errors = final_error[rows, best_lead[:, space.joint_group], np.arange(len(space.joints))]  # [R, J]
    names = space.names
    fitness = functools.reduce(np.add.outer, [curves[:, g] for g in range(space.dim)])
    best = np.unravel_index(np.argmin(fitness), fitness.shape)
    return OracleResult(
        design={name: float(axes[i, g]) for g, (name, i) in enumerate(zip(space.names, best, strict=True))},
        best_fitness=float(fitness[best]),
        grid_axes={name: axes[:, g].copy() for g, name in enumerate(space.names)},
        fitness=fitness,
        group_fitness={name: curves[:, g].copy() for g, name in enumerate(space.names)},
        final_error={name: errors[:, space.joint_group == g].max(axis=1) for g, name in enumerate(names)},
    )


def scripted_returns(cfg: RunCfg, designs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per-arm episode return and final |error| of the scripted lift, [n_designs, n_leads, J] each."""
    design_map = design_map_for(cfg.design.robot, cfg.design.bounds, cfg.design.actuator_model)
    robot, task = make_task(cfg, design_map)
    task_cfg = task.cfg
    n_leads = len(BRAKE_LEADS)
    n = len(designs) * n_leads
    sim = BatchedSim(robot, n, cfg.env.decimation, cfg.env.num_threads)
    sim.set_designs(designs)  # env k runs design k // n_leads
    lead = np.tile(BRAKE_LEADS, len(designs))[:, None]
    sim.set_state(np.arange(n), *task.start_state(n))

    lo, hi = robot.q_range.T
    target = task_cfg.target_angle
    hold = np.clip(target + np.minimum(_gravity_at_target(robot, target), sim.tau_max) / robot.kp, lo, hi)
    phase = np.full((n, len(robot.qpos_adr)), _PUSH)
    total = np.zeros(phase.shape)
    steps = math.ceil(cfg.env.episode_length_s / (robot.timestep * cfg.env.decimation) - 1e-9)  # as the env
    for _ in range(steps):
        q, qd = sim.qpos[:, robot.qpos_adr], sim.qvel[:, robot.dof_adr]
        phase[(phase == _PUSH) & (q >= target - lead * qd)] = _BRAKE
        phase[(phase == _BRAKE) & ((qd <= 0.0) | (q >= target))] = _HOLD
        q_target = np.where(phase == _PUSH, hi, np.where(phase == _BRAKE, lo, hold))
        sim.step(robot.control(q_target, np.zeros_like(q_target)))
        terms = joint_reward_terms(task_cfg, sim.qpos[:, robot.qpos_adr])
        total += sum(task.reward_weights[name] * terms[name] for name in task.reward_weights)
    error = np.abs(sim.qpos[:, robot.qpos_adr] - target)
    shape = (len(designs), n_leads, -1)
    return total.reshape(shape), error.reshape(shape)


def _gravity_at_target(robot: Robot, target: float) -> np.ndarray:
    """[J] gravity torque on each design joint with every arm at the target angle (design-independent)."""
    data = mujoco.MjData(robot.model)
    data.qpos[robot.qpos_adr] = target
    mujoco.mj_forward(robot.model, data)  # at rest, qfrc_bias is gravity alone
    return data.qfrc_bias[robot.dof_adr].copy()
