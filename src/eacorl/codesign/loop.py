"""Algorithm 1 of SPEC.md, written once for EA-CoRL, PT-FT and the fixed-design reference.

    D_i = CMA-ES.ask()                          # N_pop designs, expanded to N_env environments by the env
    EA-CoRL: i == 1: pi_0 = train(fresh, D_1)   # base policy;  pi* = pi_0
             i > 1:  pi_i = train(pi*, D_i)     # fine-tune at the adaptation learning rate
                     if J_pop,i < J*: pi* = pi_i          (continuous policy adaptation)
    PT-FT:   pi_0 = train(fresh, designs drawn uniformly over D)   # universal, then frozen
             every i: pi_i = train(pi_0, D_i); pi_i is thrown away
    fixed:   the original design (all factors 1), trained continuously, no evolution
    J_pop(d) = -evaluate(pi_i, D_i).reward(d);  J* = min over all;  d* = the design that scored J*
    CMA-ES.tell(D_i, J_pop)

CMA-ES is the default outer-loop optimizer; `codesign.optimizer` selects another one behind the same ask/tell
seam (eacorl.evolution).

Budget: EA-CoRL spends base_iterations in generation 1 and adaptation_iterations in each later one. PT-FT
fine-tunes in every generation, so its universal pre-training gets base_iterations - adaptation_iterations:
the methods then train for the same number of PPO iterations (hence environment steps), evaluate the same
number of designs, and run the same evaluations. The run table records the cumulative environment steps.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from eacorl.codesign.run_store import RunStore
from eacorl.codesign.trainer import Evaluation, Policy, PolicyTrainer, TrainResult
from eacorl.config.schema import RunCfg
from eacorl.design.design_space import DesignSpace
from eacorl.design.hardware import hardware_dict
from eacorl.evolution.optimizer import DesignSearch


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
    generation_best: float
    generation_best_success: float  # the task's success measure of the generation's best design
    elapsed_s: float
    remaining_s: float
    env_steps: int


def planned_iterations(cfg: RunCfg) -> int:
    """PPO iterations of the whole run (the same for every method, see the module docstring)."""
    return cfg.codesign.base_iterations + (cfg.cmaes.generations - 1) * cfg.codesign.adaptation_iterations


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
    method = cfg.codesign.method
    generations = cfg.cmaes.generations

    def new_search() -> DesignSearch:
        return DesignSearch(space, cfg.cmaes, cfg.seed, cfg.codesign.optimizer)

    restored = store.restore_latest(trainer, new_search if method != "fixed" else None)
    if restored is not None:
        state, policies, search = restored
    else:
        state = {
            "generation": 0,
            "best_fitness": math.inf,
            "best_design": None,
            "best_generation": None,
            "env_steps": 0,
            "records": [],
            "curve": [],
        }
        policies = {}
        search = new_search() if method != "fixed" else None
    store.write_views(state, _best_json(state, space, cfg))
    started = time.monotonic()
    iterations_at_start = len(state["curve"])

    if method == "pt-ft" and "base" not in policies:
        policies["base"] = _pretrain_universal(cfg, space, trainer, state)
        store.commit(0, state, policies, trainer, search)
        store.write_views(state, None)

    while state["generation"] < generations:
        i = state["generation"] + 1
        seed = cfg.seed * 100_003 + i
        designs = (
            search.ask() if search is not None else np.tile(space.original(), (cfg.cmaes.population_size, 1))
        )
        if i == 1 and method != "pt-ft":
            result = trainer.train(None, designs, cfg.codesign.base_iterations, cfg.ppo.learning_rate, seed)
            phase = "base"
        else:
            start = policies["base"] if method == "pt-ft" else policies["start"]
            result = trainer.train(
                start,
                designs,
                cfg.codesign.adaptation_iterations,
                cfg.codesign.adaptation_learning_rate,
                seed,
            )
            phase = "adapt"
        evaluation = trainer.evaluate(result.policy, designs, seed)
        fitness = -np.asarray(evaluation.reward, dtype=float)
        if not np.all(np.isfinite(fitness)):
            raise FloatingPointError(f"generation {i}: non-finite fitness {fitness}; the simulation blew up")
        _record(state, i, phase, designs, fitness, evaluation, result, space, method)

        generation_best = int(np.argmin(fitness))
        improved = fitness[generation_best] < state["best_fitness"]
        if improved:  # J_pop,i < J*: keep this policy and its design
            state["best_fitness"] = float(fitness[generation_best])
            state["best_design"] = designs[generation_best].tolist()
            state["best_generation"] = i
            policies["best"] = result.policy
        if (method == "ea-corl" and improved) or method == "fixed":
            policies["start"] = result.policy  # pi*: where the next generation is fine-tuned from
        policies["latest"] = result.policy
        if search is not None:
            search.tell(designs, fitness)
        state["generation"] = i
        store.commit(i, state, policies, trainer, search)
        best = _best_json(state, space, cfg)
        store.write_views(state, best)
        if improved:
            trainer.export(policies["best"], store.onnx_path)
        if on_progress is not None:
            # Time left from this session's time per PPO iteration (evaluations included).
            elapsed = time.monotonic() - started
            done = len(state["curve"])
            per_iteration = elapsed / max(1, done - iterations_at_start)
            on_progress(
                Progress(
                    i,
                    generations,
                    state["best_fitness"],
                    float(fitness[generation_best]),
                    float(evaluation.success[generation_best]),
                    elapsed,
                    per_iteration * max(0, planned_iterations(cfg) - done),
                    state["env_steps"],
                )
            )

    if not store.onnx_path.exists() and "best" in policies:
        trainer.export(policies["best"], store.onnx_path)
    return CodesignResult(
        np.array(state["best_design"]), state["best_fitness"], state["best_generation"], state["records"]
    )


def _pretrain_universal(
    cfg: RunCfg, space: DesignSpace, trainer: PolicyTrainer, state: dict[str, Any]
) -> Policy:
    """PT-FT's base policy: PPO over designs redrawn uniformly across the whole design space."""
    rng = np.random.default_rng(cfg.seed)
    total = cfg.codesign.pretrain_iterations
    policy: Policy | None = None
    done = 0
    while done < total:
        chunk = min(cfg.codesign.pretrain_resample_interval, total - done)
        designs = space.sample_uniform(rng, cfg.cmaes.population_size)
        result = trainer.train(policy, designs, chunk, cfg.ppo.learning_rate, cfg.seed * 100_003 + done)
        _record_curve(state, 0, "pretrain", result)
        policy = result.policy
        done += chunk
    assert policy is not None
    return policy


