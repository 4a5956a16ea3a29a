"""The training log: rsl_rl's TensorBoard logger, plus a per-iteration learning curve and a console line."""

from __future__ import annotations

import contextlib
import io
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import torch
from rsl_rl.runners import OnPolicyRunner
from rsl_rl.utils.logger import Logger

from eacorl.envs import CodesignEnv


class EpisodeReturnLogger(Logger):
    """rsl_rl's Logger that also records, per iteration, the mean return of the episodes that ended in it.

    rsl_rl's own reward buffer only runs when a log dir is set and is a rolling window of 100 episodes,
    so it is neither always there nor per iteration. Only episodes that ran from a reset count: a training
    run starts with every env reset and random initial episode lengths, so each env's first episode is cut
    short by a random amount, and so is its return: counted, they drew a saw-tooth at every design change
    that was logging, not the policy. An episode counts once more than one full episode length has passed
    since the run started: by then every such first episode has ended, and an episode that ends then
    started from a reset, whether it timed out or failed early. Per step, the returns are summed on the
    device (no host sync); the iteration's log reads them, and the env's episode figures (episode_log).
    """

    def __init__(self, *args: Any, max_episode_length: int, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.max_episode_length = max_episode_length
        self._return = torch.zeros(self.num_envs, device=self.device)
        self._ended_return = torch.zeros((), device=self.device)  # sum over the iteration's ended episodes
        self._ended_count = torch.zeros((), device=self.device)
        self.episode_log: Callable[[], dict[str, float]] = dict
        self._steps = 0  # env steps since the run started
        self.iteration_rewards: list[float] = []
        self.print_every = 0

    @classmethod
    def install(
        cls, runner: OnPolicyRunner, env: CodesignEnv, log_dir: str | None, device: str, print_every: int
    ) -> EpisodeReturnLogger:
        """Replace `runner`'s logger with one of these, printing one console line per `print_every`
        iterations (0: none)."""
        logger = cls(
            log_dir=log_dir,
            cfg=runner.cfg,
            env_cfg=env.cfg,
            num_envs=env.num_envs,
            is_distributed=runner.is_distributed,
            gpu_world_size=runner.gpu_world_size,
            gpu_global_rank=runner.gpu_global_rank,
            device=device,
            max_episode_length=int(torch.as_tensor(env.max_episode_length).max()),
        )
        logger.print_every = print_every
        logger.episode_log = env.episode_log
        # rsl_rl stores the git state of the code with the logs; of rsl_rl itself by default, which is an
        # installed package (no repository: a warning at every train() call). Keep eacorl's, where it is one.
        source = Path(__file__).resolve().parents[1] / "__init__.py"  # eacorl's own, without importing it
        in_repository = any((parent / ".git").exists() for parent in source.parents)
        logger.git_status_repos = [str(source)] if in_repository else []
        runner.logger = logger
        return logger

    def start_run(self) -> None:
        """All envs were just reset (set_designs): forget partial episodes and the last run's curve."""
        self._return.zero_()
        self.cur_reward_sum.zero_()
        self.cur_episode_length.zero_()
        self._ended_return.zero_()
        self._ended_count.zero_()
        self._steps = 0
        self.iteration_rewards = []

    def end_run(self) -> None:
        """Close this run's TensorBoard writer: learn() opens a new one each call and never closes it."""
        if self.writer is not None:
            self.writer.close()

    def process_env_step(
        self,
        rewards: torch.Tensor,
        dones: torch.Tensor,
        extras: dict,
        intrinsic_rewards: torch.Tensor | None = None,
    ) -> None:
        super().process_env_step(rewards, dones, extras, intrinsic_rewards)
        self._return += rewards
        self._steps += 1
        ended = dones > 0
        if self._steps > self.max_episode_length:
            self._ended_return += torch.where(ended, self._return, 0.0).sum()
            self._ended_count += ended.sum()
        self._return.masked_fill_(ended, 0.0)

    def log(self, *args: Any, **kwargs: Any) -> None:
        # rsl_rl prints a block of ~30 lines per iteration; the co-design console prints one line per
        # `print_every` iterations instead (TensorBoard still gets everything).
        episodes = self.episode_log()  # read every iteration: it starts the env's sums anew
        if self.writer is not None and episodes:
            self.ep_extras.append({name: torch.tensor(value) for name, value in episodes.items()})
        with contextlib.redirect_stdout(io.StringIO()):
            super().log(*args, **kwargs)
        count = int(self._ended_count.item())
        self.iteration_rewards.append(self._ended_return.item() / count if count else float("nan"))
        self._ended_return.zero_()
        self._ended_count.zero_()
        done = len(self.iteration_rewards)
        if self.print_every and (done % self.print_every == 0 or kwargs["it"] + 1 == kwargs["total_it"]):
            seconds = kwargs["collect_time"] + kwargs["learn_time"]
            steps_per_s = self.cfg["num_steps_per_env"] * self.num_envs / max(seconds, 1e-9)
            recent = np.array(self.iteration_rewards[-self.print_every :])
            ended = np.isfinite(recent)
            returns = "no episode from a reset ended yet"
            if ended.any():
                returns = f"mean episode return {recent[ended].mean():.3f}"
            print(
                f"  PPO iteration {done}/{kwargs['total_it'] - kwargs['start_it']}: {returns}, "
                f"{steps_per_s:,.0f} env steps/s",
                flush=True,
            )
