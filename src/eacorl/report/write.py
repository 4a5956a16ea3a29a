"""report.md and its figures for a comparison folder (DIR/<method>/seed_<k>) or a single run folder.

Whatever is missing (no sweeps, one method, unfinished seeds, no filmstrip) is said in the report, under
"Missing", with the command that would produce it.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from eacorl.codesign.sweep import FitnessGrid
from eacorl.config.schema import ConfigError
from eacorl.design.design_space import DesignSpace
from eacorl.play.paths import filmstrip_path
from eacorl.report.agreement import design_spread_section, success_section
from eacorl.report.curves import fitness_figure, learning_figure
from eacorl.report.designs import hardware_table, heatmap_figure, radar_figure
from eacorl.report.pareto import pareto_section
from eacorl.report.runs import (
    Run,
    best_run,
    by_method,
    find_runs,
    fitness_labels,
    method_label,
    readable_columns,
)
from eacorl.report.stats import (
    MethodSummary,
    best_name,
    compare_methods,
    digits,
    known_optimum,
    mean_std,
    median_quartiles,
    statistics_section,
    summarise,
)
from eacorl.report.verify import verify_section
from eacorl.utils.atomic import atomic_write_text


def write_report(root: str | Path) -> Path:
    """Write report.md and its figures (in root/figures) for a comparison folder or one run folder;
    returns the report's path."""
    root = Path(root)
    runs = find_runs(root)
    if not runs:
        raise ConfigError(f"report: no run folder (with a config.yaml) in '{root}'")
    figures = root / "figures"
    figures.mkdir(exist_ok=True)
    groups = by_method(runs)
    missing: list[str] = []
    tasks = sorted({r.cfg.task for r in runs})
    space = runs[0].space
    lines = [f"# Co-design report: {', '.join(tasks)}", ""]
    if len(tasks) > 1 or any(r.space.names != space.names for r in runs):
        missing.append("the runs are of different tasks or design spaces; only per-method results compare")
    definitions = sorted({r.fitness_definition for r in runs})
    if len(definitions) > 1:
        missing.append(
            f"the runs rank their designs by different fitness definitions ({', '.join(definitions)}); "
            "their J* do not compare: compare the returns and successes of their best designs"
        )

    lines += ["## Runs", "", *_runs_table(groups, missing), ""]
    started = [r for r in runs if r.table]
    if not started:
        missing.append("no run has finished a generation yet (generations.csv): no figures")
        return _finish(root, lines, missing)

    summaries = {m: summarise(m, rs) for m, rs in groups.items() if any(r.table for r in rs)}
    lines += ["## Final results", "", *_results_table(summaries, fitness_labels(started)), ""]
    lines += [compare_methods(summaries.get("ea-corl"), summaries.get("pt-ft")), ""]
    lines += ["## Statistics", "", *_statistics(list(summaries.values()), started, space, missing)]
    lines += ["## Do the seeds agree?", "", *design_spread_section(list(summaries.values()), space)]
    lines += success_section(list(summaries.values()))
    for method in ("ea-corl", "pt-ft"):
        if method not in groups:
            missing.append(f"no {method_label(method)} runs: `eacorl compare --methods ea-corl,pt-ft,fixed`")

    fitness = fitness_figure(groups, figures / "fitness.png")
    learning = learning_figure(groups, figures / "learning_curves.png")
    lines += ["## Fitness over design evaluations", "", _image(root, fitness, "best-so-far fitness"), ""]
    lines += ["## Learning curves", "", _image(root, learning, "learning curves"), ""]

    best = {m: b for m, b in ((m, best_run(rs)) for m, rs in groups.items()) if b is not None}
    # The original design (the fixed reference's) is in every figure and table already. Not `evolves`:
    # random search has no optimizer, and its best design is one like any other method's.
    original = space.original()
    designs = {
        m: d
        for m, r in best.items()
        if (d := r.best_design()) is not None and not np.array_equal(d, original)
    }
    radar = radar_figure(space, designs, figures / "designs.png")
    lines += ["## Best designs", "", _image(root, radar, "radar chart of the best designs"), ""]
    lines += [
        "Best design of each method (its seed with the lowest J*), in hardware units beside the original:",
        "",
        hardware_table(space, designs),
        "",
    ]
    fronts = pareto_section(runs, figures, lambda path, alt: _image(root, path, alt))
    lines += ["## Pareto fronts", "", *fronts] if fronts else []
    lines += ["## Specialist re-evaluation", "", *verify_section(runs, missing)]
    lines += ["## Fitness heat-maps", "", *_heatmaps(root, best, designs, figures, missing)]
    lines += ["## Actuator demand", "", *_demand(root, best, figures, missing)]
    lines += _every_seed_speed(groups, missing)
    lines += ["## The best episode", ""]
    lines += _filmstrips(root, best, missing)
    return _finish(root, lines, missing)


