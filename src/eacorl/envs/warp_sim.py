"""N environments of one robot on MuJoCo Warp: one model on the device for all worlds, designs per world.

MuJoCo Warp kernels read a model field with a leading world dimension per world (`field[world % len]`),
so the one model put on the device (`mujoco_warp.put_model(..., batch_sizes)`) gets an [N, ...] array for
every field a design changes. Which those are is measured, not listed: the factor-1 design and each group
at its lower and at its upper bound (the other factors 1) are built as BatchedSim builds a design's model
(Robot.design_model's model laws, Robot.write_limits' actuator figures, C MuJoCo's mj_setConst), put
through put_model, and compared field by field. Gear ratios change the force ranges or the motor drives'
constants (dcmotor gainprm) and, where the rotor acts, the armature (with `physical` the damping) and the
constants mj_setConst derives from it (inverse weights, actuator_acc0); mass the masses, inertias, subtree
masses and those constants; stiffness jnt_stiffness; link length, compiled per design, the frames,
inertials, geom sizes and positions and what the compiler derives from them (geom_aabb, geom_rbound,
children's body_pos). A law that changes a field MuJoCo Warp holds once for all worlds is refused by name
(dof_length counts only where the model sleeps: sleeping islands alone read it). A new population is
written into the per-world arrays in place, from each design's C model: nothing is rebuilt, and captured
CUDA graphs stay valid. The constants are C MuJoCo's, exactly BatchedSim's: MuJoCo Warp's own set_const
differs (RH5: inverse weights up to 0.5 % apart, and a slide-only body's body_invweight0 altogether).

Same semantics as BatchedSim (eacorl.envs.simulator.Simulator): PD actuators inside every substep, their
torque clipped at the force range or a motor drive's voltage limit; site positions from the last substep's
sensors, contact forces the mean over the substeps. On CUDA the `decimation` substeps (with the sensor reads)
and the reset of finished worlds are each one captured CUDA graph where the CUDA version runs MuJoCo Warp's
graph conditionals (capture_refusal; else the calls run one by one, and the run says so); on Warp's CPU
device (tests) the calls run one by one. The state is float32 torch tensors that share memory with MuJoCo
Warp's arrays (wp.to_torch). A world that C MuJoCo would reset (a non-finite or huge qpos, qvel or qacc, or
more constraint rows than njmax) gets a NaN time, which the env's blow-up check (time jump) catches; it then
resets that world alone. The contact pool is one for all worlds (nconmax per world): a step that overflows
it drops contacts of whichever worlds came last, so it is a ConfigError naming the nconmax it needed,
checked every POOL_CHECK_STEPS steps (one read on the host). Unless given, nconmax and njmax come from a
short C MuJoCo probe of the same designs from the task's start states (probe_constraints), printed at the
start.
"""

from __future__ import annotations

import dataclasses
import gc
import math
from collections.abc import Sequence
from contextlib import contextmanager
from typing import Any

import mujoco
import mujoco_warp as mjw
import numpy as np
import torch
import warp as wp

from eacorl.config.schema import ConfigError
from eacorl.design.design_space import DesignGroup, DesignSpace
from eacorl.design.expansion import expand_to_envs
from eacorl.design.laws import ScaledLimits
from eacorl.envs.robot import Robot
from eacorl.envs.starts import task_start_states
from eacorl.envs.task import Task

