"""The chin-up (SPEC.md section 4) as pure functions of a batched Frame (eacorl.envs.task.Task).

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
"""

from __future__ import annotations

from dataclasses import asdict

import mujoco
import numpy as np

from eacorl.design.design_space import DesignError
from eacorl.envs.robot import Robot
from eacorl.envs.task import Frame
from eacorl.tasks.chinup.config import ChinupCfg

SITES = ("head", "foot_l", "foot_r", "grip_l", "grip_r")
_HEAD, _FOOT_L, _FOOT_R, _GRIP_L, _GRIP_R = range(len(SITES))


def projected_gravity(quat: np.ndarray) -> np.ndarray:
    """World gravity direction (0, 0, -1) in the base frame, for base quaternions [N, 4] (w, x, y, z)."""
    w, v = quat[:, :1], quat[:, 1:]
    g = np.array([0.0, 0.0, -1.0])
    # Rotation by the conjugate quaternion: g (2w^2 - 1) - 2w (v x g) + 2 v (v . g).
    return g * (2.0 * w**2 - 1.0) - 2.0 * w * np.cross(v, g) + 2.0 * v * (v @ g)[:, None]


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

    def __init__(self, cfg: ChinupCfg, robot: Robot, dt: float) -> None:
        self.cfg = cfg
        self.robot = robot
        scale = dt if cfg.scale_rewards_by_dt else 1.0
        self.reward_weights = {name: w * scale for name, w in asdict(cfg.rewards).items()}
        self.action_scale = cfg.action_scale
        self.velocity_scale = cfg.velocity_scale
        self.clip_actions = cfg.clip_actions
        model = robot.model
        self.root = int(model.joint("root").qposadr[0])
        self.start_height = float(robot.home_qpos[self.root + 2])
        self.bar = model.body("bar").pos.copy()  # a child of the world body: its pos is in world coordinates
        self.goal = self.bar + np.array([0.0, 0.0, cfg.goal_above_bar])
        home = mujoco.MjData(model)
        home.qpos[:] = robot.home_qpos
        mujoco.mj_kinematics(model, home)
        self.home_head_height = float(home.site_xpos[robot.site_ids[_HEAD], 2])
        joints = robot.space.joints
        for left, right, _ in cfg.mirror_pairs:
            for joint in (left, right):
                if joint not in joints:
                    raise DesignError(
                        f"chin-up mirror pair joint '{joint}' is not a design joint of the robot"
                    )
        self.left = np.array([joints.index(p[0]) for p in cfg.mirror_pairs], dtype=int)
        self.right = np.array([joints.index(p[1]) for p in cfg.mirror_pairs], dtype=int)
        self.mirror_sign = np.array([p[2] for p in cfg.mirror_pairs])

    def reset_state(self, rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
        robot = self.robot
        qpos = np.tile(robot.home_qpos, (n, 1))
        noise = rng.uniform(-self.cfg.init_joint_noise, self.cfg.init_joint_noise, (n, len(robot.qpos_adr)))
        lo, hi = robot.q_range.T
        qpos[:, robot.qpos_adr] = np.clip(robot.home_q + noise, lo, hi)
        return qpos, np.zeros((n, robot.model.nv))

    def _base(self, frame: Frame) -> tuple[np.ndarray, np.ndarray]:
        return frame.qpos[:, self.root : self.root + 3], frame.qpos[:, self.root + 3 : self.root + 7]

    def observations(self, frame: Frame) -> dict[str, np.ndarray]:
        n = len(frame.q)
        pos, quat = self._base(frame)
        head = frame.site_pos[:, _HEAD]
        policy = np.concatenate(
            [
                self.goal - head,  # head-to-goal vector
                np.broadcast_to(self.goal, (n, 3)),  # command: the goal (fixed here; a task may vary it)
                projected_gravity(quat),
                frame.q - self.robot.home_q,
                frame.qd,
                frame.actions,  # the previous action of the policy's next decision
            ],
            axis=1,
        )
        privileged = np.concatenate(
            [
                frame.qvel[:, :6],  # base linear and angular velocity
                pos - self.robot.home_qpos[self.root : self.root + 3],
                frame.site_pos[:, [_FOOT_L, _FOOT_R], 2],
                frame.site_pos[:, [_GRIP_L, _GRIP_R], 1],
                frame.torque / frame.tau_max,
            ],
            axis=1,
        )
        return {"policy": policy, "privileged": privileged}

    def reward_terms(self, frame: Frame) -> dict[str, np.ndarray]:
        pos, quat = self._base(frame)
        sites = frame.site_pos
        head = sites[:, _HEAD]
        cylinder_gap = sites[:, _GRIP_L, 1] - sites[:, _GRIP_R, 1]
        feet_z = 0.5 * (sites[:, _FOOT_L, 2] + sites[:, _FOOT_R, 2])
        base_ok = (pos[:, 0] < self.bar[0]) | ((feet_z < pos[:, 2]) & (pos[:, 2] < self.bar[2]))
        asymmetry = frame.q[:, self.left] - self.mirror_sign * frame.q[:, self.right]
        lo, hi = self.robot.q_range.T
        soft_tau = self.cfg.soft_torque_limit * frame.tau_max
        return {
            "chin_up": np.exp(-np.sum((head - self.goal) ** 2, axis=1)),
            "head_height": np.maximum(head[:, 2] - self.home_head_height, 0.0),
            "hollow_cylinder": np.where((cylinder_gap > 0.5) & (cylinder_gap < 0.8), 0.0, 10.0),
            "base_position": np.where(base_ok, 0.0, 20.0),
            "joint_regularisation": np.sum(1.0 - np.exp(-(asymmetry**2)), axis=1),
            "orientation": np.sum(projected_gravity(quat)[:, :2] ** 2, axis=1),
            "torque": np.sum(frame.torque**2, axis=1),
            "joint_acceleration": np.sum(((frame.qd - frame.qd_prev) / frame.dt) ** 2, axis=1),
            "action_rate": np.sum((frame.actions - frame.prev_actions) ** 2, axis=1),
            "joint_position_limit": np.sum(
                np.maximum(lo - frame.q, 0.0) + np.maximum(frame.q - hi, 0.0), axis=1
            ),
            "joint_velocity_limit": np.sum(np.clip(np.abs(frame.qd) - frame.qd_max, 0.0, 1.0), axis=1),
            "joint_torque_limit": np.sum(np.clip(np.abs(frame.pd_torque) - soft_tau, 0.0, 1.0), axis=1),
        }

    def terminated(self, frame: Frame) -> np.ndarray:
        pos, _ = self._base(frame)
        fallen = pos[:, 2] < self.start_height - self.cfg.fall_height
        # Distance of each grip site from the bar axis (the bar runs along world y).
        grips = frame.site_pos[:, [_GRIP_L, _GRIP_R]][:, :, [0, 2]]
        off_bar = np.any(np.linalg.norm(grips - self.bar[[0, 2]], axis=2) > self.cfg.hand_off_bar, axis=1)
        return fallen | off_bar

    def success(self, frame: Frame) -> np.ndarray:
        sites = frame.site_pos
        feet_off = (sites[:, _FOOT_L, 2] > self.cfg.feet_off_floor) & (
            sites[:, _FOOT_R, 2] > self.cfg.feet_off_floor
        )
        return feet_off & (sites[:, _HEAD, 2] > self.bar[2])

    def episode_metrics(self, frame: Frame) -> dict[str, np.ndarray]:
        return {"head_above_bar": frame.site_pos[:, _HEAD, 2] - self.bar[2]}
