"""Start, resume and sweep a run folder; compute a task's oracle. Each prints its progress as a line a
PPO iteration block or a generation, as `eacorl codesign` always has."""

from __future__ import annotations

import json
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from eacorl.codesign.fitness import fitness_named
from eacorl.codesign.loop import CodesignResult, Progress, run_codesign
from eacorl.codesign.run_store import RunStore
from eacorl.codesign.sweep import FitnessGrid, parse_pairs, sweep_grid
from eacorl.config import load_run_config, resolve_task
from eacorl.config.loader import save_config
from eacorl.config.schema import ConfigError, RunCfg
from eacorl.design import design_map_of
from eacorl.design.design_map import DesignMap
from eacorl.design.design_space import DesignSpace
from eacorl.envs import CodesignEnv, make_env
from eacorl.utils.checkpoint import space_for

# What a run that ran out of space keeps, and how it goes on (eacorl.utils.checkpoint.space_for).
_ONCE_THERE_IS_SPACE = (
    "every committed generation is kept; free some space, then continue with `eacorl resume {folder}`"
)
PRINT_EVERY = 10  # PPO iterations between console lines
SWEEP_RESOLUTION = 7  # grid points per group of a run's sweep


@dataclass
class Built:
    """What a run builds from its config, once, for every part that needs it."""

    cfg: RunCfg
    design_map: DesignMap
    env: CodesignEnv

    @property
    def space(self) -> DesignSpace:
        return self.design_map.space


def build(cfg: RunCfg) -> Built:
    design_map = design_map_of(cfg)
    return Built(cfg, design_map, make_env(cfg, design_map))


def start(cfg: RunCfg, out: str | Path | None = None) -> CodesignResult:
    """Run a co-design of `cfg` into the new run folder `out` (default `runs/<task>_<method>_s<seed>_<time>`).

    Returns the run's result: its best design and fitness.
    """
    # The task's name, not its reference: an import path is no folder name.
    name = resolve_task(cfg.task).name
    folder = (
        Path(out)
        if out
        else Path("runs") / f"{name}_{cfg.codesign.method}_s{cfg.seed}_{time.strftime('%Y%m%d-%H%M%S')}"
    )
    if (folder / "config.yaml").exists():
        raise ConfigError(
            f"--out: run folder '{folder}' already holds a run; continue it with `eacorl resume {folder}` "
            "or choose another folder"
        )
    # Build everything a bad config, design map or model can break before the run folder exists.
    built = build(cfg)
    with space_for(folder, _ONCE_THERE_IS_SPACE.format(folder=folder)):
        folder.mkdir(parents=True, exist_ok=True)
        save_config(cfg, folder / "config.yaml")
        return _run(built, folder)


def resume(run: str | Path) -> CodesignResult:
    """Continue the run folder `run` from its config.yaml and newest intact checkpoint (a finished one
    just returns its result)."""
    folder = Path(run)
    built = build(load_run_config(folder / "config.yaml"))
    with space_for(folder, _ONCE_THERE_IS_SPACE.format(folder=folder)):
        return _run(built, folder)


