"""Costs by name, the values of `design.costs` (eacorl.utils.registry).

eacorl's own are entry points of its pyproject.toml (parts-changed, price, added-mass, factor-distance).
Register your own from your package, in code:

    from eacorl.design.costs import Cost, register_cost

    @register_cost("actuators")
    class Actuators(Cost): ...

or, to select it from a config alone (`design.costs=[actuators]`), with an entry point in your package's
pyproject.toml:

    [project.entry-points."eacorl.costs"]
    actuators = "mypackage.costs:Actuators"
"""

from __future__ import annotations

from typing import Any

from eacorl.design.costs.base import Cost
from eacorl.utils.registry import Registry


def _is_cost(target: Any) -> bool:
    return isinstance(target, type) and issubclass(target, Cost)


COSTS: Registry[Any] = Registry(
    "eacorl.costs",
    field="design.costs",
    kind="cost",
    expected="a Cost subclass",
    accepts=_is_cost,
    order=("parts-changed", "price", "added-mass", "factor-distance"),
)
register_cost = COSTS.register
cost_names = COSTS.names
cost_class = COSTS.get
