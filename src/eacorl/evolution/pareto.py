"""Pareto fronts of minimised objectives: which points no other beats, and the 2-D hypervolume.

A point dominates another if it is no worse in every objective and better in one. The front of a set is
its non-dominated points; of equal points, the first stands for all (the front lists each once).
Written here because Optuna keeps its own (optuna.study._multi_objective, optuna._hypervolume) private, and
these few lines are not worth a dependency on pymoo.
"""

from __future__ import annotations

import numpy as np


def non_dominated(objectives: np.ndarray) -> np.ndarray:
    """The mask [n] of the points of objectives [n, M] (lower is better) that no other dominates."""
    points = np.asarray(objectives, dtype=float)
    keep = np.ones(len(points), dtype=bool)
    for i, point in enumerate(points):
        no_worse = np.all(points <= point, axis=1)
        better = np.any(points < point, axis=1)
        equal_before = np.all(points == point, axis=1) & (np.arange(len(points)) < i)
        keep[i] = not np.any((no_worse & better) | equal_before)
    return keep


def front_2d(objectives: np.ndarray) -> np.ndarray:
    """The front of points [n, 2] (both minimised), by the first objective: a sweep, O(n log n), for sets
    too large for `non_dominated` (a dense grid)."""
    points = np.asarray(objectives, dtype=float).reshape(-1, 2)
    if not len(points):
        return points
    # Sorted by the first objective, the front is each point that lowers the second.
    points = points[np.lexsort((points[:, 1], points[:, 0]))]
    lowest = np.minimum.accumulate(points[:, 1])
    return points[np.concatenate(([True], points[1:, 1] < lowest[:-1]))]


def hypervolume_2d(objectives: np.ndarray, reference: tuple[float, float]) -> float:
    """The area that points [n, 2] dominate up to `reference` (both minimised; points beyond it add none)."""
    points = np.asarray(objectives, dtype=float).reshape(-1, 2)
    front = front_2d(points[np.all(points < np.asarray(reference), axis=1)])
    widths = np.diff(np.append(front[:, 0], reference[0]))
    return float(np.sum(widths * (reference[1] - front[:, 1])))
