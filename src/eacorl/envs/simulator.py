"""What CodesignVecEnv needs from a physics backend: N environments of one robot, one design per group of
environments, stepped together with PD control inside the physics substeps.

Backends (eacorl.envs.backends): `BatchedSim` (C MuJoCo's threaded rollout on the CPU; its torch tensors
share memory with the NumPy arrays MuJoCo writes) and `WarpSim` (MuJoCo Warp, all worlds of one model on a
GPU, or on Warp's CPU device for tests). State tensors live on `device` in `dtype`; the env and every task
compute on them there, so a GPU backend never copies state to the host.

The protocol is public API (eacorl.utils.protocols.API_VERSION); another package's simulator comes in
through a Backend (eacorl.envs.backends), and `checked_simulator` holds it to the protocol.
"""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np
import torch

from eacorl.envs.robot import Robot
from eacorl.utils.protocols import described, positional_arity_ok, refused


class Simulator(Protocol):
    """N environments of one robot, one design per group of environments, stepped together.

    Every attribute is set when it is built (the state views by its constructor, the design figures by
    its first set_designs, of the original design); the [N, ...] tensors are views that step(), set_state()
    and reset_where() update in place, on `device` in `dtype`.
    """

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


# Each method of the protocol and the positional arguments it takes (self not counted).
_METHODS = {"set_designs": 1, "set_state": 3, "reset_where": 3, "step": 1}
# What API 2 (eacorl 0.2) added to API 1's simulator, and why: a simulator of API 1 lacks them.
_ADDED = {
    "reset_where": "the env resets its finished environments by a mask on the device, which a GPU backend "
    "must not read on the host",
    "drive_back_emf": "a motor drive compensates its back-EMF (Robot.drive_back_emf; zeros where none)",
}


def checked_simulator(sim: Any) -> Simulator:
    """`sim` if it implements the Simulator protocol, else a ConfigError of one line naming what it lacks."""
    where = f"simulator {described(sim)}"
    for name, why in _ADDED.items():
        if not hasattr(sim, name):
            raise refused(
                where,
                f"it has no Simulator.{name}, which API 2 added ({why})",
                "add it (eacorl.envs.simulator.Simulator)",
            )
    for name, count in _METHODS.items():
        method = getattr(sim, name, None)
        if not callable(method) or positional_arity_ok(method, count) is False:
            raise refused(
                where,
                f"Simulator.{name} is missing or takes other arguments",
                "implement it as eacorl.envs.simulator.Simulator does",
            )
    return sim