# C MuJoCo resets a world whose qpos, qvel or qacc exceed mjMAXVAL (mj_checkPos/Vel/Acc).
_MAXVAL = wp.constant(1.0e10)
# One world's constraint rows beyond njmax (or Jacobian entries beyond njmax_nnz): that world lost
# constraints, as a C MuJoCo world whose arena is full, which C resets. The broadphase and narrowphase flags
# are not a world's own: MuJoCo Warp raises them in every world when the shared contact pool overflows.
_WORLD_OVERFLOW = wp.constant(int(mjw.OverflowType.NEFC | mjw.OverflowType.NJMAX_NNZ))
# Model fields MuJoCo Warp can hold per world: those with a leading '*' dimension (put_model's batch_sizes).
_BATCHABLE = frozenset(
    f.name for f in dataclasses.fields(mjw.Model) if getattr(f.type, "shape", ())[:1] == ("*",)
)
# Fields MuJoCo Warp holds once for all worlds but reads only in sleeping islands (its sleep module).
_SLEEP_ONLY = frozenset({"dof_length"})
# Fields MuJoCo Warp (4.2 on) holds once for all worlds but reads only in its SDF narrowphase, which runs
# only for a model with SDF geoms: the static bounding boxes that a geom's size changes.
_SDF_ONLY = frozenset({"bvh_aabb"})
# MuJoCo Warp's solver loop is a conditional node of the captured graph: CUDA 12.4, in the driver and in
# the toolkit Warp was built with.
_CONDITIONAL_GRAPHS = (12, 4)
# The probe that sizes nconmax and njmax: this long from the home pose, in this many worlds per design.
_PROBE_SECONDS = 1.0
_PROBE_WORLDS = 2
# Policy steps between two reads of the contact pool's peak on the host.
POOL_CHECK_STEPS = 50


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
    nefc: wp.array(dtype=int),
    njmax: int,
    time: wp.array(dtype=float),
    overflows: wp.array(dtype=int),
):
    w = wp.tid()
    if (overflow[w] & _WORLD_OVERFLOW) != 0:
        if not wp.isnan(time[w]):  # once: the flag stays until the world is reset
            wp.printf(
                "eacorl: world %d needed %d constraint rows, over sim.njmax = %d: "
                "it is reset (raise sim.njmax)\n",
                w,
                nefc[w],
                njmax,
            )
            wp.atomic_add(overflows, 0, 1)
        time[w] = wp.nan
    elif _beyond(qpos, w) or _beyond(qvel, w) or _beyond(qacc, w):
        time[w] = wp.nan


@wp.kernel
def _track_pool(ncollision: wp.array(dtype=int), nacon: wp.array(dtype=int), peak: wp.array(dtype=int)):
    """peak[0]: the most entries of the contact pool (broadphase pairs or contacts, all worlds) a step
    needed; both counters go on counting past the pool's end. (The CCD pool is as large, its pairs among
    these.)"""
    peak[0] = wp.max(peak[0], wp.max(ncollision[0], nacon[0]))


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


def capture_refusal(
    driver: tuple[int, int] | None, toolkit: tuple[int, int] | None, mempool: bool
) -> str | None:
    """Why a step on a CUDA device cannot run as captured graphs, in a few words; None where it can.

    driver and toolkit: the CUDA versions of the driver and of the toolkit Warp was built with
    (wp.get_cuda_driver_version(), wp.get_cuda_toolkit_version()); mempool: Warp's memory pool is on for the
    device (a graph's allocations come from it)."""

    def named(version: tuple[int, int] | None) -> str:
        return "unknown" if version is None else ".".join(map(str, version))

    need = named(_CONDITIONAL_GRAPHS)
    if driver is None or driver < _CONDITIONAL_GRAPHS:
        return f"the CUDA driver is {named(driver)}; MuJoCo Warp's graph conditionals need {need}"
    if toolkit is None or toolkit < _CONDITIONAL_GRAPHS:
        return f"Warp was built with CUDA {named(toolkit)}; MuJoCo Warp's graph conditionals need {need}"
    if not mempool:
        return "Warp's memory pool is off on the device"
    return None


@dataclasses.dataclass(frozen=True)
class ConstraintProbe:
    """The most contacts and constraint rows one world needed in one physics step of a C MuJoCo probe."""

    ncon: int
    nefc: int
    worlds: int
    seconds: float  # simulated, per world

    @property
    def nconmax(self) -> int:
        return _with_margin(self.ncon)

    @property
    def njmax(self) -> int:
        return _with_margin(self.nefc)


def _with_margin(peak: int) -> int:
    """Twice a probe's peak, a multiple of 8 and at least 8: a trained policy goes where random targets
    did not."""
    return 8 * max(1, math.ceil(2 * peak / 8))


