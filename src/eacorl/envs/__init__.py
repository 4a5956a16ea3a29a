"""Batched MuJoCo environments for co-design: any robot (model file + design map), any task
(eacorl.envs.task). `CodesignEnv` is what the trainer needs of one."""

from typing import Any

from eacorl.config.schema import RunCfg
from eacorl.config.task_def import resolve_task
from eacorl.envs.protocol import CodesignEnv, checked_env

__all__ = ["CodesignEnv", "make_env"]


def make_env(cfg: RunCfg, design_map: Any) -> Any:
    """The environments of a run (a CodesignVecEnv), built by its task's factory from its design map and
    held to the CodesignEnv protocol."""
    return checked_env(resolve_task(cfg.task).make_env(cfg, design_map), f"task '{cfg.task}'")
