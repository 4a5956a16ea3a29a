"""The gear-lift task as pure functions of a batched Frame (eacorl.envs.task.Task).

Each arm starts hanging down (q = 0, small noise, at rest) and must reach the target angle (60 deg by
default) as fast as possible and hold it until the fixed-length episode ends; there is no early
termination, so every return is over the same number of steps. The reward only depends on how far each arm
is from the target (see GearliftRewardWeights): mostly the error integrated over the approach, so the
highest return is the fastest lift, and designs rank by how fast their gearbox lets the payload get there.
Success: every arm within `success_angle` of the target and slower than `success_speed`.
"""

from __future__ import annotations

from dataclasses import asdict

import numpy as np

from eacorl.envs.robot import Robot
from eacorl.envs.task import Frame
from eacorl.tasks.gearlift.config import GearliftCfg

SITES = ("left_payload", "right_payload")


def joint_reward_terms(cfg: GearliftCfg, q: np.ndarray) -> dict[str, np.ndarray]:
    """Unweighted reward terms of each arm, [N, J] each; the task's terms are their sums over the arms.

    The oracle scores its scripted controller with this same function, one arm at a time.
    """
    error = np.abs(q - cfg.target_angle)
    return {"target": np.exp(-((error / cfg.tracking_sigma) ** 2)), "error": error}


class GearliftTask:
    sites = SITES

    def __init__(self, cfg: GearliftCfg, robot: Robot, dt: float) -> None:
        self.cfg = cfg
        self.robot = robot
        self.reward_weights = {name: w * dt for name, w in asdict(cfg.rewards).items()}
        self.action_scale = cfg.action_scale
        self.velocity_scale = cfg.velocity_scale
        self.clip_actions = cfg.clip_actions
        model = robot.model
        # The arm bodies hang from the world body, so their pos is their shoulder's world position.
        self.shoulder_z = np.array([model.body_pos[model.joint(j).bodyid[0], 2] for j in robot.space.joints])

    def start_state(self, n: int) -> tuple[np.ndarray, np.ndarray]:
        """The noise-free start: every arm hanging straight down, at rest."""
        robot = self.robot
        qpos = np.tile(robot.model.qpos0, (n, 1))
        qpos[:, robot.qpos_adr] = 0.0
        return qpos, np.zeros((n, robot.model.nv))

    def reset_state(self, rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
        qpos, qvel = self.start_state(n)
        noise = self.cfg.init_joint_noise
        qpos[:, self.robot.qpos_adr] += rng.uniform(-noise, noise, (n, len(self.robot.qpos_adr)))
        return qpos, qvel

    def observations(self, frame: Frame) -> dict[str, np.ndarray]:
        policy = np.concatenate(
            [
                frame.q - self.cfg.target_angle,
                frame.q - self.robot.home_q,
                frame.qd,
                frame.actions,  # the previous action of the policy's next decision
            ],
            axis=1,
        )
        # How hard each drive works against its limit: tells the critic when a design is torque-bound.
        return {"policy": policy, "privileged": frame.torque / frame.tau_max}

    def reward_terms(self, frame: Frame) -> dict[str, np.ndarray]:
        return {name: term.sum(axis=1) for name, term in joint_reward_terms(self.cfg, frame.q).items()}

    def terminated(self, frame: Frame) -> np.ndarray:
        return np.zeros(len(frame.q), dtype=bool)

    def success(self, frame: Frame) -> np.ndarray:
        at_target = np.abs(frame.q - self.cfg.target_angle) < self.cfg.success_angle
        return np.all(at_target & (np.abs(frame.qd) < self.cfg.success_speed), axis=1)

    def episode_metrics(self, frame: Frame) -> dict[str, np.ndarray]:
        # Height of the lower payload above its shoulder: its episode maximum is 0 m once both got level.
        return {"lowest_payload_height": np.min(frame.site_pos[:, :, 2] - self.shoulder_z, axis=1)}
