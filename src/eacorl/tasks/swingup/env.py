"""The swing-up environment factory, named by the task definition (eacorl.tasks.swingup.TASK)."""

from __future__ import annotations

from eacorl.config.schema import RunCfg
from eacorl.design.design_map import DesignMap
from eacorl.envs.assembly import assemble_task
from eacorl.envs.robot import Robot
from eacorl.envs.simulator import Simulator
from eacorl.envs.vec_env import CodesignVecEnv
from eacorl.tasks.swingup.config import SwingupCfg
from eacorl.tasks.swingup.task import SITES, SwingupTask


def make_task(
    cfg: RunCfg, design_map: DesignMap, num_envs: int | None = None
) -> tuple[Robot, Simulator, SwingupTask]:
    """The robot, simulation (cfg.env.num_envs environments, or num_envs) and task of a run."""
    return assemble_task(cfg, design_map, SwingupTask, SwingupCfg, SITES, num_envs)


def make_env(cfg: RunCfg, design_map: DesignMap) -> CodesignVecEnv:
    _, sim, task = make_task(cfg, design_map)
    return CodesignVecEnv(sim, task, cfg.env, seed=cfg.seed, cfg=cfg)
