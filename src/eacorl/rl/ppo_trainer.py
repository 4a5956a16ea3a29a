"""PPO training and evaluation of the design-aware policy, through rsl_rl's OnPolicyRunner.

rsl_rl does the PPO update, rollout storage, normalisation, TensorBoard logging and ONNX export; this
module adds what the co-design loops need on top: policies as copyable snapshots, training from any
snapshot on a given population of designs, and a deterministic per-design evaluation.
"""

from __future__ import annotations

import contextlib
import copy
import dataclasses
import io
import logging
import os
import tempfile
import warnings
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import onnx
import torch
from rsl_rl.runners import OnPolicyRunner
from rsl_rl.utils.logger import Logger
from tensordict import TensorDict

from eacorl.envs import CodesignEnv
from eacorl.rl.types import Evaluation, Policy, TrainResult
from eacorl.utils.atomic import atomic_write
from eacorl.utils.checkpoint import CheckpointError

MODEL_CLASS = "eacorl.rl.design_aware_model:DesignAwareMLPModel"
ALGORITHM_CLASS = "eacorl.rl.cpu_update_ppo:CpuUpdatePPO"

# rsl_rl checkpoints to the log dir every `save_interval` iterations and at the end of every learn() call;
# the end-of-call checkpoint is enough here (the co-design loops save their own policies).
_SAVE_INTERVAL = 1_000_000


def runner_cfg(ppo: Any) -> dict:
    """rsl_rl's train_cfg for a PpoCfg (dataclass, or a mapping with the same fields)."""
    p = dict(ppo) if isinstance(ppo, Mapping) else dataclasses.asdict(ppo)

    def model(hidden_dims: tuple[int, ...]) -> dict:
        return {
            "class_name": MODEL_CLASS,
            "hidden_dims": list(hidden_dims),
            "activation": p["activation"],
            "obs_normalization": p["empirical_normalization"],
            "design_encoder_dims": list(p["design_encoder_dims"]),
            "design_latent_dim": p["design_latent_dim"],
        }

    return {
        "num_steps_per_env": p["num_steps_per_env"],
        "save_interval": _SAVE_INTERVAL,
        "logger": "tensorboard",
        # The trainer appends "privileged" to the critic's groups when the env provides it.
        "obs_groups": {"actor": ["policy", "design"], "critic": ["policy", "design"]},
        "algorithm": {
            "class_name": ALGORITHM_CLASS,
            "update_threads": p["update_torch_threads"],
            "learning_rate": p["learning_rate"],
            "schedule": p["schedule"],
            "desired_kl": p["desired_kl"],
            "num_learning_epochs": p["num_learning_epochs"],
            "num_mini_batches": p["num_mini_batches"],
            "clip_param": p["clip_param"],
            "gamma": p["gamma"],
            "lam": p["lam"],
            "entropy_coef": p["entropy_coef"],
            "value_loss_coef": p["value_loss_coef"],
            "max_grad_norm": p["max_grad_norm"],
        },
        "actor": {
            **model(p["actor_hidden_dims"]),
            "distribution_cfg": {"class_name": "GaussianDistribution", "init_std": p["init_noise_std"]},
        },
        "critic": model(p["critic_hidden_dims"]),
    }


