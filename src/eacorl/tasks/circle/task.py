"""Circle tracking as pure torch functions of a batched Frame (eacorl.envs.task.Task).

The target runs around the circle at a constant rate, carried by its marker body (arm.xml), so its phase
is the marker's joint angle and the task needs no clock. Each episode starts at a random phase with the arm
on the circle, moving with the target (the inverse kinematics of circle_geometry, elbow bent positively).
The reward pays for tracking and charges each drive's copper loss (CircleRewardWeights). No termination.
Success: the tip within `success_radius` of the target at some step.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import mujoco
import numpy as np
import torch

from eacorl.envs.robot import Robot
from eacorl.envs.task import Frame, ResetDesigns
from eacorl.tasks.circle.config import CircleCfg

SITES = ("tip", "target")
PHASE_JOINT = "phase"


@dataclass(frozen=True)
class CircleGeometry:
    """The arm's link lengths and the target's circle, in the arm's plane, from the compiled model."""

    upper: float  # m: shoulder to elbow
    fore: float  # m: elbow to tip
    centre: tuple[float, float]  # m: the circle's centre from the shoulder
    radius: float  # m


@dataclass(frozen=True)
class ArmInertia:
    """The planar arm's mass matrix without its rotors, M(q) = [[a + 2 b cos q2, c + b cos q2],
    [c + b cos q2, c]] (the form of every two-link planar arm), read from MuJoCo's at q2 = 0 and pi / 2."""

    a: float
    b: float
    c: float


def arm_inertia(robot: Robot) -> ArmInertia:
    model = robot.model
    data = mujoco.MjData(model)
    saved = model.dof_armature.copy()
    model.dof_armature[robot.dof_adr] = 0.0
    full = np.zeros((model.nv, model.nv))
    m11 = []
    try:
        for elbow in (0.0, math.pi / 2):
            data.qpos[robot.qpos_adr] = (0.0, elbow)
            mujoco.mj_forward(model, data)
            mujoco.mj_fullM(model, data, full)
            m11.append(full[robot.dof_adr[0], robot.dof_adr[0]])
        c = float(full[robot.dof_adr[1], robot.dof_adr[1]])
    finally:
        model.dof_armature[:] = saved
    return ArmInertia(a=float(m11[1]), b=float(m11[0] - m11[1]) / 2, c=c)


def circle_geometry(robot: Robot) -> CircleGeometry:
    model = robot.model
    shoulder = model.body("upper_arm").pos
    return CircleGeometry(
        upper=float(model.body("forearm").pos[0]),
        fore=float(model.site("tip").pos[0]),
        centre=tuple(float(x) for x in model.body("target_marker").pos[:2] - shoulder[:2]),
        radius=float(model.site("target").pos[0]),
    )


def circle_joints(
    geometry: CircleGeometry, phase: torch.Tensor, rate: float
) -> tuple[torch.Tensor, torch.Tensor]:
    """Joint angles [n, 2] and velocities [n, 2] that put the tip on the target at `phase` (rad), moving
    with it at `rate` (rad/s): the inverse kinematics, elbow bent positively."""
    l1, l2 = geometry.upper, geometry.fore
    x = geometry.centre[0] + geometry.radius * torch.cos(phase)
    y = geometry.centre[1] + geometry.radius * torch.sin(phase)
    elbow = torch.arccos(((x.square() + y.square() - l1 * l1 - l2 * l2) / (2 * l1 * l2)).clamp(-1, 1))
    shoulder = torch.atan2(y, x) - torch.atan2(l2 * torch.sin(elbow), l1 + l2 * torch.cos(elbow))
    # qd = J^-1 p', p' the target's velocity; det J = l1 l2 sin(elbow), nonzero on this circle.
    vx, vy = -rate * geometry.radius * torch.sin(phase), rate * geometry.radius * torch.cos(phase)
    s1, c1 = torch.sin(shoulder), torch.cos(shoulder)
    s12, c12 = torch.sin(shoulder + elbow), torch.cos(shoulder + elbow)
    det = l1 * l2 * torch.sin(elbow)
    qd_shoulder = (l2 * c12 * vx + l2 * s12 * vy) / det
    qd_elbow = (-(l1 * c1 + l2 * c12) * vx - (l1 * s1 + l2 * s12) * vy) / det
    return torch.stack([shoulder, elbow], dim=1), torch.stack([qd_shoulder, qd_elbow], dim=1)


