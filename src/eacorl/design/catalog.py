"""Catalogs: the parts an actuator can be built with, read from a design map.

A gear-ratio group's actuator may list the parts that exist (a gearbox's ratios, a screw's leads) and what
is known of each; its group is then searched over those parts, not over a continuous factor:

    actuators:
      - name: shoulder
        kind: rotational                  # a ratio 1:N; linear: a screw lead in mm
        original: 100
        joints: [shoulder_l, shoulder_r]
        catalog:
          series: Example SG-20           # names a part without a part number: 'Example SG-20 1:100'
          source: the manufacturer's catalogue, and where in it (figures here made up for the example)
          parts:
            - {ratio: 50, part: SG-20-50, mass: 0.6, reflected_inertia: 0.005, price: 800}
            - {ratio: 100, mass: 0.6, reflected_inertia: 0.02, price: unknown}  # not known: 'unknown'

A part's factor is its value against the original: ratio / original for a gearbox, original / lead for a
screw. Its figures: mass (kg, each drive's), reflected_inertia (kg·m² on a hinge, kg on a slide: the joint's
armature with the part fitted, rotor included), efficiency (0 to 1], price (one currency across the map).
"""

from __future__ import annotations

import dataclasses
import math
import sys
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from eacorl.design.errors import DesignError

# The key of a part's value, and how a part without a part number is named, per actuator kind.
VALUE_KEYS = {"rotational": "ratio", "linear": "lead"}
_LABELS = {"rotational": "1:{:g}", "linear": "lead {:g} mm"}
FIGURES = ("mass", "reflected_inertia", "efficiency", "price")
_UNKNOWN = "unknown"
_CATALOG_KEYS = {"series", "source", "parts"}


@dataclass(frozen=True)
class Part:
    """One part of a catalog: its value (a gearbox's ratio N, a screw's lead in mm), what names it and the
    figures known of it (None: not known)."""

    value: float
    label: str  # the value as a catalogue writes it: '1:50', 'lead 2 mm'
    number: str = ""  # the manufacturer's part number
    series: str = ""
    mass: float | None = None  # kg
    reflected_inertia: float | None = None  # kg·m² (kg on a slide): the joint's armature with this part
    efficiency: float | None = None
    price: float | None = None

    @property
    def name(self) -> str:
        """Its part number, or its series and value."""
        return self.number or f"{self.series} {self.label}".strip()

    @property
    def tag(self) -> str:
        """What names it beside its value: its part number, or its series."""
        return self.number or self.series


@dataclass(frozen=True)
class Catalog:
    """The parts an actuator can be built with, in the order the design map lists them."""

    parts: tuple[Part, ...]
    series: str = ""
    source: str = ""

    def __post_init__(self) -> None:
        if not self.parts:
            raise DesignError("its catalog lists no parts")
        values = [p.value for p in self.parts]
        twice = next((v for v in values if values.count(v) > 1), None)
        if twice is not None:
            raise DesignError(f"its catalog lists the value {twice:g} twice")

    def gives(self, figure: str) -> bool:
        """Whether every part gives `figure` (FIGURES)."""
        return all(getattr(p, figure) is not None for p in self.parts)

    def lacking(self, figure: str) -> Part | None:
        """The first part that does not give `figure`, or None."""
        return next((p for p in self.parts if getattr(p, figure) is None), None)


def parse_catalog(raw: object, kind: str, where: str) -> Catalog:
    """An actuator's `catalog` entry of a design map (`kind`: the actuator's, rotational or linear)."""
    if not isinstance(raw, dict):
        raise DesignError(f"{where}: 'catalog' must be a mapping with keys {sorted(_CATALOG_KEYS)}")
    unknown = set(raw) - _CATALOG_KEYS
    if unknown:
        raise DesignError(
            f"{where}: unknown keys {sorted(unknown, key=str)}; allowed: {sorted(_CATALOG_KEYS)}"
        )
    parts = raw.get("parts")
    if not isinstance(parts, list) or not parts:
        raise DesignError(f"{where}: its catalog lists no parts ('parts' must be a non-empty list)")
    series = str(raw.get("series", ""))
    listed = tuple(_part(p, kind, series, f"{where}, part {i + 1}") for i, p in enumerate(parts))
    try:
        return Catalog(listed, series, str(raw.get("source", "")))
    except DesignError as err:
        raise DesignError(f"{where}: {err}") from None


def _part(raw: object, kind: str, series: str, where: str) -> Part:
    key = VALUE_KEYS.get(kind)
    if key is None:
        raise DesignError(f"{where}: an actuator of kind '{kind}' takes no catalog")
    allowed = {key, "part", *FIGURES}
    if not isinstance(raw, dict) or key not in raw:
        raise DesignError(f"{where}: a part must be a mapping with its '{key}', got {raw!r}")
    stray = set(raw) - allowed
    if stray:
        raise DesignError(f"{where}: unknown keys {sorted(stray, key=str)}; allowed: {sorted(allowed)}")
    value = raw[key]
    if not (is_finite_number(value) and value > 0):
        raise DesignError(f"{where}: {key} = {value!r} must be a positive number")
    part = Part(float(value), _LABELS[kind].format(value), str(raw.get("part", "")), series)
    where = f"{where} ('{part.name}')"
    figures = {figure: _figure(raw, figure, where) for figure in FIGURES}
    return dataclasses.replace(part, **figures)


def _figure(raw: Mapping[str, Any], figure: str, where: str) -> float | None:
    value = raw.get(figure, _UNKNOWN)
    if value == _UNKNOWN:
        return None
    valid = is_finite_number(value) and (0 < value <= 1 if figure == "efficiency" else value >= 0)
    if not valid:
        need = "a number in (0, 1]" if figure == "efficiency" else "a non-negative number"
        raise DesignError(f"{where}: {figure} = {value!r} must be {need}, or '{_UNKNOWN}'")
    return float(value)


def is_finite_number(value: object) -> bool:
    """A number a float holds, not infinite nor NaN (YAML reads 1e999 as infinity, and keeps an integer of
    hundreds of digits, past a float's range)."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        return False
    return abs(value) <= sys.float_info.max and math.isfinite(value)


def same_factor(a: float, b: float) -> bool:
    """Whether two factors are one part's (they come from a division, and back from CSV and JSON)."""
    return math.isclose(a, b, rel_tol=1e-9)
