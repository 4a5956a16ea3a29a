"""The fixed-design reference: the original design (every factor 1), trained continuously, no evolution."""

from __future__ import annotations

import numpy as np

from eacorl.codesign.methods.base import Method, Policies
from eacorl.design.design_space import DesignSpace
from eacorl.evolution.optimizer import DesignSearch
from eacorl.rl.types import Policy


class Fixed(Method):
    evolves = False
    label = "fixed (original design)"
    color = "tab:gray"
    marker = "s"

    def designs(self, search: DesignSearch | None, space: DesignSpace, population: int) -> np.ndarray:
        # The same design over the whole population: the same environments and budget as the others.
        return np.tile(space.original(), (population, 1))

    def keep(self, policy: Policy, improved: bool, policies: Policies) -> None:
        policies["start"] = policy  # one design: every generation goes on training the last policy
