"""The env's episode figures reach TensorBoard once per PPO iteration, as means over the episodes that
ended in it (summed on the device per step, read at the iteration's log: tests/envs/test_host_sync.py)."""

from __future__ import annotations

import numpy as np
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

from eacorl.config.schema import EnvCfg, EvolutionCfg, PpoCfg, RunCfg
from eacorl.design.design_map import design_map_for
from eacorl.rl.ppo_trainer import PpoTrainer
from eacorl.tasks.chinup.config import ChinupCfg
from eacorl.tasks.chinup.env import make_env


def test_episode_figures_are_logged_per_iteration(tmp_path) -> None:
    cfg = RunCfg(
        # Episodes of 10 policy steps, 24 steps per iteration: episodes end in every iteration.
        env=EnvCfg(num_envs=4, num_threads=1, episode_length_s=0.2),
        evolution=EvolutionCfg(population_size=2, parents=1),
        task_cfg=ChinupCfg(),
    )
    env = make_env(cfg, design_map_for("rh5", (0.5, 4.0), "motor"))
    ppo = PpoCfg(actor_hidden_dims=(16,), critic_hidden_dims=(16,), design_encoder_dims=(8,))
    trainer = PpoTrainer(env, ppo, log_dir=str(tmp_path), seed=0)
    trainer.train(None, np.ones((2, 4)), 3, 1e-3, seed=0)
    events = EventAccumulator(str(tmp_path))
    events.Reload()
    tags = set(events.Tags()["scalars"])
    assert {"Episode_Reward/chin_up", "Episode_Metric/success_rate", "Episode_Termination/time_out"} <= tags
    for tag in ("Episode_Termination/time_out", "Episode_Termination/terminated"):
        values = [e.value for e in events.Scalars(tag)]
        assert len(values) == 3 and all(0.0 <= v <= 1.0 for v in values)
    # Each episode either timed out or was terminated: the two shares sum to one in every iteration.
    time_out, terminated = (
        events.Scalars(t) for t in ("Episode_Termination/time_out", "Episode_Termination/terminated")
    )
    assert all(abs(a.value + b.value - 1.0) < 1e-6 for a, b in zip(time_out, terminated, strict=True))
