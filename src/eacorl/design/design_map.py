"""Design maps: the YAML file that makes any robot co-designable.

A design map names the robot's model file, its design groups (each with its law, bounds and what it acts
on), each design joint's default torque and velocity limits and the PD gains of its position/velocity-target
controller, and whether the model's own actuators on the design joints are used or replaced
(eacorl.design.actuators). `eacorl inspect` checks one against its model.

    model: robot.xml                  # MJCF, or URDF that MuJoCo loads; relative to this file, or
                                      # package:path/in/it, a file of an installed Python package
    model_actuators: replace          # or use: the model's own motors / position actuators
    groups:
      - {name: knee, law: gear_ratio, joints: [knee_l, knee_r], bounds: [0.5, 4.0],
         actuators: [{name: knee drive, kind: rotational, original: 100, joints: [knee_l, knee_r],
                      catalog: {series: CSF-2UH, parts: [{ratio: 50}, {ratio: 100}, {ratio: 160}]}}]}
      - {name: shank, law: link_length, bodies: [shank_l, shank_r], bounds: [0.8, 1.25]}  # axis: [0, 0, -1]
      - {name: load, law: mass, bodies: [torso], bounds: [0.5, 2.0]}
      - {name: spring, law: stiffness, joints: [knee_l, knee_r], stiffness: 20.0, bounds: [0.1, 2.0]}
    limits:                           # every design joint: the policy drives these
      knee_l: {torque: 100, velocity: 8}
      hip_l: {torque: 150, velocity: 6}   # in no gear group: a fixed joint, driven at factor 1
    pd_gains:
      knee_l: {kp: 300, kd: 10}

An actuator's optional `catalog` lists the parts that exist (eacorl.design.catalog): its group is then
searched over them. A shipped robot may ship other maps beside its own: `rh5/catalog` names
robots/rh5/design_map_catalog.yaml.

The design joints are the joints of the gear-ratio groups and every other joint `limits` names. With
`model_actuators: use`, a figure the model's actuator gives (torque, kp, kd) is left out here; velocity
limits are always given. With the default actuator model (`motor`) a joint's torque is its drive's torque at
rest and its velocity the drive's no-load speed (eacorl.design.actuators.ActuatorModel).
"""

from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Sequence
from dataclasses import dataclass, replace
from importlib import resources
from pathlib import Path

import mujoco
import numpy as np
import yaml

from eacorl.config.schema import RunCfg
from eacorl.design.actuators import DEFAULT_ACTUATOR_MODEL, actuator_mode, get_actuator_model
from eacorl.design.catalog import is_finite_number, parse_catalog
from eacorl.design.costs import cost_class
from eacorl.design.design_space import (
    DesignError,
    DesignGroup,
    DesignSpace,
    HardwareActuator,
    part_mass_group,
)
from eacorl.design.laws import ActuatorLaw, Targets, get_law, joint_id
from eacorl.design.model_file import bake_total_mass, compile_spec, load_spec

_TOP_KEYS = {"model", "model_actuators", "groups", "limits", "pd_gains"}
_GROUP_KEYS = {"name", "bounds", "law"}
_ACTUATOR_KEYS = {"name", "kind", "original", "joints"}
_CATALOG = "catalog"


@dataclass(frozen=True)
class DesignMap:
    path: Path
    model_path: Path
    space: DesignSpace
    # [J] per design joint, in space.joints order; NaN: the model's actuator gives it (model_actuators: use)
    torque: np.ndarray  # default torque limit (N·m)
    velocity: np.ndarray  # default velocity limit (rad/s)
    kp: np.ndarray  # PD stiffness (N·m/rad)
    kd: np.ndarray  # PD damping (N·m·s/rad)
    model_actuators: str = "replace"  # eacorl.design.actuators.ACTUATOR_MODES
    actuator_model: str = DEFAULT_ACTUATOR_MODEL  # how the limits act: eacorl.design.actuators.ActuatorModel
    # Multiplies every default torque limit (`torque`, or the model's actuator's) where the robot is built:
    # tau_max(d) = torque_limit_scale * tau_default * d (the run's design.torque_limit_scale).
    torque_limit_scale: float = 1.0
    # Playback's actuator demand: a sensor of each limited design joint's stop torque (eacorl.envs.robot).
    # Off in training, where nothing reads them: 17 on RH5 cost ~7 % of its physics step.
    stop_sensors: bool = False

    def __post_init__(self) -> None:
        if not (is_finite_number(self.torque_limit_scale) and self.torque_limit_scale > 0):
            raise DesignError(
                f"design map '{self.path}': torque_limit_scale = {self.torque_limit_scale!r} must be a "
                "positive number"
            )


