"""The protocol a task implements to run in CodesignVecEnv, and the batched frame it reads.

A task is pure torch functions of a `Frame` (batched tensors on the simulator's device, one row per
environment): it never steps physics, never loops over environments, never copies to the host and keeps
no per-environment state, so the same task runs on the CPU and on a GPU backend. The env owns the state
(simulation, actions, episode bookkeeping) and hands the task a fresh Frame after every policy step.

Action convention (shared by all tasks, applied by the env): the policy outputs [N, 2 J] for the J design
joints, a position half and a velocity half; q* = q_home + task.action_scale * a_pos and
qd* = task.velocity_scale * a_vel, clipped to the joint range and to +-qdot_max(d).

The protocol is public API (eacorl.utils.protocols.API_VERSION): `checked_task` holds a task to it when its
environments are built, adapting one written to API 1 (`reset_state(generator, n)`, eacorl 0.1).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Protocol

import torch

from eacorl.utils.protocols import described, positional_arity_ok, refused, warn_adapted


@dataclass(frozen=True)
class ContactSensor:
    """The net contact force that object 1 exerts on object 2, summed over their contacts (world frame).

    Each side names at most one of a geom, a body or a body's subtree; a side that names none matches
    anything. Robot adds it as a MuJoCo contact sensor (data=force, reduce=netforce).
    """

    name: str
    geom1: str | None = None
    body1: str | None = None
    subtree1: str | None = None
    geom2: str | None = None
    body2: str | None = None
    subtree2: str | None = None


@dataclass(frozen=True)
class Frame:
    """What the task sees after a policy step: torch tensors [N, ...] on the simulator's device, in its
    dtype (float64 on the CPU backend, float32 on MuJoCo Warp) unless noted.

    `site_pos` comes from MuJoCo framepos sensors, which are evaluated at the start of each physics step,
    so it lags qpos/qvel by one physics substep (5 ms on RH5); at reset it is exact.
    """

    qpos: torch.Tensor  # [N, nq] full generalised positions (free joint first where there is one)
    qvel: torch.Tensor  # [N, nv]
    q: torch.Tensor  # [N, J] design-joint positions, in DesignSpace.joints order
    qd: torch.Tensor  # [N, J] design-joint velocities
    qd_prev: torch.Tensor  # [N, J] design-joint velocities one policy step earlier
    site_pos: torch.Tensor  # [N, S, 3] world positions of task.sites, in that order
    actions: torch.Tensor  # [N, 2 J] the actions just applied (clipped, finite)
    prev_actions: torch.Tensor  # [N, 2 J] the actions of the step before
    pd_torque: torch.Tensor  # [N, J] PD torque kp (q* - q) + kd (qd* - qd) BEFORE clipping, at the new state
    # [N, J] the drive torque: the PD torque clipped to +-tau_max(d), a motor drive's with its back-EMF
    # compensation added before the clip (the joint gets it less that back-EMF: Robot.drive_back_emf)
    torque: torch.Tensor
    tau_max: torch.Tensor  # [N, J] torque limit of each env's design
    qd_max: torch.Tensor  # [N, J] velocity limit of each env's design
    # [N, C, 3] task.contact_sensors' net forces (N, world frame), averaged over the policy step's physics
    # substeps: the mean force over the step (impulse / dt), so a short hit counts by what it carried.
    contact_force: torch.Tensor
    dt: float  # policy step (s) = timestep * decimation


@dataclass(frozen=True)
class ResetDesigns:
    """What `Task.reset_state` knows of the designs of the environments it starts: tensors [n, ...] on the
    simulator's device, in its dtype, a row per environment being reset.

    `home_lowest_z` is measured in each design's own model, as the design laws built it (a link length
    compiles one), by MuJoCo's kinematics: subtracting it from the height of the robot's root (a free
    joint's z, a vertical slide at the root) starts that design in the home pose with its lowest point on
    the floor, z = 0, whatever its legs' length.
    """

    factors: torch.Tensor  # [n, G] design factors, in DesignSpace.names order
    # [n] world height of the lowest point of the robot's colliding geoms (those on bodies a joint moves) in
    # the home pose (the robot's home qpos); NaN where the robot has none
    home_lowest_z: torch.Tensor


class Task(Protocol):
    """A task: a start-state distribution, observations, reward terms, termination and success.

    Construct it with the Robot it runs on (joint indices, home pose and ranges come from there) and the
    simulator's device and dtype, on which it keeps its constants. Every method is a pure function of its
    arguments returning batched tensors on that device. A task's environment factory (TaskDef.env) builds
    it and hands it to `CodesignVecEnv`, which checks it (`checked_task`).

    Attributes:
        sites: Sites whose world positions the env tracks (Frame.site_pos); Robot adds their sensors.
        contact_sensors: Contact forces the env tracks (Frame.contact_force).
        reward_weights: Term name -> weight w_i of R = sum_i w_i r_i (dt scaling included).
        penalty_terms: Regularisation terms (smoothness, effort, limits) that a penalty curriculum ramps in,
            never the terms that define the task (CodesignCfg.penalty_curriculum_iterations).
        action_scale: Rad (or m) of position target per unit action.
        velocity_scale: Rad/s (or m/s) of velocity target per unit action.
        clip_actions: Raw actions are clipped to +-clip_actions (NaN actions become 0).
    """

    sites: tuple[str, ...]
    contact_sensors: tuple[ContactSensor, ...]
    reward_weights: Mapping[str, float]
    penalty_terms: tuple[str, ...]
    action_scale: float
    velocity_scale: float
    clip_actions: float

    def reset_state(
        self, generator: torch.Generator, n: int, designs: ResetDesigns
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """Start states of n environments: qpos [n, nq], qvel [n, nv], drawn with `generator` only.

        `designs` holds the n environments' designs, row for row: a start may depend on them (each design
        standing on its own feet: subtract `designs.home_lowest_z` from the root's height).
        """
        ...

    def observations(self, frame: Frame) -> dict[str, torch.Tensor]:
        """Observation groups: "policy" [N, P] required; "privileged" [N, C] optional (critic only).

        The env adds the "design" group (the design factors) itself.
        """
        ...

    def reward_terms(self, frame: Frame) -> dict[str, torch.Tensor]:
        """Unweighted reward terms r_i, each [N]; keys are those of reward_weights."""
        ...

    def terminated(self, frame: Frame) -> torch.Tensor:
        """[N] bool: the episode failed (not a time-out). Numerical blow-ups are handled by the env."""
        ...

    def success(self, frame: Frame) -> torch.Tensor:
        """[N] bool: the task is achieved at this step; an episode succeeds if this holds at any step."""
        ...

    def episode_metrics(self, frame: Frame) -> dict[str, torch.Tensor]:
        """Per-step [N] figures whose maximum over each episode the env logs as Episode_Metric/<name>."""
        ...


# Each method of the protocol and the positional arguments it takes (self not counted).
_METHODS = {
    "reset_state": 3,
    "observations": 1,
    "reward_terms": 1,
    "terminated": 1,
    "success": 1,
    "episode_metrics": 1,
}
_ATTRIBUTES = (
    "sites",
    "contact_sensors",
    "reward_weights",
    "penalty_terms",
    "action_scale",
    "velocity_scale",
    "clip_actions",
)


class _ResetWithoutDesigns:
    """A task written to API 1 as this protocol calls it: reset_state without the designs, whose starts
    then cannot depend on them; everything else is the task's own."""

    def __init__(self, task: Any) -> None:
        self.task = task

    def reset_state(
        self, generator: torch.Generator, n: int, designs: ResetDesigns
    ) -> tuple[torch.Tensor, torch.Tensor]:
        return self.task.reset_state(generator, n)

    def __getattr__(self, name: str) -> Any:
        if name == "task":  # not set yet (copy and pickle build the object without __init__)
            raise AttributeError(name)
        return getattr(self.task, name)


def checked_task(task: Any, where: str | None = None) -> Task:
    """`task` held to the Task protocol before its environments run.

    A task of API 1, whose `reset_state(generator, n)` takes no designs, comes back adapted (called without
    them) with a FutureWarning; one without a method or attribute of the protocol, or whose method takes
    other arguments, is a ConfigError of one line. `where` names the task in messages (its run's
    `task` reference); its class is named beside it.
    """
    if isinstance(task, _ResetWithoutDesigns):
        return task  # checked and adapted already (make_simulator, then the env)
    where = f"task '{where}' ({described(task)})" if where else f"task {described(task)}"
    for name in _ATTRIBUTES:
        if not hasattr(task, name):
            raise refused(where, f"it has no attribute Task.{name}", "add it (eacorl.envs.task.Task)")
    for name, count in _METHODS.items():
        method = getattr(task, name, None)
        if not callable(method):
            raise refused(where, f"it has no method Task.{name}", "add it (eacorl.envs.task.Task)")
        if positional_arity_ok(method, count) is False:
            if name == "reset_state" and positional_arity_ok(method, 2):
                warn_adapted(
                    where,
                    "Task.reset_state(generator, n)",
                    "passes reset_state(generator, n, designs) (eacorl.envs.task.ResetDesigns)",
                    "add the argument designs",
                )
                return _ResetWithoutDesigns(task)  # type: ignore[return-value]
            arguments = "generator, n, designs" if name == "reset_state" else "frame"
            raise refused(
                where,
                f"Task.{name} cannot be called as {name}({arguments})",
                f"give it the arguments ({arguments}) (eacorl.envs.task.Task)",
            )
    return task
