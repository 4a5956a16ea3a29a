"""What does rounding a continuous design to parts that exist cost, against searching the catalog?

    python benchmarks/catalog_rounding.py RUN [RUN ...] [--catalog rh5/catalog] [--searched RUN ...]

For each RUN (a co-design over continuous factors), its best policy is evaluated, as its fitness does, on
its best design and on that design rounded to the catalog map's parts (each group to its nearest part
factor, nearest on a log scale: a ratio's steps are relative), from the same start states, with --seeds
evaluation seeds; the rounded design is what a designer would buy, and the difference is what the rounding
costs the policy that chose the design. The physics of a factor is the same in both maps where the catalog
gives no part figures (RH5's gives none). Each --searched RUN (a co-design over the catalog itself) has its
best design, parts already, evaluated by its own policy in the same way, for comparison.
Prints one block per run and `name: value` summary lines.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from eacorl.codesign.fitness import fitness_named
from eacorl.codesign.run_store import RunStore
from eacorl.config import load_run_config
from eacorl.design import design_map_of
from eacorl.design.design_map import design_map_for
from eacorl.design.design_space import DesignSpace
from eacorl.design.hardware import hardware_values
from eacorl.envs import make_env
from eacorl.rl.ppo_trainer import PpoTrainer


def rounded_to_parts(catalog: DesignSpace, design: np.ndarray) -> np.ndarray:
    """Each group's factor replaced by its nearest catalog factor on a log scale."""
    rounded = np.array(design, dtype=float)
    for k, group in enumerate(catalog.groups):
        if group.catalog_factors:
            factors = np.array(group.catalog_factors)
            rounded[k] = factors[np.argmin(np.abs(np.log(factors) - np.log(design[k])))]
    return rounded


def evaluate(run: Path, designs: np.ndarray, seeds: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(fitness, return, success) [len(designs)] of RUN's best policy, each the mean over `seeds` seeds."""
    cfg = load_run_config(run / "config.yaml")
    design_map = design_map_of(cfg)
    checkpoint = RunStore(run).latest_checkpoint()
    if checkpoint is None or not (checkpoint / "best.pt").exists():
        raise SystemExit(f"{run}: no completed generation with a best policy")
    trainer = PpoTrainer(make_env(cfg, design_map), cfg.ppo, log_dir=None, device=cfg.device, seed=cfg.seed)
    policy = trainer.load(checkpoint / "best.pt")
    fitness_of = fitness_named(cfg)
    # The env evaluates exactly population_size designs: pad with repeats of the last.
    padded = np.concatenate(
        [designs, np.repeat(designs[-1:], cfg.evolution.population_size - len(designs), axis=0)]
    )
    fitness, reward, success = [], [], []
    for seed in range(seeds):
        evaluation = trainer.evaluate(policy, padded, 1000 + seed)
        fitness.append(fitness_of.values(evaluation)[: len(designs)])
        reward.append(evaluation.reward[: len(designs)])
        success.append(evaluation.success[: len(designs)])
    return tuple(np.mean(x, axis=0) for x in (fitness, reward, success))


def _parts(space: DesignSpace, design: np.ndarray) -> str:
    return ", ".join(f"{v.actuator} {v.format(v.designed)}" for v in hardware_values(space, design))


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--catalog", default="rh5/catalog", help="design map with the catalogs")
    parser.add_argument("--searched", nargs="*", type=Path, default=[], help="runs over the catalog")
    parser.add_argument("--seeds", type=int, default=4, help="evaluation seeds per design")
    args = parser.parse_args()
    losses, rounded_success, searched_fitness = [], [], []
    for run in args.runs:
        cfg = load_run_config(run / "config.yaml")
        catalog = design_map_for(args.catalog, cfg.design.bounds, cfg.design.actuator_model).space
        space = design_map_of(cfg).space
        best = space.from_dict(json.loads((run / "best.json").read_text())["design"])
        rounded = rounded_to_parts(catalog, best)
        fitness, reward, success = evaluate(run, np.stack([best, rounded]), args.seeds)
        losses.append(fitness[1] - fitness[0])
        rounded_success.append(success[1])
        print(f"{run} (fitness {cfg.codesign.fitness}, {args.seeds} evaluation seeds)")
        print(
            f"  continuous {np.round(best, 3).tolist()}: J {fitness[0]:.3f}, return {reward[0]:.1f}, "
            f"success {success[0]:.0%}"
        )
        print(
            f"  rounded    {rounded.tolist()}: J {fitness[1]:.3f}, return {reward[1]:.1f}, "
            f"success {success[1]:.0%}"
        )
        print(f"  parts: {_parts(catalog, rounded)}")
    for run in args.searched:
        cfg = load_run_config(run / "config.yaml")
        space = design_map_of(cfg).space
        best = space.from_dict(json.loads((run / "best.json").read_text())["design"])
        fitness, reward, success = evaluate(run, best[None], args.seeds)
        searched_fitness.append(fitness[0])
        print(f"{run} (searched over the catalog, fitness {cfg.codesign.fitness})")
        print(f"  best {best.tolist()}: J {fitness[0]:.3f}, return {reward[0]:.1f}, success {success[0]:.0%}")
        print(f"  parts: {_parts(space, best)}")
    print(f"rounding_fitness_loss_median: {np.median(losses):.3f}")
    print(f"rounding_fitness_loss_max: {np.max(losses):.3f}")
    print(f"rounded_designs_succeeding: {int(np.sum(np.array(rounded_success) >= 0.5))}/{len(losses)}")
    if searched_fitness:
        print(f"searched_catalog_fitness_median: {np.median(searched_fitness):.3f}")


if __name__ == "__main__":
    main()
