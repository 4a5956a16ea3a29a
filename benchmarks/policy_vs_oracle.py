"""What a run's own policy makes of each design, against the task's oracle: is the design a run found the
best for its policy, and how far is its policy from what the physics allows?

For each run folder (of a task with an oracle, `TaskDef.oracle`), its best policy is evaluated, one
deterministic episode per environment as the co-design loop evaluates, over each design group's bounds
(the other groups at the run's best design). It prints, per run: its best design and the oracle's, each
factor's distance in percent, and the policy's return along each group's axis with its own optimum there,
beside the return of the oracle's own controller at each design where the task has one group (`swingup`:
its fastest swing-up, held; a return of 0.5 + the seconds upright).

    python benchmarks/policy_vs_oracle.py RUN [RUN ...] [--points 15] [--oracle-resolution 0]

--oracle-resolution: grid points of the oracle's own search (0: its default; swingup's takes about a
minute on one core, and is computed once for all runs of one config).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from eacorl.codesign.run_store import RunStore
from eacorl.codesign.sweep import evaluate_in_batches, grid_axis
from eacorl.config import load_run_config
from eacorl.config.loader import config_to_yaml
from eacorl.design import design_map_of
from eacorl.rl.ppo_trainer import PpoTrainer
from eacorl.runs import oracle
from eacorl.runs.api import make_env


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--points", type=int, default=15, help="designs along each group's axis")
    parser.add_argument("--oracle-resolution", type=int, default=0)
    args = parser.parse_args()
    optima: dict[str, object] = {}
    for run in args.runs:
        cfg = load_run_config(run / "config.yaml")
        key = config_to_yaml(cfg.design) + cfg.task
        if key not in optima:
            optima[key] = oracle(cfg, args.oracle_resolution or None)
        optimum = optima[key]
        design_map = design_map_of(cfg)
        space = design_map.space
        best = space.from_dict(json.loads((run / "best.json").read_text())["design"])
        opt = np.array([optimum.design[name] for name in space.names])
        off = ", ".join(
            f"{name} {b:.3f} vs {o:.3f} ({100 * (b - o) / o:+.1f} %)"
            for name, b, o in zip(space.names, best, opt, strict=True)
        )
        within = bool(np.all(abs(best - opt) <= 0.05 * opt))
        print(f"{run}: best design {off}; within 5 % in every factor: {within}")
        trainer = PpoTrainer(
            make_env(cfg, design_map), cfg.ppo, log_dir=None, device=cfg.device, seed=cfg.seed
        )
        policy = trainer.load(RunStore(run).best_policy_checkpoint("policy_vs_oracle") / "best.pt")
        batch = cfg.evolution.population_size
        for k, group in enumerate(space.groups):
            axis = grid_axis(group.lower, group.upper, args.points, best[k])
            designs = np.tile(best, (len(axis), 1))
            designs[:, k] = axis
            returns, success = evaluate_in_batches(trainer, policy, designs, batch, cfg.seed)
            top = int(np.argmax(returns))
            print(f"  {group.name}: the policy's best return {returns[top]:.3f} at {axis[top]:.3f}")
            for factor, ret, ok in zip(axis, returns, success, strict=True):
                line = f"    {group.name}={factor:.3f}: return {ret:.3f}, success {ok:.2f}"
                if len(space.groups) == 1:  # the oracle's own return there: minus its fitness on its grid
                    line += f" (the oracle's {-_oracle_fitness_at(optimum, factor):.3f})"
                print(line)
        print(
            f"  the oracle's optimum: fitness {optimum.best_fitness:.3f} (this run's J* {_best_j(run):.3f})"
        )


def _oracle_fitness_at(optimum, factor: float) -> float:
    """A one-group oracle's fitness at `factor`, interpolated over the designs of its grid it solved."""
    (axis,) = optimum.grid_axes.values()
    solved = np.isfinite(optimum.fitness)
    return float(np.interp(factor, axis[solved], optimum.fitness[solved]))


def _best_j(run: Path) -> float:
    return float(json.loads((run / "best.json").read_text())["fitness"])


if __name__ == "__main__":
    main()
