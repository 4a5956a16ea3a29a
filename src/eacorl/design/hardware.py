"""A design in hardware units: what each design law's factor means on the robot, with its unit.

Every law turns a group's factor into hardware values (eacorl.design.laws): gear ratios (rotational 1:N
multiplied by the factor, screw pitches in mm divided), link lengths (m), body masses (kg), spring
stiffnesses (N·m/rad, N/m). A value's kind fixes its unit, how it is written and how it follows the factor.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from eacorl.design.errors import DesignError

if TYPE_CHECKING:
    from eacorl.design.design_space import DesignSpace


@dataclass(frozen=True)
class HardwareKind:
    """A kind of hardware quantity: its unit, how a value is written, and its exponent of the factor."""

    name: str
    unit: str
    pattern: str  # str.format pattern of one value
    exponent: int  # designed = original * factor ** exponent

    def designed(self, original: float, factor: float) -> float:
        return original * factor**self.exponent


HARDWARE_KINDS = {
    kind.name: kind
    for kind in (
        # A larger gear factor means more torque and less speed: a higher ratio, or a finer screw pitch.
        HardwareKind("rotational", "ratio 1:N", "1:{:.4g}", 1),
        HardwareKind("linear", "pitch mm", "{:.4g} mm", -1),
        HardwareKind("length", "length m", "{:.4g} m", 1),
        HardwareKind("mass", "mass kg", "{:.4g} kg", 1),
        HardwareKind("rotational_stiffness", "stiffness N·m/rad", "{:.4g} N·m/rad", 1),
        HardwareKind("linear_stiffness", "stiffness N/m", "{:.4g} N/m", 1),
    )
}


def hardware_kind(name: str) -> HardwareKind:
    if name not in HARDWARE_KINDS:
        raise DesignError(f"hardware kind '{name}' is not one of {list(HARDWARE_KINDS)}")
    return HARDWARE_KINDS[name]


@dataclass(frozen=True)
class HardwareValue:
    """One hardware item of a group at a design: an actuator's ratio, a link's length, a body's mass..."""

    group: str
    actuator: str  # the item's name: an actuator of the design map, or '<body> length', '<joint> spring'
    kind: str
    factor: float
    original: float
    designed: float
    law: str = "gear_ratio"

    @property
    def unit(self) -> str:
        return HARDWARE_KINDS[self.kind].unit

    def format(self, value: float) -> str:
        return HARDWARE_KINDS[self.kind].pattern.format(value)


def hardware_values(space: DesignSpace, design: np.ndarray) -> list[HardwareValue]:
    """Every hardware item of the design space, with its value for `design` ([G] factors)."""
    design = space.validate(np.asarray(design, dtype=float))
    return [
        value
        for group, factor in zip(space.groups, design, strict=True)
        for value in group.design_law.hardware_values(group, float(factor))
    ]


def hardware_dict(space: DesignSpace, design: np.ndarray) -> dict[str, dict[str, float | str]]:
    """Hardware values keyed by item, for best.json and the report."""
    return {
        v.actuator: {
            "group": v.group,
            "law": v.law,
            "kind": v.kind,
            "unit": v.unit,
            "original": v.format(v.original),
            "designed": v.format(v.designed),
            "designed_value": v.designed,
        }
        for v in hardware_values(space, design)
    }
