"""Algorithm 1 of SPEC.md, written once for every co-design method (eacorl.codesign.methods).

    D_i = method.designs(...)                   # CMA-ES.ask(): N_pop designs, expanded to N_env by the env
    i == 1: method.prepare(...)                 # PT-FT: its universal policy, frozen (committed as gen 0)
    pi_i = train(method.start(i), D_i)          # None: fresh networks, base_iterations (the base policy);
                                                # else fine-tune adaptation_iterations at the adaptation rate
    J_pop(d) = fitness(evaluate(pi_i, D_i))(d); J* = min over all;  d* = the design that scored J*
    method.keep(pi_i, J_pop,i < J*)             # EA-CoRL: pi* = pi_i when it improved; PT-FT: thrown away
    CMA-ES.tell(D_i, J_pop)

EA-CoRL: fresh on D_1, then fine-tuned from pi*; PT-FT: every generation from its frozen universal policy;
fixed: the original design (all factors 1), trained continuously, no evolution. CMA-ES is the default
outer-loop optimizer; `codesign.optimizer` selects another one behind the same ask/tell seam
(eacorl.evolution), and `codesign.fitness` how an evaluation becomes J_pop (eacorl.codesign.fitness:
minus the mean return by default, the original's).

Multi-objective (codesign.objectives: the fitness, then costs of design.costs): the optimizer is told each
design's objectives, and pareto.csv lists the evaluated designs no other dominates (all generations so far,
from generations.csv's rows). The policy rule does not change: J* is the best fitness, pi* its policy.

Budget: EA-CoRL spends base_iterations in generation 1 and adaptation_iterations in each later one. PT-FT
fine-tunes in every generation, so its universal pre-training gets base_iterations - adaptation_iterations:
the methods then train for the same number of PPO iterations (hence environment steps), evaluate the same
number of designs, and run the same evaluations. The run table records the cumulative environment steps.
"""

from __future__ import annotations

import csv
import io
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from eacorl.codesign.fitness import Fitness, fitness_named
from eacorl.codesign.methods import method_named
from eacorl.codesign.run_store import RunStore
from eacorl.codesign.state import LoopState
from eacorl.config.schema import RunCfg
from eacorl.design.design_space import DesignSpace
from eacorl.design.hardware import hardware_dict
from eacorl.evolution.optimizer import DesignSearch
from eacorl.evolution.pareto import non_dominated
from eacorl.rl.types import PolicyTrainer
from eacorl.utils.atomic import atomic_write_text
from eacorl.utils.errors import ConfigError

PARETO_FILE = "pareto.csv"  # a multi-objective run's front


@dataclass
class CodesignResult:
    best_design: np.ndarray  # d*
    best_fitness: float  # J*
    best_generation: int
    records: list[dict[str, Any]]


@dataclass
class Progress:
    generation: int  # completed generations
    generations: int
    best_fitness: float
    best_row: dict[str, Any]  # generations.csv's row of J*'s design
    generation_best_row: dict[str, Any]  # the row of this generation's best design
    fitness: str  # the label of the fitness that ranked the designs (Fitness.label)
    readable: tuple[str, ...]  # the columns of a row that a reader reads in place of J (Fitness.readable)
    elapsed_s: float
    remaining_s: float
    env_steps: int


def planned_iterations(cfg: RunCfg) -> int:
    """PPO iterations of the whole run (the same for every method, see the module docstring)."""
    return cfg.codesign.base_iterations + (cfg.evolution.generations - 1) * cfg.codesign.adaptation_iterations


def run_codesign(
    cfg: RunCfg,
    space: DesignSpace,
    trainer: PolicyTrainer,
    store: RunStore,
    on_progress: Callable[[Progress], None] | None = None,
) -> CodesignResult:
    """Run (or continue, from the run folder's newest intact checkpoint) a co-design in `store`.

    The folder is held for this process until the run ends: another process's run_codesign on it raises
    RunLockedError (eacorl.utils.folder_lock) before it changes anything.
    """
    with store.writing():
        return _run_codesign(cfg, space, trainer, store, on_progress)


