"""Build a RunCfg from defaults, a preset, a YAML file and `key.path=value` overrides, validating as it goes.

Precedence, lowest first: dataclass defaults < the task's own defaults < preset < --config file <
command-line overrides. The result is printable (`config_to_yaml`) and saved with every run.

load_config and load_run_config resolve the task (eacorl.config.task_def) and check every registered name
a config holds (method, optimizer, fitness, backend) by the names their registries declare, without
importing the layers that define them (eacorl.utils.registry).
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import sys
import types
import typing
from collections.abc import Mapping, Sequence
from importlib.resources.abc import Traversable
from pathlib import Path
from typing import Any, Literal

import yaml

from eacorl.config.schema import DEFAULT_TASK, ConfigError, RunCfg
from eacorl.config.task_def import TaskDef, resolve_task
from eacorl.utils.atomic import atomic_write_text
from eacorl.utils.registry import is_import_path, registered_names, unknown_name

AUTO_BACKEND = "auto"  # sim.backend: the backend layer picks one for the run's device
# Config sections renamed since runs were first saved: old name -> new. A saved config or an override that
# uses the old name still loads.
RENAMED_SECTIONS = {"cmaes": "evolution"}
# The registered names of a config: field -> (how to read it, what one is, entry point group); a field that
# lists names (design.costs) reads as a tuple.
_REGISTERED = {
    "codesign.method": (lambda cfg: cfg.codesign.method, "method", "eacorl.methods"),
    "codesign.optimizer": (lambda cfg: cfg.codesign.optimizer, "optimizer", "eacorl.optimizers"),
    "codesign.fitness": (lambda cfg: cfg.codesign.fitness, "fitness", "eacorl.fitness"),
    "sim.backend": (lambda cfg: cfg.sim.backend, "backend", "eacorl.backends"),
    "design.costs": (lambda cfg: cfg.design.costs, "cost", "eacorl.costs"),
}


def load_config(
    task: str = DEFAULT_TASK,
    preset: str | None = None,
    config_file: str | Path | None = None,
    overrides: Sequence[str] = (),
) -> RunCfg:
    """A task's RunCfg: dataclass defaults < the task's robot and defaults < preset (name or .yaml) < file <
    overrides.

    preset None applies no preset (the dataclass defaults: the original study's); the CLI passes the
    task's `default_preset` when given none.
    """
    definition = resolve_task(task)
    cfg = compose_config(
        task,
        definition.config,
        defaults=task_defaults(definition),
        preset=None if preset is None else definition.preset_file(preset),
        config_file=config_file,
        overrides=overrides,
    )
    return check_names(cfg)


def task_defaults(definition: TaskDef) -> dict[str, Any]:
    """The config values a task sets under its presets: its robot, then its own `defaults`."""
    raw: dict[str, Any] = {"design": {"robot": str(definition.robot)}}
    _merge(raw, _plain({section: dict(fields) for section, fields in (definition.defaults or {}).items()}))
    return raw


def load_run_config(path: str | Path) -> RunCfg:
    """Load a saved config.yaml exactly (no preset): a run repeats from it alone."""
    raw = read_config_file(path)
    try:
        definition = resolve_task(raw["task"])
    except ConfigError as err:
        raise ConfigError(f"config file '{path}': {err}") from None
    return check_names(build_config(raw, definition.config))


def _check_whole(text: str, path: Path) -> None:
    lines = text.splitlines()
    if lines and lines[0] == RUN_CONFIG_HEAD and lines[-1] != RUN_CONFIG_END:
        raise ConfigError(
            f"config file '{path}' is cut short: its last line is not '{RUN_CONFIG_END}' (the file was "
            "damaged after it was saved; restore it from a copy of the run)"
        )


def check_names(cfg: RunCfg) -> RunCfg:
    """The config's registered names, each against the names its registry declares (an import path
    module:attribute is checked when the layer that uses it imports it)."""
    for field, (read, kind, group) in _REGISTERED.items():
        value = read(cfg)
        names = registered_names(group) + ([AUTO_BACKEND] if field == "sim.backend" else [])
        for name in value if isinstance(value, tuple) else (value,):
            if name not in names and not is_import_path(name):
                raise ConfigError(unknown_name(field, kind, name, names, group))
    _check_objectives(cfg)
    return cfg


def _check_objectives(cfg: RunCfg) -> None:
    """A multi-objective run's costs are among the run's (design.costs), which compute them. Whether its
    optimizer takes several objectives is checked when the search is built (eacorl.evolution), before the
    run trains: this layer knows the optimizers by name only."""
    for name in cfg.codesign.objectives[1:]:
        if name not in cfg.design.costs:
            raise ConfigError(
                f"codesign.objectives: '{name}' is not one of the run's costs (design.costs: "
                f"{list(cfg.design.costs)}); add it there"
            )


def compose_config(
    task: str,
    task_config: type,
    defaults: Mapping[str, Any] | None = None,
    preset: Path | Traversable | None = None,
    config_file: str | Path | None = None,
    overrides: Sequence[str] = (),
) -> RunCfg:
    """The RunCfg of `task` (its reference, saved as `task`) with `task_config` typing its task_cfg.

    `defaults` are the task's own values under its preset (e.g. its robot); `preset` is a YAML file.
    """
    raw: dict[str, Any] = {"task": task}
    _merge(raw, _renamed(_plain(defaults or {})))
    if preset is not None:
        _merge(raw, _renamed(_yaml_file(preset, f"preset '{preset}'")))
    if config_file is not None:
        path = Path(config_file)
        if not path.is_file():
            raise ConfigError(f"config file '{path}' does not exist")
        _merge(raw, _renamed(_yaml_file(path, f"config file '{path}'")))
    for item in overrides:
        _apply_override(raw, item)
    if raw["task"] != task:
        raise ConfigError(f"task: the config says '{raw['task']}' but the run's task is '{task}'")
    return build_config(raw, task_config)


def read_config_file(path: str | Path) -> dict[str, Any]:
    """The fields of a saved config.yaml, untyped: its `task` says which config class types them."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"config file '{path}' does not exist")
    where = f"config file '{path}'"
    text = _read_text(path, where)
    _check_whole(text, path)
    raw = _yaml_mapping(text, where)
    raw.setdefault("task", DEFAULT_TASK)
    return raw


