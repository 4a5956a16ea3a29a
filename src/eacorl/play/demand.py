"""Actuator demand: what a run's best policy asks of each joint's actuator, step by step, on given designs.

Each design runs one deterministic (mean-action) episode of the evaluation's length on every environment
of a PlaySession, all from the same start states (the env is reseeded before each design), so that the
designs compare episode for episode. The per-step figures come from the env's own Frame, which it hands
the task after every policy step; a stand-in task keeps a copy of each (_FrameTap), and the joint speeds
and stop torques of each physics substep of that step from the CPU backend that playback runs on
(BatchedSim).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch

from eacorl.design.design_space import DesignSpace
from eacorl.envs.batched_sim import BatchedSim
from eacorl.envs.task import Frame, Task
from eacorl.play.session import PlaySession


@dataclass(frozen=True)
class DemandRecord:
    """One design's episodes: per-step arrays [T, E, ...] (policy steps, episodes), joints in space order."""

    label: str  # what the design is in the figures and tables: "original", "best" or "given"
    space: DesignSpace  # the run's design space: groups and joints
    design: np.ndarray  # [G] factors
    torque: np.ndarray  # [T, E, J] drive torque: the PD torque clipped to +-tau_max (Frame.torque)
    qd: np.ndarray  # [T, E, J] joint speed
    q: np.ndarray  # [T, E, J] joint position
    q_range: np.ndarray  # [J, 2] each joint's range (+-inf where it has none)
    # [T, E, D, J] joint speed after each of the D physics substeps of each policy step (the last is qd):
    # a peak between two policy steps, which qd alone misses
    qd_substeps: np.ndarray
    valid: np.ndarray  # [T, E] bool: the step belongs to the episode (False after an early termination)
    tau_max: np.ndarray  # [J] this design's torque limit
    qd_max: np.ndarray  # [J] this design's speed limit (the no-load speed with the physical model)
    back_emf: np.ndarray  # [J] N m s/rad: the physical model's back-EMF damping (0 in the ideal model)
    tau_original: np.ndarray  # [J] torque limit at factor 1, the figures' common unit
    qd_original: np.ndarray  # [J] speed limit at factor 1
    # [T, E, J] the torque each joint's stop exerts (MuJoCo's joint-limit force), mean over the step's
    # substeps; 0 for a joint without a range
    stop_torque: np.ndarray
    contact_names: tuple[str, ...]  # the task's contact sensors
    contact_force: np.ndarray  # [T, E, C] norm of each contact sensor's force (N)
    body_bar_load: np.ndarray | None  # [T, E] the chin-up's bar load on non-hand parts (robot weights)
    dt: float  # policy step (s)

    @property
    def output_torque(self) -> np.ndarray:
        """[T, E, J] the torque the actuator delivers: the drive torque less the back-EMF term.

        With the physical model it lies between the lines tau = +-tau_max - back_emf * qd, on a line while
        the drive saturates; in the ideal model it is the drive torque.
        """
        return self.torque - self.back_emf * self.qd


def record_demand(
    run: Path, design: np.ndarray | None = None, seed: int | None = None, original: bool = True
) -> list[DemandRecord]:
    """RUN's best policy on the original design, then on its best design (or `design`) unless that is the
    original; one episode per environment of a PlaySession each (seed: of the start states). With
    original=False, on the best (or given) design alone."""
    session = PlaySession(run, design, seed=seed, stop_sensors=True)
    designs = {"original": session.space.original()}
    if not np.allclose(session.design, designs["original"]):
        designs["best" if session.is_best else "given"] = session.design
        if not original:
            del designs["original"]
    env = session.env
    tap = _FrameTap(env.task, env.sim)
    env.task = tap
    try:
        return [_record(session, tap, d, label) for label, d in designs.items()]
    finally:
        env.task = tap.task