def _run_codesign(
    cfg: RunCfg,
    space: DesignSpace,
    trainer: PolicyTrainer,
    store: RunStore,
    on_progress: Callable[[Progress], None] | None,
) -> CodesignResult:
    method = method_named(cfg.codesign.method)
    fitness_of = fitness_named(cfg)
    generations = cfg.evolution.generations

    def new_search() -> DesignSearch:
        return DesignSearch(
            space, cfg.evolution, cfg.seed, cfg.codesign.optimizer, len(cfg.codesign.objectives)
        )

    restored = store.restore_latest(trainer, new_search if method.evolves else None)
    if restored is not None:
        state, policies, search = restored
    else:
        state, policies = LoopState(), {}
        search = new_search() if method.evolves else None
    if state.records and state.records[-1]["fitness_definition"] != fitness_of.definition:
        # J* and the optimizer's state hold the old definition's values: the new one's would not compare.
        raise ConfigError(
            f"codesign.fitness: run folder '{store.root}' ranked its designs by "
            f"'{state.records[-1]['fitness_definition']}', and the config selects '{fitness_of.definition}'"
        )
    store.write_views(state, _best_json(state, space, cfg, fitness_of))
    started = time.monotonic()
    iterations_at_start = len(state.curve)

    if method.prepare(cfg, space, trainer, state, policies):
        store.commit(0, state, policies, trainer, search)
        store.write_views(state, None)

    while state.generation < generations:
        i = state.generation + 1
        seed = cfg.seed * 100_003 + i
        designs = method.designs(search, space, cfg.evolution.population_size)
        start = method.start(i, policies)
        if start is None:
            result = trainer.train(None, designs, cfg.codesign.base_iterations, cfg.ppo.learning_rate, seed)
            phase = "base"
        else:
            result = trainer.train(
                start,
                designs,
                cfg.codesign.adaptation_iterations,
                cfg.codesign.adaptation_learning_rate,
                seed,
            )
            phase = "adapt"
        evaluation = trainer.evaluate(result.policy, designs, seed)
        fitness = np.asarray(fitness_of.values(evaluation), dtype=float)
        if not np.all(np.isfinite(fitness)):
            raise FloatingPointError(f"generation {i}: non-finite fitness {fitness}; the simulation blew up")
        state.record_generation(
            i, phase, designs, fitness, fitness_of.definition, evaluation, result, space, method.name
        )

        generation_best = int(np.argmin(fitness))
        improved = fitness[generation_best] < state.best_fitness
        if improved:  # J_pop,i < J*: keep this policy and its design
            state.best_fitness = float(fitness[generation_best])
            state.best_design = designs[generation_best].tolist()
            state.best_generation = i
            policies["best"] = result.policy
        method.keep(result.policy, improved, policies)
        policies["latest"] = result.policy
        if search is not None:
            search.tell(designs, _objectives(cfg, space, designs, fitness))
        state.generation = i
        store.commit(i, state, policies, trainer, search)
        best = _best_json(state, space, cfg, fitness_of)
        store.write_views(state, best)
        if cfg.codesign.multi_objective:
            atomic_write_text(store.root / PARETO_FILE, _front_csv(state.records, cfg.codesign.objectives))
        if improved:
            trainer.export(policies["best"], store.onnx_path)
        if on_progress is not None:
            # Time left from this session's time per PPO iteration (evaluations included).
            elapsed = time.monotonic() - started
            done = len(state.curve)
            per_iteration = elapsed / max(1, done - iterations_at_start)
            rows = state.records[-len(designs) :]  # this generation's
            on_progress(
                Progress(
                    i,
                    generations,
                    state.best_fitness,
                    min(state.records, key=lambda row: row["fitness"]),  # the first of J*, as best.json's
                    rows[generation_best],
                    fitness_of.label or fitness_of.name,
                    fitness_of.readable,
                    elapsed,
                    per_iteration * max(0, planned_iterations(cfg) - done),
                    state.env_steps,
                )
            )

    if not store.onnx_path.exists() and "best" in policies:
        trainer.export(policies["best"], store.onnx_path)
    return CodesignResult(
        np.array(state.best_design), state.best_fitness, state.best_generation, state.records
    )


def _objectives(cfg: RunCfg, space: DesignSpace, designs: np.ndarray, fitness: np.ndarray) -> np.ndarray:
    """What the optimizer is told: the fitness [N], or [N, M] with the selected costs beside it."""
    if not cfg.codesign.multi_objective:
        return fitness
    costs = space.cost_values(designs)
    return np.column_stack([fitness, *(costs[name] for name in cfg.codesign.objectives[1:])])


def front_rows(records: list[dict[str, Any]], objectives: tuple[str, ...]) -> list[dict[str, Any]]:
    """The rows of generations.csv that no other row dominates in the objectives, by fitness."""
    columns = ["fitness", *(f"cost_{name}" for name in objectives[1:])]
    values = np.array([[row[c] for c in columns] for row in records], dtype=float)
    kept = [row for row, on in zip(records, non_dominated(values), strict=True) if on]
    return sorted(kept, key=lambda row: row["fitness"])


def _front_csv(records: list[dict[str, Any]], objectives: tuple[str, ...]) -> str:
    rows = front_rows(records, objectives)
    out = io.StringIO()
    writer = csv.DictWriter(out, fieldnames=list(rows[0]), lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    return out.getvalue()


def _best_json(state: LoopState, space: DesignSpace, cfg: RunCfg, fitness: Fitness) -> dict[str, Any] | None:
    if state.best_design is None:
        return None
    design = np.array(state.best_design)
    return {
        "design": space.as_dict(design),
        "fitness": state.best_fitness,
        "fitness_definition": fitness.definition,
        "generation": state.best_generation,
        "method": cfg.codesign.method,
        "hardware": hardware_dict(space, design),
        "env_steps": state.env_steps,
    }
