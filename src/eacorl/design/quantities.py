"""Hardware quantities: the kinds of value a design law's factor means on the robot, each with its unit, and
one item's value at a design.

Every law turns a group's factor into hardware values (eacorl.design.laws): gear ratios (rotational 1:N
multiplied by the factor, screw pitches in mm divided), link lengths (m), body masses (kg), spring
stiffnesses (N·m/rad, N/m). A value's kind fixes its unit, how it is written and how it follows the factor.
An actuator with a catalog (eacorl.design.catalog) names the part a value is: 1:160 (CSF-20-160-2UH).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from eacorl.design.catalog import Catalog, Part, same_factor


@dataclass(frozen=True)
class HardwareKind:
    """A kind of hardware quantity: its unit, how a value is written, and its exponent of the factor."""

    name: str
    unit: str
    pattern: str  # str.format pattern of one value
    exponent: int  # designed = original * factor ** exponent

    def designed(self, original: float, factor: float) -> float:
        return original * factor**self.exponent

    def factor(self, original: float, designed: float) -> float:
        """The factor that makes `designed` of `original` (a catalog part's: ratio / N0, lead0 / lead)."""
        ratio = designed / original if self.exponent > 0 else original / designed
        return ratio ** (1 / abs(self.exponent))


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
    parts: tuple[Part, ...] = ()  # the item's catalog

    @property
    def unit(self) -> str:
        return HARDWARE_KINDS[self.kind].unit

    @property
    def part(self) -> str | None:
        """The name of the catalog part the designed value is, or None (no catalog, or between parts)."""
        found = self._part_of(self.designed)
        return None if found is None else found.name

    def format(self, value: float) -> str:
        """The value in its unit; a catalog part's with its part number or series beside it."""
        text = HARDWARE_KINDS[self.kind].pattern.format(value)
        found = self._part_of(value)
        return f"{text} ({found.tag})" if found is not None and found.tag else text

    def _part_of(self, value: float) -> Part | None:
        return next((p for p in self.parts if math.isclose(p.value, value, rel_tol=1e-9)), None)


ACTUATOR_KINDS = ("rotational", "linear")


@dataclass(frozen=True)
class HardwareActuator:
    """An original actuator: a rotational ratio 1:N (times d) or a screw pitch in mm (divided by d); with a
    catalog, the parts it can be built with, each of the factor its value makes of the original."""

    name: str
    kind: str
    original: float
    joints: tuple[str, ...]
    catalog: Catalog | None = None
    bodies: tuple[str, ...] = ()  # the body each joint moves, read from the model where its parts give masses

    def part_factor(self, part: Part) -> float:
        return HARDWARE_KINDS[self.kind].factor(self.original, part.value)

    def part_at(self, factor: float) -> Part | None:
        """Its catalog's part of the group factor `factor`; None without a catalog or a part there."""
        if self.catalog is None:
            return None
        return next((p for p in self.catalog.parts if same_factor(self.part_factor(p), factor)), None)
