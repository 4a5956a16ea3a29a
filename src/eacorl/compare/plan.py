"""The runs of a comparison and where each stands, read from its run folder alone.

A comparison is the folder DIR/<method>/seed_<k> of every method and seed. A run is `done` when its latest
checkpoint has completed all evolution.generations (or, in a results folder whose checkpoints were left out
by eacorl.benchmark.export, when its generations.csv and best.json record them all), `resume` when its
folder holds a config.yaml but not all generations (it was killed, or is still being written by another
process), and `start` when it has none.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from eacorl.codesign.methods import method_names
from eacorl.codesign.run_store import RunStore
from eacorl.config import load_config, load_run_config
from eacorl.config.loader import config_to_yaml
from eacorl.config.schema import ConfigError, RunCfg

Status = Literal["done", "resume", "start"]


@dataclass(frozen=True)
class RunSpec:
    method: str
    seed: int
    folder: Path
    cfg: RunCfg


def run_folder(out: Path, method: str, seed: int) -> Path:
    return out / method / f"seed_{seed}"


def plan_runs(
    task: str,
    methods: list[str],
    seeds: int,
    preset: str | None,
    out: Path,
    overrides: list[str],
    config_file: str | None = None,
) -> list[RunSpec]:
    """One RunSpec per method and seed 0..seeds-1, with the method and seed set over the overrides."""
    registered = method_names()
    unknown = [m for m in methods if m not in registered]
    if unknown or not methods:
        raise ConfigError(f"--methods: unknown method(s) {unknown}; allowed: {', '.join(registered)}")
    if len(set(methods)) != len(methods):
        raise ConfigError(f"--methods: a method is listed twice: {methods}")
    if seeds < 1:
        raise ConfigError(f"--seeds: need at least 1 seed, got {seeds}")
    specs = []
    for method in methods:
        for seed in range(seeds):
            cfg = load_config(
                task, preset, config_file, [*overrides, f"codesign.method={method}", f"seed={seed}"]
            )
            specs.append(RunSpec(method, seed, run_folder(out, method, seed), cfg))
    return specs


def run_status(spec: RunSpec) -> Status:
    store = RunStore(spec.folder)
    if not store.config_path.exists():
        return "start"
    saved = load_run_config(store.config_path)
    # A folder left by a comparison with other settings must not be silently continued under the new ones.
    if config_to_yaml(saved) != config_to_yaml(spec.cfg):
        raise ConfigError(
            f"run folder '{spec.folder}' holds a run with another config than this comparison's; "
            "repeat the comparison with the same task, preset and overrides, or choose another --out"
        )
    generations = spec.cfg.evolution.generations
    if store.completed_generations() >= generations:
        return "done"
    return "done" if not store.committed() and store.recorded_generations() >= generations else "resume"
