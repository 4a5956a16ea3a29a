"""The subcommands behind `eacorl`; each takes the parsed arguments and returns an exit code."""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path
from typing import Any

import numpy as np

from eacorl.config.loader import config_to_yaml, save_config
from eacorl.config.schema import ConfigError, RunCfg
from eacorl.design.design_map import DesignMap, design_map_for, load_design_map
from eacorl.design.hardware import hardware_values
from eacorl.tasks import load_config, load_run_config, make_env, resolve_task

PRINT_EVERY = 10  # PPO iterations between console lines


def resolve_config(args: argparse.Namespace) -> RunCfg:
    preset = args.preset or resolve_task(args.task).default_preset
    overrides = list(args.overrides)
    for flag, key in (
        ("seed", "seed"),
        ("device", "device"),
        ("num_envs", "env.num_envs"),
        ("method", "codesign.method"),
    ):
        value = getattr(args, flag, None)
        if value is not None:
            overrides.append(f"{key}={value}")
    return load_config(args.task, preset, args.config_file, overrides)


def print_config(args: argparse.Namespace) -> int:
    print(config_to_yaml(resolve_config(args)), end="")
    return 0


def codesign(args: argparse.Namespace) -> int:
    cfg = resolve_config(args)
    # The task's name, not its reference: an import path is no folder name.
    name = resolve_task(cfg.task).name
    out = (
        Path(args.out)
        if args.out
        else Path("runs") / f"{name}_{cfg.codesign.method}_s{cfg.seed}_{time.strftime('%Y%m%d-%H%M%S')}"
    )
    if (out / "config.yaml").exists():
        raise ConfigError(
            f"--out: run folder '{out}' already holds a run; continue it with `eacorl resume {out}` "
            "or choose another folder"
        )
    # Build everything a bad config, design map or model can break before the run folder exists.
    design_map, env = _environment(cfg)
    out.mkdir(parents=True, exist_ok=True)
    save_config(cfg, out / "config.yaml")
    return _run(cfg, out, design_map, env)


def resume(args: argparse.Namespace) -> int:
    run = Path(args.run)
    cfg = load_run_config(run / "config.yaml")
    return _run(cfg, run, *_environment(cfg))


def _environment(cfg: RunCfg) -> tuple[DesignMap, Any]:
    design_map = design_map_for(cfg.design.robot, cfg.design.bounds, cfg.design.actuator_model)
    return design_map, make_env(cfg, design_map)


def _run(cfg: RunCfg, out: Path, design_map: DesignMap, env: Any) -> int:
    from eacorl.codesign.loop import Progress, run_codesign
    from eacorl.codesign.run_store import RunStore
    from eacorl.envs.backends import resolve_backend
    from eacorl.rl.ppo_trainer import PpoTrainer

    backend = resolve_backend(cfg)
    print(f"eacorl: physics {backend.name} ({backend.description}), device {cfg.device}", flush=True)
    space = design_map.space
    store = RunStore(out)
    trainer = PpoTrainer(
        env,
        cfg.ppo,
        log_dir=str(store.tensorboard),
        device=cfg.device,
        seed=cfg.seed,
        print_every=PRINT_EVERY,
        penalty_curriculum_iterations=cfg.codesign.penalty_curriculum_iterations,
    )
    print(
        f"eacorl: {cfg.codesign.method} on {cfg.task}, {cfg.cmaes.generations} generations of "
        f"{cfg.cmaes.population_size} designs, {cfg.env.num_envs} envs -> {out}",
        flush=True,
    )

    def report(p: Progress) -> None:
        print(
            f"[generation {p.generation}/{p.generations}] J* = {p.best_fitness:.3f} | "
            f"this generation's best {p.generation_best:.3f}, "
            f"success {p.generation_best_success:.0%} | {p.env_steps:,} env steps | "
            f"elapsed {_hms(p.elapsed_s)} | left ~{_hms(p.remaining_s)}",
            flush=True,
        )

    result = run_codesign(cfg, space, trainer, store, on_progress=report)
    print(
        f"best design (generation {result.best_generation}): "
        + ", ".join(f"{k}={v:.3f}" for k, v in space.as_dict(result.best_design).items())
        + f"  J* = {result.best_fitness:.3f}"
    )
    print(f"run folder: {out} (best.json, generations.csv, policy.onnx)")
    return 0


