"""What a task's start state knows of a design: where its home pose has its lowest point; and the start a
fixed-base task shares (RestStart).

A design whose legs change length stands at another height: ResetDesigns.home_lowest_z, measured here in
each design's own model by MuJoCo's kinematics, lets a task put every design on its feet
(eacorl.envs.task.Task.reset_state). The env measures it once per design when the designs change, and the
MuJoCo Warp backend's constraint probe for its probe designs.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import mujoco
import numpy as np
import torch

from eacorl.envs.robot import Robot
from eacorl.envs.task import ResetDesigns, Task

_GEOM = mujoco.mjtGeom


def lowest_geom_z(robot: Robot, model: mujoco.MjModel) -> float:
    """World height of the lowest point of the robot's colliding geoms in its home pose, in `model` (a
    design's own model: its geometry), by MuJoCo's kinematics; NaN where the robot has no such geom.

    The robot's geoms are those of bodies a joint moves (not the world's, a static body's or a mocap
    body's); colliding: contype or conaffinity set. Primitives are exact, meshes by their vertices, height
    fields and SDFs by their bounding sphere; planes have no lowest point and are left out.
    """
    data = mujoco.MjData(model)
    data.qpos[:] = robot.home_qpos
    mujoco.mj_kinematics(model, data)
    weld = model.body_weldid[model.geom_bodyid]
    kind = model.geom_type
    ids = np.flatnonzero(
        (weld != 0)
        & (model.body_mocapid[weld] < 0)
        & ((model.geom_contype | model.geom_conaffinity) != 0)
        & (kind != _GEOM.mjGEOM_PLANE)
    )
    if len(ids) == 0:
        return math.nan
    kind, size = kind[ids], model.geom_size[ids]
    up = data.geom_xmat[ids].reshape(-1, 3, 3)[:, 2, :]  # the world's z in each geom's frame
    along = np.abs(up[:, 2])  # |cos| of a capsule's or cylinder's axis to the vertical
    # How far each geom reaches below its centre (its support along -z).
    below = np.where(kind == _GEOM.mjGEOM_SPHERE, size[:, 0], model.geom_rbound[ids])
    below = np.where(kind == _GEOM.mjGEOM_CAPSULE, size[:, 0] + size[:, 1] * along, below)
    cylinder = size[:, 1] * along + size[:, 0] * np.sqrt(np.clip(1.0 - along**2, 0.0, None))
    below = np.where(kind == _GEOM.mjGEOM_CYLINDER, cylinder, below)
    below = np.where(kind == _GEOM.mjGEOM_BOX, (size * np.abs(up)).sum(axis=1), below)
    below = np.where(kind == _GEOM.mjGEOM_ELLIPSOID, np.linalg.norm(size * up, axis=1), below)
    for i in np.flatnonzero(kind == _GEOM.mjGEOM_MESH):  # a loop over the few mesh geoms
        mesh = model.geom_dataid[ids[i]]
        start = model.mesh_vertadr[mesh]
        vertices = model.mesh_vert[start : start + model.mesh_vertnum[mesh]]  # in the geom's frame
        below[i] = -float((vertices @ up[i]).min())
    return float((data.geom_xpos[ids, 2] - below).min())


def designs_lowest_z(robot: Robot, designs: np.ndarray) -> np.ndarray:
    """[n_designs] lowest_geom_z of each design [n_designs, G], in the design's own model."""
    if not robot.space.model_groups:  # actuator laws only: every design has the model file's geometry
        return np.full(len(designs), lowest_geom_z(robot, robot.model))
    # The design's model as the simulator runs it (a compile where geometry changes, a few ms a design),
    # once per generation.
    return np.array([lowest_geom_z(robot, robot.design_model(design)) for design in designs])


def task_start_states(
    task: Task,
    robot: Robot,
    designs: np.ndarray,
    models: Sequence[mujoco.MjModel],
    per_design: int,
    device: torch.device,
    dtype: torch.dtype,
    seed: int = 0,
) -> list[tuple[np.ndarray, np.ndarray]]:
    """`per_design` start states (qpos [k, nq], qvel [k, nv], on the host) the task draws for each design
    [n_designs, G], whose models are `models`: for a probe before the run, not for the step path."""
    factors = np.repeat(np.asarray(designs, dtype=float), per_design, axis=0)
    lowest = np.repeat([lowest_geom_z(robot, model) for model in models], per_design)
    generator = torch.Generator(device=device).manual_seed(seed)
    reset = ResetDesigns(
        torch.as_tensor(factors, dtype=dtype, device=device),
        torch.as_tensor(lowest, dtype=dtype, device=device),
    )
    qpos, qvel = task.reset_state(generator, len(factors), reset)
    qpos, qvel = qpos.double().cpu().numpy(), qvel.double().cpu().numpy()
    return [(qpos[k : k + per_design], qvel[k : k + per_design]) for k in range(0, len(factors), per_design)]


class RestStart:
    """A fixed-base robot's start: the model's qpos0 with every design joint at 0, at rest; a reset adds
    uniform noise of +-`noise` rad on the design joints (the gear-lift's and swing-up's start)."""

    def __init__(self, robot: Robot, noise: float, device: torch.device | str, dtype: torch.dtype) -> None:
        start = robot.model.qpos0.copy()
        start[robot.qpos_adr] = 0.0
        self.noise = noise
        self._qpos = torch.as_tensor(start, dtype=dtype, device=device)
        self._qpos_adr = torch.as_tensor(robot.qpos_adr, device=device)
        self._nv = robot.model.nv

    def state(self, n: int) -> tuple[torch.Tensor, torch.Tensor]:
        """n noise-free starts: qpos [n, nq], qvel [n, nv]."""
        qpos = self._qpos.repeat(n, 1)
        return qpos, torch.zeros((n, self._nv), dtype=qpos.dtype, device=qpos.device)

    def draw(self, generator: torch.Generator, n: int) -> tuple[torch.Tensor, torch.Tensor]:
        """n starts with the design joints' noise drawn from `generator`."""
        qpos, qvel = self.state(n)
        noise = torch.rand(
            (n, len(self._qpos_adr)), generator=generator, dtype=qpos.dtype, device=qpos.device
        )
        qpos[:, self._qpos_adr] += (2.0 * noise - 1.0) * self.noise
        return qpos, qvel
