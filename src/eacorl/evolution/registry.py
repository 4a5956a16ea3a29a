"""Optimizers by name, the values of `codesign.optimizer` (eacorl.utils.registry).

eacorl's own are entry points of its pyproject.toml, imported when first used, so that an optional library
(Optuna) is needed only by the runs that select it. Register your own from your package, in code:

    from eacorl.evolution import Optimizer, register_optimizer

    @register_optimizer("my-search")
    class MySearch(Optimizer): ...

or, to select it from a config alone (`eacorl codesign codesign.optimizer=my-search`), with an entry point
in your package's pyproject.toml:

    [project.entry-points."eacorl.optimizers"]
    my-search = "mypackage.search:MySearch"
"""

from __future__ import annotations

from typing import Any

from eacorl.evolution.base import Optimizer
from eacorl.utils.registry import Registry


def _is_optimizer(target: Any) -> bool:
    return isinstance(target, type) and issubclass(target, Optimizer)


OPTIMIZERS: Registry[Any] = Registry(
    "eacorl.optimizers", field="codesign.optimizer", expected="an Optimizer subclass", accepts=_is_optimizer
)
register_optimizer = OPTIMIZERS.register
optimizer_names = OPTIMIZERS.names
optimizer_class = OPTIMIZERS.get
