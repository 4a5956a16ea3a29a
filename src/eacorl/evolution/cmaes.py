"""CMA-ES on PyCMA ('cmaes', the default optimizer): in [0, 1]^G, with the bounds handled by PyCMA there
(its BoundTransform).

Its state is PyCMA's own: the pickled `cma.CMAEvolutionStrategy` (optimizer.pycma.pkl), in which the one
eacorl object it refers to, the Gaussian sampler, is left out as a reference and stored as data, the state
of its numpy generator (in optimizer.json).
"""

from __future__ import annotations

import io
import pickle
from typing import Any

import cma
import numpy as np

from eacorl.config.schema import CmaesCfg
from eacorl.evolution.optimizer import Optimizer, OptimizerState

_STRATEGY = "pycma.pkl"
_SAMPLER = "eacorl-randn"  # the persistent id of the sampler inside the pickled strategy


class _GaussianSampler:
    """PyCMA's `randn` option from a private Generator: PyCMA otherwise samples numpy's global RNG, which
    any other code (or a second optimizer) can advance, and which a pickle of the strategy does not
    capture."""

    def __init__(self, seed: int) -> None:
        self.rng = np.random.default_rng(seed)

    def __call__(self, *shape: int) -> np.ndarray:
        return self.rng.standard_normal(shape)


class CmaesOptimizer(Optimizer):
    """N_pop = cfg.population_size, mu = cfg.parents, mean and step size from cfg.initial_mean and
    cfg.initial_sigma (normalised)."""

    def __init__(self, dim: int, cfg: CmaesCfg, seed: int) -> None:
        super().__init__(dim, cfg, seed)
        self._sampler = _GaussianSampler(seed)
        options = {
            "popsize": cfg.population_size,
            "CMA_mu": cfg.parents,
            "bounds": [0.0, 1.0],
            "randn": self._sampler,
            "verbose": -9,
        }
        x0 = np.full(dim, cfg.initial_mean)
        # PyCMA refuses a 1-D search; pad with an unused coordinate that stays outside every design.
        if dim == 1:
            x0 = np.append(x0, 0.5)
        self.es = cma.CMAEvolutionStrategy(x0, cfg.initial_sigma, options)
        self._asked: list[np.ndarray] | None = None

    @property
    def mean(self) -> np.ndarray:
        """The distribution mean, normalised."""
        return np.asarray(self.es.mean)[: self.dim]

    def ask(self) -> np.ndarray:
        self._asked = self.es.ask()
        return np.array(self._asked)[:, : self.dim]

    def tell(self, x: np.ndarray, fitness: np.ndarray) -> None:
        if self._asked is None:
            raise RuntimeError("tell() without a pending ask()")
        self.es.tell(self._asked, np.asarray(fitness, dtype=float).tolist())  # the padded points as asked
        self._asked = None

    def state(self) -> OptimizerState:
        return strategy_state(self.es, self._sampler.rng, _GaussianSampler)

    def restore(self, state: OptimizerState) -> None:
        self._sampler.rng.bit_generator.state = state.data["randn"]
        unpickler = pickle.Unpickler(io.BytesIO(state.files[_STRATEGY]))
        unpickler.persistent_load = self._persistent_load
        try:
            self.es = unpickler.load()
        except Exception as err:  # PyCMA's classes changed under the pickle, or the pickle is not one
            raise ValueError(
                f"{type(err).__name__}: {err} (written by cma {state.data['cma']}, installed: cma "
                f"{cma.__version__})"
            ) from err

    def _persistent_load(self, pid: Any) -> _GaussianSampler:
        if pid != _SAMPLER:
            raise pickle.UnpicklingError(f"unknown reference {pid!r} in the PyCMA state")
        return self._sampler


def strategy_state(es: cma.CMAEvolutionStrategy, rng: np.random.Generator, sampler: type) -> OptimizerState:
    """The state of a strategy whose `randn` is a `sampler` instance drawing from `rng` (see the module)."""

    class _Pickler(pickle.Pickler):
        def persistent_id(self, obj: Any) -> str | None:
            return _SAMPLER if isinstance(obj, sampler) else None

    out = io.BytesIO()
    _Pickler(out, protocol=pickle.HIGHEST_PROTOCOL).dump(es)
    data = {"cma": cma.__version__, "randn": rng.bit_generator.state}
    return OptimizerState(data, {_STRATEGY: out.getvalue()})