def probe_constraints(
    robot: Robot,
    models: Sequence[mujoco.MjModel],
    decimation: int,
    starts: Sequence[tuple[np.ndarray, np.ndarray]] | None = None,
    seconds: float = _PROBE_SECONDS,
    worlds_per_model: int = _PROBE_WORLDS,
    seed: int = 0,
) -> ConstraintProbe:
    """Step C MuJoCo worlds of each model for `seconds` from its start states (starts[k]: qpos and qvel of
    each of its worlds, as the task draws them; None: the robot's home pose, at rest) under PD targets drawn
    uniformly over the design joints' ranges each policy step, and keep the most contacts and constraint
    rows of any world in any step."""
    rng = np.random.default_rng(seed)
    unbounded = robot.home_q[:, None] + np.array([-np.pi, np.pi])
    span = np.where(np.isfinite(robot.q_range), robot.q_range, unbounded)
    steps = max(1, round(seconds / (robot.timestep * decimation)))
    no_velocity = np.zeros(len(span))
    ncon = nefc = 0
    for k, model in enumerate(models):  # a loop over the few probe designs
        for w in range(worlds_per_model):
            data = mujoco.MjData(model)
            data.qpos[:] = robot.home_qpos if starts is None else starts[k][0][w]
            if starts is not None:
                data.qvel[:] = starts[k][1][w]
            for _ in range(steps):
                data.ctrl[:] = robot.control(rng.uniform(span[:, 0], span[:, 1]), no_velocity)
                for _ in range(decimation):
                    mujoco.mj_step(model, data)
                    ncon, nefc = max(ncon, data.ncon), max(nefc, data.nefc)
    return ConstraintProbe(ncon, nefc, len(models) * worlds_per_model, steps * decimation * robot.timestep)


def _probe_designs(space: DesignSpace) -> tuple[np.ndarray, list[DesignGroup]]:
    """The factor-1 design, then each group at its lower and at its upper bound, or at its smallest and
    largest part where it has a catalog (a part's figures act only at the parts), the others at 1; and the
    group each of the latter varies."""
    designs, groups = [space.original()], []
    for gi, group in enumerate(space.groups):
        ends = (group.catalog_factors[0], group.catalog_factors[-1]) if group.catalog_factors else ()
        for factor in ends or (group.lower, group.upper):
            design = space.original()
            design[gi] = factor
            designs.append(design)
            groups.append(group)
    return np.array(designs), groups


def _values(obj: Any, prefix: str = "") -> dict[str, Any]:
    """Every value of a MuJoCo Warp model by its dotted name (options nested), arrays as NumPy."""

    def plain(value: Any) -> Any:
        if isinstance(value, wp.array):
            return value.numpy()
        if dataclasses.is_dataclass(value):
            return tuple(plain(getattr(value, f.name)) for f in dataclasses.fields(value))
        if isinstance(value, tuple | list):
            return tuple(plain(v) for v in value)
        return value

    out = {}
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        if f.name == "opt":
            out.update(_values(value, "opt."))
        else:
            out[prefix + f.name] = plain(value)
    return out


def _same(a: Any, b: Any) -> bool:
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return np.shape(a) == np.shape(b) and np.array_equal(a, b, equal_nan=True)
    if isinstance(a, tuple) and isinstance(b, tuple):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    return bool(a == b)


def _put_model(robot: Robot, mjm: mujoco.MjModel, batch_sizes: dict[str, int] | None = None) -> mjw.Model:
    try:
        return mjw.put_model(mjm, batch_sizes=batch_sizes)
    except (NotImplementedError, ValueError) as err:
        raise ConfigError(
            f"sim.backend: MuJoCo Warp cannot run model '{robot.path}': {err}; run it with sim.backend=cpu"
        ) from None


