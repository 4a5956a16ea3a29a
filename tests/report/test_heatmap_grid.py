"""The heat-maps' grid: cells around the points a sweep evaluated, and what the report says of it."""

from __future__ import annotations

import numpy as np

from eacorl.codesign.sweep import FitnessGrid, grid_axis
from eacorl.design.design_space import DesignGroup, DesignSpace
from eacorl.report.designs import cell_edges
from eacorl.report.write import grid_resolution

SPACE = DesignSpace([DesignGroup(n, (n,), 0.5, 4.0) for n in ("leg", "arm", "wrist")])


def _grid(groups: tuple[str, str], base: np.ndarray) -> FitnessGrid:
    i, j = (SPACE.names.index(n) for n in groups)
    axes = (grid_axis(0.5, 4.0, 8, base[i]), grid_axis(0.5, 4.0, 8, base[j]))
    fitness = np.zeros((len(axes[0]), len(axes[1])))
    return FitnessGrid(groups, axes, fitness, fitness.copy(), base, 8)


def test_each_cell_holds_the_designs_nearest_its_grid_point_and_the_map_stops_at_the_bounds() -> None:
    axis = grid_axis(0.5, 4.0, 8, 1.7)  # steps of 0.5, and 1.7 between 1.5 and 2.0
    np.testing.assert_allclose(axis, [0.5, 1.0, 1.5, 1.7, 2.0, 2.5, 3.0, 3.5, 4.0])
    edges = cell_edges(axis, 0.5, 4.0)
    np.testing.assert_allclose(edges, [0.5, 0.75, 1.25, 1.6, 1.85, 2.25, 2.75, 3.25, 3.75, 4.0])
    for x in np.linspace(0.5, 4.0, 101):
        cell = np.searchsorted(edges, x, side="right") - 1
        nearest = np.argmin(abs(axis - x))
        assert abs(axis[min(cell, len(axis) - 1)] - x) == abs(axis[nearest] - x)


def test_the_report_names_the_grid_and_the_marked_designs_that_share_a_cell() -> None:
    best = {"ea-corl": np.array([1.7, 1.0, 3.0]), "pt-ft": np.array([1.8, 3.9, 3.0])}
    grids = [_grid(pair, best["ea-corl"]) for pair in (("leg", "arm"), ("leg", "wrist"), ("arm", "wrist"))]
    text = grid_resolution("ea-corl", grids, SPACE, best)
    assert "8 evenly spaced factors per group over its bounds (steps of 0.5), plus its best design's" in text
    # leg 1.7 and 1.8 fall in the cell of 1.7, wrist 3.0 in the same: they share it on leg x wrist only.
    assert text.endswith("Marked designs that share a cell: EA-CoRL and PT-FT on leg × wrist.")
    apart = {"ea-corl": best["ea-corl"], "pt-ft": np.array([3.0, 3.9, 0.5])}
    text = grid_resolution("ea-corl", grids, SPACE, apart)
    assert text.endswith("Every marked best design lies in a cell of its own.")
