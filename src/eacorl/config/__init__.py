"""Typed run configuration: dataclasses, YAML load/save, command-line overrides, validation.

Task-agnostic: eacorl.tasks resolves a task and its presets and composes its config with these.
"""

from eacorl.config.loader import (
    build_config,
    compose_config,
    config_to_yaml,
    read_config_file,
    save_config,
)
from eacorl.config.schema import CmaesCfg, CodesignCfg, ConfigError, DesignCfg, EnvCfg, PpoCfg, RunCfg

__all__ = [
    "CmaesCfg",
    "CodesignCfg",
    "ConfigError",
    "DesignCfg",
    "EnvCfg",
    "PpoCfg",
    "RunCfg",
    "build_config",
    "compose_config",
    "config_to_yaml",
    "read_config_file",
    "save_config",
]
