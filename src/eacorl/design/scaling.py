"""Scaling laws: how a design factor changes a joint's actuator.

A law is a pure function of the default (factor 1) joint figures and the factor. Gear ratios are the first
kind; another kind of design parameter (link length, mass, spring stiffness) adds a law here and the
simulator fields it writes, without touching the optimiser or the loops.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ScaledLimits:
    """Per-joint actuator figures of a batch of designs, each array [n_designs, n_joints]."""

    torque: np.ndarray
    velocity: np.ndarray
    armature: np.ndarray
    back_emf_damping: np.ndarray


def gear_ratio_law(
    torque: np.ndarray, velocity: np.ndarray, armature: np.ndarray, factor: np.ndarray, physical: bool
) -> ScaledLimits:
    """A gear ratio factor d: tau_max = tau * d and qdot_max = qdot / d (SPEC.md section 2).

    With the physical actuator model, the rotor's reflected inertia grows with the square of the ratio
    (armature * d^2), and the torque-speed envelope of a voltage-limited motor falls linearly from tau_max
    at rest to zero at the no-load speed qdot_max: a viscous term tau_max / qdot_max = (tau/qdot) * d^2 on
    top of the clipped drive torque gives exactly that line while the drive saturates.
    """
    tau = torque * factor
    qdot = velocity / factor
    if physical:
        arm = armature * factor**2
        damping = tau / qdot
    else:
        arm = np.broadcast_to(armature, factor.shape).copy()
        damping = np.zeros_like(tau)
    return ScaledLimits(torque=tau, velocity=qdot, armature=arm, back_emf_damping=damping)


SCALING_LAWS = {"gear_ratio": gear_ratio_law}
