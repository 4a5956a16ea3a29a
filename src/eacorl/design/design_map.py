"""Design maps: the YAML file that makes any robot co-designable.

A design map names the robot's model file, its design groups (each with its law, bounds and what it acts
on), each design joint's default torque and velocity limits and the PD gains of its position/velocity-target
controller, and whether the model's own actuators on the design joints are used or replaced
(eacorl.design.actuators). `eacorl inspect` checks one against its model.

    model: robot.xml                  # MJCF, or URDF that MuJoCo loads; relative to this file
    model_actuators: replace          # or use: the model's own motors / position actuators
    groups:
      - {name: knee, law: gear_ratio, joints: [knee_l, knee_r], bounds: [0.5, 4.0],
         actuators: [{name: knee drive, kind: rotational, original: 100, joints: [knee_l, knee_r]}]}
      - {name: shank, law: link_length, bodies: [shank_l, shank_r], bounds: [0.8, 1.25]}  # axis: [0, 0, -1]
      - {name: load, law: mass, bodies: [torso], bounds: [0.5, 2.0]}
      - {name: spring, law: stiffness, joints: [knee_l, knee_r], stiffness: 20.0, bounds: [0.1, 2.0]}
    limits:                           # every design joint: the policy drives these
      knee_l: {torque: 100, velocity: 8}
      hip_l: {torque: 150, velocity: 6}   # in no gear group: a fixed joint, driven at factor 1
    pd_gains:
      knee_l: {kp: 300, kd: 10}

The design joints are the joints of the gear-ratio groups and every other joint `limits` names. With
`model_actuators: use`, a figure the model's actuator gives (torque, kp, kd) is left out here; velocity
limits are always given.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, replace
from importlib import resources
from pathlib import Path

import numpy as np
import yaml

from eacorl.design.actuators import actuator_mode
from eacorl.design.design_space import DesignError, DesignGroup, DesignSpace, HardwareActuator
from eacorl.design.laws import ActuatorLaw, Targets, get_law
from eacorl.design.model_file import bake_total_mass, compile_spec, load_spec

_TOP_KEYS = {"model", "model_actuators", "groups", "limits", "pd_gains"}
_GROUP_KEYS = {"name", "bounds", "law"}
_ACTUATOR_KEYS = {"name", "kind", "original", "joints"}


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


def shipped_robot(name: str) -> Path:
    """The design map of a robot shipped with eacorl (e.g. 'rh5')."""
    return Path(str(resources.files("eacorl.robots") / name / "design_map.yaml"))


def resolve_design_map(name_or_path: str) -> Path:
    path = Path(name_or_path)
    if path.suffix in (".yaml", ".yml"):
        return path
    shipped = shipped_robot(name_or_path)
    if not shipped.is_file():
        raise DesignError(
            f"'{name_or_path}' is neither a design map file (.yaml) nor a robot shipped with eacorl"
        )
    return shipped


def load_design_map(
    name_or_path: str, model: str | None = None, physical_actuators: bool = False
) -> DesignMap:
    """Read and validate a design map; `model` overrides the map's own model file.

    Groups whose law reads the model (link_length, mass, stiffness) are checked against the model file and
    take their hardware figures from it (lengths, masses); a gear-ratio map is read without the model.
    """
    path = resolve_design_map(name_or_path)
    if not path.is_file():
        raise DesignError(f"design map '{path}' does not exist")
    try:
        raw = yaml.safe_load(path.read_text())
    except yaml.YAMLError as err:
        raise DesignError(f"design map '{path}' is not valid YAML: {err}") from None
    where = f"design map '{path}'"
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
    model_path = Path(model_file) if model else path.parent / model_file
    if not isinstance(raw["groups"], list):
        raise DesignError(f"{where}: 'groups' must be a list of groups")
    if not isinstance(raw["limits"], dict) or not raw["limits"]:
        raise DesignError(f"{where}: 'limits' must map each design joint to {{torque, velocity}}")
    groups = [_group(g, where) for g in raw["groups"]]
    driven = {j for g in groups if isinstance(g.design_law, ActuatorLaw) for j in g.joints}
    fixed = [str(j) for j in raw["limits"] if j not in driven]
    space = DesignSpace(groups, physical_actuators, fixed)
    if any(g.design_law.reads_model for g in groups):
        space = _bind(space, model_path, where)
    optional = {"torque", "kp", "kd"} if from_model else set()
    torque, velocity = _per_joint(
        raw["limits"], space, ("torque", "velocity"), f"{where}, limits", True, optional
    )
    kp, kd = _per_joint(raw.get("pd_gains", {}), space, ("kp", "kd"), f"{where}, pd_gains", False, optional)
    return DesignMap(path, model_path, space, torque, velocity, kp, kd, mode.name)


def _bind(space: DesignSpace, model_path: Path, where: str) -> DesignSpace:
    """The space with its model-reading groups checked against the model file and given its figures."""
    spec = load_spec(model_path)
    bake_total_mass(spec)  # as the robot does: the figures are those of the model it simulates
    model = compile_spec(spec, f"model file '{model_path}'")
    groups = [
        dataclasses.replace(g, options=g.design_law.bind(g, spec, model, f"{where}, group '{g.name}'"))
        if g.design_law.reads_model
        else g
        for g in space.groups
    ]
    return DesignSpace(groups, space.physical_actuators, space.fixed_joints)


def _check_keys(raw: dict, allowed: set[str], where: str, required: set[str]) -> None:
    unknown = set(raw) - allowed
    if unknown:
        raise DesignError(f"{where}: unknown keys {sorted(unknown)}; allowed: {sorted(allowed)}")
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
    for act in raw.get("actuators", []):
        _check_keys(act, _ACTUATOR_KEYS, f"{at}, actuator", required=_ACTUATOR_KEYS)
        actuators.append(
            HardwareActuator(str(act["name"]), str(act["kind"]), float(act["original"]), tuple(act["joints"]))
        )
    targets = {t.value: () for t in Targets}
    targets[target] = _names(raw[target], target, at)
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
        raise DesignError(f"{where}: joints {sorted(stray)} are in no design group and have no limits")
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
            valid = (
                isinstance(value, int | float)
                and math.isfinite(value)
                and (value > 0 or (not positive and value == 0))
            )
            if not valid:
                sign = "positive" if positive else "non-negative"
                raise DesignError(f"{where}: joint '{joint}' {field} = {value!r} must be a {sign} number")
            values.append(float(value))
        columns.append(np.array(values))
    return tuple(columns)


def design_map_for(robot: str, bounds: tuple[float, float] | None, actuator_model: str) -> DesignMap:
    """The design map of a run: the robot's map with the run's common bounds and actuator model applied."""
    design_map = load_design_map(robot, physical_actuators=actuator_model == "physical")
    if bounds is None:
        return design_map
    return replace(design_map, space=design_map.space.with_bounds(*bounds))
