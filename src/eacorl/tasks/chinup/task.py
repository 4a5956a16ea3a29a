"""The chin-up (SPEC.md section 4) as pure torch functions of a batched Frame (eacorl.envs.task.Task).

The robot starts standing under the bar at keyframe 'home', hands on the bar; the goal is a point
`goal_above_bar` above the bar axis. The two terms SPEC.md flags:

- Joint regularisation penalises left/right asymmetry with the mirror sign s of each pair
  (ChinupCfg.mirror_pairs; for RH5 s = -1 for WristPitch, +1 otherwise):
  r = sum_pairs 1 - exp(-(q_L - s q_R)^2),
  which is 0 for a mirror-symmetric posture and grows towards 1 per pair with the asymmetry. With the
  negative weight that is the intent of the original's sum exp(-(q_i - q_j)^2), whose sign as printed would
  reward asymmetry.
- The torque-limit term uses the PD torque BEFORE MuJoCo clips it, against soft_torque_limit * tau_max(d):
  r = sum clip(|tau_pd| - soft * tau_max, 0, 1). The clipped torque could never exceed tau_max, so the term
  would never fire. The PD torque is the one the controller asks for at the state after the policy step.

The other terms are the original's as printed; `torque` is the applied (clipped) torque. `head_height`
(weight 0 in the original) is the head's rise above its height at 'home': max(0, z_head - z_head_home).

The hands lift the robot (SPEC.md section 4, our reading): the body load is the net contact force of the
bar on the robot less that on its hands, |F_bar->robot - F_bar->hands|, averaged over the policy step, as
a fraction of the robot's weight m g. While it exceeds cfg.max_body_bar_load the step is no success, and
the chin-up and head-height terms are 0; the `body_bar_load` term, min(load, 5), makes resting on the bar
cost (the original is silent on it: weight 0 restores its reward). With cfg.success_range_tolerance set (not
the original's rule), a step with a design joint beyond its range by more than that is no success either and
pays no chin-up or head-height term: a chin-up "within its joint limits" (SPEC.md section 3).
"""

from __future__ import annotations

from dataclasses import asdict

import mujoco
import numpy as np
import torch

from eacorl.design.design_space import DesignError
from eacorl.envs.robot import Robot
from eacorl.envs.task import ContactSensor, Frame, ResetDesigns
from eacorl.tasks.chinup.config import ChinupCfg

SITES = ("head", "foot_l", "foot_r", "grip_l", "grip_r")
_HEAD, _FOOT_L, _FOOT_R, _GRIP_L, _GRIP_R = range(len(SITES))
# Slices, not index lists: a Python list as an index is a host-to-device copy at every use.
_FEET, _GRIPS = slice(_FOOT_L, _FOOT_R + 1), slice(_GRIP_L, _GRIP_R + 1)
_XZ = slice(0, 3, 2)  # a position's x and z
_LOAD_CAP = 5.0  # body_bar_load term: a hard hit costs at most as much as 5 robot weights resting


def bar_contact_sensors(cfg: ChinupCfg) -> tuple[ContactSensor, ...]:
    """The bar's force on the whole robot (first), then on each hand's subtree."""
    return (
        ContactSensor("bar_robot", geom1=cfg.bar_geom, subtree2=cfg.robot_root_body),
        *(ContactSensor(f"bar_{hand}", geom1=cfg.bar_geom, subtree2=hand) for hand in cfg.hand_bodies),
    )


def projected_gravity(quat: torch.Tensor) -> torch.Tensor:
    """World gravity direction (0, 0, -1) in the base frame, for base quaternions [N, 4] (w, x, y, z)."""
    w, v = quat[:, :1], quat[:, 1:]
    g = torch.zeros_like(v)  # made on the device: a tensor of a Python list would be copied there
    g[:, 2] = -1.0
    # Rotation by the conjugate quaternion: g (2w^2 - 1) - 2w (v x g) + 2 v (v . g).
    return (
        g * (2.0 * w**2 - 1.0) - 2.0 * w * torch.linalg.cross(v, g) + 2.0 * v * (v * g).sum(1, keepdim=True)
    )


