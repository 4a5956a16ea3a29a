"""Configuration of the gear-lift validation task (eacorl.tasks.gearlift.task)."""

from __future__ import annotations

from dataclasses import dataclass, field

from eacorl.config.schema import require


@dataclass
class GearliftRewardWeights:
    """Weights of R_t = sum_i w_i r_i, each term summed over the design joints and multiplied by the step dt.

    The return is dominated by `error`, the integral of |q - q_stop| over the episode: the area swept while
    the joints travel to their stops, plus the whole shortfall of a lift that stalls below its stop. The
    small `target` bonus only marks arrival; no precise holding is asked for, since the stops hold the arms.
    """

    target: float = 0.05  # r = exp(-(q - q_stop)^2 / sigma^2)
    error: float = -1.0  # r = |q - q_stop| (rad)


@dataclass
class GearliftCfg:
    rewards: GearliftRewardWeights = field(default_factory=GearliftRewardWeights)
    tracking_sigma: float = 0.05  # rad: width sigma of the target term
    init_joint_noise: float = 0.02  # rad: uniform noise on the start pose (lifts hanging, swings at 0)
    # q* = q_home + action_scale * a_pos, q_home 0.3 rad past the stops. A small scale: the best lift is the
    # saturated push that the zero action already gives, and exploration noise must not undo it.
    action_scale: float = 0.05  # rad
    velocity_scale: float = 0.5  # rad/s: qd* = velocity_scale * a_vel (kd = 0.2: 0.1 N m per unit)
    clip_actions: float = 3.0  # +-0.15 rad of position target: the drive saturates whatever the action
    success_angle: float = 0.05  # rad: every joint within this of its stop ...
    success_speed: float = 0.2  # rad/s: ... and this slow

    def __post_init__(self) -> None:
        require(
            self.init_joint_noise >= 0,
            "init_joint_noise",
            f"must be non-negative, got {self.init_joint_noise}",
        )
        for name in (
            "tracking_sigma",
            "action_scale",
            "velocity_scale",
            "clip_actions",
            "success_angle",
            "success_speed",
        ):
            require(getattr(self, name) > 0, name, f"must be positive, got {getattr(self, name)}")
