"""The circle task's best gearing in closed form: the least copper loss of the circle tracked exactly.

No learning: the tip on the target all the way round fixes the joints' motion q(t) (the task's inverse
kinematics, circle_joints) and, by MuJoCo's inverse dynamics on the model without its rotors, the load
torque tau_L(t) each joint needs. A joint geared by d drives tau_L + J_m d^2 qdd (its rotor's reflected
inertia), and its drive's copper loss is R i^2 = tau^2 qdot_max / tau_max = tau^2 qdot0 / (tau0 d^2) (the
motor actuator model's constants, V = 1). Averaged over one turn:

    loss_j(d) = (qdot0 / tau0) (A / d^2 + 2 B + C d^2),  A = <tau_L^2>, B = <tau_L J_m qdd>, C = <(J_m qdd)^2>

so each joint's least loss is at d^4 = A / C, the inertia match: below it the motor's torque costs, above
it the rotor's. The joints' losses add, so the best design is each joint's own. It holds where the drive can
track at all: the voltage |tau / tau_max + qd / qdot_max| <= 1 all the way round; where the closed form
violates that, the optimum is the least loss within the feasible factors (SciPy's bounded search). The
fitness of a design is the task's -return with the tip exactly on target: |w_loss| times the episode's
length times the mean loss (the tracking term pays nothing there).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
import torch
from scipy.optimize import minimize_scalar

from eacorl.config.schema import ConfigError, RunCfg
from eacorl.design.design_map import design_map_of
from eacorl.envs.robot import Robot
from eacorl.tasks.circle.config import CircleCfg
from eacorl.tasks.circle.task import SITES, circle_geometry, circle_joints
from eacorl.utils.atomic import atomic_save_figure

SAMPLES = 2000  # points on one turn: the means converge to 1e-6 relative well before


@dataclass(frozen=True)
class JointLoad:
    """One joint's demand along the circle, for the loss's coefficients and the voltage check."""

    torque: np.ndarray  # [S] load torque tau_L, N m
    speed: np.ndarray  # [S] qd, rad/s
    acceleration: np.ndarray  # [S] qdd, rad/s^2
    armature: float  # J_m at d = 1
    tau0: float
    qdot0: float

    def loss(self, d: np.ndarray) -> np.ndarray:
        """Mean copper loss over a turn at factors d (V = 1 units)."""
        d = np.asarray(d, dtype=float)[..., None]
        tau = self.torque + self.armature * d**2 * self.acceleration
        return (tau**2).mean(axis=-1) * self.qdot0 / (self.tau0 * d[..., 0] ** 2)

    def voltage_margin(self, d: np.ndarray) -> np.ndarray:
        """1 - max |tau / tau_max + qd / qdot_max| over the turn: >= 0 where the drive can track."""
        d = np.asarray(d, dtype=float)[..., None]
        tau = self.torque + self.armature * d**2 * self.acceleration
        return 1.0 - np.abs(tau / (self.tau0 * d) + self.speed * d / self.qdot0).max(axis=-1)

    def closed_form(self) -> float:
        """The unconstrained least-loss factor, (A / C)^(1/4)."""
        a = np.mean(self.torque**2)
        c = np.mean((self.armature * self.acceleration) ** 2)
        return float((a / c) ** 0.25)


@dataclass(frozen=True)
class OracleResult:
    design: dict[str, float]  # the optimum: group -> factor
    best_fitness: float  # fitness at the optimum
    closed_form: dict[str, float]  # group -> (A / C)^(1/4), before the voltage limit
    grid_axes: dict[str, np.ndarray]  # group -> its [R] grid factors
    fitness: np.ndarray  # [R] * G, axes in DesignSpace.names order: the groups' outer sum
    group_fitness: dict[str, np.ndarray]  # group -> [R] its share
    feasible: dict[str, np.ndarray]  # group -> [R] bool: the drive can track the circle

    def line(self) -> str:
        return "optimum: " + ",".join(f"{name}={value:.2f}" for name, value in self.design.items())

    def surface_lines(self) -> list[str]:
        lines = []
        for name, axis in self.grid_axes.items():
            curve, ok = self.group_fitness[name], self.feasible[name]
            marks = [
                f"{d:.2f}:{f:.4f}" + ("" if k else "(infeasible)")
                for d, f, k in zip(axis, curve, ok, strict=True)
            ]
            lines.append(f"{name}: " + " ".join(marks[:: max(1, len(marks) // 15)]))
            lines.append(f"{name}: closed form {self.closed_form[name]:.3f}, optimum {self.design[name]:.3f}")
        return lines


def joint_loads(cfg: RunCfg, robot: Robot) -> list[JointLoad]:
    """Each design joint's load along one turn of the circle, tracked exactly."""
    task_cfg = cfg.task_cfg if cfg.task_cfg is not None else CircleCfg()
    rate = 2 * math.pi / task_cfg.period
    phase = torch.linspace(0, 2 * math.pi, SAMPLES + 1, dtype=torch.float64)[:-1]
    q, qd = (x.numpy() for x in circle_joints(circle_geometry(robot), phase, rate))
    step = task_cfg.period / SAMPLES
    qdd = (np.roll(qd, -1, axis=0) - np.roll(qd, 1, axis=0)) / (2 * step)  # periodic central differences
    model = robot.model
    saved = model.dof_armature.copy()
    model.dof_armature[robot.dof_adr] = 0.0  # the load alone: the design law gives the rotor's
    try:
        data = mujoco.MjData(model)
        torque = np.empty_like(q)
        for k in range(SAMPLES):
            data.qpos[robot.qpos_adr], data.qvel[robot.dof_adr], data.qacc[robot.dof_adr] = (
                q[k],
                qd[k],
                qdd[k],
            )
            mujoco.mj_inverse(model, data)
            torque[k] = data.qfrc_inverse[robot.dof_adr]
    finally:
        model.dof_armature[:] = saved
    return [
        JointLoad(
            torque[:, j],
            qd[:, j],
            qdd[:, j],
            float(robot.armature[j]),
            float(robot.torque[j]),
            float(robot.velocity[j]),
        )
        for j in range(len(robot.dof_adr))
    ]