class WarpSim:
    """`num_envs` worlds of `robot` on a Warp device ('cuda', 'cuda:1', or 'cpu'); nconmax and njmax: the
    contacts and constraint rows allocated per world (None: sized by probe_constraints, from the start
    states `task` draws where it is given, else from the home pose)."""

    dtype = torch.float32

    def __init__(
        self,
        robot: Robot,
        num_envs: int,
        decimation: int,
        device: str = "cuda",
        nconmax: int | None = None,
        njmax: int | None = None,
        task: Task | None = None,
    ) -> None:
        self.robot = robot
        self.num_envs = n = num_envs
        self.decimation = decimation
        self._wp_device = wp.get_device(device)
        self.device = torch.device(wp.device_to_torch(self._wp_device))
        space = robot.space
        probes, varied = _probe_designs(space)
        models = self._design_models(
            probes, space.scaled_limits(probes, robot.torque, robot.velocity, robot.armature)
        )
        self._batched = self._per_world_fields(models, varied)
        if nconmax is None or njmax is None:
            starts = None
            if task is not None:
                starts = task_start_states(
                    task, robot, probes, models, _PROBE_WORLDS, self.device, self.dtype
                )
            probe = probe_constraints(robot, models, decimation, starts)
            nconmax = probe.nconmax if nconmax is None else nconmax
            njmax = probe.njmax if njmax is None else njmax
            where = "the task's start states" if task is not None else "the home pose"
            print(
                f"eacorl: warp arrays sized by a C MuJoCo probe ({probe.worlds} worlds of the original "
                f"design and of each group at its bounds, {probe.seconds:g} s of random targets from "
                f"{where}; at most {probe.ncon} contacts and {probe.nefc} constraint rows a world): "
                f"sim.nconmax={nconmax}, sim.njmax={njmax}",
                flush=True,
            )
        self.nconmax, self.njmax = nconmax, njmax
        base = models[0]  # the factor-1 design: the fields no design changes are its own
        with wp.ScopedDevice(self._wp_device):
            self._m = _put_model(robot, base, dict.fromkeys(self._batched, n))
            self._d = mjw.put_data(base, mujoco.MjData(base), nworld=n, nconmax=nconmax, njmax=njmax)
            self._all = wp.ones(n, dtype=wp.bool)
            self._reset_worlds = wp.zeros(n, dtype=wp.bool)
            self._qpos_in = wp.zeros((n, base.nq), dtype=float)
            self._qvel_in = wp.zeros((n, base.nv), dtype=float)
            self._site_adr = wp.array(robot.site_sensor_adr, dtype=int)
            self._contact_adr = wp.array(robot.contact_sensor_adr, dtype=int)
            self._site_pos = wp.zeros((n, len(robot.sites), 3), dtype=float)
            self._contact_force = wp.zeros((n, len(robot.contact_sensors), 3), dtype=float)
            self._pool_peak = wp.zeros(1, dtype=int)
            self._overflows = wp.zeros(1, dtype=int)
            wp.synchronize_device()  # the uploads are done before torch touches the arrays
        d = self._d
        # Views that share memory with MuJoCo Warp's arrays (written in place only).
        self.qpos, self.qvel, self.time = wp.to_torch(d.qpos), wp.to_torch(d.qvel), wp.to_torch(d.time)
        self.site_pos = wp.to_torch(self._site_pos)
        self.contact_force = wp.to_torch(self._contact_force)
        # [1]: worlds reset because their constraint rows overflowed njmax, since the start.
        self.constraint_overflows = wp.to_torch(self._overflows)
        self._pool_peak_t = wp.to_torch(self._pool_peak)
        self._ctrl = wp.to_torch(d.ctrl)
        self._reset_mask = wp.to_torch(self._reset_worlds)
        self._qpos_in_t, self._qvel_in_t = wp.to_torch(self._qpos_in), wp.to_torch(self._qvel_in)
        self._steps = 0
        self._step_graph = self._reset_graph = None
        self._streams: tuple[wp.Stream, wp.Stream] | None = None
        refusal = None
        if self._wp_device.is_cuda:
            # Warp runs on its own stream, ordered against torch's current one by events (no host sync).
            self._streams = (wp.Stream(self._wp_device), wp.stream_from_torch(self.device))
            refusal = capture_refusal(
                wp.get_cuda_driver_version(),
                wp.get_cuda_toolkit_version(),
                wp.is_mempool_enabled(self._wp_device),
            )
            if refusal is not None:
                # The solver then runs its iteration count, not a loop that asks the device when to stop.
                self._m.opt.graph_conditional = False
                print(f"eacorl: warp steps run without CUDA graphs, call by call: {refusal}", flush=True)
        self.set_designs(space.original()[None, :])
        self.set_state(torch.arange(n, device=self.device), self.qpos.clone(), self.qvel.clone())
        if self._wp_device.is_cuda and refusal is None:
            # Capture after one eager run of each, so every kernel is compiled and loaded; a graph keeps
            # the arrays' addresses, which is why designs and states are only ever written in place.
            self._run(None, self._substeps)
            self._step_graph = self._capture(self._substeps)
            self._reset_graph = self._capture(self._reset)
            self.set_state(torch.arange(n, device=self.device), self.qpos.clone(), self.qvel.clone())
            # What that step met, from the model's own qpos0, is no run's.
            self._pool_peak_t.zero_()
            self.constraint_overflows.zero_()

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
        self.drive_back_emf = per_env(robot.drive_back_emf(limits))
        models = self._design_models(designs, limits)
        for name in self._batched:
            field = wp.to_torch(getattr(self._m, name))
            values = np.stack([getattr(model, name) for model in models])[self.design_index]
            field.copy_(torch.as_tensor(values, device=self.device).reshape(field.shape))

    def _design_models(self, designs: np.ndarray, limits: ScaledLimits) -> list[mujoco.MjModel]:
        """Each design's C model as BatchedSim builds it: the model laws (Robot.design_model), the actuator
        figures (Robot.write_limits), and the constants mj_setConst derives from both."""
        robot = self.robot
        models = []
        for k, design in enumerate(designs):  # a loop over the few designs, once per generation
            model = robot.design_model(design)
            robot.write_limits(model, limits, k)
            if robot.actuator_model.rotor or robot.needs_set_const:
                mujoco.mj_setConst(model, mujoco.MjData(model))
            models.append(model)
        return models

    def _per_world_fields(self, models: list[mujoco.MjModel], varied: list[DesignGroup]) -> tuple[str, ...]:
        """The MuJoCo Warp fields in which the probe designs' models (models[1:], each varying one group)
        differ from the factor-1 design's (models[0]); a ConfigError names a law that changes one MuJoCo
        Warp holds once for all worlds."""
        with wp.ScopedDevice("cpu"):  # host copies, compared on the host
            base, *probes = (_values(_put_model(self.robot, model)) for model in models)
        unread = set()
        if not models[0].opt.enableflags & mujoco.mjtEnableBit.mjENBL_SLEEP:
            unread |= _SLEEP_ONLY
        if not (models[0].geom_type == mujoco.mjtGeom.mjGEOM_SDF).any():
            unread |= _SDF_ONLY
        fields: dict[str, None] = {}
        for group, values in zip(varied, probes, strict=True):
            changed = [name for name, value in values.items() if not _same(value, base[name])]
            shared = [f for f in changed if f not in _BATCHABLE and f not in unread]
            if shared:
                raise ConfigError(
                    f"sim.backend: law '{group.law}' (group '{group.name}') changes {', '.join(shared)} per "
                    "design, which MuJoCo Warp holds once for all worlds: run it with sim.backend=cpu"
                )
            fields.update(dict.fromkeys(f for f in changed if f in _BATCHABLE))
        return tuple(fields)

    def set_state(self, env_ids: torch.Tensor, qpos: torch.Tensor, qvel: torch.Tensor) -> None:
        """Put environments env_ids in states (qpos, qvel) at time 0 and evaluate their sensors."""
        if len(env_ids) == 0:
            return
        self._reset_mask.zero_()
        self._reset_mask[env_ids] = True
        self._qpos_in_t[env_ids] = qpos.to(self.dtype)
        self._qvel_in_t[env_ids] = qvel.to(self.dtype)
        self._run(self._reset_graph, self._reset)

    def reset_where(self, mask: torch.Tensor, qpos: torch.Tensor, qvel: torch.Tensor) -> None:
        """set_state of the worlds where mask [N] holds, from states [N, ...] of every world, without
        reading the mask on the host: the reset runs at every call, a forward pass of every world, and
        writes only the masked ones (at thousands of worlds some world ends at nearly every step anyway)."""
        self._reset_mask.copy_(mask)
        self._qpos_in_t.copy_(qpos)
        self._qvel_in_t.copy_(qvel)
        self._run(self._reset_graph, self._reset)

    def step(self, control: torch.Tensor) -> None:
        """Hold control [N, nu] for `decimation` physics steps of every environment."""
        self._ctrl.copy_(control)
        self._run(self._step_graph, self._substeps)
        self._steps += 1
        if self._steps % POOL_CHECK_STEPS == 0:
            self.check_contact_pool()

    def check_contact_pool(self) -> None:
        """A ConfigError if a step so far needed more of the contact pool than it holds (nconmax entries per
        world, shared by all): contacts were then dropped in whichever worlds came last. Reads the host."""
        peak = int(self._pool_peak_t.item())
        pool = self._d.naconmax
        if peak > pool:
            needed = math.ceil(peak / self.num_envs)
            raise ConfigError(
                f"sim.nconmax: MuJoCo Warp's contact pool ({self.nconmax} a world, {pool} for all "
                f"{self.num_envs} worlds) overflowed: a physics step needed {peak} broadphase pairs or "
                f"contacts, {needed} a world; set sim.nconmax={_with_margin(needed)} (twice that)"
            )

    def _substeps(self) -> None:
        m, d, n = self._m, self._d, self.num_envs
        for k in range(self.decimation):
            mjw.step(m, d)
            wp.launch(_track_pool, dim=1, inputs=[d.ncollision, d.nacon], outputs=[self._pool_peak])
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
            inputs=[d.qpos, d.qvel, d.qacc, d.overflow, d.nefc, d.njmax],
            outputs=[d.time, self._overflows],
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
