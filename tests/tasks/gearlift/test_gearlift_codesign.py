"""End to end: EA-CoRL with the default preset finds the oracle's optimum within 10% in every group."""

from __future__ import annotations

import pytest

from eacorl.codesign.loop import run_codesign
from eacorl.codesign.run_store import RunStore
from eacorl.config.loader import load_config
from eacorl.design.design_map import design_map_for
from eacorl.rl.ppo_trainer import PpoTrainer
from eacorl.tasks.gearlift.env import make_env


@pytest.mark.slow
def test_codesign_finds_the_oracle_optimum(tmp_path, oracle):
    cfg = load_config("gearlift", "default", overrides=["seed=3"])
    design_map = design_map_for(cfg.design.robot, cfg.design.bounds, cfg.design.actuator_model)
    trainer = PpoTrainer(make_env(cfg, design_map), cfg.ppo, log_dir=None, seed=cfg.seed)
    result = run_codesign(cfg, design_map.space, trainer, RunStore(tmp_path))
    found = design_map.space.as_dict(result.best_design)
    for name, optimum in oracle.design.items():
        assert abs(found[name] - optimum) <= 0.1 * optimum, (found, oracle.design)
