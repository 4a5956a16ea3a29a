"""The tiny budget of the docs' snippets (tests/docs/test_snippets.py), in every Python process a snippet
starts: this folder is put first on PYTHONPATH, so Python imports this file at start-up (`site`).

Nothing is imported here; each patch is applied to its eacorl module right after the module first runs (an
import hook), before any other module can bind its names:

- eacorl.config.loader.compose_config: SNIPPET_OVERRIDES appended last to the overrides of every config
  loaded (load_config: `eacorl codesign`, `compare`, `benchmark`, `config`, `sweep --oracle`, the Python
  API); a run folder's saved config.yaml is then tiny too (`resume`, `verify`, `sweep RUN`, `play`, `report`);
- eacorl.compare.plan.plan_runs: 1 seed per method (`compare --seeds N`, a suite's seeds);
- eacorl.benchmark.suite.load_suite: each task 1 seed, specialists 1 seed of at most 2 iterations;
- eacorl.specialists.verify: 1 seed, at most 2 iterations;
- eacorl.runs.sweep, eacorl.compare.pipeline.run_compare, eacorl.benchmark.runner.run_benchmark: sweeps of
  at most 3 points per group;
- ray.init: a Ray instance started here binds to loopback (127.0.0.1) only.
"""

from __future__ import annotations

import dataclasses
import functools
import importlib.abc
import importlib.machinery
import inspect
import sys
from collections.abc import Callable
from types import ModuleType
from typing import Any

# tests/tiny_runs.py's ONE_GENERATION, two generations of two designs, so that adaptation runs too; the
# iterations short enough that PT-FT's pre-training and a preset's penalty curriculum fit.
SNIPPET_OVERRIDES = [
    "evolution.generations=2",
    "evolution.population_size=2",
    "evolution.parents=1",
    "env.num_envs=2",
    "env.num_threads=1",
    "env.episode_length_s=0.4",
    "codesign.base_iterations=2",
    "codesign.adaptation_iterations=1",
    "codesign.pretrain_resample_interval=1",
    "codesign.penalty_curriculum_iterations=1",
    "ppo.actor_hidden_dims=[16]",
    "ppo.critic_hidden_dims=[16]",
    "ppo.update_torch_threads=1",
]
SEEDS = 1
SPECIALIST_ITERATIONS = 2
SWEEP_RESOLUTION = 3


def _rebound(function: Callable[..., Any], change: Callable[[dict[str, Any]], None]) -> Callable[..., Any]:
    """`function` with its bound arguments changed by `change` (a dict of name -> value) before each call."""
    signature = inspect.signature(function)

    @functools.wraps(function)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        bound = signature.bind(*args, **kwargs)
        bound.apply_defaults()
        change(bound.arguments)
        return function(*bound.args, **bound.kwargs)

    return wrapper


def _at_most(name: str, most: int) -> Callable[[dict[str, Any]], None]:
    def change(arguments: dict[str, Any]) -> None:
        if arguments.get(name) is not None:
            arguments[name] = min(arguments[name], most)

    return change


def _tiny_overrides(arguments: dict[str, Any]) -> None:
    arguments["overrides"] = [*arguments["overrides"], *SNIPPET_OVERRIDES]


def _one_seed(arguments: dict[str, Any]) -> None:
    arguments["seeds"] = SEEDS
    if arguments.get("iterations") is not None:
        arguments["iterations"] = min(arguments["iterations"], SPECIALIST_ITERATIONS)


def _tiny_suite(load_suite: Callable[..., Any]) -> Callable[..., Any]:
    @functools.wraps(load_suite)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        suite = load_suite(*args, **kwargs)
        tasks = []
        for task in suite.tasks:
            budget = task.verify
            if budget is not None:
                iterations = min(budget.iterations or SPECIALIST_ITERATIONS, SPECIALIST_ITERATIONS)
                budget = dataclasses.replace(budget, iterations=iterations, seeds=SEEDS)
            tasks.append(dataclasses.replace(task, seeds=SEEDS, verify=budget))
        return dataclasses.replace(suite, tasks=tasks)

    return wrapper


Wrap = Callable[[Callable[..., Any]], Callable[..., Any]]


def _patch(attribute: str, wrap: Wrap) -> Callable[[ModuleType], None]:
    def apply(module: ModuleType) -> None:
        setattr(module, attribute, wrap(getattr(module, attribute)))

    return apply


def _loopback_ray(init: Callable[..., Any]) -> Callable[..., Any]:
    @functools.wraps(init)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        if kwargs.get("address", args[0] if args else None) in (None, "local"):
            kwargs.setdefault("_node_ip_address", "127.0.0.1")
        return init(*args, **kwargs)

    return wrapper


PATCHES: dict[str, list[Callable[[ModuleType], None]]] = {
    "eacorl.config.loader": [_patch("compose_config", lambda f: _rebound(f, _tiny_overrides))],
    "eacorl.compare.plan": [_patch("plan_runs", lambda f: _rebound(f, _one_seed))],
    "eacorl.benchmark.suite": [_patch("load_suite", _tiny_suite)],
    "eacorl.specialists": [_patch("verify", lambda f: _rebound(f, _one_seed))],
    "eacorl.runs": [_patch("sweep", lambda f: _rebound(f, _at_most("resolution", SWEEP_RESOLUTION)))],
    "eacorl.compare.pipeline": [
        _patch("run_compare", lambda f: _rebound(f, _at_most("sweep_resolution", SWEEP_RESOLUTION)))
    ],
    "eacorl.benchmark.runner": [
        _patch("run_benchmark", lambda f: _rebound(f, _at_most("sweep_resolution", SWEEP_RESOLUTION)))
    ],
    "ray": [_patch("init", _loopback_ray)],
}


class _PatchAfterImport(importlib.abc.MetaPathFinder):
    """Finds the modules of PATCHES as Python would, and patches each once it has run."""

    def find_spec(self, name: str, path: Any, target: Any = None) -> importlib.machinery.ModuleSpec | None:
        if name not in PATCHES:
            return None
        others = [finder for finder in sys.meta_path if finder is not self]
        for finder in others:
            spec = finder.find_spec(name, path, target) if hasattr(finder, "find_spec") else None
            if spec is not None and spec.loader is not None and hasattr(spec.loader, "exec_module"):
                run = spec.loader.exec_module

                def exec_module(module: ModuleType, run: Callable[[ModuleType], None] = run) -> None:
                    run(module)
                    for apply in PATCHES[module.__name__]:
                        apply(module)

                spec.loader.exec_module = exec_module  # type: ignore[method-assign]
                return spec
        return None


sys.meta_path.insert(0, _PatchAfterImport())
