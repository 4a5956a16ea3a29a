"""Expansion of a population to environments (Algorithm 1 of SPEC.md)."""

from __future__ import annotations

import numpy as np

from eacorl.design.design_space import DesignError


def expand_to_envs(num_designs: int, num_envs: int) -> np.ndarray:
    """Index of the design each environment runs, [num_envs].

    With N_exp = N_env / N_pop, environment k (1-based) runs design ceil(k / N_exp); zero-based that is
    k // N_exp, so every design gets a contiguous block of N_exp environments. A remainder would give some
    designs more rollouts than others and bias their fitness, so it is an error.
    """
    if num_designs < 1 or num_envs < 1:
        raise DesignError(f"need at least one design and one environment, got {num_designs} and {num_envs}")
    if num_envs % num_designs:
        raise DesignError(
            f"num_envs = {num_envs} is not a multiple of the population size {num_designs}: "
            "every design must run "
            f"the same number of environments (N_exp = N_env / N_pop); use e.g. num_envs = "
            f"{(num_envs // num_designs + 1) * num_designs}"
        )
    return np.arange(num_envs) // (num_envs // num_designs)