def shipped_robot(name: str) -> Path:
    """The design map of a robot shipped with eacorl: 'rh5' its own, 'rh5/catalog' design_map_catalog.yaml
    beside it."""
    robot, _, variant = name.partition("/")
    file = f"design_map_{variant}.yaml" if variant else "design_map.yaml"
    return Path(str(resources.files("eacorl.robots") / robot / file))


def resolve_design_map(name_or_path: str) -> Path:
    """A design map by reference: a .yaml file, `package:path.yaml` inside an installed package (what a
    task of a package names, so that its runs' config.yaml holds no path of one installation), or a robot
    shipped with eacorl by name."""
    inside = package_file(name_or_path, f"design map '{name_or_path}'")
    if inside is not None:
        return inside
    path = Path(name_or_path)
    if path.suffix in (".yaml", ".yml"):
        return path
    shipped = shipped_robot(name_or_path)
    if not shipped.is_file():
        raise DesignError(
            f"'{name_or_path}' is neither a design map file (.yaml), nor package:path.yaml, nor a robot "
            "shipped with eacorl"
        )
    return shipped


_PACKAGE_FILE = re.compile(r"([A-Za-z_][\w.]*):(?![\\/])(.+)")  # gymnasium:envs/..., not C:/ or C:\\


def package_file(reference: str, what: str) -> Path | None:
    """The file of `package:path` inside an installed Python package (None: not such a reference, e.g. a
    plain or Windows path). Read from the installation, never downloaded."""
    found = _PACKAGE_FILE.fullmatch(reference)
    if found is None or len(found[1]) == 1:  # one letter: a Windows drive
        return None
    package, inside = found[1], found[2]
    try:
        root = resources.files(package)
    except ModuleNotFoundError:
        raise DesignError(f"{what}: package '{package}' is not installed (pip install {package})") from None
    return Path(str(root / inside))


def _model_path(folder: Path, model_file: str, where: str) -> Path:
    """A map's model file: relative to the map's folder, or `package:path` inside an installed package (a
    stock model a package ships, such as Gymnasium's MuJoCo assets)."""
    inside = package_file(model_file, f"{where}: model '{model_file}'")
    return folder / model_file if inside is None else inside


def load_design_map(
    name_or_path: str, model: str | None = None, actuator_model: str = DEFAULT_ACTUATOR_MODEL
) -> DesignMap:
    """Read and validate a design map; `model` overrides the map's own model file, `actuator_model` says
    how the design's limits act (eacorl.design.actuators.ActuatorModel: limits, physical, motor).

    Groups whose law reads the model (link_length, mass, stiffness) are checked against the model file and
    take their hardware figures from it (lengths, masses); a gear-ratio map is read without the model.
    """
    path = resolve_design_map(name_or_path)
    if not path.is_file():
        raise DesignError(f"design map '{path}' does not exist")
    try:
        raw = yaml.safe_load(path.read_text())
    except yaml.YAMLError as err:
        raise DesignError(f"design map '{path}' is not valid YAML: {' '.join(str(err).split())}") from None
    except (OSError, UnicodeDecodeError) as err:
        raise DesignError(f"design map '{path}' cannot be read: {err}") from None
    where = f"design map '{path}'"
    limits_model = get_actuator_model(actuator_model, where)
    if not isinstance(raw, dict):
        raise DesignError(f"{where}: expected a mapping with keys {sorted(_TOP_KEYS)}")
    mode = actuator_mode(str(raw.get("model_actuators", "replace")), where)
    # Where the model's own actuators give the figures, their gains may stand for the whole pd_gains.
    from_model = mode.figures_from_model
    _check_keys(
        raw, _TOP_KEYS, where, required={"groups", "limits"} | (set() if from_model else {"pd_gains"})
    )
    model_file = model or raw.get("model")
    if not model_file:
        raise DesignError(f"{where}: no 'model' file given (in the map or with --model)")
    model_path = Path(model_file) if model else _model_path(path.parent, str(model_file), where)
    if not isinstance(raw["groups"], list):
        raise DesignError(f"{where}: 'groups' must be a list of groups")
    if not isinstance(raw["limits"], dict) or not raw["limits"]:
        raise DesignError(f"{where}: 'limits' must map each design joint to {{torque, velocity}}")
    groups = [_group(g, where) for g in raw["groups"]]
    driven = {j for g in groups if isinstance(g.design_law, ActuatorLaw) for j in g.joints}
    fixed = [str(j) for j in raw["limits"] if j not in driven]
    try:
        space = DesignSpace(groups, limits_model.rotor, fixed)
    except DesignError as err:
        raise DesignError(f"{where}: {err}") from None
    weighed = any(a.catalog is not None and a.catalog.gives("mass") for g in groups for a in g.actuators)
    if weighed or any(g.design_law.reads_model for g in groups):
        space = _bind(space, model_path, where)
    optional = {"torque", "kp", "kd"} if from_model else set()
    torque, velocity = _per_joint(
        raw["limits"], space, ("torque", "velocity"), f"{where}, limits", True, optional
    )
    kp, kd = _per_joint(raw.get("pd_gains", {}), space, ("kp", "kd"), f"{where}, pd_gains", False, optional)
    return DesignMap(path, model_path, space, torque, velocity, kp, kd, mode.name, limits_model.name)


