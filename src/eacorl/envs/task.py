"""The protocol a task implements to run in CodesignVecEnv, and the batched frame it reads.

A task is pure functions of a `Frame` (batched arrays, one row per environment): it never steps physics,
never loops over environments and keeps no per-environment state. The env owns the state (simulation,
actions, episode bookkeeping) and hands the task a fresh Frame after every policy step.

Action convention (shared by all tasks, applied by the env): the policy outputs [N, 2 J] for the J design
joints, a position half and a velocity half; q* = q_home + task.action_scale * a_pos and
qd* = task.velocity_scale * a_vel, clipped to the joint range and to +-qdot_max(d).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Protocol

import numpy as np


@dataclass(frozen=True)
class Frame:
    """What the task sees after a policy step; arrays are [N, ...] float64 unless noted.

    `site_pos` comes from MuJoCo framepos sensors, which are evaluated at the start of each physics step,
    so it lags qpos/qvel by one physics substep (5 ms on RH5); at reset it is exact.
    """

    qpos: np.ndarray  # [N, nq] full generalised positions (free joint first where there is one)
    qvel: np.ndarray  # [N, nv]
    q: np.ndarray  # [N, J] design-joint positions, in DesignSpace.joints order
    qd: np.ndarray  # [N, J] design-joint velocities
    qd_prev: np.ndarray  # [N, J] design-joint velocities one policy step earlier
    site_pos: np.ndarray  # [N, S, 3] world positions of task.sites, in that order
    actions: np.ndarray  # [N, 2 J] the actions just applied (clipped, finite)
    prev_actions: np.ndarray  # [N, 2 J] the actions of the step before
    pd_torque: np.ndarray  # [N, J] PD torque kp (q* - q) + kd (qd* - qd) BEFORE clipping, at the new state
    torque: np.ndarray  # [N, J] the same clipped to +-tau_max(d): what the actuators apply
    tau_max: np.ndarray  # [N, J] torque limit of each env's design
    qd_max: np.ndarray  # [N, J] velocity limit of each env's design
    dt: float  # policy step (s) = timestep * decimation


class Task(Protocol):
    """A task: a start-state distribution, observations, reward terms, termination and success.

    Construct it with the Robot it runs on (joint indices, home pose and ranges come from there). Every
    method is a pure function of its arguments returning batched arrays.
    """

    sites: tuple[str, ...]  # sites whose world positions the env tracks (Frame.site_pos); Robot adds sensors
    reward_weights: Mapping[str, float]  # term name -> weight w_i of R = sum_i w_i r_i (dt scaling included)
    # Regularisation terms (smoothness, effort, limits): the ones a penalty curriculum ramps in, never the
    # terms that define the task (CodesignCfg.penalty_curriculum_iterations).
    penalty_terms: tuple[str, ...]
    action_scale: float  # rad (or m) of position target per unit action
    velocity_scale: float  # rad/s (or m/s) of velocity target per unit action
    clip_actions: float  # raw actions are clipped to +-clip_actions (NaN actions become 0)

    def reset_state(self, rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
        """Start states of n environments: qpos [n, nq], qvel [n, nv]."""
        ...

    def observations(self, frame: Frame) -> dict[str, np.ndarray]:
        """Observation groups: "policy" [N, P] required; "privileged" [N, C] optional (critic only).

        The env adds the "design" group (the design factors) itself.
        """
        ...

    def reward_terms(self, frame: Frame) -> dict[str, np.ndarray]:
        """Unweighted reward terms r_i, each [N]; keys are those of reward_weights."""
        ...

    def terminated(self, frame: Frame) -> np.ndarray:
        """[N] bool: the episode failed (not a time-out). Numerical blow-ups are handled by the env."""
        ...

    def success(self, frame: Frame) -> np.ndarray:
        """[N] bool: the task is achieved at this step; an episode succeeds if this holds at any step."""
        ...

    def episode_metrics(self, frame: Frame) -> dict[str, np.ndarray]:
        """Per-step [N] figures whose maximum over each episode the env logs as Episode_Metric/<name>."""
        ...
