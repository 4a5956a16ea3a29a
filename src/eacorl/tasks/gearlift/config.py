"""Configuration of the gear-lift validation task (eacorl.tasks.gearlift.task)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from eacorl.config.schema import require


@dataclass
class GearliftRewardWeights:
    """Weights of R_t = sum_i w_i r_i, each term summed over the arms and multiplied by the policy step dt.

    The return is dominated by `error`, the integral of |q - q_target| over the episode: mostly the area
    swept during the approach, so it ranks designs by how fast they get the payload to the target, which
    a plain PD pull already does nearly as well as the best controller. The small `target` bonus only
    rewards settling precisely; it is kept small so that fine hold precision (the part PPO learns last)
    cannot reorder the designs.
    """

    target: float = 0.1  # r = exp(-(q - q_target)^2 / sigma^2)
    error: float = -1.0  # r = |q - q_target| (rad)


@dataclass
class GearliftCfg:
    rewards: GearliftRewardWeights = field(default_factory=GearliftRewardWeights)
    # rad above hanging: 60 deg, below the horizontal, so that holding (m g L sin 60) is not what binds.
    target_angle: float = math.pi / 3
    tracking_sigma: float = 0.15  # rad: width sigma of the target term
    init_joint_noise: float = 0.02  # rad: uniform noise on the hanging start pose
    # q* = q_home + action_scale * a_pos (q_home: the target pose). Small scales: the zero action (a PD pull
    # that saturates the drive far from the target) is already a good lift, and exploration noise of a full
    # radian of position target (75 N m of PD torque) would drown the differences between designs.
    action_scale: float = 0.25  # rad
    velocity_scale: float = 0.5  # rad/s: qd* = velocity_scale * a_vel (kd = 6: 3 N m per unit)
    clip_actions: float = 3.0  # +-0.75 rad of position target: enough to saturate the drive either way
    success_angle: float = 0.05  # rad: within this of the target ...
    success_speed: float = 0.2  # rad/s: ... and this slow, an arm has reached and holds the target

    def __post_init__(self) -> None:
        require(
            0 < self.target_angle < math.pi,
            "target_angle",
            f"must lie in (0, pi) (above hanging, below upright), got {self.target_angle}",
        )
        require(
            self.init_joint_noise >= 0,
            "init_joint_noise",
            f"must be non-negative, got {self.init_joint_noise}",
        )
        for name in ("tracking_sigma", "action_scale", "velocity_scale", "clip_actions", "success_angle",
                     "success_speed"):
            require(getattr(self, name) > 0, name, f"must be positive, got {getattr(self, name)}")
