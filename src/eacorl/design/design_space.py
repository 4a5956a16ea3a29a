"""Named groups of joints or bodies with bounds and a design law; CMA-ES's normalised space and the factors.

CMA-ES searches x in [0, 1]^G; a design is d = lower + x * (upper - lower) per group. With SPEC.md's bounds
[0.5, 4.0], the paper's initial mean theta0 = 0.2 is the factor 0.5 + 0.2 * 3.5 = 1.2, and sigma0 = 0.3 is
0.3 * 3.5 = 1.05 in factor units. Normalising keeps one sigma meaningful for every group whatever its bounds.

A group whose actuators list catalogs (eacorl.design.catalog) is a choice between K parts: its coordinate is
split into K equal bins, one per part in ascending factor order, and x in bin k, [k/K, (k+1)/K), is part k's
factor (`from_normalised`); the part of the bin is what is evaluated, and what the optimizer is told about
(`choices` tells an optimizer which coordinates are such choices, to handle them as one).

The design joints (`DesignSpace.joints`, the joints the policy drives) are the joints of the groups whose law
acts on actuators (gear_ratio), group by group, then the fixed joints: driven, but scaled by no group.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from typing import Protocol

import numpy as np

from eacorl.design.catalog import same_factor
from eacorl.design.errors import DesignError
from eacorl.design.laws import ActuatorLaw, DesignGroup, ModelLaw, ScaledLimits
from eacorl.design.part_mass import PART_MASS, PartMassOptions
from eacorl.design.quantities import HardwareActuator

# DesignGroup and HardwareActuator live below (eacorl.design.laws, eacorl.design.quantities), where the laws
# that act on them are; they are named here too, where a design space is built from them.
__all__ = ["DesignCost", "DesignError", "DesignGroup", "DesignSpace", "HardwareActuator", "part_mass_group"]


class DesignCost(Protocol):
    """What a design space asks of each of its costs; eacorl.design.costs.Cost is the base class of one
    (it names the space in its signature, so the space names only this)."""

    def values(self, space: DesignSpace, designs: np.ndarray) -> np.ndarray: ...


class DesignSpace:
    """An ordered list of design groups; a design is one factor per group, an array [G] (or [n, G]).

    fixed_joints: design joints the policy drives that no group scales (their limits stay the defaults).
    physical_actuators: the actuator model's rotor acts (the motor and physical models,
    eacorl.design.actuators.ActuatorModel): scaled_limits gives the laws' reflected armature and back-EMF.
    costs: the run's costs by name (design.costs, eacorl.design.costs): figures of each design recorded
    beside its fitness.
    """

    def __init__(
        self,
        groups: Sequence[DesignGroup],
        physical_actuators: bool = False,
        fixed_joints: Sequence[str] = (),
        costs: Mapping[str, DesignCost] | None = None,
    ) -> None:
        if not groups:
            raise DesignError("a design space needs at least one group")
        names = [g.name for g in groups]
        if len(set(names)) != len(names):
            raise DesignError(f"design group names must be unique, got {names}")
        # One factor per quantity: a target in two groups of one law (or a joint in two actuator laws) would
        # get two; laws of different quantities may share one (a knee's gear ratio and its spring).
        owner: dict[tuple[str, str], str] = {}
        for group in groups:
            law = group.design_law
            role = "actuator" if isinstance(law, ActuatorLaw) else law.name
            if len(set(group.targets)) != len(group.targets):
                twice = next(t for t in group.targets if group.targets.count(t) > 1)
                raise DesignError(
                    f"{law.targets.singular} '{twice}' is named twice in design group '{group.name}'"
                )
            for target in group.targets:
                if (role, target) in owner:
                    raise DesignError(
                        f"{law.targets.singular} '{target}' is in two design groups: "
                        f"'{owner[role, target]}' and '{group.name}'"
                    )
                owner[role, target] = group.name
        driven = [
            (gi, j) for gi, g in enumerate(groups) if isinstance(g.design_law, ActuatorLaw) for j in g.joints
        ]
        twice = sorted({j for _, j in driven} & set(fixed_joints))
        if twice or len(set(fixed_joints)) != len(fixed_joints):
            raise DesignError(
                f"fixed joints must be unique and in no actuator group, got {list(fixed_joints)}"
            )
        self.groups = tuple(groups)
        self.physical_actuators = physical_actuators
        self.fixed_joints = tuple(fixed_joints)
        self.costs = dict(costs or {})
        self.names = tuple(names)
        self.lower = np.array([g.lower for g in groups])
        self.upper = np.array([g.upper for g in groups])
        self.joints = tuple(j for _, j in driven) + self.fixed_joints
        # joint_group[j]: the column of the design vector that scales joint j; -1 for a fixed joint.
        self.joint_group = np.array([gi for gi, _ in driven] + [-1] * len(self.fixed_joints), dtype=int)

    @property
    def model_groups(self) -> tuple[tuple[int, DesignGroup], ...]:
        """(column, group) of every group whose law edits the model itself (ModelLaw), then of each catalog
        group's parts' masses on its joints' bodies (law part_mass, eacorl.design.part_mass)."""
        laws = [(gi, g) for gi, g in enumerate(self.groups) if isinstance(g.design_law, ModelLaw)]
        masses = [
            (gi, part_mass_group(g))
            for gi, g in enumerate(self.groups)
            if any(a.catalog is not None and a.catalog.gives("mass") for a in g.actuators)
        ]
        return tuple(laws + masses)

    @property
    def dim(self) -> int:
        return len(self.groups)

    @property
    def choices(self) -> tuple[int, ...]:
        """Per group, the number of parts it chooses between (its catalog's); 0: a continuous factor."""
        return tuple(len(g.catalog_factors) for g in self.groups)

    def original(self) -> np.ndarray:
        """The unmodified robot: every factor 1."""
        return np.ones(self.dim)

    def from_normalised(self, x: np.ndarray) -> np.ndarray:
        """Designs of points x in [0, 1]^G; a catalog group's factor is the part of x's bin (module doc)."""
        x = np.asarray(x, dtype=float)
        design = self.lower + x * (self.upper - self.lower)
        for gi, group in enumerate(self.groups):
            parts = np.asarray(group.catalog_factors)
            if len(parts):
                design[..., gi] = parts[
                    np.clip(np.floor(x[..., gi] * len(parts)).astype(int), 0, len(parts) - 1)
                ]
        return design

    def to_normalised(self, design: np.ndarray) -> np.ndarray:
        """Each factor as its fraction of its group's bounds (the report's distances); the inverse of
        from_normalised for continuous groups only (a catalog group's point is its part's bin)."""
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
        """Parse a design a user gives, 'D1,D2,...' (one factor per group, in order) or 'group=D,...' (every
        group named once): a catalog group's factor must be one of its parts, or 1 (the robot as built)."""
        design = self._read(text)
        for group, value in zip(self.groups, design, strict=True):
            if group.catalog_factors and group.part_index(value) is None and not same_factor(value, 1.0):
                parts = ", ".join(f"{f:.4g}" for f in group.catalog_factors)
                raise DesignError(
                    f"design factor '{group.name}' = {value:g} is no part of its catalog: its parts are the "
                    f"factors {parts} (or 1, the original)"
                )
        return design

    def _read(self, text: str) -> np.ndarray:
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
        """A design saved by group name (best.json, an oracle's optimum): any factor within the bounds."""
        return self._read(",".join(f"{k}={v}" for k, v in values.items()))

    def sample_uniform(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """n designs drawn uniformly over the whole space (PT-FT's universal pre-training)."""
        return self.from_normalised(rng.random((n, self.dim)))

    def joint_factors(self, designs: np.ndarray) -> np.ndarray:
        """[n, G] designs to [n, J] per-joint factors, joints in the order of `self.joints` (fixed: 1)."""
        designs = np.atleast_2d(designs)
        factors = np.ones((len(designs), len(self.joints)))
        scaled = self.joint_group >= 0
        factors[:, scaled] = designs[:, self.joint_group[scaled]]
        return factors

    def scaled_limits(
        self, designs: np.ndarray, torque: np.ndarray, velocity: np.ndarray, armature: np.ndarray
    ) -> ScaledLimits:
        """Apply each actuator law to the default joint figures ([J] arrays) for designs [n, G].

        Fixed joints keep their defaults (and no back-EMF damping: no group models their drive).
        """
        designs = np.atleast_2d(designs)
        factors = self.joint_factors(designs)
        shape = factors.shape
        out = {
            "torque": np.broadcast_to(torque, shape).copy(),
            "velocity": np.broadcast_to(velocity, shape).copy(),
            "armature": np.broadcast_to(armature, shape).copy(),
            "back_emf_damping": np.zeros(shape),
        }
        for gi, group in enumerate(self.groups):
            law = group.design_law
            if not isinstance(law, ActuatorLaw):
                continue
            cols = self.joint_group == gi
            part = law.scale_limits(
                torque[cols], velocity[cols], armature[cols], factors[:, cols], self.physical_actuators
            )
            for name, values in out.items():
                values[:, cols] = getattr(part, name)
        if self.physical_actuators:
            self._fit_parts_inertia(designs, out["armature"])
        return ScaledLimits(**out)

    def _fit_parts_inertia(self, designs: np.ndarray, armature: np.ndarray) -> None:
        """Where a design's part gives its reflected inertia, that is the armature of the joints it drives."""
        column = {joint: j for j, joint in enumerate(self.joints)}
        for gi, group in enumerate(self.groups):
            for act in group.actuators:
                if act.catalog is None or not act.catalog.gives("reflected_inertia"):
                    continue
                cols = [column[j] for j in act.joints]
                for n, factor in enumerate(designs[:, gi]):
                    part = act.part_at(factor)
                    if part is not None:
                        armature[n, cols] = part.reflected_inertia

    def with_costs(self, costs: Mapping[str, DesignCost]) -> DesignSpace:
        """The same space recording `costs` beside each design's fitness."""
        return DesignSpace(self.groups, self.physical_actuators, self.fixed_joints, costs)

    def cost_values(self, designs: np.ndarray) -> dict[str, np.ndarray]:
        """Each of the space's costs of designs [n, G] (or [G]): name -> [n]."""
        designs = np.atleast_2d(np.asarray(designs, dtype=float))
        return {
            name: np.asarray(cost.values(self, designs), dtype=float) for name, cost in self.costs.items()
        }

    def with_bounds(self, lower: float, upper: float) -> DesignSpace:
        """The same groups, the actuator-law (gear-ratio) ones with common bounds [lower, upper].

        A run's common bounds (design.bounds, the paper's [0.5, 4] gear factors) are no bounds of a link
        length or a mass: groups of other laws keep the design map's own.
        """
        groups = [
            dataclasses.replace(g, lower=float(lower), upper=float(upper))
            if isinstance(g.design_law, ActuatorLaw)
            else g
            for g in self.groups
        ]
        return DesignSpace(groups, self.physical_actuators, self.fixed_joints, self.costs)


def part_mass_group(group: DesignGroup) -> DesignGroup:
    """The model group of a catalog group's parts' masses: what each part adds to each joint's body."""
    weighed = [a for a in group.actuators if a.catalog is not None and a.catalog.gives("mass")]
    if any(not a.bodies for a in weighed):
        raise DesignError(
            f"design group '{group.name}': its parts' masses act on the bodies of its joints, which this "
            "space does not hold: load its design map with load_design_map, which reads them from the model"
        )
    bodies = list(dict.fromkeys(b for a in weighed for b in a.bodies))
    added = np.zeros((len(group.catalog_factors), len(bodies)))
    for act in weighed:
        original = act.part_at(1.0)
        assert original is not None and original.mass is not None  # DesignGroup checked both
        for k, factor in enumerate(group.catalog_factors):
            part = act.part_at(factor)
            assert part is not None and part.mass is not None
            for body in act.bodies:
                added[k, bodies.index(body)] += part.mass - original.mass
    options = PartMassOptions(group.catalog_factors, tuple(tuple(float(m) for m in row) for row in added))
    return DesignGroup(
        group.name, (), group.lower, group.upper, PART_MASS.name, bodies=tuple(bodies), options=options
    )


def _parse_factor(name: str, text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise DesignError(f"design factor '{name}' = '{text.strip()}' is not a number") from None
