"""A run's robot, simulation and task, built once from its config for a task written as
`TaskClass(task_cfg, robot, dt, device=..., dtype=...)` with the sites its robot marks: what the shipped
fixed-base tasks' env factories (gear-lift, swing-up, circle) have in common."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any, TypeVar

from eacorl.config.schema import RunCfg
from eacorl.design.design_map import DesignMap
from eacorl.envs.backends import make_simulator, simulator_tensors
from eacorl.envs.robot import Robot
from eacorl.envs.simulator import Simulator

T = TypeVar("T")


def assemble_task(
    cfg: RunCfg,
    design_map: DesignMap,
    task_class: Callable[..., T],
    default_task_cfg: Callable[[], Any],
    sites: Sequence[str] = (),
    num_envs: int | None = None,
) -> tuple[Robot, Simulator, T]:
    """The robot, simulation (cfg.env.num_envs environments, or num_envs) and task of a run; the task's
    config is cfg.task_cfg, or default_task_cfg() where the run names none."""
    task_cfg = cfg.task_cfg if cfg.task_cfg is not None else default_task_cfg()
    robot = Robot(design_map, sites=tuple(sites))
    device, dtype = simulator_tensors(cfg)
    task = task_class(task_cfg, robot, dt=robot.timestep * cfg.env.decimation, device=device, dtype=dtype)
    return robot, make_simulator(cfg, robot, num_envs, task), task