def _runs_table(groups: dict[str, list[Run]], missing: list[str]) -> list[str]:
    readable = readable_columns([r for runs in groups.values() for r in runs])
    best = [best_name(c) for c in readable]
    lines = [
        "| method | seed | generations | designs evaluated | env steps | fitness | "
        + " | ".join(best)
        + " | "
        "folder | node |",
        "| --- | --- | --- | --- | --- | --- | " + "--- | " * len(best) + "--- | --- |",
    ]
    for method, runs in groups.items():
        for run in runs:
            total = run.cfg.evolution.generations
            done = run.generations_done
            steps = int(run.table["env_steps"].max()) if run.table else 0
            values = " | ".join(_value(run.best_value(c), digits(c)) for c in readable)
            lines.append(
                f"| {method_label(method)} | {run.seed} | {done}/{total} | "
                f"{len(run.table.get('fitness', []))} | "
                f"{steps:,} | `{run.fitness_definition}` | {values} | `{run.folder}` | "
                f"{', '.join(run.nodes()) or '—'} |"
            )
            if done < total:
                missing.append(
                    f"{method_label(method)} seed {run.seed} is unfinished ({done}/{total} generations): "
                    f"`eacorl resume {run.folder}`"
                )
    return lines


def _results_table(summaries: dict, labels: list[str]) -> list[str]:
    # J* where it reads; where its fitness has tiers (Fitness.readable), its best design's success and
    # return, which are there in any case, say what J* is without the offset between the tiers.
    shows_j = any("fitness" in s.readable for s in summaries.values())
    j_header = "best fitness J* median [Q1, Q3] | lowest J* | " if shows_j else ""
    lines = [
        f"| method | seeds | {j_header}return of best design | success of best design | "
        "success in final generation |",
        "| --- | --- | " + "--- | --- | " * shows_j + "--- | --- | --- |",
    ]
    for s in summaries.values():
        j_cells = f"{median_quartiles(s.best_fitness)} | {np.min(s.best_fitness):.3f} | " if shows_j else ""
        lines.append(
            f"| {s.label} | {s.seeds} | {j_cells}"
            f"{mean_std(s.best_return)} | {mean_std(s.best_success, 2)} | {mean_std(s.final_success, 2)} |"
        )
    tiers = (
        ""
        if shows_j
        else " J ranks by tiers: its best design's success and return say what J* is, without the offset "
        "between the tiers."
    )
    lines += [
        "",
        f"Fitness J (lower is better): {'; '.join(labels)}.{tiers} The best design is the one of J*; its "
        "return is the mean episode return of its environments, its success the task's success rate (n/a "
        "where the task has none); mean ± std over seeds.",
    ]
    return lines


def _value(value: float, decimals: int) -> str:
    return "n/a" if np.isnan(value) else f"{value:.{decimals}f}"


def _statistics(
    summaries: list[MethodSummary], runs: list[Run], space: DesignSpace, missing: list[str]
) -> list[str]:
    try:
        optimum = known_optimum(runs)
    except ConfigError as err:
        missing.append(f"no distance to the task's optimum: its oracle failed: {err}")
        optimum = None
    return statistics_section(summaries, space, optimum)


def _heatmaps(
    root: Path, best: dict[str, Run], designs: dict, figures: Path, missing: list[str]
) -> list[str]:
    if not best:
        return []
    if best[next(iter(best))].space.dim < 2:
        return ["The design space has one group: there is no pair of groups to map.", ""]
    lines = []
    for method, run in best.items():
        grids = run.sweeps()
        if not grids:
            missing.append(
                f"no sweeps of {method_label(method)}'s best run: `eacorl sweep {run.folder} --grid all`"
            )
            continue
        path = heatmap_figure(method, grids, run.space, designs, figures / f"heatmaps_{method}.png")
        lines += [_image(root, path, f"fitness heat-maps of {method_label(method)}"), ""]
        lines += [grid_resolution(method, grids, run.space, designs), ""]
    return lines or ["No heat-maps: no sweeps (see Missing).", ""]


