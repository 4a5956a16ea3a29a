"""CodesignVecEnv: rsl_rl's VecEnv over a BatchedSim and any Task (eacorl.envs.task).

One policy step: actions -> position/velocity targets -> one PD control per joint, held for `decimation`
physics substeps (MuJoCo applies and clips the PD torque at each) -> Frame -> rewards, terminations ->
auto-reset of finished environments -> observations. All of it on batched arrays.

A simulation that blows up (non-finite state, or MuJoCo resetting the data after a bad acceleration, seen as
the time jumping back) terminates that environment with zero reward, is reset and is counted in
extras["log"]["Metrics/nan_resets"]; the run goes on.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import torch
from rsl_rl.env import VecEnv
from tensordict import TensorDict

from eacorl.config.schema import EnvCfg
from eacorl.envs.batched_sim import BatchedSim
from eacorl.envs.task import Frame, Task


class CodesignVecEnv(VecEnv):
    def __init__(
        self,
        sim: BatchedSim,
        task: Task,
        env_cfg: EnvCfg,
        device: str = "cpu",
        seed: int = 0,
        cfg: Any = None,
    ) -> None:
        self.sim = sim
        self.task = task
        self.robot = sim.robot
        self.num_envs = sim.num_envs
        self.num_joints = len(self.robot.qpos_adr)
        self.num_actions = 2 * self.num_joints
        self.dt = self.robot.timestep * sim.decimation
        self.max_episode_length = math.ceil(env_cfg.episode_length_s / self.dt - 1e-9)
        self.device = device
        self.cfg = cfg if cfg is not None else env_cfg
        self.episode_length_buf = torch.zeros(self.num_envs, dtype=torch.long, device=device)
        self.nan_resets = 0  # over the env's lifetime
        self._rng = np.random.default_rng(seed)
        n, j = self.num_envs, self.num_joints
        self._actions = np.zeros((n, 2 * j))
        self._prev_actions = np.zeros((n, 2 * j))
        self._q_target = np.tile(self.robot.home_q, (n, 1))
        self._qd_target = np.zeros((n, j))
        self._qd_prev = np.zeros((n, j))
        self._episode_sums = {name: np.zeros(n) for name in task.reward_weights}
        self._episode_success = np.zeros(n, dtype=bool)
        self._episode_max: dict[str, np.ndarray] = {}
        self.set_penalty_ramp(0, 0)
        self.set_designs(sim.designs)

    @property
    def design_index(self) -> np.ndarray:
        """[N] the design each environment runs (env k runs design k // (N / n_designs))."""
        return self.sim.design_index

    def seed(self, seed: int) -> None:
        """Reseed the reset noise; with the same seed the env repeats itself exactly."""
        self._rng = np.random.default_rng(seed)

    def set_penalty_ramp(self, start_step: int, ramp_steps: int) -> None:
        """Scale the task's penalty_terms by min(1, (start_step + s) / ramp_steps) at the s-th step from now.

        ramp_steps = 0: full weights (the default, and what evaluations use).
        """
        self._ramp_step = start_step
        self._ramp_steps = ramp_steps

    @property
    def penalty_scale(self) -> float:
        return 1.0 if self._ramp_steps == 0 else min(1.0, self._ramp_step / self._ramp_steps)

    def set_designs(self, designs: np.ndarray) -> None:
        """Run designs [n_designs, G] from now on (N must be a multiple of n_designs); resets every env."""
        self.sim.set_designs(designs)
        self._design_obs = self._tensor(self.sim.designs[self.sim.design_index])
        self.reset()

    def reset(self) -> TensorDict:
        self._reset(np.arange(self.num_envs))
        self._obs = self._observations(self._frame())
        return self._obs

    def get_observations(self) -> TensorDict:
        return self._obs

    def step(self, actions: torch.Tensor) -> tuple[TensorDict, torch.Tensor, torch.Tensor, dict]:
        sim, robot, task = self.sim, self.robot, self.task
        # A policy that emits NaN must not crash the simulation: such actions become 0.
        a = actions.detach().cpu().numpy().astype(np.float64)
        a = np.clip(np.nan_to_num(a, nan=0.0), -task.clip_actions, task.clip_actions)
        self._prev_actions, self._actions = self._actions, a
        self._qd_prev = sim.qvel[:, robot.dof_adr].copy()
        lo, hi = robot.q_range.T
        j = self.num_joints
        self._q_target = np.clip(robot.home_q + task.action_scale * a[:, :j], lo, hi)
        self._qd_target = np.clip(task.velocity_scale * a[:, j:], -sim.qd_max, sim.qd_max)
        expected_time = sim.time + sim.decimation * robot.timestep
        sim.step(robot.control(self._q_target, self._qd_target))

        blown_up = ~(
            np.isfinite(sim.state).all(axis=1)
            & np.isfinite(sim.site_pos).all(axis=(1, 2))
            & (np.abs(sim.time - expected_time) < 0.5 * robot.timestep)
        )
        frame = self._frame()
        with np.errstate(all="ignore"):  # rows that blew up hold NaN; they are zeroed below
            terms = task.reward_terms(frame)
            terminated = task.terminated(frame) | blown_up
            success = task.success(frame) & ~blown_up
            metrics = task.episode_metrics(frame)
        reward = np.zeros(self.num_envs)
        penalty_scale = self.penalty_scale
        self._ramp_step += 1
        for name, weight in task.reward_weights.items():
            if name in task.penalty_terms:
                weight *= penalty_scale
            weighted = np.where(blown_up, 0.0, weight * terms[name])
            reward += weighted
            self._episode_sums[name] += weighted
        self._episode_success |= success
        for name, value in metrics.items():
            best = self._episode_max.setdefault(name, np.full(self.num_envs, -np.inf))
            self._episode_max[name] = np.where(blown_up, best, np.maximum(best, value))
        # episode_length_buf is the truth: rsl_rl may randomise it (init_at_random_ep_len).
        self.episode_length_buf += 1
        steps = self.episode_length_buf.cpu().numpy()
        time_outs = (steps >= self.max_episode_length) & ~terminated
        dones = terminated | time_outs
        nan_count = int(blown_up.sum())
        self.nan_resets += nan_count

        log: dict[str, float] = {
            "Metrics/nan_resets": float(nan_count),
            "Metrics/nan_resets_total": float(self.nan_resets),
            "Metrics/penalty_scale": penalty_scale,
        }
        done_ids = np.flatnonzero(dones)
        extras: dict[str, Any] = {
            "time_outs": torch.from_numpy(time_outs).to(self.device),
            "episode_success": self._tensor(self._episode_success.astype(np.float64)),
            # Per-env episode maxima so far (valid where dones): the per-design figures of an evaluation.
            "episode_metrics": {name: self._tensor(maxima) for name, maxima in self._episode_max.items()},
            "log": log,
        }
        if len(done_ids):
            for name, sums in self._episode_sums.items():
                log[f"Episode_Reward/{name}"] = float(sums[done_ids].mean())
            log["Episode_Metric/success_rate"] = float(self._episode_success[done_ids].mean())
            for name, maxima in self._episode_max.items():
                log[f"Episode_Metric/{name}_max"] = float(maxima[done_ids].mean())
            log["Episode_Termination/terminated"] = float(terminated[done_ids].mean())
            log["Episode_Termination/time_out"] = float(time_outs[done_ids].mean())
            self._reset(done_ids)
            frame = self._frame()
        self._obs = self._observations(frame)
        return self._obs, self._tensor(reward), torch.from_numpy(dones).to(self.device), extras

    def _reset(self, env_ids: np.ndarray) -> None:
        qpos, qvel = self.task.reset_state(self._rng, len(env_ids))
        self.sim.set_state(env_ids, qpos, qvel)
        self._actions[env_ids] = 0.0
        self._prev_actions[env_ids] = 0.0
        # Targets at the start pose, so that the first frame's PD torque is zero.
        self._q_target[env_ids] = qpos[:, self.robot.qpos_adr]
        self._qd_target[env_ids] = 0.0
        self._qd_prev[env_ids] = qvel[:, self.robot.dof_adr]
        self.episode_length_buf[torch.from_numpy(env_ids).to(self.device)] = 0
        for sums in self._episode_sums.values():
            sums[env_ids] = 0.0
        self._episode_success[env_ids] = False
        for maxima in self._episode_max.values():
            maxima[env_ids] = -np.inf

    def _frame(self) -> Frame:
        sim, robot = self.sim, self.robot
        q = sim.qpos[:, robot.qpos_adr]
        qd = sim.qvel[:, robot.dof_adr]
        pd_torque = robot.kp * (self._q_target - q) + robot.kd * (self._qd_target - qd)
        return Frame(
            qpos=sim.qpos,
            qvel=sim.qvel,
            q=q,
            qd=qd,
            qd_prev=self._qd_prev,
            site_pos=sim.site_pos,
            actions=self._actions,
            prev_actions=self._prev_actions,
            pd_torque=pd_torque,
            torque=np.clip(pd_torque, -sim.tau_max, sim.tau_max),
            tau_max=sim.tau_max,
            qd_max=sim.qd_max,
            dt=self.dt,
        )

    def _observations(self, frame: Frame) -> TensorDict:
        groups = {name: self._tensor(value) for name, value in self.task.observations(frame).items()}
        groups["design"] = self._design_obs
        return TensorDict(groups, batch_size=[self.num_envs], device=self.device)

    def _tensor(self, array: np.ndarray) -> torch.Tensor:
        return torch.from_numpy(np.ascontiguousarray(array, dtype=np.float32)).to(self.device)
