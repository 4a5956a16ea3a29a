"""Every design that does the task ranks above every design that does not; then by mean return."""

from __future__ import annotations

import numpy as np

from eacorl.codesign.fitness.base import Fitness
from eacorl.rl.types import Evaluation
from eacorl.utils.errors import ConfigError


class SuccessThenReturn(Fitness):
    """J(d) = -(R(d) + B * [s(d) >= THRESHOLD]), R(d) the mean return and s(d) the success rate of d's
    N_exp evaluation episodes.

    A design "does the task" when it succeeds in at least half of its episodes: a majority, so that one
    lucky start does not count, and a threshold rather than the rate itself, so that the return still ranks
    the designs that do it (rather than a rate that one episode of the N_exp changes). The offset B
    exceeds any spread of returns (checked), so the scalar is lexicographic in (does the task, return); it
    is a function of the design's own evaluation, unlike a rank, so J* compares across generations. CMA-ES
    and TPE use only the order of the values, which the size of B does not change; B = 10^6 keeps the
    return readable: a J of -1000178.3 is a design that does the task with a return of 178.3.
    """

    label = "−(mean return + 10⁶ · [success ≥ 50 %])"
    readable = ("success", "return")  # its tiers' figures: what a reader reads instead of J
    THRESHOLD = 0.5
    OFFSET = 1e6  # B

    def values(self, evaluation: Evaluation) -> np.ndarray:
        success = np.asarray(evaluation.success, dtype=float)
        reward = np.asarray(evaluation.reward, dtype=float)
        if np.isnan(success).any():
            raise ConfigError(
                f"codesign.fitness: '{self.name}' ranks designs by the task's success, and task "
                f"'{self.task}' reports none (its environments give no extras['episode_success'])"
            )
        spread = np.abs(reward[np.isfinite(reward)])
        if spread.size and spread.max() >= self.OFFSET / 2:
            raise ConfigError(
                f"codesign.fitness: '{self.name}' separates the designs that do the task by B = "
                f"{self.OFFSET:g}, and task '{self.task}' has a mean return of {spread.max():g}, which could "
                "cross it"
            )
        return -(reward + self.OFFSET * (success >= self.THRESHOLD))