class _EpisodeReturnLogger(Logger):
    """rsl_rl's Logger that also records, per iteration, the mean return of the episodes that ended in it.

    rsl_rl's own reward buffer only runs when a log dir is set and is a rolling window of 100 episodes,
    so it is neither always there nor per iteration. Only episodes that ran from a reset count: a training
    run starts with every env reset and random initial episode lengths, so each env's first episode is cut
    short by a random amount, and so is its return: counted, they drew a saw-tooth at every design change
    that was logging, not the policy. An episode counts once more than one full episode length has passed
    since the run started: by then every such first episode has ended, and an episode that ends then
    started from a reset, whether it timed out or failed early.
    """

    def __init__(self, *args: Any, max_episode_length: int, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.max_episode_length = max_episode_length
        self._return = torch.zeros(self.num_envs, device=self.device)
        self._ended: list[torch.Tensor] = []
        self._steps = 0  # env steps since the run started
        self.iteration_rewards: list[float] = []
        self.print_every = 0

    def start_run(self) -> None:
        """All envs were just reset (set_designs): forget partial episodes and the last run's curve."""
        self._return.zero_()
        self.cur_reward_sum.zero_()
        self.cur_episode_length.zero_()
        self._ended.clear()
        self._steps = 0
        self.iteration_rewards = []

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
            self._ended.append(self._return[ended])  # boolean indexing copies
        self._return[ended] = 0.0

    def log(self, *args: Any, **kwargs: Any) -> None:
        # rsl_rl prints a block of ~30 lines per iteration; the co-design console prints one line per
        # `print_every` iterations instead (TensorBoard still gets everything).
        with contextlib.redirect_stdout(io.StringIO()):
            super().log(*args, **kwargs)
        ended = torch.cat(self._ended) if self._ended else self._return[:0]
        self.iteration_rewards.append(ended.mean().item() if ended.numel() else float("nan"))
        self._ended.clear()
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


class PpoTrainer:
    """Trains and evaluates one design-aware PPO policy on one env (see SPEC.md section 1).

    Runs are reproducible: `train` and `evaluate` seed torch and the env's reset noise from their `seed`
    argument, so they are functions of their arguments and a resumed run repeats an uninterrupted one.
    """

    def __init__(
        self,
        env: CodesignEnv,
        ppo_cfg: Any,
        log_dir: str | None = None,
        device: str = "cpu",
        seed: int = 0,
        print_every: int = 0,
        penalty_curriculum_iterations: int = 0,
    ) -> None:
        self.env = env
        self.penalty_curriculum_iterations = penalty_curriculum_iterations
        self.device = device
        self.seed = seed
        cfg = runner_cfg(ppo_cfg)
        if "privileged" in env.get_observations():
            cfg["obs_groups"]["critic"].append("privileged")
        if torch.device(device).type == "cpu":
            torch.set_num_threads(ppo_cfg.torch_threads)
        torch.manual_seed(seed)  # fresh networks are a function of the seed
        self.runner = OnPolicyRunner(env, cfg, log_dir, device)
        runner = self.runner
        runner.logger = _EpisodeReturnLogger(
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
        runner.logger.print_every = print_every
        # rsl_rl stores the git state of the code with the logs; of rsl_rl itself by default, which is an
        # installed package (no repository: a warning at every train() call). Keep eacorl's, where it is one.
        source = Path(__file__).resolve().parents[1] / "__init__.py"  # eacorl's own, without importing it
        in_repository = any((parent / ".git").exists() for parent in source.parents)
        runner.logger.git_status_repos = [str(source)] if in_repository else []
        self._base_schedule = runner.alg.schedule
        self._fresh = self._snapshot(iteration=0)
        self._logged_iterations = 0  # continues across train() calls so the TensorBoard curves are continuous

    def train(
        self,
        policy: Policy | None,
        designs: np.ndarray,
        iterations: int,
        learning_rate: float,
        seed: int,
        *,
        continue_schedule: bool = False,
    ) -> TrainResult:
        """Train `iterations` PPO iterations on `designs` from `policy` (None: fresh networks).

        From fresh networks the cfg's schedule applies, starting at `learning_rate`; from a snapshot
        (adaptation) the learning rate stays fixed at `learning_rate`, unless `continue_schedule` (one
        training run in chunks: the cfg's schedule goes on from `learning_rate`, e.g. the snapshot's own).
        """
        start = self._fresh if policy is None else policy
        self._restore(start)
        alg = self.runner.alg
        # PPO.update reads the schedule at every update.
        alg.schedule = self._base_schedule if policy is None or continue_schedule else "fixed"
        alg.learning_rate = learning_rate
        for group in alg.optimizer.param_groups:
            group["lr"] = learning_rate
        torch.manual_seed(seed)
        self.env.seed(seed)
        self.env.set_designs(designs)
        logger: _EpisodeReturnLogger = self.runner.logger  # type: ignore[assignment]
        logger.start_run()
        # learn() leaves the counter at the last iteration done, not the next one: set it ourselves.
        self.runner.current_learning_iteration = self._logged_iterations
        # The penalty curriculum follows the policy's own iteration count (a snapshot's "iter"), so PT-FT's
        # pre-training in chunks ramps as one run does, and adaptation (past the ramp) runs at full weights.
        steps_per_iteration = self.runner.cfg["num_steps_per_env"]
        ramp_steps = self.penalty_curriculum_iterations * steps_per_iteration
        if ramp_steps:
            self.env.set_penalty_ramp(start.state["iter"] * steps_per_iteration, ramp_steps)
        try:
            # set_designs reset every env at once; random initial episode lengths spread the episode ends
            # over the iterations (as legged_gym/Isaac Lab do), so each PPO batch mixes episode phases.
            self.runner.learn(iterations, init_at_random_ep_len=True)
        finally:
            if ramp_steps:
                self.env.set_penalty_ramp(0, 0)
        self._logged_iterations += iterations
        if logger.writer is not None:
            logger.writer.close()  # learn() opens a new writer each call and never closes a SummaryWriter
        return TrainResult(
            policy=self._snapshot(start.state["iter"] + iterations),
            iteration_rewards=np.asarray(logger.iteration_rewards, dtype=float),
            env_steps=self.env.num_envs * self.runner.cfg["num_steps_per_env"] * iterations,
        )

    def evaluate(self, policy: Policy, designs: np.ndarray, seed: int) -> Evaluation:
        """Return of one deterministic episode (mean action) per env, averaged over each design's envs."""
        actor = self.inference_policy(policy)
        torch.manual_seed(seed)
        self.env.seed(seed)
        self.env.set_designs(designs)
        obs = self.env.reset().to(self.device)
        n = self.env.num_envs
        returns = torch.zeros(n, device=self.device)
        success = torch.full((n,), float("nan"), device=self.device)
        running = torch.ones(n, dtype=torch.bool, device=self.device)
        has_success = False
        metrics: dict[str, torch.Tensor] = {}
        max_steps = int(torch.as_tensor(self.env.max_episode_length).max())
        steps = 0
        with torch.inference_mode():
            while running.any() and steps < max_steps:
                obs, rewards, dones, extras = self.env.step(actor(obs).to(self.env.device))
                obs, done = obs.to(self.device), dones.to(self.device) > 0
                returns += rewards.to(self.device) * running
                first_done = running & done
                if "episode_success" in extras:
                    has_success = True
                    success[first_done] = extras["episode_success"].to(self.device).float()[first_done]
                for name, value in extras.get("episode_metrics", {}).items():
                    metrics.setdefault(name, torch.full((n,), float("nan"), device=self.device))
                    metrics[name][first_done] = value.to(self.device).float()[first_done]
                running &= ~done
                steps += 1
        index = np.asarray(self.env.design_index)
        n_designs = len(designs)
        return Evaluation(
            reward=_per_design_mean(returns.cpu().numpy(), index, n_designs),
            success=_per_design_mean(success.cpu().numpy(), index, n_designs)
            if has_success
            else np.full(n_designs, np.nan),
            env_steps=n * steps,
            metrics={k: _per_design_mean(v.cpu().numpy(), index, n_designs) for k, v in metrics.items()},
        )

    def inference_policy(self, policy: Policy) -> Callable[[TensorDict], torch.Tensor]:
        """The deterministic actor of `policy` (mean action), for rollouts outside training (play)."""
        self._restore(policy)
        return self.runner.get_inference_policy(self.device)

    def export(self, policy: Policy, path: str) -> None:
        """ONNX file with inputs "obs" [1, P] (normaliser inside) and "design" [1, G], output "actions".

        rsl_rl's exporter writes the graph and, with torch's exporter, a separate weights file, straight to
        their final names; export into a scratch folder and write one self-contained file atomically.
        """
        self._restore(policy)
        with tempfile.TemporaryDirectory() as scratch, warnings.catch_warnings():
            warnings.simplefilter("ignore")
            onnx_logger = logging.getLogger("torch.onnx")
            level = onnx_logger.level
            onnx_logger.setLevel(logging.ERROR)  # "torchvision is not installed" lines: not needed here
            try:
                self.runner.export_policy_to_onnx(scratch, "policy.onnx")
            finally:
                onnx_logger.setLevel(level)
            model = onnx.load(os.path.join(scratch, "policy.onnx"))
        atomic_write(path, lambda f: f.write(model.SerializeToString()))

    def learning_rate(self, policy: Policy) -> float:
        """The learning rate a snapshot's optimiser was at (where an adaptive schedule had taken it)."""
        return float(policy.state["optimizer_state_dict"]["param_groups"][0]["lr"])

    def save(self, policy: Policy, path: str) -> None:
        atomic_write(path, lambda f: torch.save(policy.state, f))

    def load(self, path: str) -> Policy:
        try:
            return Policy(torch.load(path, map_location=self.device, weights_only=True))
        except Exception as err:  # torch raises RuntimeError, EOFError, UnpicklingError... for a damaged file
            raise CheckpointError(path, f"{type(err).__name__}: {err}") from err

    def _snapshot(self, iteration: int) -> Policy:
        # Deep copy: PPO.save() returns live parameter and optimizer-state tensors.
        return Policy({**copy.deepcopy(self.runner.alg.save()), "iter": iteration})

    def _restore(self, policy: Policy) -> None:
        # Deep copy: Optimizer.load_state_dict may keep the given state tensors and then update them in place.
        self.runner.alg.load(copy.deepcopy(policy.state), load_cfg=None, strict=True)


def _per_design_mean(values: np.ndarray, index: np.ndarray, n_designs: int) -> np.ndarray:
    """Mean of the non-NaN `values` of each design's envs (NaN where a design has none)."""
    valid = ~np.isnan(values)
    sums = np.bincount(index[valid], weights=values[valid], minlength=n_designs)
    counts = np.bincount(index[valid], minlength=n_designs)
    return np.divide(sums, counts, out=np.full(n_designs, np.nan), where=counts > 0)