def _record(
    state: dict[str, Any],
    generation: int,
    phase: str,
    designs: np.ndarray,
    fitness: np.ndarray,
    evaluation: Evaluation,
    result: TrainResult,
    space: DesignSpace,
    method: str,
) -> None:
    """One table row per evaluated design: factors, fitness, success, the task's metrics, env steps so far."""
    _record_curve(state, generation, phase, result)
    state["env_steps"] += evaluation.env_steps
    for k, (design, value) in enumerate(zip(designs, fitness, strict=True)):
        row = {"generation": generation, "method": method, "candidate": k}
        row.update({name: float(v) for name, v in zip(space.names, design, strict=True)})
        row.update({"fitness": float(value), "success": float(evaluation.success[k])})
        row.update({name: float(values[k]) for name, values in sorted(evaluation.metrics.items())})
        row["env_steps"] = state["env_steps"]
        state["records"].append(row)


def _record_curve(state: dict[str, Any], generation: int, phase: str, result: TrainResult) -> None:
    start = len(state["curve"])
    per_iteration = result.env_steps / max(1, len(result.iteration_rewards))
    for n, reward in enumerate(result.iteration_rewards):
        state["curve"].append(
            {
                "iteration": start + n,
                "generation": generation,
                "phase": phase,
                "mean_reward": float(reward),
                "env_steps": int(state["env_steps"] + (n + 1) * per_iteration),
            }
        )
    state["env_steps"] += result.env_steps


def _best_json(state: dict[str, Any], space: DesignSpace, cfg: RunCfg) -> dict[str, Any] | None:
    if state["best_design"] is None:
        return None
    design = np.array(state["best_design"])
    return {
        "design": space.as_dict(design),
        "fitness": state["best_fitness"],
        "generation": state["best_generation"],
        "method": cfg.codesign.method,
        "hardware": hardware_dict(space, design),
        "env_steps": state["env_steps"],
    }
