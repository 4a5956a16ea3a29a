"""The design space: groups of joints, their bounds and scaling laws, and what a design means in hardware."""

from eacorl.design.design_map import DesignMap, design_map_for, load_design_map
from eacorl.design.design_space import DesignError, DesignGroup, DesignSpace
from eacorl.design.expansion import expand_to_envs
from eacorl.design.hardware import HardwareValue, hardware_dict, hardware_values
from eacorl.design.scaling import SCALING_LAWS, ScaledLimits

__all__ = [
    "SCALING_LAWS",
    "DesignError",
    "DesignGroup",
    "DesignMap",
    "DesignSpace",
    "HardwareValue",
    "ScaledLimits",
    "design_map_for",
    "expand_to_envs",
    "hardware_dict",
    "hardware_values",
    "load_design_map",
]
