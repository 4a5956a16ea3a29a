"""The gear-lift environment factory named by the task registry (eacorl.tasks.TASKS)."""

from __future__ import annotations

from eacorl.config.schema import RunCfg
from eacorl.design.design_map import DesignMap
from eacorl.envs.batched_sim import BatchedSim
from eacorl.envs.robot import Robot
from eacorl.envs.vec_env import CodesignVecEnv
from eacorl.tasks.gearlift.config import GearliftCfg
from eacorl.tasks.gearlift.task import SITES, GearliftTask


def make_task(cfg: RunCfg, design_map: DesignMap) -> tuple[Robot, GearliftTask]:
    """The robot and task of a run (shared by the env and the oracle)."""
    task_cfg = cfg.task_cfg if cfg.task_cfg is not None else GearliftCfg()
    robot = Robot(design_map, sites=SITES)
    return robot, GearliftTask(task_cfg, robot, dt=robot.timestep * cfg.env.decimation)


def make_env(cfg: RunCfg, design_map: DesignMap) -> CodesignVecEnv:
    robot, task = make_task(cfg, design_map)
    sim = BatchedSim(robot, cfg.env.num_envs, cfg.env.decimation, cfg.env.num_threads)
    return CodesignVecEnv(sim, task, cfg.env, device=cfg.device, seed=cfg.seed, cfg=cfg)
