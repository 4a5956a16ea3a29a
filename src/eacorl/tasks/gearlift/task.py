"""The gear-lift task as pure torch functions of a batched Frame (eacorl.envs.task.Task).

Each group's lift arm starts hanging down and its swing link at q = 0 (small noise, at rest); every design
joint must reach its hard stop (gearlift.xml: the upper limit of the tendon '<joint>_stop') as fast as
possible. There is no early termination, so every return is over the same number of steps. The reward only
depends on how far each joint is from its stop (see GearliftRewardWeights): the highest return is the
fastest travel, which for every design is the saturated push the zero action already gives, so designs
rank by their physics alone: a lift below d_tau stalls short of its stop, and above it the swing (and the
lift) slow down linearly with d. Success: every joint within `success_angle` of its stop and slower than
`success_speed`.
"""

from __future__ import annotations

from dataclasses import asdict

import numpy as np
import torch

from eacorl.envs.robot import Robot
from eacorl.envs.starts import RestStart
from eacorl.envs.task import Frame, ResetDesigns
from eacorl.tasks.gearlift.config import GearliftCfg

SITES = ("left_payload", "right_payload")


def stop_angles(robot: Robot) -> np.ndarray:
    """[J] each design joint's hard stop: the upper limit of its fixed tendon '<joint>_stop'."""
    model = robot.model
    return np.array([model.tendon_range[model.tendon(f"{joint}_stop").id, 1] for joint in robot.space.joints])


def joint_reward_terms(cfg: GearliftCfg, q: torch.Tensor, stops: torch.Tensor) -> dict[str, torch.Tensor]:
    """Unweighted reward terms of each design joint, [N, J] each; the task's terms are their sums.

    The oracle scores its scripted controller with this same function, one joint at a time.
    """
    error = (q - stops).abs()
    return {"target": torch.exp(-((error / cfg.tracking_sigma) ** 2)), "error": error}


class GearliftTask:
    sites = SITES
    contact_sensors = ()
    penalty_terms = ()  # both terms measure the task itself

    def __init__(
        self,
        cfg: GearliftCfg,
        robot: Robot,
        dt: float,
        device: torch.device | str = "cpu",
        dtype: torch.dtype = torch.float64,
    ) -> None:
        self.cfg = cfg
        self.robot = robot
        self.stops = torch.as_tensor(stop_angles(robot), dtype=dtype, device=device)
        self.reward_weights = {name: w * dt for name, w in asdict(cfg.rewards).items()}
        self.action_scale = cfg.action_scale
        self.velocity_scale = cfg.velocity_scale
        self.clip_actions = cfg.clip_actions
        model = robot.model
        # The lift arms hang from the world body, so their pos is their shoulder's world position.
        self.shoulder_z = torch.as_tensor(
            model.body_pos[model.site_bodyid[robot.site_ids], 2], dtype=dtype, device=device
        )
        self._start = RestStart(robot, cfg.init_joint_noise, device, dtype)

    def start_state(self, n: int) -> tuple[torch.Tensor, torch.Tensor]:
        """The noise-free start: lifts hanging straight down, swings at q = 0, at rest."""
        return self._start.state(n)

    def reset_state(
        self, generator: torch.Generator, n: int, designs: ResetDesigns
    ) -> tuple[torch.Tensor, torch.Tensor]:
        return self._start.draw(generator, n)

    def observations(self, frame: Frame) -> dict[str, torch.Tensor]:
        # q - q_home would only repeat q - q_stop shifted by a constant, so it is left out.
        policy = torch.cat(
            [
                frame.q - self.stops,
                frame.qd,
                frame.actions,  # the previous action of the policy's next decision
            ],
            dim=1,
        )
        # How hard each drive works against its limit: tells the critic when a design is torque-bound.
        return {"policy": policy, "privileged": frame.torque / frame.tau_max}

    def reward_terms(self, frame: Frame) -> dict[str, torch.Tensor]:
        terms = joint_reward_terms(self.cfg, frame.q, self.stops)
        return {name: term.sum(dim=1) for name, term in terms.items()}

    def terminated(self, frame: Frame) -> torch.Tensor:
        return torch.zeros(len(frame.q), dtype=torch.bool, device=frame.q.device)

    def success(self, frame: Frame) -> torch.Tensor:
        at_stop = (frame.q - self.stops).abs() < self.cfg.success_angle
        return (at_stop & (frame.qd.abs() < self.cfg.success_speed)).all(dim=1)

    def episode_metrics(self, frame: Frame) -> dict[str, torch.Tensor]:
        # Height of the lower payload above its shoulder: its episode maximum is 0 m once both got level.
        return {"lowest_payload_height": (frame.site_pos[:, :, 2] - self.shoulder_z).amin(dim=1)}