def _record(session: PlaySession, tap: _FrameTap, design: np.ndarray, label: str) -> DemandRecord:
    env, robot = session.env, session.env.robot
    running = np.ones(env.num_envs, dtype=bool)
    steps: list[dict[str, np.ndarray]] = []
    valid = []
    # Resets too: the env must not update in place, outside inference mode, tensors made inside it.
    with torch.inference_mode():
        env.seed(session.seed)  # every design from the same start states
        env.set_designs(design[None])
        obs = env.get_observations()
        for _ in range(session.episode_steps):
            obs, _, dones, _ = env.step(session.actor(obs))
            steps.append(tap.take())
            valid.append(running.copy())
            running &= ~_numpy(dones).astype(bool)
    per_step = {key: np.stack([s[key] for s in steps]) for key in steps[0]}
    limits = session.space.scaled_limits(design[None], robot.torque, robot.velocity, robot.armature)
    return DemandRecord(
        label=label,
        space=session.space,
        design=design,
        torque=per_step["torque"],
        qd=per_step["qd"],
        q=per_step["q"],
        q_range=np.asarray(robot.q_range, dtype=float),
        qd_substeps=per_step["qd_substeps"],
        valid=np.stack(valid),
        tau_max=limits.torque[0],
        qd_max=limits.velocity[0],
        back_emf=limits.back_emf_damping[0],
        tau_original=np.asarray(robot.torque, dtype=float),
        qd_original=np.asarray(robot.velocity, dtype=float),
        stop_torque=per_step["stop_torque"],
        contact_names=tuple(sensor.name for sensor in tap.task.contact_sensors),
        contact_force=per_step["contact_force"],
        body_bar_load=per_step.get("body_bar_load"),
        dt=float(env.dt),
    )


class _FrameTap:
    """Stands in for the env's task and keeps what the demand needs of each step's Frame.

    The env scores every step's Frame with task.reward_terms, once, before it resets the environments that
    finished, so the tap also sees each episode's last step; everything else goes to the task itself.
    """

    def __init__(self, task: Task, sim: BatchedSim) -> None:
        self.task = task
        self._sim = sim
        self._dof_adr = sim.robot.dof_adr
        adr = sim.robot.limit_sensor_adr
        self._limited = adr >= 0
        self._limit_adr = adr[self._limited]
        self._last: dict[str, np.ndarray] | None = None
        # The chin-up's load on the robot's other parts: what says whether the hands alone lift it.
        self._bar_load = getattr(task, "body_bar_load", None)

    def __getattr__(self, name: str) -> Any:
        return getattr(self.task, name)

    def reward_terms(self, frame: Frame) -> dict[str, Any]:
        # Copies: the simulator updates some of the Frame's arrays in place on its next step.
        self._last = {
            "torque": _numpy(frame.torque).copy(),
            "qd": _numpy(frame.qd).copy(),
            "q": _numpy(frame.q).copy(),
            "qd_substeps": _numpy(self._sim.substep_qvel[:, :, self._dof_adr]),  # indexing copies
            "contact_force": np.linalg.norm(_numpy(frame.contact_force), axis=-1),
            "stop_torque": self._stop_torque(),
        }
        if self._bar_load is not None:
            self._last["body_bar_load"] = _numpy(self._bar_load(frame)).copy()
        return self.task.reward_terms(frame)

    def _stop_torque(self) -> np.ndarray:
        """[E, J] each joint's stop torque over the step just taken (mean over its substeps)."""
        sensors = _numpy(self._sim.substep_sensordata[:, :, self._limit_adr])
        stop = np.zeros((len(sensors), len(self._limited)))
        stop[:, self._limited] = sensors.mean(axis=1)
        return stop

    def take(self) -> dict[str, np.ndarray]:
        """The Frame of the step just taken; each step's is taken once."""
        if self._last is None:
            raise RuntimeError("the env stepped without scoring a Frame: the demand cannot be recorded")
        last, self._last = self._last, None
        return last


def _numpy(x: Any) -> np.ndarray:
    """A float64 NumPy array of an array or a (possibly device) tensor."""
    if isinstance(x, torch.Tensor):
        x = x.detach().cpu().numpy()
    return np.asarray(x, dtype=np.float64)
