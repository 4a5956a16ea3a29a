"""Strider's task settings (`task_cfg` of a run): every field has a default; presets and overrides change
them.

This module imports neither MuJoCo nor torch: loading a run's config imports it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from eacorl.config.schema import require


@dataclass
class StriderRewardWeights:
    """Weights w_i of R = sum_i w_i r_i, each multiplied by the policy step dt (so a return is per second)."""

    forward: float = 1.0  # r = torso x velocity (m/s): the return is the distance run, in m
    torque: float = -2e-4  # r = sum tau^2 (N^2 m^2): effort
    action_rate: float = -2e-2  # r = sum (a_t - a_t-1)^2: smoothness


@dataclass
class StriderCfg:
    rewards: StriderRewardWeights = field(default_factory=StriderRewardWeights)
    init_joint_noise: float = 0.05  # rad: uniform noise on the leg joints' start angles
    start_clearance: float = 0.005  # m: each design starts in the home pose with its feet this high
    action_scale: float = 0.5  # rad of position target per unit action, about the home pose
    velocity_scale: float = 2.0  # rad/s of velocity target per unit action
    clip_actions: float = 4.0
    max_pitch: float = 1.0  # rad: a torso pitched further has fallen over, and the episode ends
    success_distance: float = 4.5  # m: the torso this far forward succeeds (1.5 m/s over a 3 s episode)

    def __post_init__(self) -> None:
        for name in ("init_joint_noise", "start_clearance"):
            value = getattr(self, name)
            require(value >= 0, name, f"must be >= 0, got {value}")
        for name in ("action_scale", "velocity_scale", "clip_actions", "max_pitch", "success_distance"):
            value = getattr(self, name)
            require(value > 0, name, f"must be positive, got {value}")
