"""Batched MuJoCo environments for co-design: any robot (model file + design map), any task
(eacorl.envs.task). `CodesignEnv` is what the trainer needs of one."""

from eacorl.envs.protocol import CodesignEnv

__all__ = ["CodesignEnv"]
