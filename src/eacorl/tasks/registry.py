"""Tasks as objects: a TaskDef names a task's config class, environment factory, robot and presets.

A run's task is a reference to a TaskDef (RunCfg.task, saved in config.yaml, so that every later command
finds the task again in a fresh process):

- a name registered in the entry point group `eacorl.tasks`: how the shipped chinup and gearlift register
  (eacorl's pyproject.toml), and how an installed package adds its own;
- an import path `module:attribute` of a TaskDef in any module Python can import (on PYTHONPATH).

A TaskDef holds its config class, whose module must import no MuJoCo or torch, and its environment factory
as an import string, so that resolving a task and loading its config imports neither.
"""

from __future__ import annotations

import dataclasses
import functools
import importlib
import re
from collections.abc import Callable, Sequence
from importlib.metadata import entry_points
from importlib.resources.abc import Traversable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from eacorl.config.loader import build_config, compose_config, read_config_file
from eacorl.config.schema import DEFAULT_TASK, ConfigError, RunCfg, require

if TYPE_CHECKING:
    from eacorl.design.design_map import DesignMap
    from eacorl.envs.vec_env import CodesignVecEnv

ENTRY_POINT_GROUP = "eacorl.tasks"
_NAME = re.compile(r"[A-Za-z0-9_-]+")  # run folders are named after it
_IMPORT_PATH = re.compile(r"[A-Za-z_]\w*(\.[A-Za-z_]\w*)*:[A-Za-z_]\w*(\.[A-Za-z_]\w*)*")


@dataclasses.dataclass(frozen=True, kw_only=True)
class TaskDef:
    """One task. Every field but `presets`, `default_preset` and `oracle` is required.

    Fields default to None only so that a missing one is a ConfigError naming it, not a TypeError.
    """

    name: str = ""  # short: run folders are <name>_<method>_s<seed>_<time>
    config: type | None = None  # dataclass of RunCfg.task_cfg; every field has a default
    # (cfg: RunCfg, design_map: DesignMap) -> CodesignVecEnv, or its import path 'module:function'
    env: str | Callable[..., Any] | None = None
    robot: str | Path | None = None  # default design.robot: a shipped robot's name, or a design map .yaml
    presets: Path | Traversable | None = None  # folder of <preset>.yaml files
    default_preset: str | None = None  # what commands use when given no --preset
    # The task's optimum by an independent method, for `eacorl sweep --oracle`: (cfg: RunCfg, resolution=...)
    # -> a result whose .design maps group -> factor; or its import path 'module:function'.
    oracle: str | Callable[..., Any] | None = None

    def __post_init__(self) -> None:
        if isinstance(self.presets, str):  # a folder given as a string is meant as a path
            object.__setattr__(self, "presets", Path(self.presets))
        if not isinstance(self.name, str) or not _NAME.fullmatch(self.name):
            raise ConfigError(
                f"task definition: name must be letters, digits, '_' or '-' (it names run folders), "
                f"got {self.name!r}"
            )
        where = f"task '{self.name}'"
        if self.config is None:
            raise ConfigError(f"{where}: no config class (config=...): the dataclass of its task_cfg")
        if not (isinstance(self.config, type) and dataclasses.is_dataclass(self.config)):
            raise ConfigError(f"{where}: config must be a dataclass (the class itself), got {self.config!r}")
        no_default = [
            f.name
            for f in dataclasses.fields(self.config)
            if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING
        ]
        if no_default:
            raise ConfigError(
                f"{where}: {self.config.__name__} fields {no_default} have no default; every task_cfg "
                "field needs one (presets and overrides only change them)"
            )
        if self.env is None:
            raise ConfigError(
                f"{where}: no env factory (env=...): the function (cfg, design_map) -> CodesignVecEnv, "
                "or its import path 'module:function'"
            )
        for field in ("env", "oracle"):
            value = getattr(self, field)
            if value is not None and not callable(value) and not _is_import_path(value):
                raise ConfigError(
                    f"{where}: {field} must be a function or its import path 'module:function', got {value!r}"
                )
        if not isinstance(self.robot, str | Path) or not str(self.robot):
            raise ConfigError(
                f"{where}: no robot (robot=...): a robot shipped with eacorl, or the path of a design map"
            )
        if self.presets is not None and not self.presets.is_dir():
            raise ConfigError(f"{where}: presets folder '{self.presets}' does not exist")
        if self.default_preset is not None and self.default_preset not in self.preset_names():
            raise ConfigError(
                f"{where}: default_preset '{self.default_preset}' is not one of its presets "
                f"{self.preset_names()}"
            )

    def preset_names(self) -> list[str]:
        if self.presets is None:
            return []
        files = self.presets.iterdir()
        return sorted(p.name.removesuffix(".yaml") for p in files if p.name.endswith(".yaml"))

    def preset_file(self, preset: str) -> Path | Traversable:
        """A preset by name (a file of the presets folder) or by path (a .yaml file)."""
        if preset.endswith((".yaml", ".yml")):
            path = Path(preset)
            if not path.is_file():
                raise ConfigError(f"preset: file '{path}' does not exist")
            return path
        available = self.preset_names()
        if preset not in available:
            raise ConfigError(
                f"preset: unknown preset '{preset}' for task '{self.name}'; allowed: {available}, "
                "or the path of a preset file (.yaml)"
            )
        assert self.presets is not None  # there are presets
        return self.presets / f"{preset}.yaml"

    def make_env(self, cfg: RunCfg, design_map: DesignMap) -> CodesignVecEnv:
        return self._function("env")(cfg, design_map)

    def optimum(self, cfg: RunCfg, **kwargs: Any) -> Any:
        if self.oracle is None:
            raise ConfigError(f"task '{self.name}' has no independent oracle (TaskDef.oracle)")
        return self._function("oracle")(cfg, **kwargs)

    def _function(self, field: str) -> Callable[..., Any]:
        value = getattr(self, field)
        if callable(value):
            return value
        function = _import(value, f"task '{self.name}': {field} '{value}'")
        if not callable(function):
            raise ConfigError(
                f"task '{self.name}': {field} '{value}' is {_describe(function)}, not a function"
            )
        return function


