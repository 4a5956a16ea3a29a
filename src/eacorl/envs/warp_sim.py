"""N environments of one robot on MuJoCo Warp: one model on the device for all worlds, designs per world.

MuJoCo Warp kernels read a model field with a leading world dimension per world (`field[world % len]`),
so the one model put on the device (`mujoco_warp.put_model(..., batch_sizes)`) gets an [N, ...] array for
every field a design changes: the actuator force ranges (the torque limits) and, with the physical
actuator model, the joint armature and damping and the constants mj_setConst derives from the armature
(dof/body/tendon inverse weights, actuator_acc0; MuJoCo Warp adds the armature to the mass matrix
directly, so it needs no dof_M0). A new population is written into these arrays in place: nothing is
rebuilt, and the captured CUDA graphs stay valid. The constants come from C MuJoCo's mj_setConst on each
design's model copy, exactly BatchedSim's: MuJoCo Warp's own set_const differs from it (RH5: inverse
weights up to 0.5 % apart, and a slide-only body's body_invweight0 altogether).

Same semantics as BatchedSim (eacorl.envs.simulator.Simulator): PD actuators inside every substep, their
torque clipped at the force range; site positions from the last substep's sensors, contact forces the mean
over the substeps. On CUDA the `decimation` substeps (with the sensor reads) and the reset of finished
worlds are each one captured CUDA graph; on Warp's CPU device (tests) the same calls run one by one. The
state is float32 torch tensors that share memory with MuJoCo Warp's arrays (wp.to_torch). A world that C
MuJoCo would reset (a non-finite or huge qpos, qvel or qacc, or constraint and contact arrays that
overflow) gets a NaN time, which the env's blow-up check (time jump) catches; it then resets the world.
"""

from __future__ import annotations

import copy
import gc
from contextlib import contextmanager

import mujoco
import mujoco_warp as mjw
import numpy as np
import torch
import warp as wp

from eacorl.config.schema import ConfigError
from eacorl.design.expansion import expand_to_envs
from eacorl.design.laws import ScaledLimits
from eacorl.envs.robot import Robot

# C MuJoCo resets a world whose qpos, qvel or qacc exceed mjMAXVAL (mj_checkPos/Vel/Acc).
_MAXVAL = wp.constant(1.0e10)
# Overflows that drop constraints or contacts: C MuJoCo resets the data when its arena is full.
_LOST_CONSTRAINTS = int(
    mjw.OverflowType.NEFC
    | mjw.OverflowType.NJMAX_NNZ
    | mjw.OverflowType.BROADPHASE
    | mjw.OverflowType.NARROWPHASE
)
# Model fields a design writes with the physical actuator model, and those mj_setConst derives from them.
_PHYSICAL_FIELDS = ("dof_armature", "dof_damping", "dof_invweight0", "body_invweight0", "actuator_acc0")


@wp.kernel
def _read_sensors(
    sensordata: wp.array2d(dtype=float),
    adr: wp.array(dtype=int),
    weight: float,
    accumulate: int,
    worlds: wp.array(dtype=wp.bool),
    out: wp.array3d(dtype=float),
):
    """out[w, s] (+)= weight * the 3-vector sensor at adr[s], in the worlds selected."""
    w, s, i = wp.tid()
    if not worlds[w]:
        return
    value = weight * sensordata[w, adr[s] + i]
    if accumulate:
        out[w, s, i] = out[w, s, i] + value
    else:
        out[w, s, i] = value


@wp.kernel
def _write_state(
    worlds: wp.array(dtype=wp.bool),
    qpos_in: wp.array2d(dtype=float),
    qvel_in: wp.array2d(dtype=float),
    qpos: wp.array2d(dtype=float),
    qvel: wp.array2d(dtype=float),
):
    w = wp.tid()
    if not worlds[w]:
        return
    for i in range(qpos.shape[1]):
        qpos[w, i] = qpos_in[w, i]
    for i in range(qvel.shape[1]):
        qvel[w, i] = qvel_in[w, i]


@wp.func
def _beyond(x: wp.array2d(dtype=float), w: int) -> bool:
    for i in range(x.shape[1]):  # noqa: SIM110 (a Warp function has no any() of a generator)
        if not (wp.abs(x[w, i]) < _MAXVAL):  # NaN fails every comparison
            return True
    return False


@wp.kernel
def _flag_diverged(
    qpos: wp.array2d(dtype=float),
    qvel: wp.array2d(dtype=float),
    qacc: wp.array2d(dtype=float),
    overflow: wp.array(dtype=int),
    lost: int,
    time: wp.array(dtype=float),
):
    w = wp.tid()
    if (overflow[w] & lost) != 0 or _beyond(qpos, w) or _beyond(qvel, w) or _beyond(qacc, w):
        time[w] = wp.nan


