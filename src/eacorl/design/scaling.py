"""The gear-ratio law: a design factor d scales a joint's actuator (the law SPEC.md section 2 names)."""

from __future__ import annotations

import numpy as np

from eacorl.design.laws import ActuatorLaw, DesignGroup, ScaledLimits
from eacorl.design.quantities import HARDWARE_KINDS, HardwareValue


def gear_ratio_law(
    torque: np.ndarray, velocity: np.ndarray, armature: np.ndarray, factor: np.ndarray, physical: bool
) -> ScaledLimits:
    """A gear ratio factor d: tau_max = tau * d and qdot_max = qdot / d (SPEC.md section 2).

    With `physical` (the actuator model's rotor acts: the motor and physical models of
    eacorl.design.actuators.ActuatorModel), the rotor's reflected inertia grows with the square of the ratio
    (armature * d^2), and the torque of a voltage-limited motor falls linearly from tau_max at rest to zero
    at the no-load speed qdot_max: back_emf_damping is that line's slope tau_max / qdot_max = (tau/qdot) d^2.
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


class GearRatioLaw(ActuatorLaw):
    """Gear ratios; the group's `actuators` are its original drives in hardware units (1:N or mm)."""

    name = "gear_ratio"
    meaning = (
        "gear ratio d: tau_max = tau·d (N·m), qdot_max = qdot/d (rad/s); motor and physical actuator "
        "models: armature·d², torque falling to 0 at qdot_max (back-EMF tau_max/qdot_max)"
    )

    def scale_limits(
        self,
        torque: np.ndarray,
        velocity: np.ndarray,
        armature: np.ndarray,
        factor: np.ndarray,
        physical: bool,
    ) -> ScaledLimits:
        return gear_ratio_law(torque, velocity, armature, factor, physical)

    def hardware_values(self, group: DesignGroup, factor: float) -> list[HardwareValue]:
        return [
            HardwareValue(
                group.name,
                act.name,
                act.kind,
                factor,
                act.original,
                HARDWARE_KINDS[act.kind].designed(act.original, factor),
                self.name,
            )
            for act in group.actuators
        ]


GEAR_RATIO = GearRatioLaw()