class ChinupTask:
    sites = SITES
    # Not hollow_cylinder and base_position: they say what the task is (hands apart, body under the bar).
    penalty_terms = (
        "joint_regularisation",
        "orientation",
        "torque",
        "joint_acceleration",
        "action_rate",
        "joint_position_limit",
        "joint_velocity_limit",
        "joint_torque_limit",
    )

    def __init__(
        self,
        cfg: ChinupCfg,
        robot: Robot,
        dt: float,
        device: torch.device | str = "cpu",
        dtype: torch.dtype = torch.float64,
    ) -> None:
        self.cfg = cfg
        self.robot = robot
        self.contact_sensors = bar_contact_sensors(cfg)
        if robot.contact_sensors != self.contact_sensors:
            raise DesignError("the chin-up's robot must be built with bar_contact_sensors(cfg)")
        scale = dt if cfg.scale_rewards_by_dt else 1.0
        self.reward_weights = {name: w * scale for name, w in asdict(cfg.rewards).items()}
        self.action_scale = cfg.action_scale
        self.velocity_scale = cfg.velocity_scale
        self.clip_actions = cfg.clip_actions

        def tensor(array: np.ndarray) -> torch.Tensor:
            return torch.as_tensor(np.asarray(array), dtype=dtype, device=device)

        model = robot.model
        self.root = int(model.joint("root").qposadr[0])
        self.start_height = float(robot.home_qpos[self.root + 2])
        bar = model.body("bar").pos.copy()  # a child of the world body: its pos is in world coordinates
        self.bar = tensor(bar)
        self.goal = tensor(bar + np.array([0.0, 0.0, cfg.goal_above_bar]))
        home = mujoco.MjData(model)
        home.qpos[:] = robot.home_qpos
        mujoco.mj_kinematics(model, home)
        self.home_head_height = float(home.site_xpos[robot.site_ids[_HEAD], 2])
        root_body = model.body(cfg.robot_root_body).id
        self.weight = float(model.body_subtreemass[root_body] * np.linalg.norm(model.opt.gravity))
        joints = robot.space.joints
        for left, right, _ in cfg.mirror_pairs:
            for joint in (left, right):
                if joint not in joints:
                    raise DesignError(
                        f"chin-up mirror pair joint '{joint}' is not a design joint of the robot"
                    )
        self.left = torch.tensor([joints.index(p[0]) for p in cfg.mirror_pairs], device=device)
        self.right = torch.tensor([joints.index(p[1]) for p in cfg.mirror_pairs], device=device)
        self.mirror_sign = tensor([p[2] for p in cfg.mirror_pairs])
        self.home_qpos = tensor(robot.home_qpos)
        self.home_q = tensor(robot.home_q)
        self.home_base = self.home_qpos[self.root : self.root + 3]
        self.qpos_adr = torch.as_tensor(robot.qpos_adr, device=device)
        self.q_lo, self.q_hi = tensor(robot.q_range[:, 0]), tensor(robot.q_range[:, 1])
        self.nv = model.nv

    def reset_state(
        self, generator: torch.Generator, n: int, designs: ResetDesigns
    ) -> tuple[torch.Tensor, torch.Tensor]:
        qpos = self.home_qpos.repeat(n, 1)
        noise = torch.rand((n, len(self.qpos_adr)), generator=generator, dtype=qpos.dtype, device=qpos.device)
        noise = (2.0 * noise - 1.0) * self.cfg.init_joint_noise
        qpos[:, self.qpos_adr] = torch.clamp(self.home_q + noise, self.q_lo, self.q_hi)
        return qpos, torch.zeros((n, self.nv), dtype=qpos.dtype, device=qpos.device)

    def _base(self, frame: Frame) -> tuple[torch.Tensor, torch.Tensor]:
        return frame.qpos[:, self.root : self.root + 3], frame.qpos[:, self.root + 3 : self.root + 7]

    def observations(self, frame: Frame) -> dict[str, torch.Tensor]:
        n = len(frame.q)
        pos, quat = self._base(frame)
        head = frame.site_pos[:, _HEAD]
        policy = torch.cat(
            [
                self.goal - head,  # head-to-goal vector
                self.goal.expand(n, 3),  # command: the goal (fixed here; a task may vary it)
                projected_gravity(quat),
                frame.q - self.home_q,
                frame.qd,
                frame.actions,  # the previous action of the policy's next decision
            ],
            dim=1,
        )
        privileged = torch.cat(
            [
                frame.qvel[:, :6],  # base linear and angular velocity
                pos - self.home_base,
                frame.site_pos[:, _FEET, 2],
                frame.site_pos[:, _GRIPS, 1],
                frame.torque / frame.tau_max,
            ],
            dim=1,
        )
        return {"policy": policy, "privileged": privileged}

    def body_bar_load(self, frame: Frame) -> torch.Tensor:
        """[N] the bar's force on the robot's parts other than its hands, in robot weights."""
        on_robot, on_hands = frame.contact_force[:, 0], frame.contact_force[:, 1:].sum(dim=1)
        return torch.linalg.vector_norm(on_robot - on_hands, dim=1) / self.weight

    def _counts(self, frame: Frame, load: torch.Tensor | None = None) -> torch.Tensor:
        """[N] bool: the step can count as a chin-up: the hands alone lift the robot and, under the range
        rule (cfg.success_range_tolerance), no design joint lies beyond its range by more than that."""
        load = self.body_bar_load(frame) if load is None else load
        counts = load <= self.cfg.max_body_bar_load
        tolerance = self.cfg.success_range_tolerance
        if tolerance is None:  # a config switch, the same at every step: no branch on the batch's data
            return counts
        return counts & ((frame.q >= self.q_lo - tolerance) & (frame.q <= self.q_hi + tolerance)).all(dim=1)

    def reward_terms(self, frame: Frame) -> dict[str, torch.Tensor]:
        pos, quat = self._base(frame)
        load = self.body_bar_load(frame)
        counts = self._counts(frame, load)
        sites = frame.site_pos
        head = sites[:, _HEAD]
        cylinder_gap = sites[:, _GRIP_L, 1] - sites[:, _GRIP_R, 1]
        feet_z = 0.5 * (sites[:, _FOOT_L, 2] + sites[:, _FOOT_R, 2])
        base_ok = (pos[:, 0] < self.bar[0]) | ((feet_z < pos[:, 2]) & (pos[:, 2] < self.bar[2]))
        asymmetry = frame.q[:, self.left] - self.mirror_sign * frame.q[:, self.right]
        soft_tau = self.cfg.soft_torque_limit * frame.tau_max
        zero = torch.zeros_like(load)
        return {
            "chin_up": torch.where(counts, torch.exp(-((head - self.goal) ** 2).sum(dim=1)), zero),
            "head_height": torch.where(counts, (head[:, 2] - self.home_head_height).clamp(min=0.0), zero),
            "body_bar_load": load.clamp(max=_LOAD_CAP),
            "hollow_cylinder": torch.where((cylinder_gap > 0.5) & (cylinder_gap < 0.8), 0.0, 10.0).to(load),
            "base_position": torch.where(base_ok, 0.0, 20.0).to(load),
            "joint_regularisation": (1.0 - torch.exp(-(asymmetry**2))).sum(dim=1),
            "orientation": (projected_gravity(quat)[:, :2] ** 2).sum(dim=1),
            "torque": (frame.torque**2).sum(dim=1),
            "joint_acceleration": (((frame.qd - frame.qd_prev) / frame.dt) ** 2).sum(dim=1),
            "action_rate": ((frame.actions - frame.prev_actions) ** 2).sum(dim=1),
            "joint_position_limit": (
                (self.q_lo - frame.q).clamp(min=0.0) + (frame.q - self.q_hi).clamp(min=0.0)
            ).sum(dim=1),
            "joint_velocity_limit": (frame.qd.abs() - frame.qd_max).clamp(0.0, 1.0).sum(dim=1),
            "joint_torque_limit": (frame.pd_torque.abs() - soft_tau).clamp(0.0, 1.0).sum(dim=1),
        }

    def terminated(self, frame: Frame) -> torch.Tensor:
        pos, _ = self._base(frame)
        fallen = pos[:, 2] < self.start_height - self.cfg.fall_height
        # Distance of each grip site from the bar axis (the bar runs along world y).
        grips = frame.site_pos[:, _GRIPS, _XZ]
        off_bar = (torch.linalg.vector_norm(grips - self.bar[_XZ], dim=2) > self.cfg.hand_off_bar).any(dim=1)
        return fallen | off_bar

    def success(self, frame: Frame) -> torch.Tensor:
        sites = frame.site_pos
        feet_off = (sites[:, _FOOT_L, 2] > self.cfg.feet_off_floor) & (
            sites[:, _FOOT_R, 2] > self.cfg.feet_off_floor
        )
        return feet_off & (sites[:, _HEAD, 2] > self.bar[2]) & self._counts(frame)

    def episode_metrics(self, frame: Frame) -> dict[str, torch.Tensor]:
        """head_above_bar: the head's height over the bar axis at steps that can count as a chin-up (at
        other steps its start height, so a pose resting on the bar never raises the episode's maximum);
        body_bar_load: the bar's load on the robot's other parts, in robot weights."""
        load = self.body_bar_load(frame)
        head = frame.site_pos[:, _HEAD, 2]
        head = torch.where(self._counts(frame, load), head, self.home_head_height)
        return {"head_above_bar": head - self.bar[2], "body_bar_load": load}
