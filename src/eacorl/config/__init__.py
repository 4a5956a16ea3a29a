"""Typed run configuration: dataclasses, presets, YAML load/save, command-line overrides, validation."""

from eacorl.config.loader import ConfigError, config_to_yaml, load_config, load_run_config, save_config
from eacorl.config.schema import CmaesCfg, CodesignCfg, DesignCfg, EnvCfg, PpoCfg, RunCfg

__all__ = [
    "CmaesCfg",
    "CodesignCfg",
    "ConfigError",
    "DesignCfg",
    "EnvCfg",
    "PpoCfg",
    "RunCfg",
    "config_to_yaml",
    "load_config",
    "load_run_config",
    "save_config",
]
