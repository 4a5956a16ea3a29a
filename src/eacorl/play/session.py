"""A run's best policy acting on one design, with environment 0's state mirrored into an MjData to draw.

The env is built from the run's own config.yaml with num_envs = population size (the smallest the config
allows), all of them running the one design; the batched state of environment 0 (mjSTATE_FULLPHYSICS rows
of BatchedSim.state) is copied into `data` with mj_setState after every policy step but one that resets it.
"""

from __future__ import annotations

import contextlib
import dataclasses
import io
import json
from pathlib import Path

import mujoco
import numpy as np
import torch

from eacorl.codesign.run_store import RunStore
from eacorl.config import load_run_config, resolve_task
from eacorl.design import design_map_of
from eacorl.design.design_space import DesignSpace
from eacorl.envs import make_env
from eacorl.rl.ppo_trainer import PpoTrainer

_FULL = mujoco.mjtState.mjSTATE_FULLPHYSICS


class PlaySession:
    def __init__(
        self, run: Path, design: np.ndarray | None = None, seed: int | None = None, stop_sensors: bool = False
    ) -> None:
        cfg = load_run_config(run / "config.yaml")
        store = RunStore(run)
        checkpoint = store.best_policy_checkpoint("play")
        # Built once: what playback changes below (device, backend, num_envs) is no part of the design map.
        # stop_sensors: the stop torques of the actuator demand (eacorl.play.demand), off for a video.
        design_map = dataclasses.replace(design_map_of(cfg), stop_sensors=stop_sensors)
        self.space: DesignSpace = design_map.space
        best = json.loads(store.best_path.read_text())
        self.is_best = design is None
        self.design = self.space.from_dict(best["design"]) if design is None else self.space.validate(design)
        # Playback runs on the CPU whatever the run trained on: one episode needs no GPU.
        cfg = dataclasses.replace(
            cfg,
            device="cpu",
            # Playback draws C MuJoCo's state (mj_setState): the CPU backend, whatever the run trained on.
            sim=dataclasses.replace(cfg.sim, backend="cpu"),
            env=dataclasses.replace(cfg.env, num_envs=cfg.evolution.population_size),
        )
        self.env = make_env(cfg, design_map)
        with contextlib.redirect_stdout(io.StringIO()):  # rsl_rl prints the networks on construction
            trainer = PpoTrainer(self.env, cfg.ppo, log_dir=None, device="cpu", seed=cfg.seed)
        policy = trainer.load(checkpoint / "best.pt")
        # rsl_rl's own loading and inference policy: the deterministic (mean) action, as in evaluation.
        self.actor = trainer.inference_policy(policy)
        self.dt = float(self.env.dt)
        self.camera = resolve_task(cfg.task).camera  # the task's default camera (None: a fixed side view)
        self.episode_steps = int(self.env.max_episode_length)
        self.seed = cfg.seed if seed is None else seed  # of the start states
        self.env.seed(self.seed)
        self.env.set_designs(self.design[None])
        self.obs = self.env.reset()
        self.model = self.env.sim.models[int(self.env.design_index[0])]
        self.data = mujoco.MjData(self.model)
        self.episode_return = 0.0  # of environment 0's first episode
        self.success: bool | None = None  # None until that episode ends, or when the task has no success
        self.episode_done = False
        self.sync()

    def step(self) -> None:
        with torch.inference_mode():
            self.obs, reward, dones, extras = self.env.step(self.actor(self.obs))
        if not self.episode_done:
            self.episode_return += float(reward[0])
            if bool(dones[0]):
                self.episode_done = True
                if "episode_success" in extras:
                    self.success = bool(extras["episode_success"][0] > 0)
        # The env resets environment 0 in the step that ends its episode (rsl_rl's auto-reset), so its
        # state is then the next start pose: keep drawing the pose before that step, the last one it drew.
        if not bool(dones[0]):
            self.sync()

    def sync(self) -> None:
        """Copy environment 0's state into `data` and recompute positions for drawing."""
        mujoco.mj_setState(self.model, self.data, self.env.sim.state[0], _FULL)
        mujoco.mj_forward(self.model, self.data)

    def design_label(self) -> str:
        return ", ".join(f"{k}={v:.2f}" for k, v in self.space.as_dict(self.design).items())
