"""Run folders read back for the report: the config, the tables, best.json, sweeps and filmstrip of each."""

from __future__ import annotations

import csv
import json
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from eacorl.codesign.fitness import Fitness, fitness_named
from eacorl.codesign.methods import Method, method_named, method_names
from eacorl.codesign.run_store import RunStore
from eacorl.codesign.state import FORMER_FITNESS
from eacorl.codesign.sweep import FitnessGrid
from eacorl.config import load_run_config
from eacorl.config.schema import ConfigError, RunCfg
from eacorl.design import design_map_of
from eacorl.design.design_space import DesignSpace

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
    table: Table  # generations.csv by column (fitness_definition and return included); empty before any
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

    @property
    def fitness_definition(self) -> str:
        """What ranked the run's designs, as generations.csv records it (the config's before any row)."""
        if self.table:
            return str(self.table["fitness_definition"][-1])
        return self.cfg.codesign.fitness

    @property
    def fitness_label(self) -> str:
        """The fitness's own label; a definition whose package is not installed here shows as recorded."""
        fitness = self._fitness()
        return self.fitness_definition if fitness is None else fitness.label or fitness.name

    @property
    def readable(self) -> tuple[str, ...]:
        """The columns of generations.csv a reader reads in place of J (Fitness.readable); J itself for a
        definition whose package is not installed here."""
        fitness = self._fitness()
        return ("fitness",) if fitness is None else fitness.readable

    def _fitness(self) -> Fitness | None:
        try:
            return fitness_named(self.cfg)
        except ConfigError:
            return None

    def best_value(self, column: str) -> float:
        """A column of generations.csv at J*'s design (its first row of the lowest fitness, best.json's);
        NaN before any generation or where the table has no such column."""
        if column == "fitness":
            return self.best_fitness
        if not self.table or column not in self.table:
            return float("nan")
        return float(self.table[column][int(np.argmin(self.table["fitness"]))])

    def best_design(self) -> np.ndarray | None:
        return None if self.best is None else self.space.from_dict(self.best["design"])

    def sweeps(self) -> list[FitnessGrid]:
        folder = self.folder / "sweeps"
        return [FitnessGrid.load(p) for p in sorted(folder.glob("*__*.npz"))] if folder.is_dir() else []

    def nodes(self) -> list[str]:
        """The Ray nodes that worked on the run, in the order they started on it, each once, as 'IP (the
        first 8 characters of Ray's node id)', read from nodes.csv (eacorl.compare.jobs); none for a run
        that ran outside Ray."""
        path = RunStore(self.folder).nodes_path
        if not path.exists():
            return []
        try:
            with path.open(newline="") as f:
                rows = list(csv.DictReader(f))
            return list(dict.fromkeys(f"{row['node_ip']} ({row['ray_node_id'][:8]})" for row in rows))
        except (OSError, UnicodeDecodeError, csv.Error, KeyError, TypeError) as err:
            raise ConfigError(
                f"report: '{path}' is no table of nodes (node_ip, ray_node_id): {err!r}"
            ) from None


def find_runs(root: Path) -> list[Run]:
    """ROOT itself when it is a run folder, else every run folder below it (method/seed_k for compare)."""
    if not root.is_dir():
        raise ConfigError(f"report: '{root}' is not a folder")
    if (root / "config.yaml").exists():
        return [load_run(root)]
    folders = [path.parent for path in sorted(root.rglob("config.yaml"))]
    # A run folder inside another is that run's own (its specialists, RUN/verify/*), not one of the study's.
    return [load_run(f) for f in folders if not any(other in f.parents for other in folders)]


def load_run(folder: Path) -> Run:
    store = RunStore(folder)
    cfg = load_run_config(store.config_path)
    space = design_map_of(cfg).space
    best = _view(store.best_path, lambda p: json.loads(p.read_text()) if p.exists() else None)
    table = with_fitness_definition(_view(store.table_path, read_table))
    return Run(folder, cfg, space, table, _view(store.curve_path, read_table), best)


def _view(path: Path, read: Callable[[Path], Any]) -> Any:
    """A view of a run folder read back, or a ConfigError naming it when damaged (resume rewrites it)."""
    try:
        return read(path)
    except (OSError, UnicodeDecodeError, ValueError, csv.Error) as err:
        raise ConfigError(
            f"report: '{path}' cannot be read ({' '.join(str(err).split())}); `eacorl resume "
            f"{path.parent}` writes it again from the run's newest checkpoint"
        ) from None


def read_table(path: Path) -> Table:
    """A CSV as columns: numbers as float arrays (NaN stays NaN), anything else as string arrays."""
    if not path.exists():
        return {}
    with path.open(newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return {}
    for k, row in enumerate(rows):
        if None in row or None in row.values():  # a row longer or shorter than the header
            raise ValueError(f"row {k + 1} does not have the header's columns")
    table: Table = {}
    for name in rows[0]:
        values = [row[name] for row in rows]
        try:
            table[name] = np.array([float(v) for v in values])
        except ValueError:
            table[name] = np.array(values)
    return table


def with_fitness_definition(table: Table) -> Table:
    """generations.csv with the columns `fitness_definition` and `return`: a table from before
    codesign.fitness has a `fitness` column only, which was minus the return."""
    if not table or "fitness_definition" in table:
        return table
    upgraded: Table = {}
    for name, values in table.items():
        upgraded[name] = values
        if name == "fitness":
            upgraded["fitness_definition"] = np.full(len(values), FORMER_FITNESS)
            upgraded["return"] = -values
    return upgraded


def by_method(runs: list[Run]) -> dict[str, list[Run]]:
    """Runs grouped by method, methods in registry order (EA-CoRL, PT-FT, fixed, then the others by name;
    one no longer registered last), seeds in order."""
    order = method_names()
    groups: dict[str, list[Run]] = {}
    rank = {m: (order.index(m) if m in order else len(order), m) for m in {r.method for r in runs}}
    for run in sorted(runs, key=lambda r: (rank[r.method], r.seed)):
        groups.setdefault(run.method, []).append(run)
    return groups


def fitness_labels(runs: list[Run]) -> list[str]:
    """The labels of the fitness definitions that ranked the runs' designs, each once, in the runs' order."""
    return list(dict.fromkeys(r.fitness_label for r in runs))


def readable_columns(runs: list[Run]) -> tuple[str, ...]:
    """The columns the runs' fitness definitions are read by (Run.readable), each once, in the runs' order."""
    return tuple(dict.fromkeys(c for r in runs for c in r.readable))


def column_name(column: str) -> str:
    """A readable column as tables and axes name it: the fitness as J, the others by their own names."""
    return "J" if column == "fitness" else column


def best_run(runs: list[Run]) -> Run | None:
    """The run with the lowest J* (None when none has finished a generation)."""
    done = [r for r in runs if r.best is not None]
    return min(done, key=lambda r: r.best_fitness) if done else None
