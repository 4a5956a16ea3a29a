"""Configuration of the geared pendulum swing-up (eacorl.tasks.swingup.task)."""

from __future__ import annotations

from dataclasses import dataclass, field

from eacorl.config.schema import require


@dataclass
class SwingupRewardWeights:
    """Weights of R_t = sum_i w_i r_i, each multiplied by the policy step dt.

    The return is (seconds spent upright) + energy (Phi(end) - Phi(start)): `upright` pays each second in
    the success region, and `energy` is potential-based shaping (Ng et al. 1999), the step's change of
    Phi = min(E / E_top, 1), the pendulum's mechanical energy against what it needs at the top. Over an
    episode the shaping adds up to Phi's change from the start, and that is the same on every design that
    ends upright (1 - Phi(hanging at rest) = 1), so among designs that swing up and hold, the return
    ranks by the time to upright alone: the oracle's minimum time (eacorl.tasks.swingup.oracle).
    """

    upright: float = 1.0  # r = 1 in the success region, else 0
    energy: float = 0.5  # r = (Phi_t - Phi_{t-1}) / dt: the energy the swing has gained, capped at E_top


@dataclass
class SwingupCfg:
    rewards: SwingupRewardWeights = field(default_factory=SwingupRewardWeights)
    init_joint_noise: float = 0.05  # rad: uniform noise on the hanging start (at rest)
    # q* = action_scale * a_pos (hanging is 0): 0.1 rad of error saturates the drive (design_map.yaml), so
    # the position target is a torque command; +-clip_actions * action_scale covers upright (+-pi) and more.
    action_scale: float = 1.0  # rad
    velocity_scale: float = 1.0  # rad/s: qd* = velocity_scale * a_vel
    clip_actions: float = 5.0
    success_angle: float = 0.2  # rad: within this of upright ...
    success_speed: float = 1.0  # rad/s: ... and this slow is the success region
    # The oracle's trajectory optimisation: shooting intervals, and the longest swing-up it looks for (a
    # design that needs longer is reported with IPOPT's status, not solved).
    oracle_intervals: int = 100
    oracle_max_time: float = 10.0  # s

    def __post_init__(self) -> None:
        require(
            self.init_joint_noise >= 0,
            "init_joint_noise",
            f"must be non-negative, got {self.init_joint_noise}",
        )
        for name in (
            "action_scale",
            "velocity_scale",
            "clip_actions",
            "success_angle",
            "success_speed",
            "oracle_max_time",
        ):
            require(getattr(self, name) > 0, name, f"must be positive, got {getattr(self, name)}")
        require(self.success_angle < 3.0, "success_angle", f"must be below 3 rad, got {self.success_angle}")
        require(
            self.oracle_intervals >= 10, "oracle_intervals", f"must be >= 10, got {self.oracle_intervals}"
        )
