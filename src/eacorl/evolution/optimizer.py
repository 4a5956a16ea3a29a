"""The outer loop's seam: an optimizer asks points of the normalised design space [0, 1]^G and is told their
fitness (lower is better); `DesignSearch` drives one for the loops.

An `Optimizer` only proposes and learns. `DesignSearch` adds what every one needs: designs in factor units,
checks of the ask/tell protocol, the generation counter, the best design and the whole history, and the
state of a completed generation saved as data (optimizer.json, and files the optimizer's own library
writes), so that a resumed run asks exactly the designs an uninterrupted one would.

A catalog group (eacorl.design.catalog) is a choice between K parts: its coordinate's K equal bins are the
parts (DesignSpace.from_normalised), and the design evaluated is the part of the point's bin. Every optimizer
runs on it as it is; one that takes `choices` in its constructor learns which coordinates are choices, and
of how many parts, to search them as such (CMA-ES as integers, TPE as categories).

A multi-objective search (codesign.objectives: the fitness, then costs) needs an optimizer whose class says
`multi_objective = True`: it is built with `objectives=M` and told a matrix [N_pop, M]. The best design
stays the one of the lowest fitness (the first objective); `front()` is the non-dominated history.
"""

from __future__ import annotations

import inspect
import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from eacorl.evolution.base import Optimizer, OptimizerState
from eacorl.evolution.pareto import non_dominated
from eacorl.evolution.registry import optimizer_class
from eacorl.utils.atomic import atomic_write_bytes, atomic_write_json
from eacorl.utils.checkpoint import CheckpointError, CheckpointFormatError, read_bytes, read_json
from eacorl.utils.errors import ConfigError

if TYPE_CHECKING:
    from eacorl.config.schema import EvolutionCfg
    from eacorl.design.design_space import DesignSpace

# The protocol lives below (eacorl.evolution.base), where the registry that checks an optimizer's class
# reads it; it is named here too, beside the search that drives it.
__all__ = ["STATE_FILE", "DesignSearch", "EvaluatedDesign", "Optimizer", "OptimizerState"]

STATE_FILE = "optimizer.json"
# Points may leave [0, 1] by float round-off (clipped); anything further breaks the optimizer contract.
_BOUND_TOLERANCE = 1e-9


@dataclass(frozen=True)
class EvaluatedDesign:
    generation: int
    design: np.ndarray  # factors [G]
    fitness: float
    costs: tuple[float, ...] = ()  # a multi-objective search's further objectives


