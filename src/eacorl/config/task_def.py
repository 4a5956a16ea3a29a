"""Tasks as objects: a TaskDef names a task's config class, environment factory, robot and presets.

A run's task is a reference to a TaskDef (RunCfg.task, saved in config.yaml, so that every later command
finds the task again in a fresh process), looked up in TASKS (eacorl.utils.registry):

- a name registered in the entry point group `eacorl.tasks`: how the shipped chinup and gearlift register
  (eacorl's pyproject.toml), and how an installed package adds its own;
- an import path `module:attribute` of a TaskDef in any module Python can import (on PYTHONPATH).

A TaskDef holds its config class, whose module must import no MuJoCo or torch, and its environment factory
as an import string, so that resolving a task and loading its config imports neither. It lives with the
config loader because loading a config means typing its task_cfg by the task's config class.
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Callable, Mapping
from importlib.resources.abc import Traversable
from pathlib import Path
from typing import Any

from eacorl.config.schema import ConfigError, RunCfg
from eacorl.utils.registry import Registry, describe, import_object, is_import_path

_NAME = re.compile(r"[A-Za-z0-9_-]+")  # run folders are named after it


@dataclasses.dataclass(frozen=True, kw_only=True)
class TaskDef:
    """One task. Every field but `presets`, `default_preset`, `oracle`, `camera`, `defaults` and `note` is
    required.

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
    # The model's camera that `eacorl play` and the report's filmstrips film from unless --camera says
    # otherwise (a tracking one for a robot that runs away); None: a side view that stays put.
    camera: str | None = None
    # Config values of the task's own, under its presets (as its robot is), by section: a variant of
    # another task is that task with these, e.g. {"design": {"torque_limit_scale": 0.7}}.
    defaults: Mapping[str, Mapping[str, Any]] | None = None
    # What sets the task apart, in a sentence or two: `eacorl config` prints it above the config.
    note: str | None = None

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
            if value is not None and not callable(value) and not is_import_path(value):
                raise ConfigError(
                    f"{where}: {field} must be a function or its import path 'module:function', got {value!r}"
                )
        if not isinstance(self.robot, str | Path) or not str(self.robot):
            raise ConfigError(
                f"{where}: no robot (robot=...): a robot shipped with eacorl, or the path of a design map"
            )
        sections = self.defaults if self.defaults is not None else {}
        if not isinstance(sections, Mapping) or not all(isinstance(v, Mapping) for v in sections.values()):
            raise ConfigError(
                f"{where}: defaults must map config sections to their fields, e.g. "
                f"{{'design': {{'torque_limit_scale': 0.7}}}}, got {self.defaults!r}"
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

    def make_env(self, cfg: RunCfg, design_map: Any) -> Any:
        """The task's environments (a CodesignVecEnv) of a run and its design map."""
        return self._function("env")(cfg, design_map)

    def optimum(self, cfg: RunCfg, **kwargs: Any) -> Any:
        if self.oracle is None:
            raise ConfigError(f"task '{self.name}' has no independent oracle (TaskDef.oracle)")
        return self._function("oracle")(cfg, **kwargs)

    def _function(self, field: str) -> Callable[..., Any]:
        value = getattr(self, field)
        if callable(value):
            return value
        function = import_object(value, f"task '{self.name}': {field} '{value}'")
        if not callable(function):
            raise ConfigError(
                f"task '{self.name}': {field} '{value}' is {describe(function)}, not a function"
            )
        return function


TASKS: Registry[TaskDef] = Registry(
    "eacorl.tasks",
    field="task",
    expected="a task definition (eacorl.tasks.TaskDef; a config class goes in its config=...)",
    accepts=lambda target: isinstance(target, TaskDef),
    order=("chinup", "gearlift", "gearlift-heavy", "cheetah"),  # the study's task, the validation ones, stock
)


def resolve_task(ref: str) -> TaskDef:
    """The TaskDef of a registered name or of an import path 'module:attribute'."""
    if not isinstance(ref, str) or not ref:
        raise ConfigError(f"task: expected a task name or an import path module:attribute, got {ref!r}")
    if ":" in ref and not is_import_path(ref):
        raise ConfigError(f"task: '{ref}' is not an import path module:attribute (e.g. my_tasks:TASK)")
    return TASKS.get(ref)
