"""Optuna's multi-objective samplers through its ask-and-tell interface: NSGA-II ('optuna-nsga2') and
multi-objective TPE, with one density per factor ('optuna-motpe', Optuna's default) or one joint density
of all factors ('optuna-motpe-multivariate', TPESampler(multivariate=True): the better on the known front
of docs/concepts/optimizers.md); the optional extra `eacorl[optuna]`.

Each minimises M objectives at once (codesign.objectives: the fitness, then each selected cost), told as a
matrix [N_pop, M]. As for 'optuna-tpe' (eacorl.evolution.optuna_tpe, whose search space and catalog parts
they share), each generation asks its N_pop trials of a fresh in-memory study holding every trial told so
far, with a sampler seeded from (seed, generation), so that the history is the whole state and a resumed
run asks what an uninterrupted one would. A told trial keeps the system attributes its sampler gave it:
NSGA-II's generation number, from which it finds each generation's parents again. NSGA-II's population is
N_pop, so that each of the loop's generations is one of its generations; the other defaults are Optuna's.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import Any, ClassVar

import numpy as np
import optuna

from eacorl.config.schema import EvolutionCfg
from eacorl.evolution.optimizer import OptimizerState
from eacorl.evolution.optuna_tpe import TpeOptimizer, _quiet


class OptunaMultiObjective(TpeOptimizer):
    """The ask-and-tell loop of a multi-objective Optuna sampler; a subclass names the sampler."""

    multi_objective: ClassVar[bool] = True

    def __init__(
        self, dim: int, cfg: EvolutionCfg, seed: int, choices: Sequence[int] = (), objectives: int = 1
    ) -> None:
        super().__init__(dim, cfg, seed, choices)
        self.objectives = objectives
        # (point, objectives, system attributes) of every completed trial
        self._trials: list[tuple[list[float], list[float], dict[str, Any]]] = []
        self._asked_attrs: list[dict[str, Any]] = []

    def sampler(self, seed: int) -> optuna.samplers.BaseSampler:
        raise NotImplementedError

    def ask(self) -> np.ndarray:
        seed = int(np.random.SeedSequence([self.seed, self._generation]).generate_state(1)[0])
        with _quiet():
            study = optuna.create_study(directions=["minimize"] * self.objectives, sampler=self.sampler(seed))
        study.add_trials(
            optuna.trial.create_trial(
                params=self._params(x), distributions=self._space, values=values, system_attrs=attrs
            )
            for x, values, attrs in self._trials
        )
        trials = [study.ask(self._space) for _ in range(self.cfg.population_size)]
        # What the sampler wrote on its trials while asking them (NSGA-II: their generation).
        self._asked_attrs = [dict(study.trials[t.number].system_attrs) for t in trials]
        return np.array(
            [[self._point(i, trial.params[f"x{i}"]) for i in range(self.dim)] for trial in trials]
        )

    def tell(self, x: np.ndarray, fitness: np.ndarray) -> None:
        values = np.asarray(fitness, dtype=float).reshape(len(x), -1)
        if values.shape[1] != self.objectives:
            raise ValueError(f"need {self.objectives} objectives per point, got {values.shape[1]}")
        attrs = self._asked_attrs or [{} for _ in range(len(x))]
        for point, row, attr in zip(np.asarray(x, dtype=float), values, attrs, strict=True):
            self._trials.append((point.tolist(), row.tolist(), attr))
        self._asked_attrs = []
        self._generation += 1

    def state(self) -> OptimizerState:
        return OptimizerState(
            {"generation": self._generation, "trials": [[x, v, a] for x, v, a in self._trials]}
        )

    def restore(self, state: OptimizerState) -> None:
        self._generation = int(state.data["generation"])
        self._trials = [
            ([float(c) for c in x], [float(v) for v in values], dict(attrs))
            for x, values, attrs in state.data["trials"]
        ]


class Nsga2Optimizer(OptunaMultiObjective):
    def sampler(self, seed: int) -> optuna.samplers.BaseSampler:
        return optuna.samplers.NSGAIISampler(population_size=self.cfg.population_size, seed=seed)


class MotpeOptimizer(OptunaMultiObjective):
    def sampler(self, seed: int) -> optuna.samplers.BaseSampler:
        return optuna.samplers.TPESampler(seed=seed)


class MultivariateMotpeOptimizer(OptunaMultiObjective):
    def sampler(self, seed: int) -> optuna.samplers.BaseSampler:
        # Optuna warns that multivariate TPE is experimental: said once in docs/concepts/optimizers.md,
        # not per ask.
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
            return optuna.samplers.TPESampler(seed=seed, multivariate=True)