def build_config(raw: Mapping[str, Any], task_config: type) -> RunCfg:
    raw = _renamed(dict(raw))
    task_cfg = _from_dict(task_config, raw.pop("task_cfg", None) or {}, "task_cfg")
    return _from_dict(RunCfg, raw, "", extra={"task_cfg": task_cfg})


def config_to_dict(cfg: Any) -> dict[str, Any]:
    return _plain(dataclasses.asdict(cfg))


def config_to_yaml(cfg: Any) -> str:
    return yaml.safe_dump(config_to_dict(cfg), sort_keys=False)


# A saved run config opens and closes with these lines, so that a file cut at a line boundary (still valid
# YAML, its lost fields read as defaults) is told from a whole one; files saved before eacorl 0.2.1 have
# neither line and are read as they are.
RUN_CONFIG_HEAD = "# eacorl run config: every field of the run; it ends with the line below"
RUN_CONFIG_END = "# end of the run config"


def save_config(cfg: RunCfg, path: str | Path) -> None:
    atomic_write_text(path, f"{RUN_CONFIG_HEAD}\n{config_to_yaml(cfg)}{RUN_CONFIG_END}\n")


def _plain(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    return value


def _yaml_file(path: Path | Traversable, where: str) -> dict[str, Any]:
    return _yaml_mapping(_read_text(path, where), where)


def _read_text(path: Path | Traversable, where: str) -> str:
    try:
        return path.read_text()
    except (OSError, UnicodeDecodeError) as err:
        raise ConfigError(f"{where} cannot be read: {err}") from None


def _yaml_mapping(text: str, where: str) -> dict[str, Any]:
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as err:
        raise ConfigError(f"{where} is not valid YAML: {' '.join(str(err).split())}") from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ConfigError(f"{where} must be a mapping of config fields, got {type(data).__name__}")
    return data


def _renamed(raw: dict[str, Any]) -> dict[str, Any]:
    """A config's top level with every renamed section under its new name (RENAMED_SECTIONS)."""
    for old, new in RENAMED_SECTIONS.items():
        if old not in raw:
            continue
        if new in raw:
            raise ConfigError(f"{old}: renamed to '{new}'; give one of the two sections, not both")
        raw[new] = raw.pop(old)
    return raw


def _merge(base: dict[str, Any], update: dict[str, Any]) -> None:
    for key, value in update.items():
        if isinstance(value, dict) and isinstance(base.get(key), dict):
            _merge(base[key], value)
        else:
            base[key] = value


def _apply_override(raw: dict[str, Any], item: str) -> None:
    key, sep, text = item.partition("=")
    if not sep or not key.strip():
        raise ConfigError(
            f"override {item!r} must look like section.field=value (e.g. evolution.population_size=8)"
        )
    try:
        value = yaml.safe_load(text)
    except yaml.YAMLError:
        value = text
    parts = key.strip().split(".")
    parts[0] = RENAMED_SECTIONS.get(parts[0], parts[0])
    node = raw
    for part in parts[:-1]:
        node = node.setdefault(part, {})
        if not isinstance(node, dict):
            raise ConfigError(f"override {item!r}: {part!r} is not a section")
    node[parts[-1]] = value


def _from_dict(cls: type, data: Any, path: str, extra: dict[str, Any] | None = None) -> Any:
    where = path or "config"
    if not isinstance(data, dict):
        raise ConfigError(f"{where}: expected a mapping of fields, got {data!r}")
    hints = typing.get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = set(data) - set(fields)
    if unknown:
        name = sorted(map(str, unknown))[0]
        # A name that is no identifier (a typo's control character, a newline) is quoted: one line.
        shown = name if name.isidentifier() else repr(name)
        raise ConfigError(f"{_join(path, shown)}: unknown field; allowed fields: {', '.join(fields)}")
    kwargs = dict(extra or {})
    for name, value in data.items():
        kwargs[name] = _coerce(hints[name], value, _join(path, name))
    try:
        return cls(**kwargs)
    except ConfigError as err:
        raise ConfigError(f"{_join(path, str(err))}" if path else str(err)) from None


_FLOAT_MAX = sys.float_info.max


def _short(value: Any) -> str:
    """A value as an error message shows it: a number of hundreds of digits cut to its first ones."""
    text = repr(value)
    return text if len(text) <= 40 else f"{text[:20]}... ({len(text)} characters)"


def _join(path: str, name: str) -> str:
    return f"{path}.{name}" if path else name


def _coerce(hint: Any, value: Any, path: str) -> Any:
    origin = typing.get_origin(hint)
    args = typing.get_args(hint)
    if dataclasses.is_dataclass(hint):
        return _from_dict(hint, value, path)
    if origin in (typing.Union, types.UnionType):
        if value is None and type(None) in args:
            return None
        options = [a for a in args if a is not type(None)]
        return _coerce(options[0], value, path) if len(options) == 1 else value
    if origin is Literal:
        if value not in args:
            raise ConfigError(
                f"{path}: '{value}' is not allowed; allowed values: {', '.join(map(str, args))}"
            )
        return value
    if origin is tuple:
        if not isinstance(value, list | tuple):
            raise ConfigError(f"{path}: expected a list, got {value!r}")
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_coerce(args[0], v, f"{path}[{i}]") for i, v in enumerate(value))
        if len(value) != len(args):
            raise ConfigError(f"{path}: expected {len(args)} values, got {len(value)}")
        return tuple(_coerce(a, v, f"{path}[{i}]") for i, (a, v) in enumerate(zip(args, value, strict=True)))
    if origin is dict and isinstance(value, dict):  # its type is the dataclass's to check
        return {k: _coerce(args[1], v, f"{path}.{k}") for k, v in value.items()}
    if hint is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"{path}: expected true or false, got {value!r}")
        return value
    if hint is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{path}: expected an integer, got {value!r}")
        return value
    if hint is float:
        if isinstance(value, str):
            # YAML 1.1 reads '1e-5' (no dot) as a string.
            with contextlib.suppress(ValueError):
                value = float(value)
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ConfigError(f"{path}: expected a number, got {value!r}")
        # Overflow: an integer past a float's range; infinity and NaN would reach the run unchecked.
        number = float(value) if -_FLOAT_MAX <= value <= _FLOAT_MAX else math.nan
        if not math.isfinite(number):
            raise ConfigError(f"{path}: expected a finite number, got {_short(value)}")
        return number
    if hint is str:
        if not isinstance(value, str):
            raise ConfigError(f"{path}: expected a string, got {value!r}")
        return value
    return value
