"""What a fitness definition decides: one scalar per design from its evaluation, lower is better."""

from __future__ import annotations

import numpy as np

from eacorl.config.schema import RunCfg
from eacorl.rl.types import Evaluation


class Fitness:
    """One definition of J_pop(d). Subclass it, override `values`, and register it (register_fitness).

    The loop asks it once per generation, and every method (EA-CoRL, PT-FT, fixed) ranks its designs by
    it: CMA-ES is told its values, J* is its lowest. What it may read of an evaluation: each design's mean
    return (`reward`), its success rate (`success`, NaN where the task reports none) and the task's episode
    metrics (`metrics`), each the mean over the design's N_exp evaluation episodes. Values must compare
    across generations (J* does), so they are a function of each design's own evaluation, not of ranks
    within one population.
    """

    label: str | None = None  # how reports and the per-generation line name it (None: its name)
    # What a reader reads in its place (the per-generation line, the reports' tables and figures): the
    # columns of a design's generations.csv row that J is made of, the one that ranks first first. The
    # default, ("fitness",), is J itself, one figure that reads; a fitness of tiers (success-then-return:
    # ("success", "return")) names its parts, so that no reader sees the offset between the tiers.
    readable: tuple[str, ...] = ("fitness",)

    def __init__(self, name: str, cfg: RunCfg) -> None:
        self.name = name  # as registered, and as codesign.fitness selects it
        self.task = cfg.task  # for errors that name the task

    @property
    def definition(self) -> str:
        """What generations.csv records in `fitness_definition`: the name, and whatever else selects it."""
        return self.name

    def values(self, evaluation: Evaluation) -> np.ndarray:
        """The fitness [n_designs] of the evaluated designs; lower is better."""
        raise NotImplementedError
