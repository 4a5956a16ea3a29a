"""A design in hardware units: rotational ratios 1:N multiplied by the factor, screw pitches (mm) divided."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from eacorl.design.design_space import DesignSpace


@dataclass(frozen=True)
class HardwareValue:
    group: str
    actuator: str
    kind: str
    factor: float
    original: float
    designed: float

    @property
    def unit(self) -> str:
        return "ratio 1:N" if self.kind == "rotational" else "pitch mm"

    def format(self, value: float) -> str:
        return f"1:{value:.4g}" if self.kind == "rotational" else f"{value:.4g} mm"


def hardware_values(space: DesignSpace, design: np.ndarray) -> list[HardwareValue]:
    """Each original actuator of the design space, with its value for `design` ([G] factors)."""
    design = space.validate(np.asarray(design, dtype=float))
    rows = []
    for group, factor in zip(space.groups, design, strict=True):
        for act in group.actuators:
            # A larger factor means more torque and less speed: a higher ratio, or a finer screw pitch.
            designed = act.original * factor if act.kind == "rotational" else act.original / factor
            rows.append(HardwareValue(group.name, act.name, act.kind, float(factor), act.original, designed))
    return rows


def hardware_dict(space: DesignSpace, design: np.ndarray) -> dict[str, dict[str, float | str]]:
    """Hardware values keyed by actuator, for best.json."""
    return {
        v.actuator: {
            "group": v.group,
            "kind": v.kind,
            "original": v.format(v.original),
            "designed": v.format(v.designed),
            "designed_value": v.designed,
        }
        for v in hardware_values(space, design)
    }
