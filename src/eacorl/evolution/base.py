"""The optimizer protocol: what an outer-loop optimizer over the normalised design space [0, 1]^G does
(ask, tell, state, restore), and its state as data. eacorl.evolution.optimizer's DesignSearch drives one;
eacorl.evolution.registry finds one by name.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

if TYPE_CHECKING:
    from eacorl.config.schema import EvolutionCfg


@dataclass
class OptimizerState:
    """An optimizer's state as data: JSON values, and named files its own library writes (bytes)."""

    data: dict[str, Any]
    files: dict[str, bytes] = field(default_factory=dict)


class Optimizer(ABC):
    """An outer-loop optimizer over [0, 1]^G, minimising; register it with `register_optimizer`.

    It is built as `cls(dim, cfg, seed)` and proposes `cfg.population_size` points per `ask`. Its proposals
    must be a function of its constructor's arguments and of what it was told (randomness from its own
    generator, seeded from `seed`), so that a run repeats from its config, and a resumed run from `state()`.
    `state` and `restore` are called between a `tell` and the next `ask` only.

    Where the space has catalog groups, an optimizer whose constructor takes `choices` is built with it: per
    coordinate the number K of parts it chooses between (0: continuous), part k being the bin
    [k/K, (k+1)/K); a point anywhere in a bin is that part, so its bin centre (k + 0.5) / K says it best.

    One with `multi_objective = True` takes `objectives` (M, the number of objectives) in its constructor
    and is told a matrix [N_pop, M] in a search of more than one objective.
    """

    multi_objective: ClassVar[bool] = False

    def __init__(self, dim: int, cfg: EvolutionCfg, seed: int, choices: Sequence[int] = ()) -> None:
        self.dim = dim
        self.cfg = cfg
        self.seed = seed
        self.choices = tuple(choices) or (0,) * dim

    @abstractmethod
    def ask(self) -> np.ndarray:
        """The next generation's points, [cfg.population_size, dim] in [0, 1]."""

    @abstractmethod
    def tell(self, x: np.ndarray, fitness: np.ndarray) -> None:
        """The fitness [N_pop] (finite, lower is better) of the points the last `ask` returned; a
        multi-objective search's objectives [N_pop, M], each minimised."""

    @abstractmethod
    def state(self) -> OptimizerState: ...

    @abstractmethod
    def restore(self, state: OptimizerState) -> None:
        """Continue from `state()` of an optimizer built with the same arguments."""