def _run(built: Built, out: Path) -> CodesignResult:
    from eacorl.envs.backends import resolve_backend
    from eacorl.rl.ppo_trainer import PpoTrainer

    cfg = built.cfg
    backend = resolve_backend(cfg)
    print(f"eacorl: physics {backend.name} ({backend.description}), device {cfg.device}", flush=True)
    space = built.space
    store = RunStore(out)
    trainer = PpoTrainer(
        built.env,
        cfg.ppo,
        log_dir=str(store.tensorboard),
        device=cfg.device,
        seed=cfg.seed,
        print_every=PRINT_EVERY,
        penalty_curriculum_iterations=cfg.codesign.penalty_curriculum_iterations,
    )
    print(
        f"eacorl: {cfg.codesign.method} on {cfg.task}, {cfg.evolution.generations} generations of "
        f"{cfg.evolution.population_size} designs, {cfg.env.num_envs} envs, fitness {cfg.codesign.fitness} "
        f"-> {out}",
        flush=True,
    )

    def report(p: Progress) -> None:
        others = [c for c in ("return", "success") if c not in p.readable]
        beside = f" ({_as_read(p.generation_best_row, others, 'J')})" if others else ""
        print(
            f"[generation {p.generation}/{p.generations}] best: {_as_read(p.best_row, p.readable, 'J*')} | "
            f"this generation's best: {_as_read(p.generation_best_row, p.readable, 'J')}{beside} | "
            f"{p.env_steps:,} env steps | elapsed {_hms(p.elapsed_s)} | left ~{_hms(p.remaining_s)}",
            flush=True,
        )

    result = run_codesign(cfg, space, trainer, store, on_progress=report)
    best_row = min(result.records, key=lambda row: row["fitness"])
    print(
        f"best design (generation {result.best_generation}): "
        + ", ".join(f"{k}={v:.3f}" for k, v in space.as_dict(result.best_design).items())
        + f"; {_as_read(best_row, fitness_named(cfg).readable, 'J*')}"
    )
    print(f"run folder: {out} (best.json, generations.csv, policy.onnx)")
    return result


def sweep(run: str | Path, grid: str = "all", resolution: int = SWEEP_RESOLUTION) -> list[FitnessGrid]:
    """Fitness of the run's best policy over grids of two design groups ('a,b', 'a,b;c,d' or 'all' pairs),
    the others at the best design; each saved as `RUN/sweeps/<a>__<b>.npz`."""
    from eacorl.rl.ppo_trainer import PpoTrainer

    folder = Path(run)
    cfg = load_run_config(folder / "config.yaml")
    store = RunStore(folder)
    checkpoint = store.best_policy_checkpoint("sweep")
    design_map = design_map_of(cfg)
    space = design_map.space
    pairs = parse_pairs(space, grid)
    trainer = PpoTrainer(make_env(cfg, design_map), cfg.ppo, log_dir=None, device=cfg.device, seed=cfg.seed)
    policy = trainer.load(checkpoint / "best.pt")
    best = json.loads(store.best_path.read_text())
    base = space.from_dict(best["design"])
    grids = []
    for pair in pairs:
        fitness_grid = sweep_grid(
            trainer, policy, space, base, pair, resolution, cfg.evolution.population_size, seed=cfg.seed
        )
        path = store.sweep_path(pair)
        fitness_grid.save(path)
        a, b = np.unravel_index(np.argmin(fitness_grid.fitness), fitness_grid.fitness.shape)
        print(
            f"{pair[0]} x {pair[1]}: best {pair[0]}={fitness_grid.axes[0][a]:.3f}, "
            f"{pair[1]}={fitness_grid.axes[1][b]:.3f} fitness {fitness_grid.fitness[a, b]:.3f} -> {path}",
            flush=True,
        )
        grids.append(fitness_grid)
    return grids


def oracle(cfg: RunCfg, resolution: int | None = None) -> Any:
    """The optimum of cfg's task by its independent method (TaskDef.oracle; gearlift has one), on cfg's
    robot and bounds; `resolution`: grid points per group (None: the oracle's own)."""
    kwargs = {"resolution": resolution} if resolution else {}
    return resolve_task(cfg.task).optimum(cfg, **kwargs)


def _as_read(row: dict[str, Any], columns: Sequence[str], fitness: str) -> str:
    """A design's figures of generations.csv as a reader reads them: its fitness as `fitness` = J, its
    success as a percentage, any other by its name (Fitness.readable says which to read in place of J)."""

    def text(column: str, value: float) -> str:
        if column == "fitness":
            return f"{fitness} = {value:.3f}"
        return f"success {value:.0%}" if column == "success" else f"{column} {value:.3f}"

    return ", ".join(text(c, float(row[c])) for c in columns)


def _hms(seconds: float) -> str:
    seconds = round(seconds)
    return f"{seconds // 3600:d}:{seconds // 60 % 60:02d}:{seconds % 60:02d}"
