"""Design laws: what a group's design factor d does to the robot, as objects registered by name.

A design map group names its law (`law: gear_ratio`, the default). The law says what the group names
(joints or bodies) and which other keys it takes, what the factor means physically and in which units
(its hardware values), and how a design changes the simulated model. There are two kinds:

- an ActuatorLaw (gear_ratio) scales the torque and velocity limits of its joints' actuators; its joints
  are design joints the policy drives, and BatchedSim writes the limits into each design's model copy;
- a ModelLaw returns a ModelEdit of the model: fields written into each design's copy (mass, stiffness: no
  compile), or an MjSpec edit compiled once per design (link_length: the geometry changes).

Shipped laws (entry points of eacorl's pyproject.toml, imported on first use, so that reading a gear-ratio
map never imports the geometry code): gear_ratio, link_length, mass, stiffness. Another package adds its own
with `register_law(MyLaw())` at import or, to be found again in a fresh process from a saved design map,
under the entry point group `eacorl.design_laws` (name: the law's name; value: 'module:attribute' of the
law object). A design map may also name a law by its import path, `law: my_package.laws:SPRING`.

A DesignGroup (one factor: its targets, bounds and law) is defined here beside the laws, because each is
the other's: a group is checked by its law, and a law's methods read a group. The law's protocol is public
API (eacorl.utils.protocols.API_VERSION).
"""

from __future__ import annotations

import math
import re
from abc import ABC, abstractmethod
from collections.abc import Mapping
from dataclasses import dataclass, field
from enum import Enum
from typing import Any

import mujoco
import numpy as np

from eacorl.design.catalog import same_factor
from eacorl.design.errors import DesignError
from eacorl.design.quantities import ACTUATOR_KINDS, HARDWARE_KINDS, HardwareActuator, HardwareValue
from eacorl.utils.registry import Registry, is_import_path

_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


class Targets(Enum):
    """What the groups of a law name in the model; the value is the design map key that lists them."""

    JOINTS = "joints"
    BODIES = "bodies"

    @property
    def singular(self) -> str:
        return {Targets.JOINTS: "joint", Targets.BODIES: "body"}[self]


@dataclass(frozen=True)
class LawOptions:
    """A law's own settings of one group: the keys of a group beyond name, bounds, law and its targets,
    and the model's figures the law reads when the design map is loaded (a law subclasses this)."""


@dataclass(frozen=True)
class ScaledLimits:
    """Per-joint actuator figures of a batch of designs, each array [n_designs, n_joints]."""

    torque: np.ndarray  # tau_max: the torque limit, the motor's torque at rest
    velocity: np.ndarray  # qdot_max: the speed limit, the motor's no-load speed
    armature: np.ndarray  # the rotor's reflected inertia where the actuator model's rotor acts
    back_emf_damping: np.ndarray  # slope tau_max / qdot_max of the motor's torque-speed line, or 0


class ModelEdit:
    """How one group's factor changes a design's model; Robot.design_model applies it.

    compiles: the law changes geometry that only the compiler propagates (body frames, inertias from geoms):
    edit_spec edits a copy of the robot's MjSpec, compiled once per design. Otherwise write_model writes the
    fields into the design's copy of the compiled model; set_const: the fields feed constants that only
    mj_setConst derives (masses: subtree masses, dof_M0, the solver's inverse weights).
    """

    compiles = False
    set_const = False

    def edit_spec(self, spec: mujoco.MjSpec, factor: float) -> None:
        """Change a copy of the robot's spec for `factor` (only when `compiles`)."""

    def write_model(self, model: mujoco.MjModel, factor: float) -> None:
        """Change the design's model fields for `factor` (after the compile, if any)."""


class DesignLaw(ABC):
    """A law: what one factor per group means. Subclass ActuatorLaw or ModelLaw, not this; register an
    instance (register_law, or the entry point group eacorl.design_laws).

    Attributes:
        name: The name a design map's `law:` selects it by: an identifier.
        targets: What its groups name in the model (joints or bodies).
        meaning: One line: what the factor d changes, and how, with units.
        option_keys: Design map keys of a group beyond name, bounds, law and its targets.
        options_type: The LawOptions subclass of a group's own settings (parse_options builds one).
        reads_model: Whether load_design_map binds its groups to the model file (bind).
    """

    name: str
    targets: Targets
    meaning: str
    option_keys: frozenset[str] = frozenset()
    options_type: type[LawOptions] = LawOptions
    reads_model: bool = False

    def parse_options(self, raw: Mapping[str, Any], where: str) -> LawOptions:
        """The law's options of a group from its design map entry (keys already checked)."""
        return self.options_type()

    def bind(self, group: DesignGroup, spec: mujoco.MjSpec, model: mujoco.MjModel, where: str) -> LawOptions:
        """Check the group's targets against a model; return its options with the model's figures."""
        return group.options

    @abstractmethod
    def hardware_values(self, group: DesignGroup, factor: float) -> list[HardwareValue]:
        """The group's hardware items at `factor` (eacorl gears, best.json, the report)."""


class ActuatorLaw(DesignLaw):
    """A law on the actuators of its joints: they are design joints, with limits scaled per design."""

    targets = Targets.JOINTS

    @abstractmethod
    def scale_limits(
        self,
        torque: np.ndarray,
        velocity: np.ndarray,
        armature: np.ndarray,
        factor: np.ndarray,
        physical: bool,
    ) -> ScaledLimits:
        """Default figures [J] of the group's joints and factors [n, J] -> scaled figures [n, J]; `physical`:
        the actuator model's rotor acts (ActuatorModel.rotor: the motor and physical models)."""


