from __future__ import annotations

import numpy as np
import pytest
from catalog_maps import gearlift_catalog

from eacorl.codesign import Policy
from eacorl.codesign.sweep import FitnessGrid, parse_pairs, sweep_grid
from eacorl.design import load_design_map
from eacorl.design.design_space import DesignError, DesignGroup, DesignSpace
from eacorl.rl.types import Evaluation


@pytest.fixture
def space() -> DesignSpace:
    return DesignSpace([DesignGroup(n, (n,), 0.5, 4.0) for n in ("leg", "arm", "wrist")])


def test_grid_runs_through_the_base_design_and_finds_the_known_optimum(tmp_path, space, quadratic_trainer):
    trainer = quadratic_trainer(noise=0.0)
    optimum = quadratic_trainer.optimum
    base = np.array([1.0, optimum[1], 2.0])  # on the even grid in wrist, off it in leg
    grid = sweep_grid(
        trainer,
        Policy({"id": 0, "skill": 0.0}),
        space,
        base,
        ("leg", "wrist"),
        resolution=15,
        batch_size=4,
        seed=0,
    )
    # 15 evenly spaced factors (steps of 0.25), and the base design's leg factor 1.0 is one of them; its
    # wrist factor 2.0 is one too: the grid is the even one.
    assert grid.fitness.shape == (15, 15) and grid.resolution == 15
    a, b = np.unravel_index(np.argmin(grid.fitness), grid.fitness.shape)
    assert abs(grid.axes[0][a] - optimum[0]) <= 0.125 + 1e-9
    assert abs(grid.axes[1][b] - optimum[2]) <= 0.125 + 1e-9
    # Every evaluated design held the third group at the base design, and no padding leaked into the grid.
    evaluated = np.concatenate([d for _, d, _ in trainer.evaluated])
    np.testing.assert_allclose(evaluated[:, 1], base[1])
    expected = np.sum(
        (np.stack(np.meshgrid(grid.axes[0], grid.axes[1], indexing="ij"), -1) - optimum[[0, 2]]) ** 2, axis=-1
    )
    np.testing.assert_allclose(grid.fitness, expected)
    grid.save(tmp_path / "g.npz")
    again = FitnessGrid.load(tmp_path / "g.npz")
    assert again.groups == ("leg", "wrist") and again.resolution == 15
    np.testing.assert_array_equal(again.fitness, grid.fitness)

    # A base design between grid points becomes one: the cell under its marker holds its own fitness.
    through = sweep_grid(trainer, Policy({"id": 0, "skill": 0.0}), space, optimum, ("leg", "wrist"), 15, 4, 0)
    assert through.fitness.shape == (16, 16)
    a, b = np.unravel_index(np.argmin(through.fitness), through.fitness.shape)
    assert (through.axes[0][a], through.axes[1][b]) == (optimum[0], optimum[2])
    assert through.fitness[a, b] == 0.0  # the optimum itself, not a neighbour half a cell away


def test_parse_pairs(space):
    assert parse_pairs(space, "all") == [("leg", "arm"), ("leg", "wrist"), ("arm", "wrist")]
    assert parse_pairs(space, "leg,arm;arm,wrist") == [("leg", "arm"), ("arm", "wrist")]
    with pytest.raises(DesignError, match="unknown design group 'knee'"):
        parse_pairs(space, "leg,knee")
    with pytest.raises(DesignError, match="two different groups"):
        parse_pairs(space, "leg,leg")


class _TwoGroupBowl:
    """evaluate() of a trainer: reward -|d - (1.6, 2.8)|^2 of each design, the designs recorded."""

    def __init__(self) -> None:
        self.evaluated: list[np.ndarray] = []

    def evaluate(self, policy: Policy, designs: np.ndarray, seed: int) -> Evaluation:
        self.evaluated.append(designs.copy())
        reward = -np.sum((designs - np.array([1.6, 2.8])) ** 2, axis=1)
        return Evaluation(reward, np.zeros(len(designs)), env_steps=len(designs))


def test_a_catalog_group_is_swept_over_its_parts(tmp_path):
    space = load_design_map(str(gearlift_catalog(tmp_path, ratios=(50, 80, 140)))).space
    trainer = _TwoGroupBowl()
    grid = sweep_grid(trainer, Policy({}), space, np.array([1.6, 1.0]), ("left", "right"), 7, 4, 0)
    # Its parts' factors 1, 1.6, 2.8 on each axis, not 7 factors between the bounds; every design a part.
    np.testing.assert_allclose(grid.axes[0], [1.0, 1.6, 2.8])
    np.testing.assert_allclose(grid.axes[1], [1.0, 1.6, 2.8])
    assert set(np.round(np.concatenate(trainer.evaluated).ravel(), 9)) == {1.0, 1.6, 2.8}
    a, b = np.unravel_index(np.argmin(grid.fitness), grid.fitness.shape)
    assert (grid.axes[0][a], grid.axes[1][b]) == (1.6, 2.8) and grid.fitness[a, b] == 0.0
