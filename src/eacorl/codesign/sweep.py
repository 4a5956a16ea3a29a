"""Fitness of a trained policy over a grid of designs: two groups varied, the others held at a base design.

This is what the report's heat-maps draw, and an independent check of what CMA-ES found. The grid is
evaluated with the same `evaluate` as the co-design loops, a population-sized batch of designs at a time,
so it runs on the environments the run was trained with. Its fitness is minus the mean return (the
`mean-return` definition) whatever codesign.fitness ranked the run's designs, and its success is kept
beside it: a map of a thresholded success offset would show two plateaus and hide the return. A group with
a catalog is swept over its parts, the designs that exist.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations
from pathlib import Path

import numpy as np

from eacorl.design.design_space import DesignError, DesignGroup, DesignSpace
from eacorl.rl.types import Policy, PolicyTrainer
from eacorl.utils.atomic import atomic_write


@dataclass
class FitnessGrid:
    groups: tuple[str, str]
    axes: tuple[np.ndarray, np.ndarray]  # factor values along each group
    fitness: np.ndarray  # [len(axes[0]), len(axes[1])]
    success: np.ndarray
    base_design: np.ndarray
    resolution: int  # evenly spaced factors per axis; the base design's own factor may add one

    def save(self, path: str | Path) -> None:
        atomic_write(
            path,
            lambda f: np.savez(
                f,
                groups=np.array(self.groups),
                axis0=self.axes[0],
                axis1=self.axes[1],
                fitness=self.fitness,
                success=self.success,
                base_design=self.base_design,
                resolution=self.resolution,
            ),
        )

    @staticmethod
    def load(path: str | Path) -> FitnessGrid:
        with np.load(path) as data:
            return FitnessGrid(
                tuple(str(g) for g in data["groups"]),
                (data["axis0"], data["axis1"]),
                data["fitness"],
                data["success"],
                data["base_design"],
                # Grids saved before the base design was a grid point were all evenly spaced.
                int(data["resolution"]) if "resolution" in data else len(data["axis0"]),
            )


def parse_pairs(space: DesignSpace, text: str) -> list[tuple[str, str]]:
    """'all' (every pair of groups) or 'a,b[;c,d...]'."""
    if text == "all":
        return list(combinations(space.names, 2))
    pairs = []
    for item in text.split(";"):
        names = tuple(n.strip() for n in item.split(","))
        if len(names) != 2 or names[0] == names[1]:
            raise DesignError(f"a grid is two different groups 'a,b', got '{item}'")
        for name in names:
            if name not in space.names:
                raise DesignError(f"unknown design group '{name}'; groups are: {', '.join(space.names)}")
        pairs.append(names)
    return pairs


def sweep_grid(
    trainer: PolicyTrainer,
    policy: Policy,
    space: DesignSpace,
    base_design: np.ndarray,
    groups: tuple[str, str],
    resolution: int,
    batch_size: int,
    seed: int,
) -> FitnessGrid:
    if resolution < 2:
        raise DesignError(f"a grid needs at least 2 points per axis, got {resolution}")
    base_design = np.asarray(base_design, dtype=float)
    i, j = space.names.index(groups[0]), space.names.index(groups[1])
    axes = tuple(group_axis(space.groups[k], resolution, base_design[k]) for k in (i, j))
    designs = np.tile(base_design, (len(axes[0]) * len(axes[1]), 1))
    designs[:, i] = np.repeat(axes[0], len(axes[1]))
    designs[:, j] = np.tile(axes[1], len(axes[0]))
    reward, success = evaluate_in_batches(trainer, policy, designs, batch_size, seed)
    shape = (len(axes[0]), len(axes[1]))
    return FitnessGrid(groups, axes, -reward.reshape(shape), success.reshape(shape), base_design, resolution)


def evaluate_in_batches(
    trainer: PolicyTrainer, policy: Policy, designs: np.ndarray, batch_size: int, seed: int
) -> tuple[np.ndarray, np.ndarray]:
    """Mean return and success [n] of `policy` on each of the n designs, batch_size designs at a time (the
    env's population)."""
    reward = np.empty(len(designs))
    success = np.empty(len(designs))
    for start in range(0, len(designs), batch_size):
        chunk = designs[start : start + batch_size]
        # The env needs exactly batch_size designs; pad the last chunk with repeats and drop them after.
        padded = np.concatenate([chunk, np.repeat(chunk[-1:], batch_size - len(chunk), axis=0)])
        evaluation = trainer.evaluate(policy, padded, seed)
        reward[start : start + len(chunk)] = evaluation.reward[: len(chunk)]
        success[start : start + len(chunk)] = evaluation.success[: len(chunk)]
    return reward, success


def group_axis(group: DesignGroup, resolution: int, through: float) -> np.ndarray:
    """A group's grid: the factors of its catalog's parts where it has one (the designs that exist), else
    grid_axis over its bounds; through `through` in both (the robot as built may be no part)."""
    if not group.catalog_factors:
        return grid_axis(group.lower, group.upper, resolution, through)
    parts = np.array(group.catalog_factors)
    return (
        parts if np.isclose(parts, through, rtol=1e-9, atol=0.0).any() else np.sort(np.append(parts, through))
    )


def grid_axis(lower: float, upper: float, resolution: int, through: float) -> np.ndarray:
    """`resolution` evenly spaced factors over the bounds, and `through` (the base design's factor).

    The base design is a grid point, so the map's cell under its marker holds that design's own fitness,
    not a neighbour's up to half a cell away.
    """
    axis = np.linspace(lower, upper, resolution)
    if np.isclose(axis, through, rtol=0.0, atol=1e-9 * (upper - lower)).any():
        return axis
    return np.sort(np.append(axis, through))
