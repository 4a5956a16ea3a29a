"""N environments stepped together with MuJoCo's threaded rollout, one MjModel per design.

The environments of one design share that design's MjModel: the robot's with the design's model laws
applied (link length compiles a model per design; mass and stiffness write fields), then its actuator
figures (Robot.write_limits: torque limits or motor drive constants, and where the actuator model's rotor
acts its armature, and with `physical` its back-EMF damping). The state
of all environments is one array [N, nstate] (mjSTATE_FULLPHYSICS: time, qpos, qvel, act, ...); every
call steps all of them in C threads, with no Python loop over environments.

It implements eacorl.envs.simulator.Simulator: its torch tensors (float64, CPU) share memory with the
NumPy arrays that MuJoCo writes, so the env and the tasks read the state without a copy.
"""

from __future__ import annotations

import os

import mujoco
import mujoco.rollout
import numpy as np
import torch

from eacorl.design.expansion import expand_to_envs
from eacorl.envs.robot import Robot

_FULL = mujoco.mjtState.mjSTATE_FULLPHYSICS


class BatchedSim:
    device = torch.device("cpu")
    dtype = torch.float64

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
        self._site_pos = np.zeros((num_envs, len(robot.sites), 3))
        self._contact_force = np.zeros((num_envs, len(robot.contact_sensors), 3))
        # Views that share memory with the arrays above (written in place only).
        state = torch.from_numpy(self.state)
        self.time, self.qpos, self.qvel = state[:, 0], state[:, self._qpos], state[:, self._qvel]
        self.site_pos = torch.from_numpy(self._site_pos)
        self.contact_force = torch.from_numpy(self._contact_force)
        # Sensor data columns of the site positions and contact forces, [S, 3] and [C, 3].
        self._site_cols = robot.site_sensor_adr[:, None] + np.arange(3)
        self._contact_cols = robot.contact_sensor_adr[:, None] + np.arange(3)
        # Preallocated rollout buffers: rollout writes every substep; only the last is kept.
        self._control = np.zeros((num_envs, decimation, m.nu))
        self._state_out = np.zeros((num_envs, decimation, self.nstate))
        self._sensor_out = np.empty((num_envs, decimation, m.nsensordata))
        # [N, decimation, nv] the last step's velocity after each substep: what a policy-step sample misses
        # (a joint's peak speed between two policy steps), for the actuator demand of playback.
        self.substep_qvel = torch.from_numpy(self._state_out)[:, :, self._qvel]
        # [N, decimation, nsensordata] the last step's sensor data of each substep (the joints' stop torques).
        self.substep_sensordata = torch.from_numpy(self._sensor_out)
        self.set_designs(robot.space.original()[None, :])

    def set_designs(self, designs: np.ndarray) -> None:
        """Give each design its own model; environment k runs design k // (N / n_designs).

        A design's model is the robot's with its model laws applied (Robot.design_model: a copy with fields
        written, or a compile where geometry changes), then its actuator figures (Robot.write_limits).
        """
        robot = self.robot
        space = robot.space
        designs = np.atleast_2d(space.validate(designs))
        self.design_index = expand_to_envs(len(designs), self.num_envs)
        self.designs = designs
        limits = space.scaled_limits(designs, robot.torque, robot.velocity, robot.armature)
        self.models = []
        for k, design in enumerate(designs):  # a loop over the few designs, once per generation
            model = robot.design_model(design)
            robot.write_limits(model, limits, k)
            if robot.actuator_model.rotor or robot.needs_set_const:
                # Armature and masses act only through the constants mj_setConst derives from them.
                mujoco.mj_setConst(model, mujoco.MjData(model))
            self.models.append(model)
        self._env_models = [self.models[k] for k in self.design_index]
        self.tau_max = torch.from_numpy(limits.torque[self.design_index])
        self.qd_max = torch.from_numpy(limits.velocity[self.design_index])
        self.drive_back_emf = torch.from_numpy(robot.drive_back_emf(limits)[self.design_index])

    def set_state(self, env_ids: torch.Tensor, qpos: torch.Tensor, qvel: torch.Tensor) -> None:
        """Put environments env_ids in states (qpos, qvel) at time 0 and evaluate their sensors."""
        self._write_states(env_ids.numpy(), qpos.numpy(), qvel.numpy())

    def reset_where(self, mask: torch.Tensor, qpos: torch.Tensor, qvel: torch.Tensor) -> None:
        """set_state of the environments where mask [N] holds, from states [N, ...] of every environment."""
        # C MuJoCo runs on the host: the mask is read there, which costs nothing for a CPU tensor.
        ids = np.flatnonzero(mask.numpy())
        self._write_states(ids, qpos.numpy()[ids], qvel.numpy()[ids])

    def _write_states(self, ids: np.ndarray, qpos: np.ndarray, qvel: np.ndarray) -> None:
        if len(ids) == 0:
            return
        state = np.zeros((len(ids), self.nstate))
        state[:, self._qpos] = qpos
        state[:, self._qvel] = qvel
        self.state[ids] = state
        # Sensors of a rollout step are evaluated before it integrates: one step from the new states gives
        # their exact values; the stepped state itself is thrown away.
        _, sensors = self._rollout.rollout(
            [self._env_models[i] for i in ids],
            self._data,
            state,
            np.zeros((len(ids), 1, self.robot.model.nu)),
        )
        self._site_pos[ids] = sensors[:, 0][:, self._site_cols]
        self._contact_force[ids] = sensors[:, 0][:, self._contact_cols]

    def step(self, control: torch.Tensor) -> None:
        """Hold control [N, nu] for `decimation` physics steps of every environment."""
        self._control[:] = control.numpy()[:, None, :]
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
        self._site_pos[:] = self._sensor_out[:, -1][:, self._site_cols]
        # The mean over the substeps: what the contacts carried over the whole policy step.
        self._contact_force[:] = self._sensor_out[:, :, self._contact_cols].mean(axis=1)
