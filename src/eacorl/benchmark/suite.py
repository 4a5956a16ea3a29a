"""A benchmark suite: the tasks to compare, each with its preset, overrides, methods and seeds.

A suite is a YAML file, or the name of one shipped in eacorl/benchmark/suites/ (`cpu`, `small`):

    methods: [ea-corl, pt-ft, fixed, random-search]   # default of every task
    seeds: 10                                          # default of every task
    tasks:
      - task: gearlift                                 # a registered name or module:attribute
        preset: default                                # default: the task's own
        overrides: [env.num_threads=1]                 # section.field=value of every run
      - task: chinup
        name: chinup-quick                             # its folder DIR/<name> (default: the task's name)
        seeds: 6
        verify: {iterations: 200, seeds: 3}            # specialists of every run's best design

`verify` (of a task, or of the suite for every task) trains, after each run, specialists of the run's best
design as `eacorl verify` does: `seeds` fresh policies (default 3) of `iterations` PPO iterations each
(default: the co-design's whole budget), the same budget for every design of the task. The original design's
specialists are those of the `fixed` method's runs.

Everything is checked when the suite is loaded, names against the registries' entry points alone, so a bad
suite fails in one line before any run starts.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from eacorl.benchmark.shipped import SUITES, shipped_suites
from eacorl.codesign.methods import method_names
from eacorl.config import resolve_task
from eacorl.config.schema import ConfigError
from eacorl.specialists import DEFAULT_SEEDS

_SUITE_KEYS = {"methods", "seeds", "tasks", "verify"}
_TASK_KEYS = {"task", "name", "preset", "overrides", "methods", "seeds", "verify"}
_VERIFY_KEYS = {"iterations", "seeds"}
_NAME = re.compile(r"[A-Za-z0-9_-]+")  # it names a folder


@dataclass(frozen=True)
class SuiteTask:
    name: str  # its comparison folder DIR/<name>
    task: str
    preset: str | None
    overrides: list[str]
    methods: list[str]
    seeds: int
    verify: SpecialistBudget | None = None  # None: no specialists


@dataclass(frozen=True)
class SpecialistBudget:
    iterations: int | None  # PPO iterations of each specialist; None: the co-design's whole budget
    seeds: int


@dataclass(frozen=True)
class Suite:
    source: str
    tasks: list[SuiteTask]

    def select(self, only: list[str] | None) -> list[SuiteTask]:
        """The suite's tasks, or those named in `only` (by their folder names)."""
        if not only:
            return self.tasks
        names = [t.name for t in self.tasks]
        unknown = [n for n in only if n not in names]
        if unknown:
            raise ConfigError(f"--only: no task {unknown} in suite {self.source}; it has {', '.join(names)}")
        return [t for t in self.tasks if t.name in only]


def load_suite(name_or_path: str) -> Suite:
    """A suite from a .yaml file, or a shipped suite by name."""
    if name_or_path.endswith((".yaml", ".yml")):
        path = Path(name_or_path)
        if not path.is_file():
            raise ConfigError(f"suite file '{path}' does not exist")
        try:
            text = path.read_text()
        except (OSError, UnicodeDecodeError) as err:
            raise ConfigError(f"suite file '{path}' cannot be read: {err}") from None
    elif name_or_path in shipped_suites():
        text = (SUITES / f"{name_or_path}.yaml").read_text()
    else:
        shipped = ", ".join(shipped_suites())
        raise ConfigError(f"suite '{name_or_path}' is neither a .yaml file nor a shipped suite ({shipped})")
    try:
        raw = yaml.safe_load(text)
    except yaml.YAMLError as err:
        raise ConfigError(f"suite {name_or_path}: not valid YAML: {' '.join(str(err).split())}") from None
    return parse_suite(raw, name_or_path)


