"""Design maps: the YAML file that makes any robot co-designable.

A design map names the robot's model file, its design groups (joints, bounds, scaling law, original
hardware units), each design joint's default torque and velocity limits, and the PD gains of its
position/velocity-target controller. `eacorl inspect` checks one against its model.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from importlib import resources
from pathlib import Path

import numpy as np
import yaml

from eacorl.design.design_space import DesignError, DesignGroup, DesignSpace, HardwareActuator

_TOP_KEYS = {"model", "groups", "limits", "pd_gains"}
_GROUP_KEYS = {"name", "joints", "bounds", "law", "actuators"}
_ACTUATOR_KEYS = {"name", "kind", "original", "joints"}


@dataclass(frozen=True)
class DesignMap:
    path: Path
    model_path: Path
    space: DesignSpace
    torque: np.ndarray  # [J] default torque limit (N·m) of each design joint, in space.joints order
    velocity: np.ndarray  # [J] default velocity limit (rad/s)
    kp: np.ndarray  # [J] PD stiffness (N·m/rad)
    kd: np.ndarray  # [J] PD damping (N·m·s/rad)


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
    """Read and validate a design map; `model` overrides the map's own model file."""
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
    _check_keys(raw, _TOP_KEYS, where, required={"groups", "limits", "pd_gains"})
    model_file = model or raw.get("model")
    if not model_file:
        raise DesignError(f"{where}: no 'model' file given (in the map or with --model)")
    model_path = Path(model_file) if model else path.parent / model_file
    if not isinstance(raw["groups"], list):
        raise DesignError(f"{where}: 'groups' must be a list of groups")
    space = DesignSpace([_group(g, where) for g in raw["groups"]], physical_actuators)
    torque, velocity = _per_joint(
        raw["limits"], space, ("torque", "velocity"), f"{where}, limits", positive=True
    )
    kp, kd = _per_joint(raw["pd_gains"], space, ("kp", "kd"), f"{where}, pd_gains", positive=False)
    return DesignMap(path, model_path, space, torque, velocity, kp, kd)


def _check_keys(raw: dict, allowed: set[str], where: str, required: set[str]) -> None:
    unknown = set(raw) - allowed
    if unknown:
        raise DesignError(f"{where}: unknown keys {sorted(unknown)}; allowed: {sorted(allowed)}")
    missing = required - set(raw)
    if missing:
        raise DesignError(f"{where}: missing keys {sorted(missing)}")


def _group(raw: object, where: str) -> DesignGroup:
    if not isinstance(raw, dict):
        raise DesignError(f"{where}: each group must be a mapping, got {raw!r}")
    _check_keys(
        raw, _GROUP_KEYS, f"{where}, group {raw.get('name', '?')}", required={"name", "joints", "bounds"}
    )
    name = str(raw["name"])
    bounds = raw["bounds"]
    if not (
        isinstance(bounds, list) and len(bounds) == 2 and all(isinstance(b, int | float) for b in bounds)
    ):
        raise DesignError(f"{where}, group '{name}': bounds must be [lower, upper], got {bounds!r}")
    actuators = []
    for act in raw.get("actuators", []):
        _check_keys(act, _ACTUATOR_KEYS, f"{where}, group '{name}', actuator", required=_ACTUATOR_KEYS)
        actuators.append(
            HardwareActuator(str(act["name"]), str(act["kind"]), float(act["original"]), tuple(act["joints"]))
        )
    return DesignGroup(
        name,
        tuple(str(j) for j in raw["joints"]),
        float(bounds[0]),
        float(bounds[1]),
        str(raw.get("law", "gear_ratio")),
        tuple(actuators),
    )


def _per_joint(
    raw: object, space: DesignSpace, fields: tuple[str, str], where: str, positive: bool
) -> tuple[np.ndarray, ...]:
    if not isinstance(raw, dict):
        raise DesignError(f"{where}: expected a mapping joint -> {{{', '.join(fields)}}}")
    stray = set(raw) - set(space.joints)
    if stray:
        raise DesignError(f"{where}: joints {sorted(stray)} are in no design group")
    columns = []
    for field in fields:
        values = []
        for joint in space.joints:
            entry = raw.get(joint)
            if not isinstance(entry, dict) or field not in entry:
                raise DesignError(f"{where}: joint '{joint}' has no '{field}'")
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
