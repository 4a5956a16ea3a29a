"""A cost: a figure of a design computed beside its fitness (design.costs), such as how many of its parts
differ from the original robot's or what they cost. Each is one column of generations.csv, cost_<name>; the
fitness (what the optimizer minimises) does not change.

A cost of your own is one subclass, registered by name (eacorl.design.costs.registry):

    class Actuators(Cost):
        def values(self, space, designs):
            return (designs != 1).sum(axis=1)
"""

from __future__ import annotations

import numpy as np

from eacorl.design.design_space import DesignSpace
from eacorl.design.errors import DesignError
from eacorl.design.laws import ActuatorLaw, DesignGroup
from eacorl.design.quantities import HardwareActuator


class Cost:
    """A function of designs, built with no arguments. Subclass it, override `values`, and register it
    (register_cost)."""

    def check(self, space: DesignSpace, where: str) -> None:
        """Raise a DesignError starting with `where` if `space` lacks what the cost needs (a catalog's
        figures); a run checks each of its costs before it trains."""

    def values(self, space: DesignSpace, designs: np.ndarray) -> np.ndarray:
        """The cost of each of designs [n, G] (factors): [n]."""
        raise NotImplementedError


def drives(space: DesignSpace) -> list[tuple[int, DesignGroup]]:
    """(column, group) of every group of an actuator law: its joints are the design's drives."""
    return [(gi, g) for gi, g in enumerate(space.groups) if isinstance(g.design_law, ActuatorLaw)]


def catalogued(space: DesignSpace, figure: str, where: str) -> list[tuple[int, HardwareActuator]]:
    """(column, actuator) of every drive's actuator, each with a catalog that gives `figure` for all its
    parts; a DesignError naming the first group or part without it."""
    found = []
    for gi, group in drives(space):
        if not group.actuators:
            raise DesignError(
                f"{where}, group '{group.name}': it lists no actuators, so no parts with a {figure}"
            )
        for act in group.actuators:
            at = f"{where}, group '{group.name}', actuator '{act.name}'"
            if act.catalog is None:
                raise DesignError(f"{at}: it has no catalog, so its parts have no {figure}")
            lacking = act.catalog.lacking(figure)
            if lacking is not None:
                raise DesignError(f"{at}: part '{lacking.name}' gives no {figure} (unknown in the catalog)")
            found.append((gi, act))
    if not found:
        raise DesignError(
            f"{where}: it has no drives (groups of the gear-ratio law), so no parts with a {figure}"
        )
    return found


def parts_total(
    space: DesignSpace, designs: np.ndarray, figure: str, relative_to_original: bool = False
) -> np.ndarray:
    """Each design's sum of its parts' `figure` over every drive (a part per joint of each actuator), less
    the original parts' where `relative_to_original`; NaN where a factor is no part."""
    total = np.zeros(len(designs))
    for gi, act in catalogued(space, figure, "cost"):
        # A catalog of masses lists the original part (DesignGroup checks it).
        base = getattr(act.part_at(1.0), figure) if relative_to_original else 0.0
        for n, factor in enumerate(designs[:, gi]):
            part = act.part_at(factor)
            total[n] += np.nan if part is None else (getattr(part, figure) - base) * len(act.joints)
    return total
