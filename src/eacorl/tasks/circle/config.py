"""Configuration of the circle-tracking task (eacorl.tasks.circle.task)."""

from __future__ import annotations

from dataclasses import dataclass, field

from eacorl.config.schema import require


@dataclass
class CircleRewardWeights:
    """Weights of R_t = sum_i w_i r_i, each multiplied by the policy step dt.

    With the tip on the target, the return is minus the copper loss of the torques the circle takes, which
    the oracle minimises over the gear factors (eacorl.tasks.circle.oracle); the tracking term is what
    makes the policy follow the circle rather than save its drives by standing still.
    """

    tracking: float = -1.0  # r = |tip - target| (m)
    # r = sum_j tau_j^2 qdot_max_j / tau_max_j: R i^2 of each drive (V = 1), tau_j the torque its joint got
    # over the step (CircleTask.joint_torque)
    copper_loss: float = -0.01


@dataclass
class CircleCfg:
    rewards: CircleRewardWeights = field(default_factory=CircleRewardWeights)
    period: float = 1.0  # s: one turn of the target around the circle (its marker's spin, arm.xml)
    init_joint_noise: float = 0.02  # rad: uniform noise on the arm's start on the circle
    action_scale: float = 1.0  # rad: q* = q_home + action_scale * a_pos
    velocity_scale: float = 2.0  # rad/s: qd* = velocity_scale * a_vel
    clip_actions: float = 3.0
    success_radius: float = 0.02  # m: the tip this close to the target is a success

    def __post_init__(self) -> None:
        require(
            self.init_joint_noise >= 0,
            "init_joint_noise",
            f"must be non-negative, got {self.init_joint_noise}",
        )
        for name in ("period", "action_scale", "velocity_scale", "clip_actions", "success_radius"):
            require(getattr(self, name) > 0, name, f"must be positive, got {getattr(self, name)}")
