"""Named groups of joints or bodies with bounds and a design law; CMA-ES's normalised space and the factors.

CMA-ES searches x in [0, 1]^G; a design is d = lower + x * (upper - lower) per group. With SPEC.md's bounds
[0.5, 4.0], the paper's initial mean theta0 = 0.2 is the factor 0.5 + 0.2 * 3.5 = 1.2, and sigma0 = 0.3 is
0.3 * 3.5 = 1.05 in factor units. Normalising keeps one sigma meaningful for every group whatever its bounds.

The design joints (`DesignSpace.joints`, the joints the policy drives) are the joints of the groups whose law
acts on actuators (gear_ratio), group by group, then the fixed joints: driven, but scaled by no group.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from eacorl.design.errors import DesignError
from eacorl.design.laws import ActuatorLaw, DesignLaw, LawOptions, ModelLaw, ScaledLimits, Targets, get_law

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
    """One design factor: the joints or bodies it acts on (which of the two: its law's `targets`)."""

    name: str
    joints: tuple[str, ...]
    lower: float
    upper: float
    law: str = "gear_ratio"
    actuators: tuple[HardwareActuator, ...] = ()  # an actuator law's original drives in hardware units
    bodies: tuple[str, ...] = ()
    options: LawOptions | None = None  # the law's own settings; None: its defaults

    def __post_init__(self) -> None:
        where = f"design group '{self.name}'"
        try:
            law = get_law(self.law)
        except DesignError as err:
            raise DesignError(f"{where}: {err}") from None
        named = {target.value: getattr(self, target.value) for target in Targets}
        key = law.targets.value
        if not named[key]:
            raise DesignError(f"{where} has no {key} (law {self.law} acts on {key})")
        stray = [k for k, v in named.items() if v and k != key]
        if stray:
            raise DesignError(f"{where}: law {self.law} acts on {key}; it takes no {stray[0]}")
        if not (math.isfinite(self.lower) and math.isfinite(self.upper) and 0.0 < self.lower < self.upper):
            raise DesignError(f"{where}: bounds [{self.lower}, {self.upper}] must satisfy 0 < lower < upper")
        if self.options is None:
            object.__setattr__(self, "options", law.parse_options({}, where))
        elif type(self.options) is not law.options_type:
            raise DesignError(f"{where}: options {self.options!r} are not law {self.law}'s")
        if self.actuators and not isinstance(law, ActuatorLaw):
            raise DesignError(f"{where}: law {self.law} drives no actuators; it takes no 'actuators'")
        for act in self.actuators:
            if act.kind not in ACTUATOR_KINDS:
                raise DesignError(
                    f"{where}, actuator '{act.name}': kind '{act.kind}' is not one of {list(ACTUATOR_KINDS)}"
                )
            if not (math.isfinite(act.original) and act.original > 0):
                raise DesignError(f"actuator '{act.name}': original value {act.original} must be positive")
            stray_joints = set(act.joints) - set(self.joints)
            if stray_joints:
                raise DesignError(
                    f"actuator '{act.name}' names joints {sorted(stray_joints)} that are not in group "
                    f"'{self.name}'"
                )

    @property
    def design_law(self) -> DesignLaw:
        return get_law(self.law)

    @property
    def targets(self) -> tuple[str, ...]:
        """The joints or bodies the group acts on."""
        return getattr(self, self.design_law.targets.value)


class DesignSpace:
    """An ordered list of design groups; a design is one factor per group, an array [G] (or [n, G]).

    fixed_joints: design joints the policy drives that no group scales (their limits stay the defaults).
    """

    def __init__(
        self,
        groups: Sequence[DesignGroup],
        physical_actuators: bool = False,
        fixed_joints: Sequence[str] = (),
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
        self.names = tuple(names)
        self.lower = np.array([g.lower for g in groups])
        self.upper = np.array([g.upper for g in groups])
        self.joints = tuple(j for _, j in driven) + self.fixed_joints
        # joint_group[j]: the column of the design vector that scales joint j; -1 for a fixed joint.
        self.joint_group = np.array([gi for gi, _ in driven] + [-1] * len(self.fixed_joints), dtype=int)

    @property
    def model_groups(self) -> tuple[tuple[int, DesignGroup], ...]:
        """(column, group) of every group whose law edits the model itself (ModelLaw)."""
        return tuple((gi, g) for gi, g in enumerate(self.groups) if isinstance(g.design_law, ModelLaw))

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
            for field, values in out.items():
                values[:, cols] = getattr(part, field)
        return ScaledLimits(**out)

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
        return DesignSpace(groups, self.physical_actuators, self.fixed_joints)


def _parse_factor(name: str, text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise DesignError(f"design factor '{name}' = '{text.strip()}' is not a number") from None