def sweep(args: argparse.Namespace) -> int:
    if args.oracle:
        return _oracle(args)
    if args.run is None:
        raise ConfigError("sweep: give a run folder (eacorl sweep RUN --grid a,b), or --oracle --task TASK")
    from eacorl.codesign.run_store import RunStore
    from eacorl.codesign.sweep import parse_pairs, sweep_grid
    from eacorl.rl.ppo_trainer import PpoTrainer

    run = Path(args.run)
    cfg = load_run_config(run / "config.yaml")
    store = RunStore(run)
    checkpoint = store.latest_checkpoint()
    if checkpoint is None or not (checkpoint / "best.pt").exists():
        raise ConfigError(f"sweep: run '{run}' has no completed generation with a best policy yet")
    design_map = design_map_for(cfg.design.robot, cfg.design.bounds, cfg.design.actuator_model)
    space = design_map.space
    pairs = parse_pairs(space, args.grid)
    env = make_env(cfg, design_map)
    trainer = PpoTrainer(env, cfg.ppo, log_dir=None, device=cfg.device, seed=cfg.seed)
    policy = trainer.load(checkpoint / "best.pt")
    best = json.loads(store.best_path.read_text())
    base = space.from_dict(best["design"])
    for pair in pairs:
        grid = sweep_grid(
            trainer, policy, space, base, pair, args.resolution or 7, cfg.cmaes.population_size, seed=cfg.seed
        )
        path = store.sweep_path(pair)
        grid.save(path)
        a, b = np.unravel_index(np.argmin(grid.fitness), grid.fitness.shape)
        print(
            f"{pair[0]} x {pair[1]}: best {pair[0]}={grid.axes[0][a]:.3f}, {pair[1]}={grid.axes[1][b]:.3f} "
            f"fitness {grid.fitness[a, b]:.3f} -> {path}",
            flush=True,
        )
    return 0


def _oracle(args: argparse.Namespace) -> int:
    if args.task is None:
        raise ConfigError("sweep --oracle: name the task with --task (e.g. --task gearlift)")
    task = resolve_task(args.task)
    cfg = load_config(args.task, args.preset or task.default_preset)
    kwargs = {"resolution": args.resolution} if args.resolution else {}
    result = task.optimum(cfg, **kwargs)
    print("optimum: " + ",".join(f"{k}={v:.3f}" for k, v in result.design.items()))
    return 0


def gears(args: argparse.Namespace) -> int:
    """A design in hardware units: gear ratios with their joints' limits, then every other law's values."""
    from eacorl.envs.robot import Robot  # the limits of a model's own actuators come from the model

    design_map = load_design_map(args.robot)
    space = design_map.space
    design = space.parse(args.design)
    robot = Robot(design_map)
    scaled = space.scaled_limits(design[None], robot.torque, robot.velocity, np.zeros(len(space.joints)))
    index = {joint: j for j, joint in enumerate(space.joints)}
    print("design: " + ", ".join(f"{k}={v:g}" for k, v in space.as_dict(design).items()))
    values = hardware_values(space, design)
    drives = {(a.name, g.name): a for g in space.groups for a in g.actuators}
    geared = [v for v in values if (v.actuator, v.group) in drives]
    width = max((len(v.actuator) for v in values), default=8)
    if geared:
        header = (
            f"{'actuator':<{width}} {'group':<9} {'factor':>6}  {'original':>10}  {'co-designed':>11}  "
            f"{'joint':<13} {'torque N·m':>18}  {'velocity rad/s':>18}"
        )
        print(header)
        print("-" * len(header))
    for value in geared:
        lead = (
            f"{value.actuator:<{width}} {value.group:<9} {value.factor:>6.4g}  "
            f"{value.format(value.original):>10}  {value.format(value.designed):>11}"
        )
        for joint in drives[value.actuator, value.group].joints:
            j = index[joint]
            print(
                f"{lead}  {joint:<13} {robot.torque[j]:>8.5g} -> {scaled.torque[0, j]:<8.5g}  "
                f"{robot.velocity[j]:>8.5g} -> {scaled.velocity[0, j]:<8.5g}".rstrip()
            )
            lead = " " * len(lead)
    others = [v for v in values if (v.actuator, v.group) not in drives]
    if others:
        header = f"{'item':<{width}} {'group':<9} {'factor':>6}  {'original':>16}  {'co-designed':>16}  unit"
        print(header)
        print("-" * len(header))
        for value in others:
            print(
                f"{value.actuator:<{width}} {value.group:<9} {value.factor:>6.4g}  "
                f"{value.format(value.original):>16}  {value.format(value.designed):>16}  {value.unit}"
            )
    print("laws:")
    for law in dict.fromkeys(g.design_law for g in space.groups):
        print(f"  {law.name}: {law.meaning}")
    return 0


def _hms(seconds: float) -> str:
    seconds = round(seconds)
    return f"{seconds // 3600:d}:{seconds // 60 % 60:02d}:{seconds % 60:02d}"
