"""Run folders read back for the report: the config, the tables, best.json, sweeps and filmstrip of each."""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from eacorl.codesign.methods import Method, method_named, method_names
from eacorl.codesign.run_store import RunStore
from eacorl.codesign.sweep import FitnessGrid
from eacorl.config.schema import ConfigError, RunCfg
from eacorl.design.design_space import DesignSpace
from eacorl.tasks import design_map_of, load_run_config

# Colours for methods that name none, in the order of their names.
_SPARE_COLORS = ("tab:green", "tab:red", "tab:purple", "tab:brown", "tab:pink", "tab:olive", "tab:cyan")
Table = dict[str, np.ndarray]


def method_shown(method: str) -> Method:
    """The registered method of a run folder's `codesign.method`, for its display; a method whose package
    is not installed here shows as a plain Method under its name."""
    try:
        return method_named(method)
    except ConfigError:
        return Method(method)


def method_label(method: str) -> str:
    return method_shown(method).label or method


def method_color(method: str) -> str:
    color = method_shown(method).color
    if color is not None:
        return color
    uncoloured = sorted(m for m in {*method_names(), method} if method_shown(m).color is None)
    return _SPARE_COLORS[uncoloured.index(method) % len(_SPARE_COLORS)]


@dataclass
class Run:
    folder: Path
    cfg: RunCfg
    space: DesignSpace
    table: Table  # generations.csv by column; empty before the first generation
    curve: Table  # learning_curve.csv by column
    best: dict[str, Any] | None  # best.json

    @property
    def method(self) -> str:
        return self.cfg.codesign.method

    @property
    def seed(self) -> int:
        return self.cfg.seed

    @property
    def generations_done(self) -> int:
        return int(self.table["generation"].max()) if self.table else 0

    @property
    def best_fitness(self) -> float:
        return float(self.best["fitness"]) if self.best else float("nan")

    def best_design(self) -> np.ndarray | None:
        return None if self.best is None else self.space.from_dict(self.best["design"])

    def sweeps(self) -> list[FitnessGrid]:
        folder = self.folder / "sweeps"
        return [FitnessGrid.load(p) for p in sorted(folder.glob("*__*.npz"))] if folder.is_dir() else []


def find_runs(root: Path) -> list[Run]:
    """ROOT itself when it is a run folder, else every run folder below it (method/seed_k for compare)."""
    if not root.is_dir():
        raise ConfigError(f"report: '{root}' is not a folder")
    configs = [root / "config.yaml"] if (root / "config.yaml").exists() else sorted(root.rglob("config.yaml"))
    # A run's own subfolders never hold a config.yaml, so every config found is one run.
    return [load_run(path.parent) for path in configs]


def load_run(folder: Path) -> Run:
    store = RunStore(folder)
    cfg = load_run_config(store.config_path)
    space = design_map_of(cfg).space
    best = json.loads(store.best_path.read_text()) if store.best_path.exists() else None
    return Run(folder, cfg, space, read_table(store.table_path), read_table(store.curve_path), best)


def read_table(path: Path) -> Table:
    """A CSV as columns: numbers as float arrays (NaN stays NaN), anything else as string arrays."""
    if not path.exists():
        return {}
    with path.open(newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return {}
    table: Table = {}
    for name in rows[0]:
        values = [row[name] for row in rows]
        try:
            table[name] = np.array([float(v) for v in values])
        except ValueError:
            table[name] = np.array(values)
    return table


def by_method(runs: list[Run]) -> dict[str, list[Run]]:
    """Runs grouped by method, methods in registry order (EA-CoRL, PT-FT, fixed, then the others by name;
    one no longer registered last), seeds in order."""
    order = method_names()
    groups: dict[str, list[Run]] = {}
    rank = {m: (order.index(m) if m in order else len(order), m) for m in {r.method for r in runs}}
    for run in sorted(runs, key=lambda r: (rank[r.method], r.seed)):
        groups.setdefault(run.method, []).append(run)
    return groups


def best_run(runs: list[Run]) -> Run | None:
    """The run with the lowest J* (None when none has finished a generation)."""
    done = [r for r in runs if r.best is not None]
    return min(done, key=lambda r: r.best_fitness) if done else None
