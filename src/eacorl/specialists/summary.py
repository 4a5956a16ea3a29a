"""verify.csv: one row per finished specialist below RUN/verify, beside the co-design's own figures.

It is a view of the specialist folders, rewritten whole (atomically) after each `eacorl verify`, as a run
folder's tables are of its checkpoints: every design verified so far, under the budget they all share.
"""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path
from typing import Any

import numpy as np

from eacorl.config.schema import RunCfg
from eacorl.design.design_space import DesignSpace
from eacorl.report.runs import Run, load_run
from eacorl.report.verify import summary_path, verify_dir
from eacorl.specialists.plan import design_label, verified_design
from eacorl.utils.atomic import atomic_write_text

GENERATION_SEED = 100_003  # the loop evaluates generation i with seed * 100_003 + i (eacorl.codesign.loop)
ROLES = ("best", "original", "best, original", "given")  # the order of the rows
COLUMNS = (
    "seed",
    "iterations",
    "evaluation_seed",
    "fitness",
    "return",
    "success",
    "fitness_definition",
    "codesign_fitness",
    "codesign_success",
    "folder",
)


def specialists(run: Path) -> list[Path]:
    """The specialist run folders below RUN/verify, finished or not (not a copy under way, whose name
    starts with a dot: eacorl.specialists.reuse)."""
    folders = (config.parent for config in verify_dir(run).glob("*/config.yaml"))
    return sorted(folder for folder in folders if not folder.name.startswith("."))


def specialist_design(space: DesignSpace, cfg: RunCfg) -> np.ndarray:
    """The design a specialist's config trains on (a fixed run's with none: the original)."""
    given = cfg.codesign.fixed_design
    return space.original() if given is None else space.from_dict(given)


def summary_rows(run: Run) -> list[dict[str, Any]]:
    """A row per finished specialist of `run`, by role, design and seed."""
    space = run.space
    rows = []
    for folder in specialists(run.folder):
        specialist = load_run(folder)
        if specialist.generations_done < specialist.cfg.evolution.generations:
            continue
        design = specialist_design(space, specialist.cfg)
        table = specialist.table
        last = table["generation"] == table["generation"].max()
        codesign_fitness, codesign_success = codesign_figures(run, design)
        seed = specialist.seed
        rows.append(
            {
                "design": design_label(space, design),
                "role": _role(run, design),
                **space.as_dict(design),
                "seed": seed,
                "iterations": specialist.cfg.codesign.base_iterations,
                "evaluation_seed": seed * GENERATION_SEED + 1,
                "fitness": float(np.mean(table["fitness"][last])),
                "return": float(np.mean(table["return"][last])),
                "success": float(np.mean(table["success"][last])),
                "fitness_definition": specialist.fitness_definition,
                "codesign_fitness": codesign_fitness,
                "codesign_success": codesign_success,
                "folder": folder.name,
            }
        )
    return sorted(rows, key=lambda r: (ROLES.index(r["role"]), r["design"], r["seed"]))


def codesign_figures(run: Run, design: np.ndarray) -> tuple[float, float]:
    """(fitness, success) of the lowest-fitness row of generations.csv with this design, as verified (NaN
    where the run never evaluated it); for the run's best design, the row of J*."""
    table = run.table
    if not table:
        return math.nan, math.nan
    rows = np.stack([table[name] for name in run.space.names], axis=1)
    same = np.array([np.array_equal(verified_design(run.space, row), design) for row in rows])
    if not same.any():
        return math.nan, math.nan
    k = np.flatnonzero(same)[np.argmin(table["fitness"][same])]
    return float(table["fitness"][k]), float(table["success"][k])


def write_summary(run: Run, rows: list[dict[str, Any]]) -> Path:
    path = summary_path(run.folder)
    out = io.StringIO()
    fields = ["design", "role", *run.space.names, *COLUMNS]
    writer = csv.DictWriter(out, fieldnames=fields, lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    atomic_write_text(path, out.getvalue())
    return path


def _role(run: Run, design: np.ndarray) -> str:
    best = run.best_design()
    roles = [
        role
        for role, same in (
            ("best", best is not None and np.array_equal(design, verified_design(run.space, best))),
            ("original", np.array_equal(design, verified_design(run.space, run.space.original()))),
        )
        if same
    ]
    return ", ".join(roles) or "given"