class CircleTask:
    sites = SITES
    contact_sensors = ()
    penalty_terms = ()  # the copper loss is what the design is for: it is not ramped in

    def __init__(
        self,
        cfg: CircleCfg,
        robot: Robot,
        dt: float,
        device: torch.device | str = "cpu",
        dtype: torch.dtype = torch.float64,
    ) -> None:
        self.cfg = cfg
        self.robot = robot
        self.geometry = circle_geometry(robot)
        self.rate = 2 * math.pi / cfg.period
        self.reward_weights = {name: w * dt for name, w in asdict(cfg.rewards).items()}
        self.action_scale = cfg.action_scale
        self.velocity_scale = cfg.velocity_scale
        self.clip_actions = cfg.clip_actions
        model = robot.model
        self.phase_qpos = int(model.jnt_qposadr[model.joint(PHASE_JOINT).id])
        self._phase_dof = int(model.jnt_dofadr[model.joint(PHASE_JOINT).id])
        self._qpos_adr = torch.as_tensor(robot.qpos_adr, device=device)
        self._dof_adr = torch.as_tensor(robot.dof_adr, device=device)
        self._nq, self._nv = model.nq, model.nv
        self.inertia = arm_inertia(robot)
        self.dt = dt
        self._tau0 = torch.as_tensor(robot.torque, dtype=dtype, device=device)
        self._rotor = torch.as_tensor(robot.armature, dtype=dtype, device=device)  # J_m at d = 1
        self._dtype, self._device = dtype, device

    def reset_state(
        self, generator: torch.Generator, n: int, designs: ResetDesigns
    ) -> tuple[torch.Tensor, torch.Tensor]:
        draw = torch.rand((n, 3), generator=generator, dtype=self._dtype, device=self._device)
        phase = 2 * math.pi * draw[:, 0]
        q, qd = circle_joints(self.geometry, phase, self.rate)
        qpos = torch.zeros((n, self._nq), dtype=self._dtype, device=self._device)
        qvel = torch.zeros((n, self._nv), dtype=self._dtype, device=self._device)
        qpos[:, self._qpos_adr] = q + (2.0 * draw[:, 1:] - 1.0) * self.cfg.init_joint_noise
        qvel[:, self._dof_adr] = qd
        qpos[:, self.phase_qpos] = phase
        qvel[:, self._phase_dof] = self.rate
        return qpos, qvel

    def observations(self, frame: Frame) -> dict[str, torch.Tensor]:
        phase = frame.qpos[:, self.phase_qpos : self.phase_qpos + 1]
        error = (frame.site_pos[:, 1] - frame.site_pos[:, 0])[:, :2]
        policy = torch.cat(
            [error, torch.sin(phase), torch.cos(phase), frame.q, frame.qd, frame.actions], dim=1
        )
        return {"policy": policy, "privileged": frame.torque / frame.tau_max}

    def joint_torque(self, frame: Frame) -> torch.Tensor:
        """[N, J] the torque each drive put on its joint over the step, by Newton from the motion: the arm's
        (M(q) + J_m d^2) qdd + its Coriolis terms, at the step's mid-point (nothing else acts on the arm).

        Not the drive's torque at the frame: that is the PD's at the step's end, off the step's mean by
        kp qd dt / 2 while the target is held, a bias that grows as 1 / d^2 in the loss.
        """
        fig = self.inertia
        qdd = (frame.qd - frame.qd_prev) / self.dt
        qd = 0.5 * (frame.qd + frame.qd_prev)
        elbow = frame.q[:, 1] - 0.5 * self.dt * qd[:, 1]
        cos, sin = torch.cos(elbow), torch.sin(elbow)
        rotor = self._rotor * (frame.tau_max / self._tau0).square()  # the gear law's J_m d^2
        off = fig.c + fig.b * cos
        shoulder = (fig.a + 2 * fig.b * cos + rotor[:, 0]) * qdd[:, 0] + off * qdd[:, 1]
        shoulder = shoulder - fig.b * sin * (2 * qd[:, 0] * qd[:, 1] + qd[:, 1].square())
        forearm = off * qdd[:, 0] + (fig.c + rotor[:, 1]) * qdd[:, 1] + fig.b * sin * qd[:, 0].square()
        return torch.stack([shoulder, forearm], dim=1)

    def reward_terms(self, frame: Frame) -> dict[str, torch.Tensor]:
        distance = torch.linalg.vector_norm(frame.site_pos[:, 1] - frame.site_pos[:, 0], dim=1)
        # R i^2 with i = tau / K, R / K^2 = qdot_max / tau_max at the unit voltage (motor_constants).
        loss = (self.joint_torque(frame).square() * frame.qd_max / frame.tau_max).sum(dim=1)
        return {"tracking": distance, "copper_loss": loss}

    def terminated(self, frame: Frame) -> torch.Tensor:
        return torch.zeros(len(frame.q), dtype=torch.bool, device=frame.q.device)

    def success(self, frame: Frame) -> torch.Tensor:
        distance = torch.linalg.vector_norm(frame.site_pos[:, 1] - frame.site_pos[:, 0], dim=1)
        return distance < self.cfg.success_radius

    def episode_metrics(self, frame: Frame) -> dict[str, torch.Tensor]:
        distance = torch.linalg.vector_norm(frame.site_pos[:, 1] - frame.site_pos[:, 0], dim=1)
        return {"tracking_error": distance}  # its episode maximum: the worst moment
