"""N environments stepped together with MuJoCo's threaded rollout, one MjModel per design.

The environments of one design share that design's MjModel; a design writes its actuator force ranges
(torque limits) and, with the physical actuator model, its armature and back-EMF damping into it. The state
of all environments is one array [N, nstate] (mjSTATE_FULLPHYSICS: time, qpos, qvel, act, ...); every
call steps all of them in C threads, with no Python loop over environments.
"""

from __future__ import annotations

import copy
import os

import mujoco
import mujoco.rollout
import numpy as np

from eacorl.design.expansion import expand_to_envs
from eacorl.envs.robot import Robot

_FULL = mujoco.mjtState.mjSTATE_FULLPHYSICS


class BatchedSim:
    def __init__(self, robot: Robot, num_envs: int, decimation: int, num_threads: int = 0) -> None:
        self.robot = robot
        self.num_envs = num_envs
        self.decimation = decimation
        m = robot.model
        self.nthread = num_threads or os.cpu_count() or 1
        self._rollout = mujoco.rollout.Rollout(nthread=self.nthread)
        self._data = [mujoco.MjData(m) for _ in range(self.nthread)]
        self.nstate = mujoco.mj_stateSize(m, _FULL)
        # mjSTATE_FULLPHYSICS starts with time (1), qpos (nq), qvel (nv).
        self._qpos = slice(1, 1 + m.nq)
        self._qvel = slice(1 + m.nq, 1 + m.nq + m.nv)
        self.state = np.zeros((num_envs, self.nstate))
        self.site_pos = np.zeros((num_envs, len(robot.sites), 3))
        # Preallocated rollout buffers: rollout writes every substep; only the last is kept.
        self._control = np.zeros((num_envs, decimation, m.nu))
        self._state_out = np.empty((num_envs, decimation, self.nstate))
        self._sensor_out = np.empty((num_envs, decimation, m.nsensordata))
        self.set_designs(robot.space.original()[None, :])

    @property
    def qpos(self) -> np.ndarray:
        return self.state[:, self._qpos]

    @property
    def qvel(self) -> np.ndarray:
        return self.state[:, self._qvel]

    @property
    def time(self) -> np.ndarray:
        return self.state[:, 0]

    def set_designs(self, designs: np.ndarray) -> None:
        """Give each design its own model copy; environment k runs design k // (N / n_designs)."""
        robot = self.robot
        space = robot.space
        designs = np.atleast_2d(space.validate(designs))
        self.design_index = expand_to_envs(len(designs), self.num_envs)
        self.designs = designs
        limits = space.scaled_limits(designs, robot.torque, robot.velocity, robot.armature)
        self.models = []
        for k in range(len(designs)):  # a loop over the few designs, once per generation
            model = copy.copy(robot.model)
            model.actuator_forcerange[robot.actuator_ids] = np.stack(
                [-limits.torque[k], limits.torque[k]], axis=1
            )
            if space.physical_actuators:
                model.dof_armature[robot.dof_adr] = limits.armature[k]
                model.dof_damping[robot.dof_adr] = robot.damping + limits.back_emf_damping[k]
            self.models.append(model)
        self._env_models = [self.models[k] for k in self.design_index]
        self.tau_max = limits.torque[self.design_index]
        self.qd_max = limits.velocity[self.design_index]

    def set_state(self, env_ids: np.ndarray, qpos: np.ndarray, qvel: np.ndarray) -> None:
        """Put environments env_ids in states (qpos, qvel) at time 0 and evaluate their site positions."""
        if len(env_ids) == 0:
            return
        state = np.zeros((len(env_ids), self.nstate))
        state[:, self._qpos] = qpos
        state[:, self._qvel] = qvel
        self.state[env_ids] = state
        # Sensors of a rollout step are evaluated before it integrates: one step from the new states gives
        # their exact site positions; the stepped state itself is thrown away.
        _, sensors = self._rollout.rollout(
            [self._env_models[i] for i in env_ids],
            self._data,
            state,
            np.zeros((len(env_ids), 1, self.robot.model.nu)),
        )
        # An explicit site count: reshape(n, -1, 3) cannot infer -1 from an empty array (no sites).
        n_sites = len(self.robot.sites)
        self.site_pos[env_ids] = sensors[:, 0].reshape(len(env_ids), n_sites, 3)

    def step(self, control: np.ndarray) -> None:
        """Hold control [N, nu] for `decimation` physics steps of every environment."""
        self._control[:] = control[:, None, :]
        self._rollout.rollout(
            self._env_models,
            self._data,
            self.state,
            self._control,
            skip_checks=True,
            nstep=self.decimation,
            state=self._state_out,
            sensordata=self._sensor_out,
        )
        self.state[:] = self._state_out[:, -1]
        self.site_pos[:] = self._sensor_out[:, -1].reshape(self.num_envs, len(self.robot.sites), 3)