def _bind(space: DesignSpace, model_path: Path, where: str) -> DesignSpace:
    """The space with its model-reading groups checked against the model file and given its figures, and
    its catalogs' parts' masses given the bodies they join."""
    spec = load_spec(model_path)
    bake_total_mass(spec)  # as the robot does: the figures are those of the model it simulates
    model = compile_spec(spec, f"model file '{model_path}'")
    groups = [
        dataclasses.replace(g, options=g.design_law.bind(g, spec, model, f"{where}, group '{g.name}'"))
        if g.design_law.reads_model
        else _bind_part_masses(g, model, f"{where}, group '{g.name}'")
        for g in space.groups
    ]
    return DesignSpace(groups, space.physical_actuators, space.fixed_joints)


def _bind_part_masses(group: DesignGroup, model: mujoco.MjModel, where: str) -> DesignGroup:
    """The group with the bodies its parts' masses join (each joint's), none of them left without mass."""
    weighed = [a for a in group.actuators if a.catalog is not None and a.catalog.gives("mass")]
    if not weighed:
        return group
    actuators = tuple(
        dataclasses.replace(
            a, bodies=tuple(model.body(model.jnt_bodyid[joint_id(model, j, where)]).name for j in a.joints)
        )
        if a in weighed
        else a
        for a in group.actuators
    )
    bound = dataclasses.replace(group, actuators=actuators)
    masses = part_mass_group(bound)
    added = np.array(masses.options.added)  # [part, body]
    for b, body in enumerate(masses.bodies):
        k = int(np.argmin(added[:, b]))
        left = float(model.body(body).mass[0]) + added[k, b]
        if left <= 0:
            parts = ", ".join(f"'{a.part_at(bound.catalog_factors[k]).name}'" for a in weighed)
            raise DesignError(
                f"{where}: part {parts} leaves body '{body}' {left:g} kg: lighter than the original part by "
                "more than the body's mass"
            )
    return bound


def _check_keys(raw: dict, allowed: set[str], where: str, required: set[str]) -> None:
    unknown = set(raw) - allowed
    if unknown:
        raise DesignError(f"{where}: unknown keys {sorted(unknown, key=str)}; allowed: {sorted(allowed)}")
    missing = required - set(raw)
    if missing:
        raise DesignError(f"{where}: missing keys {sorted(missing)}")


def _names(raw: object, key: str, where: str) -> tuple[str, ...]:
    if not (isinstance(raw, list) and all(isinstance(n, str) for n in raw)):
        raise DesignError(f"{where}: '{key}' must be a list of names, got {raw!r}")
    return tuple(raw)


