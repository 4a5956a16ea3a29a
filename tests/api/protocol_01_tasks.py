"""Extension objects written to eacorl 0.1's protocols (extension API 1), for tests/api, named by import
path (tests/ is on the path): the gear-lift task as 0.1 wrote its reset_state(generator, n), a task whose
observations take no frame (nothing can adapt that), and physics backends of 0.1's form."""

from __future__ import annotations

import dataclasses

import torch

from eacorl.config.schema import RunCfg
from eacorl.design.design_map import DesignMap
from eacorl.envs.backends import CPU, Backend, simulator_tensors
from eacorl.envs.batched_sim import BatchedSim
from eacorl.envs.robot import Robot
from eacorl.envs.vec_env import CodesignVecEnv
from eacorl.tasks.gearlift import TASK as GEARLIFT
from eacorl.tasks.gearlift.task import SITES, GearliftTask


class Gearlift01Task(GearliftTask):
    """The gear-lift task with its start states as eacorl 0.1 drew them: no designs."""

    def reset_state(self, generator: torch.Generator, n: int) -> tuple[torch.Tensor, torch.Tensor]:
        qpos, qvel = self.start_state(n)
        joints = torch.as_tensor(self.robot.qpos_adr, device=qpos.device)
        noise = torch.rand((n, len(joints)), generator=generator, dtype=qpos.dtype, device=qpos.device)
        qpos[:, joints] += (2.0 * noise - 1.0) * self.cfg.init_joint_noise
        return qpos, qvel


class NoFrameTask(GearliftTask):
    """A task whose observations read no frame: no protocol eacorl ever had."""

    def observations(self) -> dict[str, torch.Tensor]:  # type: ignore[override]
        return {}


def _env_of(task_class: type[GearliftTask]):
    def make_env(cfg: RunCfg, design_map: DesignMap) -> CodesignVecEnv:
        robot = Robot(design_map, sites=SITES)
        device, dtype = simulator_tensors(cfg)
        task = task_class(
            cfg.task_cfg, robot, dt=robot.timestep * cfg.env.decimation, device=device, dtype=dtype
        )
        sim = BatchedSim(robot, cfg.env.num_envs, cfg.env.decimation, cfg.env.num_threads)
        return CodesignVecEnv(sim, task, cfg.env, seed=cfg.seed, cfg=cfg)

    return make_env


GEARLIFT_01 = dataclasses.replace(GEARLIFT, name="gearlift-01", env=_env_of(Gearlift01Task))
NO_FRAME = dataclasses.replace(GEARLIFT, name="gearlift-no-frame", env=_env_of(NoFrameTask))


def _build_01(cfg: RunCfg, robot: Robot, num_envs: int) -> BatchedSim:
    """eacorl 0.1's Backend.build: no task."""
    return BatchedSim(robot, num_envs, cfg.env.decimation, cfg.env.num_threads)


# The CPU backend as a package wrote it for eacorl 0.1: build without the task, and no tensors.
BUILD_01 = dataclasses.replace(CPU, name="cpu-build-01", build=_build_01)
NO_TENSORS = Backend("cpu-no-tensors", CPU.description, CPU.build, CPU.runs_on)
