"""The subcommands behind `eacorl`; each takes the parsed arguments and returns an exit code."""

from __future__ import annotations

import argparse
import dataclasses
import re
import textwrap

import numpy as np

from eacorl.config import load_config, resolve_task
from eacorl.config.loader import config_to_yaml
from eacorl.config.schema import ConfigError, RunCfg
from eacorl.design.catalog import FIGURES
from eacorl.design.design_map import load_design_map
from eacorl.design.design_space import DesignSpace
from eacorl.design.hardware import hardware_values

# A config override field=value or section.field=value; a run folder is any other argument.
_OVERRIDE = re.compile(r"[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)*=")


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
    cfg = resolve_config(args)
    note = resolve_task(cfg.task).note
    if note:  # as YAML comments: the printout stays a config file
        print("\n".join(f"# {line}" for line in textwrap.wrap(note, 100)))
    print(config_to_yaml(cfg), end="")
    return 0


def codesign(args: argparse.Namespace) -> int:
    from eacorl.runs import start

    start(resolve_config(args), args.out)
    return 0


def resume(args: argparse.Namespace) -> int:
    from eacorl.runs import resume

    resume(args.run)
    return 0


def sweep(args: argparse.Namespace) -> int:
    """`sweep RUN [--grid] [--resolution]`, or `sweep --oracle --task T [--preset] [--config] [overrides]`:
    each form refuses the other's arguments rather than ignore them."""
    overrides = [item for item in args.items if _OVERRIDE.match(item)]
    folders = [item for item in args.items if not _OVERRIDE.match(item)]
    if len(folders) > 1:
        raise ConfigError(f"sweep: one run folder at most, got {folders}")
    run = folders[0] if folders else None
    if args.oracle:
        return _oracle(args, run, overrides)
    oracle_only = {
        "--task": args.task,
        "--preset": args.preset,
        "--config": args.config_file,
        "section.field=value overrides": overrides or None,
    }
    given = [flag for flag, value in oracle_only.items() if value is not None]
    if given:
        raise ConfigError(
            f"sweep: {', '.join(given)} only go with --oracle; a run's sweep uses the run's own config.yaml"
        )
    if run is None:
        raise ConfigError("sweep: give a run folder (eacorl sweep RUN --grid a,b), or --oracle --task TASK")
    from eacorl.runs import SWEEP_RESOLUTION, sweep

    sweep(run, args.grid or "all", args.resolution or SWEEP_RESOLUTION)
    return 0


def _oracle(args: argparse.Namespace, run: str | None, overrides: list[str]) -> int:
    if run is not None:
        raise ConfigError(
            f"sweep --oracle: computes a task's optimum from its config, not from a run folder ('{run}'); "
            "drop the folder, or drop --oracle to sweep the run's policy"
        )
    if args.grid is not None:
        raise ConfigError("sweep --oracle: --grid is for a run's sweep; the oracle searches every group")
    if args.task is None:
        raise ConfigError("sweep --oracle: name the task with --task (e.g. --task gearlift)")
    from eacorl.runs import oracle

    preset = args.preset or resolve_task(args.task).default_preset
    result = oracle(load_config(args.task, preset, args.config_file, overrides), args.resolution)
    # An oracle may also give its fitness surface as text (the swing-up's: each design's time, or IPOPT's
    # status where it was not solved); the optimum stays the last line.
    for line in getattr(result, "surface_lines", list)():
        print(line)
    print("optimum: " + ",".join(f"{k}={v:.3f}" for k, v in result.design.items()))
    return 0


def gears(args: argparse.Namespace) -> int:
    """A design in hardware units: gear ratios with their joints' limits, then every other law's values, then
    the parts of each catalog (the design's marked)."""
    from eacorl.envs.robot import Robot  # the limits of a model's own actuators come from the model

    design_map = load_design_map(args.robot)
    space = design_map.space
    design = space.parse(args.design)
    robot = Robot(dataclasses.replace(design_map, torque_limit_scale=args.torque_limit_scale))
    scaled = space.scaled_limits(design[None], robot.torque, robot.velocity, np.zeros(len(space.joints)))
    index = {joint: j for j, joint in enumerate(space.joints)}
    print("design: " + ", ".join(f"{k}={v:g}" for k, v in space.as_dict(design).items()))
    values = hardware_values(space, design)
    drives = {(a.name, g.name): a for g in space.groups for a in g.actuators}
    geared = [v for v in values if (v.actuator, v.group) in drives]
    width = max((len(v.actuator) for v in values), default=8)
    # A catalog part's value carries its part number or series: the columns fit the longest.
    was = max([10, *(len(v.format(v.original)) for v in geared)])
    now = max([11, *(len(v.format(v.designed)) for v in geared)])
    if geared:
        header = (
            f"{'actuator':<{width}} {'group':<9} {'factor':>6}  {'original':>{was}}  {'co-designed':>{now}}  "
            f"{'joint':<13} {'torque N·m':>18}  {'velocity rad/s':>18}"
        )
        print(header)
        print("-" * len(header))
    for value in geared:
        lead = (
            f"{value.actuator:<{width}} {value.group:<9} {value.factor:>6.4g}  "
            f"{value.format(value.original):>{was}}  {value.format(value.designed):>{now}}"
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
    _print_catalogs(space, design)
    print("laws:")
    for law in dict.fromkeys(g.design_law for g in space.groups):
        print(f"  {law.name}: {law.meaning}")
    return 0


def _print_catalogs(space: DesignSpace, design: np.ndarray) -> None:
    """Each catalog's parts with their factors and figures ('-': unknown); '*' marks the design's part."""
    listed = [(g, d, a) for g, d in zip(space.groups, design, strict=True) for a in g.actuators if a.catalog]
    if not listed:
        return
    print("catalogs (* the design's part; '-' not known):")
    for group, factor, act in listed:
        assert act.catalog is not None
        source = f"; source: {act.catalog.source}" if act.catalog.source else ""
        print(f"  {act.name} ({group.name}){source}")
        for part in act.catalog.parts:
            figures = "  ".join(
                f"{figure} {'-' if getattr(part, figure) is None else f'{getattr(part, figure):g}'}"
                for figure in FIGURES
            )
            mark = "*" if act.part_at(factor) == part else " "
            offered = (
                "" if group.part_index(act.part_factor(part)) is not None else "  (no part of the group)"
            )
            print(f"   {mark} {part.name:<28} factor {act.part_factor(part):<6.4g} {figures}{offered}")
