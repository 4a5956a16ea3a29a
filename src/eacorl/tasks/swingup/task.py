"""The geared pendulum swing-up as pure torch functions of a batched Frame (eacorl.envs.task.Task).

The pendulum starts hanging at rest (small noise) and must reach upright and stay there: the success region
is within `success_angle` of upright (q = pi, modulo 2 pi) and slower than `success_speed`. No termination:
every episode runs env.episode_length_s. The reward pays each second in the success region, plus shaping
by the pendulum's energy that adds up to the same on every design that ends upright (SwingupRewardWeights),
so the best return of a design is the episode's length minus its fastest swing-up, which the oracle
computes (eacorl.tasks.swingup.oracle). Success: the success region at some step.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import mujoco
import numpy as np
import torch

from eacorl.envs.robot import Robot
from eacorl.envs.starts import RestStart
from eacorl.envs.task import Frame, ResetDesigns
from eacorl.tasks.swingup.config import SwingupCfg

SITES = ("bob",)


@dataclass(frozen=True)
class PendulumFigures:
    """The pendulum's own figures from its compiled model, at design factor 1 and without the rotor."""

    inertia: float  # kg m^2 about the hinge, the model's armature left out (the design law scales that)
    gravity_torque: float  # N m: m g l_c, the gravity torque at q = pi / 2
    damping: float  # N m s: the joint's passive damping


def pendulum_figures(robot: Robot) -> PendulumFigures:
    model = robot.model
    data = mujoco.MjData(model)
    dof = int(robot.dof_adr[0])
    qpos = int(robot.qpos_adr[0])
    mujoco.mj_forward(model, data)
    full = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, full)
    data.qpos[qpos] = math.pi / 2
    mujoco.mj_forward(model, data)
    return PendulumFigures(
        inertia=float(full[dof, dof] - model.dof_armature[dof]),
        gravity_torque=float(data.qfrc_bias[dof]),
        damping=float(model.dof_damping[dof]),
    )


def angle_from_upright(q: torch.Tensor) -> torch.Tensor:
    """|q - pi| modulo 2 pi, in [0, pi]."""
    return (torch.remainder(q, 2 * math.pi) - math.pi).abs()


class SwingupTask:
    sites = SITES
    contact_sensors = ()
    penalty_terms = ()  # both terms define the task: neither is ramped in

    def __init__(
        self,
        cfg: SwingupCfg,
        robot: Robot,
        dt: float,
        device: torch.device | str = "cpu",
        dtype: torch.dtype = torch.float64,
    ) -> None:
        self.cfg = cfg
        self.robot = robot
        self.dt = dt
        self.figures = pendulum_figures(robot)
        self.reward_weights = {name: w * dt for name, w in asdict(cfg.rewards).items()}
        self.action_scale = cfg.action_scale
        self.velocity_scale = cfg.velocity_scale
        self.clip_actions = cfg.clip_actions
        self._start = RestStart(robot, cfg.init_joint_noise, device, dtype)

    def start_state(self, n: int) -> tuple[torch.Tensor, torch.Tensor]:
        """The noise-free start: hanging at rest (the oracle's start)."""
        return self._start.state(n)

    def reset_state(
        self, generator: torch.Generator, n: int, designs: ResetDesigns
    ) -> tuple[torch.Tensor, torch.Tensor]:
        return self._start.draw(generator, n)

    def energy_potential(self, q: torch.Tensor, qd: torch.Tensor) -> torch.Tensor:
        """Phi = min(E / E_top, 1): the pendulum's energy (rotor left out) against upright at rest's."""
        fig = self.figures
        top = 2.0 * fig.gravity_torque
        energy = 0.5 * fig.inertia * qd.square() + fig.gravity_torque * (1.0 - torch.cos(q))
        return torch.clamp(energy / top, max=1.0)

    def observations(self, frame: Frame) -> dict[str, torch.Tensor]:
        # q itself as well as its sine and cosine: the position target is absolute, so the policy needs q.
        policy = torch.cat([frame.q, torch.sin(frame.q), torch.cos(frame.q), frame.qd, frame.actions], dim=1)
        # How hard the drive works against its limit: tells the critic where a design is torque-bound.
        return {"policy": policy, "privileged": frame.torque / frame.tau_max}

    def in_region(self, q: torch.Tensor, qd: torch.Tensor) -> torch.Tensor:
        """[N] within the success region (every design joint: the pendulum has one)."""
        near = angle_from_upright(q) < self.cfg.success_angle
        return (near & (qd.abs() < self.cfg.success_speed)).all(dim=1)

    def reward_terms(self, frame: Frame) -> dict[str, torch.Tensor]:
        # The previous step's position, from the trapezoid of the two velocities: Phi's step change then
        # adds up over an episode to Phi(end) - Phi(start), up to the trapezoid's error.
        q_prev = frame.q - 0.5 * self.dt * (frame.qd + frame.qd_prev)
        gained = self.energy_potential(frame.q, frame.qd) - self.energy_potential(q_prev, frame.qd_prev)
        return {
            "upright": self.in_region(frame.q, frame.qd).to(frame.q.dtype),
            "energy": gained.sum(dim=1) / self.dt,
        }

    def terminated(self, frame: Frame) -> torch.Tensor:
        return torch.zeros(len(frame.q), dtype=torch.bool, device=frame.q.device)

    def success(self, frame: Frame) -> torch.Tensor:
        return self.in_region(frame.q, frame.qd)

    def episode_metrics(self, frame: Frame) -> dict[str, torch.Tensor]:
        # Height of the bob above the hinge over the rod's length: its episode maximum is 1 once upright.
        return {"height": -torch.cos(frame.q).amin(dim=1)}
