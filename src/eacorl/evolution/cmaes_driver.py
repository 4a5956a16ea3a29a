"""CMA-ES on PyCMA: ask designs, tell fitness (lower is better), keep the best and the whole history.

PyCMA works in the normalised space [0, 1]^G and handles the bounds there (its BoundTransform); designs go
out and come back in factor units. The whole state — the `cma` strategy object with its own random
generator, the generation counter, the best design and fitness so far, every evaluated design — saves to
one file atomically, so that a resumed run asks exactly the designs an uninterrupted one would.
"""

from __future__ import annotations

import math
import pickle
from dataclasses import dataclass
from pathlib import Path

import cma
import numpy as np

from eacorl.config.schema import CmaesCfg
from eacorl.design.design_space import DesignSpace
from eacorl.utils.atomic import atomic_write_pickle


class _GaussianSampler:
    """PyCMA's `randn` option from a private Generator: PyCMA otherwise samples numpy's global RNG, which
    any other code (or a second driver) can advance, and which a pickle of the strategy does not capture."""

    def __init__(self, seed: int) -> None:
        self.rng = np.random.default_rng(seed)

    def __call__(self, *shape: int) -> np.ndarray:
        return self.rng.standard_normal(shape)


@dataclass(frozen=True)
class EvaluatedDesign:
    generation: int
    design: np.ndarray  # factors [G]
    fitness: float


class CmaesDriver:
    def __init__(self, space: DesignSpace, cfg: CmaesCfg, seed: int) -> None:
        self.space = space
        self.cfg = cfg
        options = {
            "popsize": cfg.population_size,
            "CMA_mu": cfg.parents,
            "bounds": [0.0, 1.0],
            "randn": _GaussianSampler(seed),
            "verbose": -9,
        }
        x0 = np.full(space.dim, cfg.initial_mean)
        # PyCMA refuses a 1-D search; pad with an unused coordinate that stays outside every design.
        self._pad = space.dim == 1
        if self._pad:
            x0 = np.append(x0, 0.5)
        self.es = cma.CMAEvolutionStrategy(x0, cfg.initial_sigma, options)
        self.generation = 0
        self.best: EvaluatedDesign | None = None
        self.history: list[EvaluatedDesign] = []
        self._asked: list[np.ndarray] | None = None

    @property
    def best_fitness(self) -> float:
        return self.best.fitness if self.best else math.inf

    def ask(self) -> np.ndarray:
        """The next generation's N_pop designs, [N_pop, G] in factor units."""
        if self._asked is not None:
            raise RuntimeError("ask() called twice without tell(): a generation's designs are still pending")
        self._asked = self.es.ask()
        return self._to_designs(self._asked)

    def tell(self, designs: np.ndarray, fitness: np.ndarray) -> None:
        """Report the fitness (lower is better) of the designs returned by the last ask()."""
        if self._asked is None:
            raise RuntimeError("tell() without a pending ask()")
        fitness = np.asarray(fitness, dtype=float)
        if not np.allclose(designs, self._to_designs(self._asked)):
            raise ValueError("tell() got designs that differ from the ones the last ask() returned")
        if fitness.shape != (len(self._asked),) or not np.all(np.isfinite(fitness)):
            raise ValueError(f"need one finite fitness per design ({len(self._asked)}), got {fitness}")
        self.es.tell(self._asked, fitness.tolist())
        self._asked = None
        self.generation += 1
        for design, value in zip(designs, fitness, strict=True):
            entry = EvaluatedDesign(self.generation, np.array(design), float(value))
            self.history.append(entry)
            if value < self.best_fitness:
                self.best = entry

    def mean_design(self) -> np.ndarray:
        """The distribution mean in factor units."""
        return self._to_designs([self.es.mean])[0]

    def _to_designs(self, xs: list[np.ndarray]) -> np.ndarray:
        x = np.array(xs)[:, : self.space.dim]
        # The bound transform keeps samples feasible; the clip only removes float round-off at the edges.
        return self.space.from_normalised(np.clip(x, 0.0, 1.0))

    def save(self, path: str | Path) -> None:
        if self._asked is not None:
            raise RuntimeError("save() between ask() and tell(): only completed generations are saved")
        atomic_write_pickle(path, self)

    @staticmethod
    def load(path: str | Path) -> CmaesDriver:
        with open(path, "rb") as f:
            driver = pickle.load(f)
        if not isinstance(driver, CmaesDriver):
            raise ValueError(f"'{path}' does not hold a CMA-ES driver state")
        return driver
