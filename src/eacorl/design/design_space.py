"""Named groups of joints with bounds and a scaling law; CMA-ES's normalised space and the factor space.

CMA-ES searches x in [0, 1]^G; a design is d = lower + x * (upper - lower) per group. With SPEC.md's bounds
[0.5, 4.0], the paper's initial mean theta0 = 0.2 is the factor 0.5 + 0.2 * 3.5 = 1.2, and sigma0 = 0.3 is
0.3 * 3.5 = 1.05 in factor units. Normalising keeps one sigma meaningful for every group whatever its bounds.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from eacorl.design.scaling import SCALING_LAWS, ScaledLimits


class DesignError(ValueError):
    """A design, a design map or a design space that is not valid; the message names the problem."""


ACTUATOR_KINDS = ("rotational", "linear")


@dataclass(frozen=True)
class HardwareActuator:
    """An original actuator: a rotational ratio 1:N (times d) or a screw pitch in mm (divided by d)."""

    name: str
    kind: str
    original: float
    joints: tuple[str, ...]


@dataclass(frozen=True)
class DesignGroup:
    name: str
    joints: tuple[str, ...]
    lower: float
    upper: float
    law: str = "gear_ratio"
    actuators: tuple[HardwareActuator, ...] = ()

    def __post_init__(self) -> None:
        if not self.joints:
            raise DesignError(f"design group '{self.name}' has no joints")
        if not (math.isfinite(self.lower) and math.isfinite(self.upper) and 0.0 < self.lower < self.upper):
            raise DesignError(
                f"design group '{self.name}': bounds [{self.lower}, {self.upper}] "
                "must satisfy 0 < lower < upper"
            )
        if self.law not in SCALING_LAWS:
            raise DesignError(
                f"design group '{self.name}': unknown scaling law '{self.law}'; "
                f"allowed: {sorted(SCALING_LAWS)}"
            )
        for act in self.actuators:
            if act.kind not in ACTUATOR_KINDS:
                raise DesignError(
                    f"design group '{self.name}', actuator '{act.name}': kind '{act.kind}' is not one of "
                    f"{list(ACTUATOR_KINDS)}"
                )
            if not (math.isfinite(act.original) and act.original > 0):
                raise DesignError(f"actuator '{act.name}': original value {act.original} must be positive")
            stray = set(act.joints) - set(self.joints)
            if stray:
                raise DesignError(
                    f"actuator '{act.name}' names joints {sorted(stray)} that are not in group '{self.name}'"
                )


class DesignSpace:
    """An ordered list of design groups; a design is one factor per group, an array [G] (or [n, G])."""

    def __init__(self, groups: Sequence[DesignGroup], physical_actuators: bool = False) -> None:
        if not groups:
            raise DesignError("a design space needs at least one group")
        names = [g.name for g in groups]
        if len(set(names)) != len(names):
            raise DesignError(f"design group names must be unique, got {names}")
        owner: dict[str, str] = {}
        for group in groups:
            for joint in group.joints:
                if joint in owner:
                    raise DesignError(
                        f"joint '{joint}' is in two design groups: '{owner[joint]}' and '{group.name}'"
                    )
                owner[joint] = group.name
        self.groups = tuple(groups)
        self.physical_actuators = physical_actuators
        self.names = tuple(names)
        self.lower = np.array([g.lower for g in groups])
        self.upper = np.array([g.upper for g in groups])
        self.joints = tuple(j for g in groups for j in g.joints)
        # joint_group[j]: the column of the design vector that scales joint j.
        self.joint_group = np.array([i for i, g in enumerate(groups) for _ in g.joints])

    @property
    def dim(self) -> int:
        return len(self.groups)

    def original(self) -> np.ndarray:
        """The unmodified robot: every factor 1."""
        return np.ones(self.dim)

    def from_normalised(self, x: np.ndarray) -> np.ndarray:
        return self.lower + np.asarray(x, dtype=float) * (self.upper - self.lower)

    def to_normalised(self, design: np.ndarray) -> np.ndarray:
        return (np.asarray(design, dtype=float) - self.lower) / (self.upper - self.lower)

    def validate(self, designs: np.ndarray) -> np.ndarray:
        """Return designs as a float array [n, G] (or [G]); raise DesignError naming the first bad factor."""
        arr = np.asarray(designs, dtype=float)
        if arr.shape[-1:] != (self.dim,) or arr.ndim not in (1, 2):
            raise DesignError(
                f"a design has {self.dim} factors ({', '.join(self.names)}), "
                f"got an array of shape {arr.shape}"
            )
        rows = np.atleast_2d(arr)
        for row in rows:
            for name, value, lo, hi in zip(self.names, row, self.lower, self.upper, strict=True):
                if not math.isfinite(value):
                    raise DesignError(f"design factor '{name}' is {value}, not a finite number")
                if not lo <= value <= hi:
                    raise DesignError(
                        f"design factor '{name}' = {value:g} is outside its bounds [{lo:g}, {hi:g}]"
                    )
        return arr

    def parse(self, text: str) -> np.ndarray:
        """Parse 'D1,D2,...' (one factor per group, in order) or 'group=D,...' (every group named once)."""
        items = [item.strip() for item in text.split(",") if item.strip()]
        if items and all("=" in item for item in items):
            values: dict[str, float] = {}
            for item in items:
                name, _, value = item.partition("=")
                name = name.strip()
                if name not in self.names:
                    raise DesignError(f"unknown design group '{name}'; groups are: {', '.join(self.names)}")
                if name in values:
                    raise DesignError(f"design group '{name}' is given twice")
                values[name] = _parse_factor(name, value)
            missing = [n for n in self.names if n not in values]
            if missing:
                raise DesignError(f"design is missing groups: {', '.join(missing)}")
            design = np.array([values[n] for n in self.names])
        else:
            if len(items) != self.dim:
                raise DesignError(
                    f"a design needs {self.dim} comma-separated factors ({','.join(self.names)}), "
                    f"got {len(items)}"
                )
            design = np.array([_parse_factor(n, v) for n, v in zip(self.names, items, strict=True)])
        return self.validate(design)

    def as_dict(self, design: np.ndarray) -> dict[str, float]:
        return {name: float(v) for name, v in zip(self.names, np.asarray(design), strict=True)}

    def from_dict(self, values: Mapping[str, float]) -> np.ndarray:
        return self.parse(",".join(f"{k}={v}" for k, v in values.items()))

    def sample_uniform(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """n designs drawn uniformly over the whole space (PT-FT's universal pre-training)."""
        return self.from_normalised(rng.random((n, self.dim)))

    def joint_factors(self, designs: np.ndarray) -> np.ndarray:
        """[n, G] designs to [n, J] per-joint factors, joints in the order of `self.joints`."""
        return np.atleast_2d(designs)[:, self.joint_group]

    def scaled_limits(
        self, designs: np.ndarray, torque: np.ndarray, velocity: np.ndarray, armature: np.ndarray
    ) -> ScaledLimits:
        """Apply each group's scaling law to the default joint figures ([J] arrays) for designs [n, G]."""
        factors = self.joint_factors(designs)
        # self.joints lists joints group by group, so per-group columns concatenate back into joint order.
        parts = []
        for gi, group in enumerate(self.groups):
            cols = self.joint_group == gi
            parts.append(
                SCALING_LAWS[group.law](
                    torque[cols], velocity[cols], armature[cols], factors[:, cols], self.physical_actuators
                )
            )
        return ScaledLimits(
            **{
                field: np.concatenate([getattr(p, field) for p in parts], axis=1)
                for field in ("torque", "velocity", "armature", "back_emf_damping")
            }
        )

    def with_bounds(self, lower: float, upper: float) -> DesignSpace:
        """The same groups with common bounds [lower, upper] (a config override)."""
        groups = [
            DesignGroup(g.name, g.joints, float(lower), float(upper), g.law, g.actuators) for g in self.groups
        ]
        return DesignSpace(groups, self.physical_actuators)


def _parse_factor(name: str, text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise DesignError(f"design factor '{name}' = '{text.strip()}' is not a number") from None