def oracle_optimum(cfg: RunCfg, resolution: int = 141) -> OracleResult:
    """Each group's least-loss factor within the run's bounds, and the fitness over a grid of them."""
    if resolution < 3:
        raise ConfigError(f"circle oracle: resolution must be at least 3, got {resolution}")
    if cfg.design.actuator_model != "motor":
        raise ConfigError(
            f"circle oracle: models design.actuator_model motor (its rotor and copper loss), got "
            f"'{cfg.design.actuator_model}'"
        )
    design_map = design_map_of(cfg)
    space = design_map.space
    robot = Robot(design_map, sites=SITES)
    loads = joint_loads(cfg, robot)
    task_cfg = cfg.task_cfg if cfg.task_cfg is not None else CircleCfg()
    scale = -task_cfg.rewards.copper_loss * cfg.env.episode_length_s  # fitness = -return, tip on target
    names = space.names
    design, closed, curves, feasible, axes = {}, {}, {}, {}, {}
    for g, name in enumerate(names):
        (j,) = np.flatnonzero(space.joint_group == g)
        load, lo, hi = loads[j], float(space.lower[g]), float(space.upper[g])
        axis = np.linspace(lo, hi, resolution)
        axes[name], curves[name] = axis, scale * load.loss(axis)
        feasible[name] = load.voltage_margin(axis) >= 0
        closed[name] = load.closed_form()
        design[name] = least_feasible_loss(load, lo, hi, closed[name], feasible[name], axis, name)
    fitness = functools.reduce(np.add.outer, [curves[n] for n in names])
    best = sum(
        scale * float(loads[int(np.flatnonzero(space.joint_group == g)[0])].loss(design[n]))
        for g, n in enumerate(names)
    )
    return OracleResult(design, best, closed, axes, fitness, curves, feasible)


def least_feasible_loss(
    load: JointLoad, lo: float, hi: float, closed: float, feasible: np.ndarray, axis: np.ndarray, name: str
) -> float:
    """The closed form where it is within the bounds and the drive can track there; else SciPy's bounded
    search of the loss over the feasible grid's span."""
    if lo <= closed <= hi and load.voltage_margin(closed) >= 0:
        return closed
    if not feasible.any():
        raise ConfigError(
            f"circle oracle: group '{name}' cannot track the circle at any factor in [{lo:g}, {hi:g}]"
        )
    span = axis[feasible]

    def penalised(d: float) -> float:
        return float(load.loss(d)) if load.voltage_margin(d) >= 0 else math.inf

    return float(minimize_scalar(penalised, bounds=(span[0], span[-1]), method="bounded").x)


def draw_surface(result: OracleResult, path: str | Path) -> None:
    """Each joint's share of the fitness against its factor, the optimum and the infeasible factors marked,
    and the two-joint surface, as a PNG (atomic)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (curves, surface) = plt.subplots(1, 2, figsize=(10, 4))
    for name, axis in result.grid_axes.items():
        (line,) = curves.plot(
            axis, result.group_fitness[name], label=f"{name}: optimum {result.design[name]:.3f}"
        )
        curves.plot(
            [result.design[name]],
            [np.interp(result.design[name], axis, result.group_fitness[name])],
            "*",
            color=line.get_color(),
            ms=10,
        )
        bad = ~result.feasible[name]
        if bad.any():
            curves.plot(axis[bad], result.group_fitness[name][bad], "x", color="r")
    curves.set_xlabel("gear factor d")
    curves.set_ylabel("fitness share (copper loss, tip on target)")
    curves.grid(alpha=0.3)
    curves.legend(fontsize=8)
    (first, x), (second, y) = result.grid_axes.items()
    image = surface.contourf(x, y, result.fitness.T, levels=30)
    surface.plot([result.design[first]], [result.design[second]], "w*", ms=12)
    surface.set_xlabel(first)
    surface.set_ylabel(second)
    fig.colorbar(image, ax=surface, label="fitness")
    fig.suptitle("circle: least copper loss of the circle tracked exactly (the oracle)")
    fig.tight_layout()
    atomic_save_figure(fig, path, dpi=120)
    plt.close(fig)
