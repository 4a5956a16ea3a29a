from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from eacorl.config import ConfigError, config_to_yaml, load_config, load_run_config, save_config
from eacorl.config.loader import RUN_CONFIG_END, RUN_CONFIG_HEAD


def test_paper_preset_is_the_spec_table_exactly():
    cfg = load_config("chinup", "paper")
    assert cfg.evolution.population_size == 50
    assert cfg.evolution.generations == 50
    assert cfg.evolution.initial_mean == 0.2
    assert cfg.evolution.initial_sigma == 0.3
    assert cfg.evolution.parents == 10
    assert cfg.design.bounds == (0.5, 4.0)
    assert cfg.env.num_envs == 4000
    assert cfg.env.num_envs // cfg.evolution.population_size == 80
    assert cfg.codesign.adaptation_iterations == 2500
    assert cfg.codesign.base_iterations == 5000
    assert cfg.codesign.adaptation_learning_rate == 1e-5


def test_quick_preset_is_smaller_but_the_same_method():
    quick, paper = load_config("chinup", "quick"), load_config("chinup", "paper")
    assert quick.env.num_envs < paper.env.num_envs
    assert quick.env.num_envs % quick.evolution.population_size == 0
    assert quick.codesign.method == paper.codesign.method == "ea-corl"


def test_overrides_apply_with_types():
    cfg = load_config(
        "chinup",
        "quick",
        overrides=[
            "evolution.generations=3",
            "ppo.learning_rate=3e-4",
            "ppo.actor_hidden_dims=[32,32]",
            "task_cfg.rewards.chin_up=10",
        ],
    )
    assert cfg.evolution.generations == 3
    assert cfg.ppo.learning_rate == 3e-4
    assert cfg.ppo.actor_hidden_dims == (32, 32)
    assert cfg.task_cfg.rewards.chin_up == 10.0


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ("evolution.popsize=8", "evolution.popsize: unknown field; allowed fields: population_size"),
        (
            "codesign.method=random",
            r"codesign.method: unknown method 'random'; registered: ea-corl, .*pt-ft.*"
            r"\(entry point group 'eacorl.methods'\)",
        ),
        ("evolution.generations=two", "evolution.generations: expected an integer"),
        ("evolution.parents=100", "evolution.parents: must be between 1 and population_size"),
        ("evolution.initial_mean=1.2", r"evolution.initial_mean: is normalised, must lie in \[0, 1\]"),
        ("env.num_envs=65", "env.num_envs: 65 must be a multiple of evolution.population_size"),
        ("design.bounds=[4, 0.5]", "design.bounds: need 0 < lower < upper"),
        ("task_cfg.rewards.chinup=1", "task_cfg.rewards.chinup: unknown field"),
        ("ppo.gamma=1.5", r"ppo.gamma: must lie in \(0, 1\]"),
        (
            "codesign.penalty_curriculum_iterations=260",
            r"codesign.penalty_curriculum_iterations: must lie in "
            r"\[0, base_iterations - adaptation_iterations = 250\]",
        ),
        ("cmaes", "must look like section.field=value"),
    ],
)
def test_bad_values_name_the_field_and_what_is_allowed(override, message):
    with pytest.raises(ConfigError, match=message):
        load_config("chinup", "quick", overrides=[override])


def test_unknown_task_and_preset():
    with pytest.raises(ConfigError, match="unknown task 'walk'"):
        load_config("walk")
    with pytest.raises(
        ConfigError, match=r"unknown preset 'huge' for task 'chinup'; allowed: \['paper', 'quick'\]"
    ):
        load_config("chinup", "huge")


def test_saved_config_repeats_the_run(tmp_path):
    cfg = load_config("chinup", "quick", overrides=["seed=7", "evolution.generations=3"])
    save_config(cfg, tmp_path / "config.yaml")
    again = load_run_config(tmp_path / "config.yaml")
    assert again == cfg
    head, *body, end = (tmp_path / "config.yaml").read_text().splitlines()
    assert (head, end) == (RUN_CONFIG_HEAD, RUN_CONFIG_END)
    assert config_to_yaml(again) == "".join(f"{line}\n" for line in body)


def test_a_saved_config_cut_at_any_line_is_refused_not_read_with_defaults(tmp_path):
    cfg = load_config("gearlift", overrides=["seed=7", "ppo.learning_rate=0.002"])
    path = tmp_path / "config.yaml"
    save_config(cfg, path)
    lines = path.read_text().splitlines(keepends=True)
    for kept in range(1, len(lines)):  # every cut at a line boundary is still valid YAML
        path.write_text("".join(lines[:kept]))
        with pytest.raises(ConfigError, match="cut short"):
            load_run_config(path)
    # A config saved before the end line existed (eacorl 0.2.0) has neither line and is read as it is.
    path.write_text("".join(lines[1:-1]))
    assert load_run_config(path) == cfg


def test_config_file_layers_over_preset(tmp_path):
    path = tmp_path / "mine.yaml"
    path.write_text("cmaes:\n  generations: 5\nseed: 3\n")
    cfg = load_config("chinup", "quick", config_file=path, overrides=["seed=4"])
    assert (cfg.evolution.generations, cfg.seed, cfg.evolution.population_size) == (5, 4, 8)
    path.write_text("- not a mapping\n")
    with pytest.raises(ConfigError, match="must be a mapping"):
        load_config("chinup", "quick", config_file=path)


def test_config_is_below_the_tasks():
    # eacorl.tasks types task_cfg by the task's config class; config itself takes that class as an argument.
    check = """
import sys
from dataclasses import dataclass
from eacorl.config import compose_config

@dataclass
class Cfg:
    gain: float = 1.0

cfg = compose_config("mine:TASK", Cfg, overrides=["task_cfg.gain=2"])
assert cfg.task_cfg == Cfg(2.0), cfg.task_cfg
above = [m for m in sys.modules if m.startswith("eacorl.tasks") or m in ("mujoco", "torch")]
assert not above, above
"""
    done = subprocess.run([sys.executable, "-c", check], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr


def test_a_config_of_the_old_cmaes_section_still_loads(tmp_path):
    """Run folders saved before the section was renamed `evolution` resume as they were made."""
    saved = Path(__file__).parents[2] / "docs/results/chinup_quick/ea-corl/seed_0/config.yaml"
    assert "\ncmaes:\n" in saved.read_text()
    old = load_run_config(saved)
    assert (old.evolution.population_size, old.evolution.generations) == (8, 10)
    cfg = load_config("chinup", "quick", overrides=["cmaes.generations=3"])
    assert cfg.evolution.generations == 3
    both = tmp_path / "both.yaml"
    both.write_text("cmaes:\n  generations: 5\nevolution:\n  generations: 6\n")
    with pytest.raises(ConfigError, match="cmaes: renamed to 'evolution'; give one of the two sections"):
        load_config("chinup", "quick", config_file=both)