class ModelLaw(DesignLaw):
    """A law on the model itself (bodies, joints); its groups add no design joints."""

    @abstractmethod
    def prepare(
        self, group: DesignGroup, spec: mujoco.MjSpec, model: mujoco.MjModel, where: str
    ) -> ModelEdit:
        """The group's edit, from the robot's final spec and its compiled model (factor 1)."""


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
    # The factors its actuators' catalogs offer, ascending (the factors every catalog has a part of); ()
    # without a catalog: any factor within the bounds.
    catalog_factors: tuple[float, ...] = field(init=False, default=())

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
        object.__setattr__(self, "catalog_factors", self._catalog_factors(where))

    def _catalog_factors(self, where: str) -> tuple[float, ...]:
        listed = [a for a in self.actuators if a.catalog is not None]
        for act in listed:
            _check_catalog(act, self.lower, self.upper, f"{where}, actuator '{act.name}'")
        if not listed:
            return ()
        first, others = listed[0], listed[1:]
        factors = sorted(first.part_factor(p) for p in first.catalog.parts)
        shared = tuple(f for f in factors if all(a.part_at(f) is not None for a in others))
        if not shared:
            offers = "; ".join(
                f"'{a.name}' {', '.join(f'{a.part_factor(p):.4g}' for p in a.catalog.parts)}" for a in listed
            )
            raise DesignError(f"{where}: its actuators' catalogs share no factor (offered: {offers})")
        return shared

    def part_index(self, factor: float) -> int | None:
        """Which of `catalog_factors` `factor` is; None: none (or no catalog)."""
        return next((k for k, f in enumerate(self.catalog_factors) if same_factor(f, factor)), None)

    @property
    def design_law(self) -> DesignLaw:
        return get_law(self.law)

    @property
    def targets(self) -> tuple[str, ...]:
        """The joints or bodies the group acts on."""
        return getattr(self, self.design_law.targets.value)


def _check_catalog(act: HardwareActuator, lower: float, upper: float, where: str) -> None:
    """An actuator's parts within its group's bounds; the figures that act on the motion of all or none."""
    assert act.catalog is not None
    for part in act.catalog.parts:
        factor = act.part_factor(part)
        if not lower <= factor <= upper:
            raise DesignError(
                f"{where}: part '{part.name}' is the factor {factor:.4g}, outside the group's bounds "
                f"[{lower:g}, {upper:g}]"
            )
    for figure in ("mass", "reflected_inertia"):
        lacking = act.catalog.lacking(figure)
        if lacking is not None and any(getattr(p, figure) is not None for p in act.catalog.parts):
            raise DesignError(
                f"{where}: part '{lacking.name}' gives no {figure} and others do; a part's {figure} acts on "
                "the motion: give every part's, or none"
            )
    if act.catalog.gives("mass") and act.part_at(1.0) is None:
        original = HARDWARE_KINDS[act.kind].pattern.format(act.original)
        raise DesignError(
            f"{where}: its parts give masses, which act as their difference from the original part's (the "
            f"model holds that one): list the original ({original}) with its mass"
        )


def _is_law(target: Any) -> bool:
    return isinstance(target, ActuatorLaw | ModelLaw)


LAWS: Registry[DesignLaw] = Registry(
    "eacorl.design_laws",
    field="law",
    kind="design law",
    expected="an ActuatorLaw or ModelLaw instance",
    accepts=_is_law,
    error=DesignError,
    name_pattern=_NAME,
)


def register_law(law: DesignLaw) -> DesignLaw:
    """Make `law` known by its name (a package calls this at import); returns it, so it can decorate."""
    if not _is_law(law):
        raise DesignError(f"a design law must be an ActuatorLaw or a ModelLaw instance, got {law!r}")
    return LAWS.register(getattr(law, "name", None), law)


def known_laws() -> list[str]:
    return LAWS.names()


def get_law(name: str) -> DesignLaw:
    """A law by its registered name, an entry point name or an import path 'module:attribute'."""
    law = LAWS.get(name)
    if not is_import_path(name) and law.name != name:
        raise DesignError(f"design law '{name}' names itself '{law.name}'")
    return law


def body_id(model: mujoco.MjModel, name: str, where: str) -> int:
    """The id of body `name` in a compiled model; a DesignError naming it and the model's bodies if none."""
    found = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)
    if found <= 0:  # 0 is the world, which no law can change
        bodies = [model.body(i).name for i in range(1, model.nbody)]
        raise DesignError(f"{where}: body '{name}' is not in the model; its bodies: {', '.join(bodies)}")
    return found


def joint_id(model: mujoco.MjModel, name: str, where: str) -> int:
    """The id of joint `name` in a compiled model; a DesignError naming it and the model's joints if none."""
    found = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
    if found < 0:
        joints = [model.joint(i).name for i in range(model.njnt)]
        raise DesignError(f"{where}: joint '{name}' is not in the model; its joints: {', '.join(joints)}")
    return found


def bound_figures(group: DesignGroup, figures: tuple[Any, ...]) -> tuple[Any, ...]:
    """A group's figures read from its model (ModelLaw.bind); a group built without its model has none."""
    if not figures:
        raise DesignError(
            f"design group '{group.name}' (law {group.law}) holds no figures of its model: "
            "load its design map with load_design_map, which reads them"
        )
    return figures