class DesignSearch:
    """The optimizer named `optimizer` over `space`, in factor units, with the loops' bookkeeping."""

    def __init__(
        self,
        space: DesignSpace,
        cfg: EvolutionCfg,
        seed: int,
        optimizer: str = "cmaes",
        objectives: int = 1,
    ) -> None:
        self.space = space
        self.cfg = cfg
        self.name = optimizer
        self.objectives = objectives
        cls = optimizer_class(optimizer)
        # An optimizer that cannot take the choices still searches the parts: the bins decode its points.
        given: dict[str, Any] = (
            {"choices": space.choices} if any(space.choices) and _takes_choices(cls) else {}
        )
        if objectives > 1:
            if not cls.multi_objective:
                raise ConfigError(
                    f"codesign.objectives: optimizer '{optimizer}' optimises one objective; select a "
                    "multi-objective one (codesign.optimizer: optuna-motpe-multivariate, optuna-motpe, "
                    "optuna-nsga2)"
                )
            given["objectives"] = objectives
        self.optimizer = cls(space.dim, cfg, seed, **given)
        self.generation = 0
        self.best: EvaluatedDesign | None = None
        self.history: list[EvaluatedDesign] = []
        self._asked: np.ndarray | None = None

    @property
    def best_fitness(self) -> float:
        return self.best.fitness if self.best else math.inf

    def ask(self) -> np.ndarray:
        """The next generation's N_pop designs, [N_pop, G] in factor units."""
        if self._asked is not None:
            raise RuntimeError("ask() called twice without tell(): a generation's designs are still pending")
        x = np.asarray(self.optimizer.ask(), dtype=float)
        expected = (self.cfg.population_size, self.space.dim)
        if x.shape != expected or not np.all((x >= -_BOUND_TOLERANCE) & (x <= 1 + _BOUND_TOLERANCE)):
            raise ValueError(
                f"optimizer '{self.name}' asked points of shape {x.shape} (need {expected}) or outside [0, 1]"
            )
        self._asked = x
        return self._to_designs(x)

    def tell(self, designs: np.ndarray, fitness: np.ndarray) -> None:
        """Report the fitness (lower is better) of the designs returned by the last ask(): [N_pop], or the
        objectives [N_pop, M] of a multi-objective search, the fitness first."""
        if self._asked is None:
            raise RuntimeError("tell() without a pending ask()")
        fitness = np.asarray(fitness, dtype=float)
        if not np.allclose(designs, self._to_designs(self._asked)):
            raise ValueError("tell() got designs that differ from the ones the last ask() returned")
        if self.objectives == 1:
            if fitness.shape != (len(self._asked),) or not np.all(np.isfinite(fitness)):
                raise ValueError(f"need one finite fitness per design ({len(self._asked)}), got {fitness}")
        elif fitness.shape != (len(self._asked), self.objectives) or not np.all(np.isfinite(fitness)):
            shape = (len(self._asked), self.objectives)
            raise ValueError(f"need finite objectives {shape} (a row per design), got {fitness}")
        self.optimizer.tell(self._asked, fitness)
        self._asked = None
        self.generation += 1
        for design, row in zip(designs, fitness.reshape(len(designs), -1), strict=True):
            value = float(row[0])
            entry = EvaluatedDesign(self.generation, np.array(design), value, tuple(map(float, row[1:])))
            self.history.append(entry)
            if value < self.best_fitness:
                self.best = entry

    def front(self) -> list[EvaluatedDesign]:
        """The evaluated designs that no other dominates in (fitness, costs), in the order evaluated."""
        objectives = np.array([(e.fitness, *e.costs) for e in self.history]).reshape(len(self.history), -1)
        return [e for e, kept in zip(self.history, non_dominated(objectives), strict=True) if kept]

    def _to_designs(self, x: np.ndarray) -> np.ndarray:
        # The optimizers keep their points feasible; the clip only removes float round-off at the edges.
        return self.space.from_normalised(np.clip(x, 0.0, 1.0))

    def save(self, directory: Path) -> None:
        """Write optimizer.json and the optimizer's own files (optimizer.<name>) into `directory`."""
        if self._asked is not None:
            raise RuntimeError("save() between ask() and tell(): only completed generations are saved")
        state = self.optimizer.state()
        for name, data in state.files.items():
            atomic_write_bytes(directory / f"optimizer.{name}", data)
        atomic_write_json(
            directory / STATE_FILE,
            {
                "optimizer": self.name,
                "generation": self.generation,
                "history": [_entry_json(e) for e in self.history],
                "best": None if self.best is None else _entry_json(self.best),
                "files": sorted(state.files),
                "state": state.data,
            },
        )

    def load(self, directory: Path) -> None:
        """Continue from what `save` wrote (into a fresh search built with the run's arguments)."""
        path = directory / STATE_FILE
        saved = read_json(path)
        try:
            name, data, files = saved["optimizer"], saved["state"], saved["files"]
            generation, history, best = saved["generation"], saved["history"], saved["best"]
        except (KeyError, TypeError) as err:
            raise CheckpointError(path, f"not an optimizer state (no {err})") from err
        if name != self.name:
            raise CheckpointFormatError(
                f"checkpoint '{directory}' holds the state of optimizer '{name}', and the run's config "
                f"selects '{self.name}' (codesign.optimizer)"
            )
        state = OptimizerState(data, {n: read_bytes(directory / f"optimizer.{n}") for n in files})
        try:
            self.optimizer.restore(state)
        except Exception as err:  # whatever the optimizer's library raises for a state it cannot take
            raise CheckpointError(path, f"optimizer '{name}' cannot restore it: {err}") from err
        self.generation = generation
        self.history = [_entry(e) for e in history]
        self.best = None if best is None else _entry(best)


def _takes_choices(cls: type) -> bool:
    parameters = inspect.signature(cls).parameters.values()
    return any(p.name == "choices" or p.kind is inspect.Parameter.VAR_KEYWORD for p in parameters)


def _entry_json(entry: EvaluatedDesign) -> dict[str, Any]:
    # A single-objective entry is written as before multi-objective searches existed.
    costs = {"costs": list(entry.costs)} if entry.costs else {}
    return {
        "generation": entry.generation,
        "design": entry.design.tolist(),
        "fitness": entry.fitness,
        **costs,
    }


def _entry(data: dict[str, Any]) -> EvaluatedDesign:
    design = np.array(data["design"], dtype=float)
    return EvaluatedDesign(data["generation"], design, data["fitness"], tuple(data.get("costs", ())))
