"""Strider's environment factory: the robot, the batched simulation, the task, the env.

A task's start state (`reset_state`) cannot depend on the design, but a leg-length design changes how high
the torso stands. `StandingStart` wraps the simulation so that every environment starts with its own
design's feet on the floor: it shifts the torso's height (the root slide `rootz`) by the difference between
its design's standing height and the model file's, in the home pose.
"""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np
import torch

from eacorl.config.schema import RunCfg
from eacorl.design.design_map import DesignMap
from eacorl.envs.backends import make_simulator
from eacorl.envs.robot import Robot
from eacorl.envs.simulator import Simulator
from eacorl.envs.vec_env import CodesignVecEnv

from .task import FEET, StriderTask


def lowest_foot(robot: Robot, model: mujoco.MjModel) -> float:
    """Height of the lowest foot's bottom under the torso in the home pose, torso at height 0 (m, < 0)."""
    data = mujoco.MjData(model)
    data.qpos[:] = robot.home_qpos
    data.qpos[model.joint("rootz").qposadr[0]] = 0.0
    mujoco.mj_kinematics(model, data)
    return min(float(data.geom(f).xpos[2] - model.geom(f).size[0]) for f in FEET)


class StandingStart:
    """A Simulator starting each environment at its design's standing height; the rest is the wrapped one."""

    def __init__(self, sim: Simulator) -> None:
        self._sim = sim
        self._rootz = int(sim.robot.model.joint("rootz").qposadr[0])
        self._home_height = float(sim.robot.home_qpos[self._rootz])
        self._lift = torch.zeros(sim.num_envs, dtype=sim.dtype, device=sim.device)

    def __getattr__(self, name: str) -> Any:  # qpos, qvel, site_pos, tau_max, step, ...: the wrapped sim's
        return getattr(self._sim, name)

    def set_designs(self, designs: np.ndarray) -> None:
        sim = self._sim
        sim.set_designs(designs)
        robot = sim.robot
        # Robot.design_model compiles a link-length design's model: a few ms per design, once per generation.
        lift = [-lowest_foot(robot, robot.design_model(d)) - self._home_height for d in sim.designs]
        self._lift = torch.as_tensor(np.asarray(lift)[sim.design_index], dtype=sim.dtype, device=sim.device)

    def set_state(self, env_ids: torch.Tensor, qpos: torch.Tensor, qvel: torch.Tensor) -> None:
        qpos = qpos.clone()
        qpos[:, self._rootz] += self._lift[env_ids]
        self._sim.set_state(env_ids, qpos, qvel)


def make_env(cfg: RunCfg, design_map: DesignMap) -> CodesignVecEnv:
    robot = Robot(design_map, sites=StriderTask.sites)  # adds the PD actuators and the site sensors
    sim = StandingStart(make_simulator(cfg, robot))  # C MuJoCo's threaded rollout on the CPU (sim.backend)
    dt = robot.timestep * cfg.env.decimation
    task = StriderTask(cfg.task_cfg, robot, dt, device=sim.device, dtype=sim.dtype)
    return CodesignVecEnv(sim, task, cfg.env, seed=cfg.seed, cfg=cfg)
