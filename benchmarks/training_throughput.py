"""Training throughput: environment-only steps/s against full PPO training steps/s (collection + update).

    python benchmarks/training_throughput.py [--task chinup] [--preset quick] [--iterations 5]

Both figures use the preset's environments and the quick preset's network: the environment alone is
stepped with random actions; training runs rsl_rl's PPO for a few iterations through PpoTrainer, counting
environment steps over the wall time of collection and update. Prints `name: value` lines, ending with
`train_vs_env_ratio: X` (target X >= 0.6).
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import torch

from eacorl.config import load_config
from eacorl.design.design_map import design_map_for
from eacorl.rl.ppo_trainer import PpoTrainer
from eacorl.tasks import env_factory


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--task", default="chinup")
    parser.add_argument("--preset", default="quick")
    parser.add_argument("--iterations", type=int, default=5, help="PPO iterations timed (after one warm-up)")
    parser.add_argument("overrides", nargs="*", help="config overrides, e.g. env.num_envs=128")
    args = parser.parse_args()

    cfg = load_config(args.task, args.preset, overrides=args.overrides)
    design_map = design_map_for(cfg.design.robot, cfg.design.bounds, cfg.design.actuator_model)
    env = env_factory(cfg.task)(cfg, design_map)
    space = design_map.space
    designs = space.sample_uniform(np.random.default_rng(0), cfg.cmaes.population_size)
    trainer = PpoTrainer(env, cfg.ppo, log_dir=None, device=cfg.device, seed=0)
    steps_per_iteration = env.num_envs * cfg.ppo.num_steps_per_env

    env.set_designs(designs)
    generator = torch.Generator().manual_seed(0)
    actions = [torch.randn(env.num_envs, env.num_actions, generator=generator) for _ in range(8)]
    env.step(actions[0])  # warm-up
    n_steps = cfg.ppo.num_steps_per_env * args.iterations
    start = time.perf_counter()
    for k in range(n_steps):
        env.step(actions[k % len(actions)])
    env_seconds = time.perf_counter() - start
    env_rate = n_steps * env.num_envs / env_seconds

    policy = trainer.train(None, designs, 1, cfg.ppo.learning_rate, seed=0).policy  # warm-up
    start = time.perf_counter()
    trainer.train(policy, designs, args.iterations, cfg.ppo.learning_rate, seed=1)
    train_seconds = time.perf_counter() - start
    train_rate = args.iterations * steps_per_iteration / train_seconds

    print(f"task: {cfg.task}")
    print(f"num_envs: {env.num_envs}")
    print(f"designs: {len(designs)}")
    print(f"actor_hidden_dims: {list(cfg.ppo.actor_hidden_dims)}")
    print(f"torch_threads: {torch.get_num_threads()}")
    print(f"env_policy_steps_per_s: {env_rate:.1f}")
    print(f"train_policy_steps_per_s: {train_rate:.1f}")
    print(f"train_vs_env_ratio: {train_rate / env_rate:.3f}")


if __name__ == "__main__":
    main()
