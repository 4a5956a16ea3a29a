"""Optimizers by name, the values of `codesign.optimizer`.

eacorl's own are listed here as "module:Class" references, imported when first used, so that an optional
library (Optuna) is needed only by the runs that select it. Register your own from your package, in code:

    from eacorl.evolution import Optimizer, register_optimizer

    @register_optimizer("my-search")
    class MySearch(Optimizer): ...

or, to select it from a config alone (`eacorl codesign codesign.optimizer=my-search`), with an entry point
in your package's pyproject.toml:

    [project.entry-points."eacorl.optimizers"]
    my-search = "mypackage.search:MySearch"
"""

from __future__ import annotations

from importlib.metadata import EntryPoint, entry_points
from typing import TYPE_CHECKING

from eacorl.config.schema import ConfigError

if TYPE_CHECKING:
    from eacorl.evolution.optimizer import Optimizer

ENTRY_POINT_GROUP = "eacorl.optimizers"

_registry: dict[str, type[Optimizer] | str] = {
    "cmaes": "eacorl.evolution.cmaes:CmaesOptimizer",
    "optuna-tpe": "eacorl.evolution.optuna_tpe:TpeOptimizer",
}


def register_optimizer(name: str, cls: type[Optimizer] | str | None = None):
    """Make `cls` (an Optimizer subclass, or "module:Class" to import when first used) selectable as
    `codesign.optimizer=name`; without `cls`, a class decorator."""

    def add(target: type[Optimizer] | str) -> type[Optimizer] | str:
        if _registry.get(name, target) != target:
            raise ValueError(f"an optimizer named '{name}' is already registered ({_registry[name]})")
        _registry[name] = target
        return target

    return add if cls is None else add(cls)


def optimizer_names() -> list[str]:
    return sorted(set(_registry) | {ep.name for ep in entry_points(group=ENTRY_POINT_GROUP)})


def optimizer_class(name: str) -> type[Optimizer]:
    from eacorl.evolution.optimizer import Optimizer  # here: that module imports this one

    target = _registry.get(name)
    if target is None:
        found = entry_points(group=ENTRY_POINT_GROUP, name=name)
        if not found:
            raise ConfigError(
                f"codesign.optimizer: '{name}' is not a registered optimizer; registered: "
                f"{', '.join(optimizer_names())}"
            )
        target = next(iter(found)).value
    if isinstance(target, str):
        try:
            target = EntryPoint(name, target, ENTRY_POINT_GROUP).load()
        except ModuleNotFoundError as err:
            raise ConfigError(
                f"codesign.optimizer: '{name}' needs the package '{err.name}', which is not installed "
                "(eacorl's optional optimizers: pip install 'eacorl[optuna]')"
            ) from None
    if not (isinstance(target, type) and issubclass(target, Optimizer)):
        raise ConfigError(f"codesign.optimizer: '{name}' names {target!r}, not an Optimizer subclass")
    _registry[name] = target
    return target
