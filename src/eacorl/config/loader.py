"""Build a RunCfg from defaults, a preset, a YAML file and `key.path=value` overrides, validating as it goes.

Precedence, lowest first: dataclass defaults < the task's own defaults < preset < --config file <
command-line overrides. The result is printable (`config_to_yaml`) and saved with every run.

Nothing here knows a task: the caller (eacorl.tasks, the layer above) passes the task's reference, its
config class and its preset file, so that config stays at the bottom of the package.
"""

from __future__ import annotations

import dataclasses
import types
import typing
from collections.abc import Mapping, Sequence
from importlib.resources.abc import Traversable
from pathlib import Path
from typing import Any, Literal

import yaml

from eacorl.config.schema import DEFAULT_TASK, ConfigError, RunCfg
from eacorl.utils.atomic import atomic_write_text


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
    _merge(raw, _plain(defaults or {}))
    if preset is not None:
        _merge(raw, _yaml_mapping(preset.read_text(), f"preset '{preset}'"))
    if config_file is not None:
        path = Path(config_file)
        if not path.is_file():
            raise ConfigError(f"config file '{path}' does not exist")
        _merge(raw, _yaml_mapping(path.read_text(), f"config file '{path}'"))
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
    raw = _yaml_mapping(path.read_text(), f"config file '{path}'")
    raw.setdefault("task", DEFAULT_TASK)
    return raw


def build_config(raw: Mapping[str, Any], task_config: type) -> RunCfg:
    raw = dict(raw)
    task_cfg = _from_dict(task_config, raw.pop("task_cfg", None) or {}, "task_cfg")
    return _from_dict(RunCfg, raw, "", extra={"task_cfg": task_cfg})


def config_to_dict(cfg: Any) -> dict[str, Any]:
    return _plain(dataclasses.asdict(cfg))


def config_to_yaml(cfg: Any) -> str:
    return yaml.safe_dump(config_to_dict(cfg), sort_keys=False)


def save_config(cfg: RunCfg, path: str | Path) -> None:
    atomic_write_text(path, config_to_yaml(cfg))


def _plain(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    return value


def _yaml_mapping(text: str, where: str) -> dict[str, Any]:
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as err:
        raise ConfigError(f"{where} is not valid YAML: {err}") from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ConfigError(f"{where} must be a mapping of config fields, got {type(data).__name__}")
    return data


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
            f"override '{item}' must look like section.field=value (e.g. cmaes.population_size=8)"
        )
    try:
        value = yaml.safe_load(text)
    except yaml.YAMLError:
        value = text
    parts = key.strip().split(".")
    node = raw
    for part in parts[:-1]:
        node = node.setdefault(part, {})
        if not isinstance(node, dict):
            raise ConfigError(f"override '{item}': '{part}' is not a section")
    node[parts[-1]] = value


def _from_dict(cls: type, data: Any, path: str, extra: dict[str, Any] | None = None) -> Any:
    where = path or "config"
    if not isinstance(data, dict):
        raise ConfigError(f"{where}: expected a mapping of fields, got {data!r}")
    hints = typing.get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = set(data) - set(fields)
    if unknown:
        name = sorted(unknown)[0]
        raise ConfigError(f"{_join(path, name)}: unknown field; allowed fields: {', '.join(fields)}")
    kwargs = dict(extra or {})
    for name, value in data.items():
        kwargs[name] = _coerce(hints[name], value, _join(path, name))
    try:
        return cls(**kwargs)
    except ConfigError as err:
        raise ConfigError(f"{_join(path, str(err))}" if path else str(err)) from None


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
            try:
                return float(value)
            except ValueError:
                pass
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ConfigError(f"{path}: expected a number, got {value!r}")
        return float(value)
    if hint is str:
        if not isinstance(value, str):
            raise ConfigError(f"{path}: expected a string, got {value!r}")
        return value
    return value
