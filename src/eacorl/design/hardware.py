"""A design in hardware units: each hardware item of a design space with its value for a design
(eacorl.design.quantities says what the kinds and units are), for `eacorl gears`, best.json and the report.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from eacorl.design.design_space import DesignSpace
from eacorl.design.quantities import HARDWARE_KINDS, HardwareKind, HardwareValue

__all__ = ["HARDWARE_KINDS", "HardwareKind", "HardwareValue", "hardware_dict", "hardware_values"]


def hardware_values(space: DesignSpace, design: np.ndarray) -> list[HardwareValue]:
    """Every hardware item of the design space, with its value for `design` ([G] factors)."""
    design = space.validate(np.asarray(design, dtype=float))
    values = []
    for group, factor in zip(space.groups, design, strict=True):
        catalogs = {a.name: a.catalog for a in group.actuators if a.catalog is not None}
        for value in group.design_law.hardware_values(group, float(factor)):
            catalog = catalogs.get(value.actuator)
            values.append(value if catalog is None else dataclasses.replace(value, parts=catalog.parts))
    return values


def hardware_dict(space: DesignSpace, design: np.ndarray) -> dict[str, dict[str, float | str]]:
    """Hardware values keyed by item, for best.json and the report; an item with a catalog names its part
    (None: the design's factor is none of its parts)."""
    return {
        v.actuator: {
            "group": v.group,
            "law": v.law,
            "kind": v.kind,
            "unit": v.unit,
            "original": v.format(v.original),
            "designed": v.format(v.designed),
            "designed_value": v.designed,
            **({"part": v.part} if v.parts else {}),
        }
        for v in hardware_values(space, design)
    }