def grid_resolution(method: str, grids: list[FitnessGrid], space: DesignSpace, designs: dict) -> str:
    """The maps' grid in words, and which marked designs share a cell (their values are then one)."""
    label = method_label(method)
    continuous = [k for k, g in enumerate(space.groups) if not g.catalog_factors]
    parts = [g for g in space.groups if g.catalog_factors]
    described = []
    if continuous:
        widths = [f"{(space.upper[k] - space.lower[k]) / (grids[0].resolution - 1):.3g}" for k in continuous]
        steps = (
            widths[0]
            if len(set(widths)) == 1
            else ", ".join(f"{w} ({space.names[k]})" for w, k in zip(widths, continuous, strict=True))
        )
        described.append(
            f"{grids[0].resolution} evenly spaced factors per group over its bounds (steps of {steps}), "
            f"plus its best design's own factor, so the cell under {label}'s own marker holds that design's "
            "fitness"
        )
    if parts:
        listed = [f"{g.name} ({', '.join(f'{f:g}' for f in g.catalog_factors)})" for g in parts]
        described.append("the factors of its catalog's parts in " + ", ".join(listed))
    text = f"Grid of {label}'s maps: {'; '.join(described)}."
    shared = []
    for grid in grids:
        i, j = (space.names.index(n) for n in grid.groups)
        cells: dict[tuple[int, int], list[str]] = {}
        for m, design in designs.items():
            cell = (
                int(np.argmin(abs(grid.axes[0] - design[i]))),
                int(np.argmin(abs(grid.axes[1] - design[j]))),
            )
            cells.setdefault(cell, []).append(method_label(m))
        shared += [f"{' and '.join(n)} on {' × '.join(grid.groups)}" for n in cells.values() if len(n) > 1]
    if shared:
        return text + " Marked designs that share a cell: " + "; ".join(shared) + "."
    return text + " Every marked best design lies in a cell of its own."


def _demand(root: Path, best: dict[str, Run], figures: Path, missing: list[str]) -> list[str]:
    """Each method's best policy on the original design and on its best design (eacorl.report.demand)."""
    # The rollouts import MuJoCo and torch: only once a run has a policy to roll out.
    from eacorl.report.demand import DEFINITION, write_demand

    lines = []
    for method, run in best.items():
        try:
            files = write_demand(run.folder, figures, f"demand_{method}")
        except ConfigError as err:
            missing.append(f"no actuator demand of {method_label(method)}'s best run: {err}")
            continue
        lines += [
            f"{method_label(method)}, best run (seed {run.seed}): its policy on {files.designs}; "
            f"{files.episodes}.",
            "",
            _image(root, files.torque_speed, f"torque-speed points of {method_label(method)}"),
            "",
            _image(root, files.timeline, f"limits over an episode of {method_label(method)}"),
            "",
            files.table,
            "",
        ]
    return [*lines, DEFINITION, ""] if lines else ["No actuator demand (see Missing).", ""]


def _every_seed_speed(groups: dict[str, list[Run]], missing: list[str]) -> list[str]:
    """Does every seed's best policy keep to its design's speed limits? One row per finished seed."""
    from eacorl.play.demand import record_demand
    from eacorl.report.demand import peak_speed_table

    records = {}
    for method, runs in groups.items():
        for run in runs:
            if run.generations_done < run.cfg.evolution.generations:
                continue
            try:
                # The best design's record (the original's where that is the best).
                (record,) = record_demand(run.folder, original=False)
                records[f"{method_label(method)} seed {run.seed}"] = record
            except ConfigError as err:
                missing.append(f"no speed check of {method_label(method)} seed {run.seed}: {err}")
    if not records:
        return []
    return [
        "Every finished seed's best policy on its best design, the same start states as above: peak joint "
        "speed of each group as a fraction of its design's speed limit, the share of the steps above the "
        "limit and, in brackets, how many of those the drive brakes.",
        "",
        peak_speed_table(records),
        "",
    ]


def _filmstrips(root: Path, best: dict[str, Run], missing: list[str]) -> list[str]:
    lines = []
    for method, run in best.items():
        path = filmstrip_path(run.folder)
        if path.exists():
            lines += [
                f"{method_label(method)}, best run (seed {run.seed}):",
                "",
                _image(root, path, "filmstrip"),
                "",
            ]
        else:
            missing.append(f"no filmstrip of {method_label(method)}'s best run: `eacorl play {run.folder}`")
    return lines or ["No filmstrip (see Missing).", ""]


def _image(root: Path, path: Path, alt: str) -> str:
    return f"![{alt}]({Path(os.path.relpath(path, root)).as_posix()})"


def _finish(root: Path, lines: list[str], missing: list[str]) -> Path:
    lines += ["## Missing", ""]
    lines += [f"- {item}" for item in missing] if missing else ["Nothing: every figure and table is there."]
    path = root / "report.md"
    atomic_write_text(path, "\n".join(lines) + "\n")
    return path