def parse_suite(raw: Any, source: str) -> Suite:
    where = f"suite {source}"
    suite = _mapping(raw, where, _SUITE_KEYS)
    tasks = suite.get("tasks")
    if not isinstance(tasks, list) or not tasks:
        raise ConfigError(f"{where}: 'tasks' must be a non-empty list of tasks (task: NAME, ...)")
    parsed = [_parse_task(entry, f"{where}: tasks[{k}]", suite) for k, entry in enumerate(tasks)]
    names = [t.name for t in parsed]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise ConfigError(f"{where}: two tasks share the folder name {twice}; give one a 'name'")
    return Suite(source, parsed)


def _parse_task(raw: Any, where: str, suite: dict[str, Any]) -> SuiteTask:
    entry = _mapping(raw, where, _TASK_KEYS)
    task = entry.get("task")
    if not isinstance(task, str) or not task:
        raise ConfigError(f"{where}: 'task' must be a task name or module:attribute, got {task!r}")
    try:
        definition = resolve_task(task)
    except ConfigError as err:
        raise ConfigError(f"{where}: {err}") from None
    where = f"{where} ({task})"
    name = entry.get("name", definition.name)
    if not isinstance(name, str) or not _NAME.fullmatch(name):
        raise ConfigError(f"{where}: 'name' must be letters, digits, '_' or '-' (a folder), got {name!r}")
    preset = entry.get("preset", definition.default_preset)
    if preset is not None and not isinstance(preset, str):
        raise ConfigError(f"{where}: 'preset' must be a preset name or a .yaml file, got {preset!r}")
    overrides = entry.get("overrides", [])
    if not isinstance(overrides, list) or not all(isinstance(o, str) and "=" in o for o in overrides):
        raise ConfigError(f"{where}: 'overrides' must be a list of section.field=value, got {overrides!r}")
    methods = entry.get("methods", suite.get("methods"))
    if not isinstance(methods, list) or not methods or not all(isinstance(m, str) for m in methods):
        raise ConfigError(f"{where}: 'methods' (of the task or the suite) must be a list of names")
    registered = method_names()
    unknown = [m for m in methods if m not in registered]
    if unknown:
        raise ConfigError(f"{where}: unknown method(s) {unknown}; allowed: {', '.join(registered)}")
    if len(set(methods)) != len(methods):
        raise ConfigError(f"{where}: a method is listed twice: {methods}")
    seeds = entry.get("seeds", suite.get("seeds"))
    if not _is_int(seeds) or seeds < 1:
        raise ConfigError(f"{where}: 'seeds' (of the task or the suite) must be at least 1, got {seeds!r}")
    verify = _parse_verify(entry.get("verify", suite.get("verify")), where)
    return SuiteTask(name, task, preset, list(overrides), list(methods), seeds, verify)


def _parse_verify(raw: Any, where: str) -> SpecialistBudget | None:
    if raw is None:
        return None
    entry = _mapping(raw, f"{where}: verify", _VERIFY_KEYS)
    iterations = entry.get("iterations")
    if iterations is not None and (not _is_int(iterations) or iterations < 1):
        raise ConfigError(
            f"{where}: verify: 'iterations' (each specialist's PPO iterations) must be at least 1, got "
            f"{iterations!r}"
        )
    seeds = entry.get("seeds", DEFAULT_SEEDS)
    if not _is_int(seeds) or seeds < 1:
        raise ConfigError(
            f"{where}: verify: 'seeds' (specialists per design) must be at least 1, got {seeds!r}"
        )
    return SpecialistBudget(iterations, seeds)


def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _mapping(raw: Any, where: str, keys: set[str]) -> dict[str, Any]:
    if not isinstance(raw, dict):
        raise ConfigError(f"{where}: expected a mapping of {', '.join(sorted(keys))}, got {raw!r}")
    extra = sorted(set(raw) - keys, key=str)
    if extra:
        raise ConfigError(f"{where}: unknown key(s) {extra}; allowed: {', '.join(sorted(keys))}")
    return raw
