"""CodesignVecEnv: rsl_rl's VecEnv over a Simulator backend and any Task (eacorl.envs.task).

One policy step: actions -> position/velocity targets -> one PD control per joint, held for `decimation`
physics substeps (the simulator applies and clips the PD torque at each) -> Frame -> rewards,
terminations -> auto-reset of finished environments -> observations. All of it on batched torch tensors
on the simulator's device: nothing of the state goes to the host on a step, and the step never waits on
the host (tests/envs/test_host_sync.py). Finished environments are a mask, never a list of indices (Isaac
Lab and mjlab take theirs with `nonzero`, a sync): each step draws a start state for every environment and
writes it where the mask holds (Simulator.reset_where). The episode figures of extras["log"] of rsl_rl's
habit are means over the environments that finished, which a step cannot know without a sync; they are
summed on the device instead and read once per PPO iteration (episode_log).

A simulation that blows up (non-finite state, or MuJoCo resetting the data after a bad acceleration, seen as
the time jumping back) terminates that environment with zero reward, is reset and is counted in
extras["log"]["Metrics/nan_resets"]; the run goes on.

A reset hands the task the reset environments' designs (eacorl.envs.task.ResetDesigns): their factors and
where each design's home pose has its lowest point, measured once per design when the designs change.

Every entry point runs in torch.inference_mode: rsl_rl steps the env in it, so the env's buffers are
inference tensors, which may only be updated in place inside it (a reset from set_designs included).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import torch
from rsl_rl.env import VecEnv
from tensordict import TensorDict

from eacorl.config.schema import EnvCfg
from eacorl.envs.simulator import Simulator, checked_simulator
from eacorl.envs.starts import designs_lowest_z
from eacorl.envs.task import Frame, ResetDesigns, Task, checked_task


class CodesignVecEnv(VecEnv):
    def __init__(self, sim: Simulator, task: Task, env_cfg: EnvCfg, seed: int = 0, cfg: Any = None) -> None:
        # Both held to their protocols (an API 1 task adapted) before anything runs; cfg names the run's task.
        self.sim = checked_simulator(sim)
        self.task = checked_task(task, getattr(cfg, "task", None))
        self.robot = robot = sim.robot
        self.num_envs = n = sim.num_envs
        self.num_joints = j = len(robot.qpos_adr)
        self.num_actions = 2 * j
        self.dt = robot.timestep * sim.decimation
        self.max_episode_length = math.ceil(env_cfg.episode_length_s / self.dt - 1e-9)
        self.device = device = sim.device
        self.cfg = cfg if cfg is not None else env_cfg

        def tensor(array: Any) -> torch.Tensor:
            return torch.as_tensor(np.asarray(array), dtype=sim.dtype, device=device)

        self._qpos_adr = torch.as_tensor(robot.qpos_adr, device=device)
        self._dof_adr = torch.as_tensor(robot.dof_adr, device=device)
        self._home_q = tensor(robot.home_q)
        self._q_lo, self._q_hi = tensor(robot.q_range[:, 0]), tensor(robot.q_range[:, 1])
        self._kp, self._kd = tensor(robot.kp), tensor(robot.kd)
        # The whole actuator control: u on the design joints' actuators, the model's own elsewhere.
        self._actuator_ids = torch.as_tensor(robot.actuator_ids, device=device)
        self._control = tensor(robot.ctrl0).repeat(n, 1)
        self.episode_length_buf = torch.zeros(n, dtype=torch.long, device=device)
        self.nan_resets = torch.zeros((), dtype=torch.long, device=device)  # over the env's lifetime
        self._generator = torch.Generator(device=device)
        self._generator.manual_seed(seed)
        zeros = torch.zeros((n, 2 * j), dtype=sim.dtype, device=device)
        self._actions, self._prev_actions = zeros.clone(), zeros.clone()
        self._q_target = self._home_q.repeat(n, 1)
        self._qd_target = torch.zeros((n, j), dtype=sim.dtype, device=device)
        self._qd_prev = torch.zeros((n, j), dtype=sim.dtype, device=device)
        self._episode_sums = {
            name: torch.zeros(n, dtype=sim.dtype, device=device) for name in task.reward_weights
        }
        self._episode_success = torch.zeros(n, dtype=torch.bool, device=device)
        self._episode_max: dict[str, torch.Tensor] = {}
        self._ended_sums: dict[str, torch.Tensor] = {}  # episode_log's: figures summed over ended episodes
        self._ended_count = torch.zeros((), dtype=sim.dtype, device=device)
        self.set_penalty_ramp(0, 0)
        self.set_designs(sim.designs)

    @property
    def design_index(self) -> np.ndarray:
        """[N] the design each environment runs (env k runs design k // (N / n_designs))."""
        return self.sim.design_index

    def seed(self, seed: int) -> None:
        """Reseed the reset noise; with the same seed the env repeats itself exactly."""
        self._generator.manual_seed(seed)

    def set_penalty_ramp(self, start_step: int, ramp_steps: int) -> None:
        """Scale the task's penalty_terms by min(1, (start_step + s) / ramp_steps) at the s-th step from now.

        ramp_steps = 0: full weights (the default, and what evaluations use).
        """
        self._ramp_step = start_step
        self._ramp_steps = ramp_steps

    @property
    def penalty_scale(self) -> float:
        return 1.0 if self._ramp_steps == 0 else min(1.0, self._ramp_step / self._ramp_steps)

    @torch.inference_mode()
    def set_designs(self, designs: np.ndarray) -> None:
        """Run designs [n_designs, G] from now on (N must be a multiple of n_designs); resets every env."""
        sim = self.sim
        sim.set_designs(designs)
        env_designs = sim.designs[sim.design_index]
        self._design_obs = torch.as_tensor(env_designs, dtype=torch.float32, device=self.device)
        self._design_factors = torch.as_tensor(env_designs, dtype=sim.dtype, device=self.device)
        self._home_lowest_z = torch.as_tensor(
            designs_lowest_z(self.robot, sim.designs)[sim.design_index], dtype=sim.dtype, device=self.device
        )
        self.reset()

    @torch.inference_mode()
    def reset(self) -> TensorDict:
        self._reset_where(torch.ones(self.num_envs, dtype=torch.bool, device=self.device))
        # Episodes that ended before a full reset (an evaluation's, before training) are not the next log's.
        self._clear_ended()
        self._obs = self._observations(self._frame())
        return self._obs

    def get_observations(self) -> TensorDict:
        return self._obs

    @torch.inference_mode()
    def step(self, actions: torch.Tensor) -> tuple[TensorDict, torch.Tensor, torch.Tensor, dict]:
        sim, task = self.sim, self.task
        # A policy that emits NaN must not crash the simulation: such actions become 0.
        a = actions.detach().to(device=self.device, dtype=sim.dtype)
        a = torch.nan_to_num(a, nan=0.0).clamp(-task.clip_actions, task.clip_actions)
        self._prev_actions, self._actions = self._actions, a
        self._qd_prev = sim.qvel[:, self._dof_adr]
        j = self.num_joints
        self._q_target = torch.clamp(self._home_q + task.action_scale * a[:, :j], self._q_lo, self._q_hi)
        self._qd_target = torch.clamp(task.velocity_scale * a[:, j:], -sim.qd_max, sim.qd_max)
        expected_time = sim.time + sim.decimation * self.robot.timestep
        # u = q* + (kd / kp) qd*: the PD actuators' control (eacorl.envs.robot.Robot.control)
        self._control[:, self._actuator_ids] = self._q_target + (self._kd / self._kp) * self._qd_target
        sim.step(self._control)

        blown_up = ~(
            torch.isfinite(sim.qpos).all(dim=1)
            & torch.isfinite(sim.qvel).all(dim=1)
            & torch.isfinite(sim.site_pos).flatten(1).all(dim=1)
            & torch.isfinite(sim.contact_force).flatten(1).all(dim=1)
            & ((sim.time - expected_time).abs() < 0.5 * self.robot.timestep)
        )
        frame = self._frame()
        terms = task.reward_terms(frame)
        terminated = task.terminated(frame) | blown_up
        success = task.success(frame) & ~blown_up
        metrics = task.episode_metrics(frame)
        reward = torch.zeros(self.num_envs, dtype=sim.dtype, device=self.device)
        penalty_scale = self.penalty_scale
        self._ramp_step += 1
        for name, weight in task.reward_weights.items():  # a loop over the few reward terms
            if name in task.penalty_terms:
                weight *= penalty_scale
            # torch.where, not a product: a blown-up row holds NaN, and NaN * 0 is NaN.
            weighted = torch.where(blown_up, 0.0, weight * terms[name])
            reward += weighted
            self._episode_sums[name] += weighted
        self._episode_success |= success
        for name, value in metrics.items():
            best = self._episode_max.setdefault(
                name, torch.full((self.num_envs,), -math.inf, dtype=sim.dtype, device=self.device)
            )
            self._episode_max[name] = torch.where(blown_up, best, torch.maximum(best, value))
        # episode_length_buf is the truth: rsl_rl may randomise it (init_at_random_ep_len).
        self.episode_length_buf += 1
        time_outs = (self.episode_length_buf >= self.max_episode_length) & ~terminated
        dones = terminated | time_outs
        nan_count = blown_up.sum()
        self.nan_resets += nan_count

        log: dict[str, Any] = {
            "Metrics/nan_resets": nan_count.float(),
            "Metrics/nan_resets_total": self.nan_resets.float(),
            "Metrics/penalty_scale": penalty_scale,
        }
        extras: dict[str, Any] = {
            "time_outs": time_outs,
            "episode_success": self._episode_success.float(),
            # Per-env episode maxima so far (valid where dones): the per-design figures of an evaluation.
            "episode_metrics": {name: maxima.float() for name, maxima in self._episode_max.items()},
            "log": log,
        }
        self._log_ended(dones, terminated, time_outs)
        self._reset_where(dones)
        self._obs = self._observations(self._frame())
        return self._obs, reward.float(), dones, extras

    def _log_ended(self, dones: torch.Tensor, terminated: torch.Tensor, time_outs: torch.Tensor) -> None:
        """Add the finished episodes' figures to the sums that episode_log reads."""
        figures = {f"Episode_Reward/{name}": sums for name, sums in self._episode_sums.items()}
        figures["Episode_Metric/success_rate"] = self._episode_success
        figures.update({f"Episode_Metric/{name}_max": m for name, m in self._episode_max.items()})
        figures["Episode_Termination/terminated"] = terminated
        figures["Episode_Termination/time_out"] = time_outs
        for name, values in figures.items():
            if name not in self._ended_sums:  # a task's metrics appear at its first step
                self._ended_sums[name] = torch.zeros((), dtype=self.sim.dtype, device=self.device)
            # where, not a product: a running env's maximum may still be -inf, and -inf * 0 is NaN.
            self._ended_sums[name] += torch.where(dones, values.to(self.sim.dtype), 0.0).sum()
        self._ended_count += dones.sum()

    @torch.inference_mode()
    def episode_log(self) -> dict[str, float]:
        """The mean of each episode figure (Episode_Reward/<term>, Episode_Metric/..., Episode_Termination/
        ...) over the episodes that ended since the last call, and start anew; {} when none ended. Reads the
        host: once per PPO iteration, not per step."""
        count = int(self._ended_count.item())
        log = {name: float(total.item()) / count for name, total in self._ended_sums.items()} if count else {}
        self._clear_ended()
        return log

    def _clear_ended(self) -> None:
        for total in self._ended_sums.values():
            total.zero_()
        self._ended_count.zero_()

    def _reset_where(self, mask: torch.Tensor) -> None:
        """Start new episodes where mask [N] holds: every env's start state is drawn, the masked ones kept."""
        designs = ResetDesigns(self._design_factors, self._home_lowest_z)
        qpos, qvel = self.task.reset_state(self._generator, self.num_envs, designs)
        self.sim.reset_where(mask, qpos, qvel)
        rows = mask[:, None]
        # masked_fill_ with a number and where: neither reads the mask on the host.
        self._actions.masked_fill_(rows, 0.0)
        self._prev_actions.masked_fill_(rows, 0.0)
        # Targets at the start pose, so that the first frame's PD torque is zero.
        self._q_target = torch.where(rows, qpos[:, self._qpos_adr], self._q_target)
        self._qd_target.masked_fill_(rows, 0.0)
        self._qd_prev = torch.where(rows, qvel[:, self._dof_adr], self._qd_prev)
        self.episode_length_buf.masked_fill_(mask, 0)
        for sums in self._episode_sums.values():
            sums.masked_fill_(mask, 0.0)
        self._episode_success.masked_fill_(mask, False)
        for maxima in self._episode_max.values():
            maxima.masked_fill_(mask, -math.inf)

    def _frame(self) -> Frame:
        sim = self.sim
        q = sim.qpos[:, self._qpos_adr]
        qd = sim.qvel[:, self._dof_adr]
        pd_torque = self._kp * (self._q_target - q) + self._kd * (self._qd_target - qd)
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
            # A motor drive's torque before its back-EMF: clipped where its voltage limit binds (Robot).
            torque=torch.clamp(pd_torque + sim.drive_back_emf * qd, -sim.tau_max, sim.tau_max),
            tau_max=sim.tau_max,
            qd_max=sim.qd_max,
            contact_force=sim.contact_force,
            dt=self.dt,
        )

    def _observations(self, frame: Frame) -> TensorDict:
        groups = {name: value.float() for name, value in self.task.observations(frame).items()}
        groups["design"] = self._design_obs
        return TensorDict(groups, batch_size=[self.num_envs], device=self.device)