@contextmanager
def _no_gc():
    """Python's garbage collector paused: a Warp array freed during a capture would record its free."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


class WarpSim:
    """`num_envs` worlds of `robot` on a Warp device ('cuda', 'cuda:1', or 'cpu'); nconmax and njmax: the
    contacts and constraint rows allocated per world (None: MuJoCo Warp's estimate for the model)."""

    dtype = torch.float32

    def __init__(
        self,
        robot: Robot,
        num_envs: int,
        decimation: int,
        device: str = "cuda",
        nconmax: int | None = None,
        njmax: int | None = None,
    ) -> None:
        space = robot.space
        if space.model_groups:
            laws = ", ".join(f"law '{g.law}' (group '{g.name}')" for _, g in space.model_groups)
            raise ConfigError(
                f"sim.backend: the warp backend runs one model for every world and varies only the "
                f"actuator limits per world (actuator laws, the physical actuator model); {laws} changes "
                "the model itself per design: run it with sim.backend=cpu"
            )
        self.robot = robot
        self.num_envs = n = num_envs
        self.decimation = decimation
        self._wp_device = wp.get_device(device)
        self.device = torch.device(wp.device_to_torch(self._wp_device))
        mjm = robot.model
        self._physical_fields = ()
        if space.physical_actuators:
            self._physical_fields = _PHYSICAL_FIELDS + (("tendon_invweight0",) if mjm.ntendon else ())
        batched = ("actuator_forcerange", *self._physical_fields)
        with wp.ScopedDevice(self._wp_device):
            try:
                self._m = mjw.put_model(mjm, batch_sizes=dict.fromkeys(batched, n))
            except (NotImplementedError, ValueError) as err:
                raise ConfigError(
                    f"sim.backend: MuJoCo Warp cannot run model '{robot.path}': {err}; run it with "
                    "sim.backend=cpu"
                ) from None
            self._d = mjw.put_data(mjm, mujoco.MjData(mjm), nworld=n, nconmax=nconmax, njmax=njmax)
            self._all = wp.ones(n, dtype=wp.bool)
            self._reset_worlds = wp.zeros(n, dtype=wp.bool)
            self._qpos_in = wp.zeros((n, mjm.nq), dtype=float)
            self._qvel_in = wp.zeros((n, mjm.nv), dtype=float)
            self._site_adr = wp.array(robot.site_sensor_adr, dtype=int)
            self._contact_adr = wp.array(robot.contact_sensor_adr, dtype=int)
            self._site_pos = wp.zeros((n, len(robot.sites), 3), dtype=float)
            self._contact_force = wp.zeros((n, len(robot.contact_sensors), 3), dtype=float)
            wp.synchronize_device()  # the uploads are done before torch touches the arrays
        d = self._d
        # Views that share memory with MuJoCo Warp's arrays (written in place only).
        self.qpos, self.qvel, self.time = wp.to_torch(d.qpos), wp.to_torch(d.qvel), wp.to_torch(d.time)
        self.site_pos = wp.to_torch(self._site_pos)
        self.contact_force = wp.to_torch(self._contact_force)
        self._ctrl = wp.to_torch(d.ctrl)
        self._reset_mask = wp.to_torch(self._reset_worlds)
        self._qpos_in_t, self._qvel_in_t = wp.to_torch(self._qpos_in), wp.to_torch(self._qvel_in)
        self._forcerange = wp.to_torch(self._m.actuator_forcerange)  # [N, nu, 2]
        self._act_ids = torch.as_tensor(robot.actuator_ids, device=self.device)
        self._step_graph = self._reset_graph = None
        self._streams: tuple[wp.Stream, wp.Stream] | None = None
        if self._wp_device.is_cuda:
            # Warp runs on its own stream, ordered against torch's current one by events (no host sync).
            self._streams = (wp.Stream(self._wp_device), wp.stream_from_torch(self.device))
        self.set_designs(space.original()[None, :])
        self.set_state(torch.arange(n, device=self.device), self.qpos.clone(), self.qvel.clone())
        if self._streams is not None and wp.is_mempool_enabled(self._wp_device):
            # Capture after one eager run of each, so every kernel is compiled and loaded; a graph keeps
            # the arrays' addresses, which is why designs and states are only ever written in place.
            self.step(self._ctrl.clone())
            self._step_graph = self._capture(self._substeps)
            self._reset_graph = self._capture(self._reset)
            self.set_state(torch.arange(n, device=self.device), self.qpos.clone(), self.qvel.clone())

    def set_designs(self, designs: np.ndarray) -> None:
        """Write designs [n_designs, G] into the per-world fields; environment k runs design k // (N / n)."""
        robot = self.robot
        space = robot.space
        designs = np.atleast_2d(space.validate(designs))
        self.design_index = expand_to_envs(len(designs), self.num_envs)
        self.designs = designs
        limits = space.scaled_limits(designs, robot.torque, robot.velocity, robot.armature)

        def per_env(values: np.ndarray) -> torch.Tensor:
            return torch.as_tensor(values[self.design_index], dtype=self.dtype, device=self.device)

        self.tau_max = per_env(limits.torque)
        self.qd_max = per_env(limits.velocity)
        self._forcerange[:, self._act_ids] = torch.stack([-self.tau_max, self.tau_max], dim=-1)
        for name, values in self._physical_values(limits).items():
            field = wp.to_torch(getattr(self._m, name))
            field.copy_(per_env(values).reshape(field.shape))

    def _physical_values(self, limits: ScaledLimits) -> dict[str, np.ndarray]:
        """[n_designs, ...] of each physical field: the designs' armature and damping, each written into a
        copy of the model, and the constants mj_setConst derives from them there."""
        if not self._physical_fields:
            return {}
        robot = self.robot
        models = []
        for k in range(len(limits.armature)):  # a loop over the few designs, once per generation
            model = copy.copy(robot.model)
            model.dof_armature[robot.dof_adr] = limits.armature[k]
            model.dof_damping[robot.dof_adr] = robot.damping + limits.back_emf_damping[k]
            mujoco.mj_setConst(model, mujoco.MjData(model))
            models.append(model)
        return {name: np.stack([getattr(model, name) for model in models]) for name in self._physical_fields}

    def set_state(self, env_ids: torch.Tensor, qpos: torch.Tensor, qvel: torch.Tensor) -> None:
        """Put environments env_ids in states (qpos, qvel) at time 0 and evaluate their sensors."""
        if len(env_ids) == 0:
            return
        self._reset_mask.zero_()
        self._reset_mask[env_ids] = True
        self._qpos_in_t[env_ids] = qpos.to(self.dtype)
        self._qvel_in_t[env_ids] = qvel.to(self.dtype)
        self._run(self._reset_graph, self._reset)

    def step(self, control: torch.Tensor) -> None:
        """Hold control [N, nu] for `decimation` physics steps of every environment."""
        self._ctrl.copy_(control)
        self._run(self._step_graph, self._substeps)

    def _substeps(self) -> None:
        m, d, n = self._m, self._d, self.num_envs
        for k in range(self.decimation):
            mjw.step(m, d)
            # Sensors are evaluated at the start of each step: substep k's contact forces, averaged.
            wp.launch(
                _read_sensors,
                dim=(n, len(self.robot.contact_sensors), 3),
                inputs=[d.sensordata, self._contact_adr, 1.0 / self.decimation, int(k > 0), self._all],
                outputs=[self._contact_force],
            )
        wp.launch(
            _read_sensors,
            dim=(n, len(self.robot.sites), 3),
            inputs=[d.sensordata, self._site_adr, 1.0, 0, self._all],
            outputs=[self._site_pos],
        )
        wp.launch(
            _flag_diverged,
            dim=n,
            inputs=[d.qpos, d.qvel, d.qacc, d.overflow, _LOST_CONSTRAINTS],
            outputs=[d.time],
        )

    def _reset(self) -> None:
        """Reset the worlds in _reset_worlds to the staged states, then evaluate their sensors."""
        m, d, n, worlds = self._m, self._d, self.num_envs, self._reset_worlds
        mjw.reset_data(m, d, reset=worlds)  # time 0, no warm start, no contacts, overflow cleared
        wp.launch(
            _write_state, dim=n, inputs=[worlds, self._qpos_in, self._qvel_in], outputs=[d.qpos, d.qvel]
        )
        # Every world's derived quantities at its current state; the others' reported sensors are kept.
        mjw.forward(m, d)
        for adr, out, count in (
            (self._site_adr, self._site_pos, len(self.robot.sites)),
            (self._contact_adr, self._contact_force, len(self.robot.contact_sensors)),
        ):
            wp.launch(
                _read_sensors, dim=(n, count, 3), inputs=[d.sensordata, adr, 1.0, 0, worlds], outputs=[out]
            )

    @contextmanager
    def _ordered(self):
        """Warp work on this device, after the torch work queued so far and before torch's next."""
        with wp.ScopedDevice(self._wp_device):
            if self._streams is None:  # CPU: torch and Warp both run synchronously
                yield
                return
            warp_stream, torch_stream = self._streams
            warp_stream.wait_stream(torch_stream)
            with wp.ScopedStream(warp_stream):
                yield
            torch_stream.wait_stream(warp_stream)

    def _run(self, graph: wp.Graph | None, launch) -> None:
        with self._ordered():
            if graph is not None:
                wp.capture_launch(graph)
            else:
                launch()

    def _capture(self, launch) -> wp.Graph:
        # Every kernel is loaded by the eager run before: loading all of MuJoCo Warp's would compile its
        # unused modules too.
        with self._ordered(), _no_gc(), wp.ScopedCapture(force_module_load=False) as capture:
            launch()
        return capture.graph


def peak_device_memory(device: torch.device) -> int:
    """Bytes at the peak on a CUDA device: torch's allocations plus Warp's memory pool (MuJoCo Warp's
    arrays; without a pool Warp allocates outside any count)."""
    wp_device = wp.get_device(str(device))
    pool = wp.get_mempool_used_mem_high(wp_device) if wp.is_mempool_enabled(wp_device) else 0
    return torch.cuda.max_memory_allocated(device) + pool