def resolve_task(ref: str) -> TaskDef:
    """The TaskDef of a registered name or of an import path 'module:attribute'."""
    if not isinstance(ref, str) or not ref:
        raise ConfigError(f"task: expected a task name or an import path module:attribute, got {ref!r}")
    if ":" in ref:
        if not _is_import_path(ref):
            raise ConfigError(f"task: '{ref}' is not an import path module:attribute (e.g. my_tasks:TASK)")
        found = _import(ref, f"task '{ref}'")
    else:
        points = {point.name: point for point in entry_points(group=ENTRY_POINT_GROUP)}
        if ref not in points:
            raise ConfigError(
                f"task: unknown task '{ref}'; allowed: {sorted(points)} (entry point group "
                f"'{ENTRY_POINT_GROUP}'), or an import path module:attribute of a TaskDef"
            )
        found = _import(points[ref].value, f"task '{ref}' (entry point '{points[ref].value}')")
    if not isinstance(found, TaskDef):
        hint = ""
        if isinstance(found, type) and dataclasses.is_dataclass(found):
            hint = "; it looks like a config class: name the TaskDef that holds it"
        raise ConfigError(
            f"task: '{ref}' is {_describe(found)}, not a task definition (eacorl.tasks.TaskDef){hint}"
        )
    return found


def check_names(cfg: RunCfg) -> RunCfg:
    """The config's registered names, each against the registry that owns it (eacorl.config, below every
    registry, checks types and ranges only)."""
    from eacorl.codesign.methods.registry import method_names
    from eacorl.envs.backends import AUTO, backend_names
    from eacorl.evolution.registry import optimizer_names

    names = method_names()
    require(
        cfg.codesign.method in names,
        "codesign.method",
        f"'{cfg.codesign.method}' is not allowed; allowed values: {', '.join(names)}",
    )
    names = optimizer_names()
    require(
        cfg.codesign.optimizer in names,
        "codesign.optimizer",
        f"'{cfg.codesign.optimizer}' is not a registered optimizer; registered: {', '.join(names)}",
    )
    names = [AUTO, *backend_names()]
    require(cfg.sim.backend in names, "sim.backend", f"'{cfg.sim.backend}' is not one of {', '.join(names)}")
    return cfg


def load_config(
    task: str = DEFAULT_TASK,
    preset: str | None = None,
    config_file: str | Path | None = None,
    overrides: Sequence[str] = (),
) -> RunCfg:
    """A task's RunCfg: dataclass defaults < the task's robot < preset (name or .yaml) < file < overrides.

    preset None applies no preset (the dataclass defaults: the original study's); the CLI passes the
    task's `default_preset` when given none.
    """
    definition = resolve_task(task)
    cfg = compose_config(
        task,
        definition.config,
        defaults={"design": {"robot": str(definition.robot)}},
        preset=None if preset is None else definition.preset_file(preset),
        config_file=config_file,
        overrides=overrides,
    )
    return check_names(cfg)


def load_run_config(path: str | Path) -> RunCfg:
    """Load a saved config.yaml exactly (no preset): a run repeats from it alone."""
    raw = read_config_file(path)
    try:
        definition = resolve_task(raw["task"])
    except ConfigError as err:
        raise ConfigError(f"config file '{path}': {err}") from None
    return check_names(build_config(raw, definition.config))


def design_map_of(cfg: RunCfg) -> DesignMap:
    """The design map a run's config selects: its robot, with the config's bounds and actuator model."""
    from eacorl.design.design_map import design_map_for

    return design_map_for(cfg.design.robot, cfg.design.bounds, cfg.design.actuator_model)


def make_env(cfg: RunCfg, design_map: DesignMap) -> CodesignVecEnv:
    """The environments of a run, built by its task's factory."""
    return resolve_task(cfg.task).make_env(cfg, design_map)


def _is_import_path(value: object) -> bool:
    return isinstance(value, str) and _IMPORT_PATH.fullmatch(value) is not None


def _import(target: str, what: str) -> Any:
    module_name, _, attribute = target.partition(":")
    try:
        module = importlib.import_module(module_name)
    except ImportError as err:
        missing = isinstance(err, ModuleNotFoundError) and err.name is not None
        hint = ""
        if missing and (module_name == err.name or module_name.startswith(f"{err.name}.")):
            hint = "; is its folder on PYTHONPATH, or its package installed?"
        raise ConfigError(f"{what}: cannot import module '{module_name}' ({err}){hint}") from None
    try:
        return functools.reduce(getattr, attribute.split("."), module)
    except AttributeError:
        raise ConfigError(f"{what}: module '{module_name}' has no attribute '{attribute}'") from None


def _describe(value: object) -> str:
    if isinstance(value, type):
        return f"the class {value.__name__}"
    return f"a {type(value).__name__}"