def _group(raw: object, where: str) -> DesignGroup:
    if not isinstance(raw, dict):
        raise DesignError(f"{where}: each group must be a mapping, got {raw!r}")
    name = str(raw.get("name", "?"))
    at = f"{where}, group '{name}'"
    try:
        law = get_law(str(raw.get("law", "gear_ratio")))
    except DesignError as err:
        raise DesignError(f"{at}: {err}") from None
    target = law.targets.value
    allowed = (
        _GROUP_KEYS | {target} | law.option_keys | ({"actuators"} if isinstance(law, ActuatorLaw) else set())
    )
    _check_keys(raw, allowed, f"{at} (law {law.name})", required={"name", target, "bounds"})
    bounds = raw["bounds"]
    if not (
        isinstance(bounds, list) and len(bounds) == 2 and all(isinstance(b, int | float) for b in bounds)
    ):
        raise DesignError(f"{at}: bounds must be [lower, upper], got {bounds!r}")
    actuators = []
    listed = raw.get("actuators", [])
    if not isinstance(listed, list):
        raise DesignError(f"{at}: 'actuators' must be a list of actuators, got {listed!r}")
    for act in listed:
        if not isinstance(act, dict):
            raise DesignError(f"{at}: each actuator must be a mapping with keys {sorted(_ACTUATOR_KEYS)}")
        _check_keys(act, _ACTUATOR_KEYS | {_CATALOG}, f"{at}, actuator", required=_ACTUATOR_KEYS)
        act_at = f"{at}, actuator '{act['name']}'"
        if not (is_finite_number(act["original"]) and act["original"] > 0):
            raise DesignError(f"{act_at}: original = {act['original']!r} must be a positive number")
        catalog = parse_catalog(act[_CATALOG], str(act["kind"]), act_at) if _CATALOG in act else None
        joints = _names(act["joints"], "joints", act_at)
        actuators.append(
            HardwareActuator(str(act["name"]), str(act["kind"]), float(act["original"]), joints, catalog)
        )
    targets = {t.value: () for t in Targets}
    targets[target] = _names(raw[target], target, at)
    try:
        return DesignGroup(
            name,
            targets["joints"],
            float(bounds[0]),
            float(bounds[1]),
            str(raw.get("law", "gear_ratio")),
            tuple(actuators),
            targets["bodies"],
            law.parse_options(raw, at),
        )
    except DesignError as err:
        raise DesignError(f"{where}: {err}") from None


def _per_joint(
    raw: object,
    space: DesignSpace,
    fields: tuple[str, str],
    where: str,
    positive: bool,
    optional: set[str],
) -> tuple[np.ndarray, ...]:
    """Columns [J] of `fields` for every design joint; an optional field left out is NaN."""
    if not isinstance(raw, dict):
        raise DesignError(f"{where}: expected a mapping joint -> {{{', '.join(fields)}}}")
    stray = set(raw) - set(space.joints)
    if stray:
        raise DesignError(
            f"{where}: joints {sorted(stray, key=str)} are in no design group and have no limits"
        )
    columns = []
    for field in fields:
        values = []
        for joint in space.joints:
            entry = raw.get(joint, {})
            if not isinstance(entry, dict):
                raise DesignError(f"{where}: joint '{joint}' must map to {{{', '.join(fields)}}}")
            if field not in entry:
                if field not in optional:
                    raise DesignError(f"{where}: joint '{joint}' has no '{field}'")
                values.append(math.nan)
                continue
            value = entry[field]
            valid = is_finite_number(value) and (value > 0 or (not positive and value == 0))
            if not valid:
                sign = "positive" if positive else "non-negative"
                raise DesignError(f"{where}: joint '{joint}' {field} = {value!r} must be a {sign} number")
            values.append(float(value))
        columns.append(np.array(values))
    return tuple(columns)


def design_map_for(
    robot: str,
    bounds: tuple[float, float] | None,
    actuator_model: str,
    costs: Sequence[str] = (),
    torque_limit_scale: float = 1.0,
) -> DesignMap:
    """The design map of a run: the robot's map with the run's common bounds, actuator model, costs
    (registered names, eacorl.design.costs, each checked to find the figures it needs in the map) and scale
    of its default torque limits."""
    design_map = load_design_map(robot, actuator_model=actuator_model)
    space = design_map.space
    if bounds is not None:
        try:
            space = space.with_bounds(*bounds)
        except DesignError as err:
            raise DesignError(
                f"design map '{design_map.path}' with design.bounds [{bounds[0]:g}, {bounds[1]:g}]: {err}"
            ) from None
    named = {name: cost_class(name)() for name in costs}
    for name, cost in named.items():
        cost.check(space, f"design.costs: cost '{name}', design map '{design_map.path}'")
    return replace(design_map, space=space.with_costs(named), torque_limit_scale=torque_limit_scale)


def design_map_of(cfg: RunCfg) -> DesignMap:
    """The design map a run's config selects: its robot, with the config's bounds, actuator model, costs
    and torque-limit scale."""
    design = cfg.design
    return design_map_for(
        design.robot, design.bounds, design.actuator_model, design.costs, design.torque_limit_scale
    )
