"""What CodesignVecEnv needs from a physics backend: N environments of one robot, one design per group of
environments, stepped together with PD control inside the physics substeps.

Backends (eacorl.envs.backends): `BatchedSim` (C MuJoCo's threaded rollout on the CPU; its torch tensors
share memory with the NumPy arrays MuJoCo writes) and `WarpSim` (MuJoCo Warp, all worlds of one model on a
GPU, or on Warp's CPU device for tests). State tensors live on `device` in `dtype`; the env and every task
compute on them there, so a GPU backend never copies state to the host.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
import torch

from eacorl.envs.robot import Robot


class Simulator(Protocol):
    robot: Robot
    num_envs: int
    decimation: int
    device: torch.device
    dtype: torch.dtype
    designs: np.ndarray  # [n_designs, G] the designs running now (host: they change once per generation)
    design_index: np.ndarray  # [N] the design each environment runs

    # [N, ...] views of the current state, updated in place by step() and set_state()
    qpos: torch.Tensor
    qvel: torch.Tensor
    time: torch.Tensor
    site_pos: torch.Tensor  # [N, S, 3] world positions of robot.sites
    contact_force: torch.Tensor  # [N, C, 3] robot.contact_sensors' forces, mean over the last step's substeps
    tau_max: torch.Tensor  # [N, J] torque limit of each environment's design
    qd_max: torch.Tensor  # [N, J] velocity limit of each environment's design
    drive_back_emf: torch.Tensor  # [N, J] back-EMF a motor drive compensates (Robot.drive_back_emf), else 0

    def set_designs(self, designs: np.ndarray) -> None:
        """Run designs [n_designs, G]: environment k runs design k // (N / n_designs)."""
        ...

    def set_state(self, env_ids: torch.Tensor, qpos: torch.Tensor, qvel: torch.Tensor) -> None:
        """Put environments env_ids in states (qpos, qvel) at time 0 and evaluate their sensors."""
        ...

    def reset_where(self, mask: torch.Tensor, qpos: torch.Tensor, qvel: torch.Tensor) -> None:
        """Put the environments where mask [N] holds in states qpos [N, nq], qvel [N, nv] (the other rows
        are not read) at time 0 and evaluate their sensors: set_state for the env step, whose finished
        environments are a mask on the device; a device backend must not read it on the host."""
        ...

    def step(self, control: torch.Tensor) -> None:
        """Hold the actuator control [N, nu] for `decimation` physics steps of every environment."""
        ...
