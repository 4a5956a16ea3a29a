"""Format-0 checkpoints (eacorl before checkpoint versions): cmaes.pkl, a pickle of the CmaesDriver object.

It is read without the classes that wrote it: every eacorl object in the pickle becomes a bare holder of
its attributes, from which the PyCMA strategy, its sampler's generator, the generation counter and the
history are taken, whatever eacorl's classes look like now.
"""

from __future__ import annotations

import pickle
from pathlib import Path
from typing import Any

import numpy as np

from eacorl.evolution.cmaes import strategy_state
from eacorl.evolution.optimizer import DesignSearch, EvaluatedDesign
from eacorl.utils.checkpoint import FORMAT, CheckpointError, CheckpointFormatError

STATE_FILE = "cmaes.pkl"


class _Attributes:
    """Stands in for any eacorl object of the pickle (whatever its constructor took): keeps its attributes."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        pass


class _Format0Unpickler(pickle.Unpickler):
    def find_class(self, module: str, name: str) -> Any:
        return _Attributes if module.partition(".")[0] == "eacorl" else super().find_class(module, name)


def load_format0(checkpoint: Path, search: DesignSearch) -> None:
    """Restore a fresh CMA-ES `search` from a format-0 checkpoint's cmaes.pkl."""
    path = checkpoint / STATE_FILE
    if search.name != "cmaes":
        raise CheckpointFormatError(
            f"checkpoint '{checkpoint}' has format 0 (before checkpoint versions), which holds CMA-ES state "
            f"only, and the run's config selects optimizer '{search.name}'"
        )
    try:
        with open(path, "rb") as f:
            old = _Format0Unpickler(f).load()
        sampler = old.es.opts["randn"]
        state = strategy_state(old.es, sampler.rng, _Attributes)
        generation, history, best = old.generation, old.history, old.best
    except FileNotFoundError:
        raise CheckpointError(path, "missing") from None
    except Exception as err:  # whatever a damaged or foreign pickle raises
        reason = f"not a format-0 CMA-ES state ({type(err).__name__}: {err})"
        raise CheckpointError(path, f"{reason}; this eacorl writes format {FORMAT}") from err
    search.optimizer.restore(state)
    search.generation = generation
    search.history = [_entry(e) for e in history]
    search.best = None if best is None else _entry(best)


def _entry(old: _Attributes) -> EvaluatedDesign:
    return EvaluatedDesign(old.generation, np.array(old.design), float(old.fitness))
