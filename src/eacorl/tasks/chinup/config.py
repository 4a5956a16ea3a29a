"""Configuration of the RH5 chin-up task (SPEC.md section 4)."""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import Literal

from eacorl.config.schema import require


@dataclass
class ChinupRewardWeights:
    """Weights w_i of R_t = sum_i w_i r_i; the defaults are the original's."""

    chin_up: float = 30.0
    # Not the original's (0 keeps its reward): the head's rise above its start height, in m. The chin-up
    # term's exp(-d^2) pays only ~12 % more with the head at the bar than 0.23 m under it; this slope leads
    # to the swing that takes the head over the bar (docs/concepts/tasks.md, "The presets").
    head_height: float = 0.0
    # Not in the original (which does not say): the load that the bar puts on any part of the robot other
    # than its hands, as a multiple of the robot's weight (capped at 5). A robot that rests its head on the
    # bar or clamps the bar between hands and head pays for it (docs/concepts/tasks.md, "chinup").
    body_bar_load: float = -10.0
    hollow_cylinder: float = -2.0
    base_position: float = -2.0
    joint_regularisation: float = -5.0
    orientation: float = -5.0
    torque: float = -1e-5
    joint_acceleration: float = -1e-5
    action_rate: float = -1e-3
    joint_position_limit: float = -2.0
    joint_velocity_limit: float = -2.0
    joint_torque_limit: float = -2.0

    def names(self) -> tuple[str, ...]:
        return tuple(f.name for f in fields(self))


@dataclass
class ChinupCfg:
    # constraint: the hands slide along and turn about the bar on equality constraints (no collision);
    # ring: the original's hollow cylinders of capsules colliding with the bar, kept for comparison.
    grip: Literal["constraint", "ring"] = "constraint"
    rewards: ChinupRewardWeights = field(default_factory=ChinupRewardWeights)
    goal_above_bar: float = 0.15  # m: the head's goal p_goal lies this far above the bar axis
    init_joint_noise: float = 0.05  # rad: uniform noise on the design joints at reset
    soft_torque_limit: float = 0.9  # the torque-limit term fires above this fraction of tau_max(d)
    action_scale: float = 0.5  # rad: q* = q_home + action_scale * a_pos
    velocity_scale: float = 2.0  # rad/s: qd* = velocity_scale * a_vel
    clip_actions: float = 10.0  # raw policy actions are clipped to +-clip_actions
    # legged_gym (the original's code base) multiplies every weight by the policy step dt; keep that scale.
    scale_rewards_by_dt: bool = True
    fall_height: float = 0.3  # m: terminate when the base drops this far below its start height
    hand_off_bar: float = 0.1  # m: terminate when a grip site is this far from the bar axis
    feet_off_floor: float = 0.02  # m: a foot has left the floor when its sole site is this high
    # The hands lift the robot: while the bar bears on any other part of it with more than this fraction of
    # the robot's weight (mean force over the policy step), the step is no success and the chin-up and
    # head-height terms pay nothing.
    max_body_bar_load: float = 0.05
    # Not the original's rule (None keeps it): a step at which a design joint lies beyond an end of its range
    # by more than this, in rad, is no success and pays no chin-up or head-height term. The original study
    # says RH5 cannot do the chin-up "within its joint limits"; MuJoCo's joint limits are soft, and a hold
    # pressing into a stop lets the stop carry load (docs/results/chinup_premise).
    success_range_tolerance: float | None = None
    bar_geom: str = "bar"
    robot_root_body: str = "pelvis"  # the robot's subtree: every contact of the bar with the robot
    hand_bodies: tuple[str, ...] = ("hand_l", "hand_r")  # their subtrees may bear on the bar (ring model)
    # Left/right joint pairs and mirror sign s: a mirror-symmetric posture has q_left = s * q_right.
    mirror_pairs: tuple[tuple[str, str, float], ...] = (
        ("LLHip3", "LRHip3", 1.0),
        ("LLKnee", "LRKnee", 1.0),
        ("ALShoulder1", "ARShoulder1", 1.0),
        ("ALShoulder2", "ARShoulder2", 1.0),
        ("ALShoulder3", "ARShoulder3", 1.0),
        ("ALElbow", "ARElbow", 1.0),
        ("ALWristPitch", "ARWristPitch", -1.0),
        ("ALWristYaw", "ARWristYaw", 1.0),
    )

    def __post_init__(self) -> None:
        require(
            self.goal_above_bar >= 0, "goal_above_bar", f"must be non-negative, got {self.goal_above_bar}"
        )
        require(
            self.init_joint_noise >= 0,
            "init_joint_noise",
            f"must be non-negative, got {self.init_joint_noise}",
        )
        require(
            0 < self.soft_torque_limit <= 1,
            "soft_torque_limit",
            f"must lie in (0, 1], got {self.soft_torque_limit}",
        )
        for name in ("action_scale", "velocity_scale", "clip_actions", "fall_height", "hand_off_bar"):
            require(getattr(self, name) > 0, name, f"must be positive, got {getattr(self, name)}")
        require(
            self.feet_off_floor >= 0, "feet_off_floor", f"must be non-negative, got {self.feet_off_floor}"
        )
        require(
            0 <= self.max_body_bar_load < 1,
            "max_body_bar_load",
            f"is a fraction of the robot's weight, must lie in [0, 1), got {self.max_body_bar_load}",
        )
        require(
            self.success_range_tolerance is None or self.success_range_tolerance >= 0,
            "success_range_tolerance",
            f"is in rad beyond a range end, must be null or non-negative, got {self.success_range_tolerance}",
        )
        for pair in self.mirror_pairs:
            require(
                len(pair) == 3 and pair[2] in (1.0, -1.0),
                "mirror_pairs",
                f"each pair is [left, right, sign] with sign 1 or -1, got {pair}",
            )
