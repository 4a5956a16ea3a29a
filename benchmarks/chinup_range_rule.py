"""Does a run's chin-up hold within RH5's joint limits? Its best policy judged again under the range rule.

The original study says RH5 as built cannot do the chin-up "within its joint limits" (SPEC.md section 3);
MuJoCo's joint limits are soft, and the original design's hold here presses several joints into their stops
(docs/results/chinup_premise). For each chin-up run folder, its best policy is evaluated on its best design
(every environment of the run's config, one deterministic episode each from its own start noise) under the
success rule it was trained with (its config's), then with `task_cfg.success_range_tolerance` set to each
tolerance: a step at which a design joint lies beyond an end of its range by more than that (rad) is no
success. It prints, per run, the share of episodes that succeed under each rule. The policy is not
retrained: this says what the run's chin-up leans on, not whether a policy trained under the rule would find
another.

    python benchmarks/chinup_range_rule.py RUN [RUN ...] [--tolerances 0,0.01,0.05]
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
from dataclasses import replace
from pathlib import Path

import numpy as np

from eacorl.codesign.run_store import RunStore
from eacorl.codesign.sweep import evaluate_in_batches
from eacorl.config import load_run_config
from eacorl.design import design_map_of
from eacorl.rl.ppo_trainer import PpoTrainer
from eacorl.runs.api import make_env


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--tolerances", default="0,0.01,0.05", help="rad beyond a range end, comma-separated")
    args = parser.parse_args()
    tolerances = [float(t) for t in args.tolerances.split(",")]
    header = ["run", "design", "episodes", "success as trained"] + [
        f"within range + {t:g} rad" for t in tolerances
    ]
    print("| " + " | ".join(header) + " |")
    print("|" + " --- |" * len(header))
    for run in args.runs:
        cfg = load_run_config(run / "config.yaml")
        if not hasattr(cfg.task_cfg, "success_range_tolerance"):
            raise SystemExit(f"{run}: task '{cfg.task}' has no range rule (task_cfg.success_range_tolerance)")
        design_map = design_map_of(cfg)
        best = design_map.space.from_dict(json.loads((run / "best.json").read_text())["design"])
        batch = cfg.evolution.population_size
        designs = np.tile(best, (batch, 1))  # every environment of the population on the run's best design
        checkpoint = RunStore(run).best_policy_checkpoint("chinup_range_rule") / "best.pt"
        rates = []
        for tolerance in [cfg.task_cfg.success_range_tolerance, *tolerances]:  # first: as trained
            judged = replace(cfg, task_cfg=replace(cfg.task_cfg, success_range_tolerance=tolerance))
            with contextlib.redirect_stdout(io.StringIO()):  # rsl_rl prints the networks it builds
                trainer = PpoTrainer(
                    make_env(judged, design_map),
                    judged.ppo,
                    log_dir=None,
                    device=judged.device,
                    seed=judged.seed,
                )
                policy = trainer.load(checkpoint)
            _, success = evaluate_in_batches(trainer, policy, designs, batch, cfg.seed)
            rates.append(float(success.mean()))
        factors = ", ".join(f"{f:.2f}" for f in best)
        row = [str(run), factors, str(cfg.env.num_envs)] + [f"{r:.2f}" for r in rates]
        print("| " + " | ".join(row) + " |", flush=True)


if __name__ == "__main__":
    main()
