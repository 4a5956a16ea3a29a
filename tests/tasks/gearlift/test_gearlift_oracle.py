"""The oracle: an interior optimum per group, with both sides of the torque-speed trade-off visible."""

from __future__ import annotations

import math
import re

import numpy as np

from eacorl.design.design_map import design_map_for
from eacorl.tasks.gearlift.oracle import scripted_returns


def test_optimum_is_interior_and_distinct(oracle):
    for name, axis in oracle.grid_axes.items():
        assert axis[0] < oracle.design[name] < axis[-1], name
    assert abs(oracle.design["left"] - oracle.design["right"]) > 0.5
    assert oracle.fitness.shape == (71, 71)
    assert oracle.best_fitness == oracle.fitness.min()


def test_optimum_is_well_above_the_holding_threshold(oracle, gearlift_cfg):
    """Analytic check: holding at the target needs tau0 * d >= m g L_com sin(target) (the model's header).

    The optimum is set by the speed limit and the reflected inertia, not by holding: at least 1.3 x the
    threshold, so that a slightly imprecise hold does not make the payload sag at the optimum.
    """
    design_map = design_map_for(gearlift_cfg.design.robot, None, "physical")
    arm = {"left": 0.3, "right": 0.5}  # link (0.2 kg, centre at L/2) and 0.9 kg payload at L
    sin_target = math.sin(gearlift_cfg.task_cfg.target_angle)
    for j, name in enumerate(design_map.space.names):
        gravity = (0.2 * arm[name] / 2 + 0.9 * arm[name]) * 9.81 * sin_target
        threshold = gravity / design_map.torque[j]
        found = oracle.design[name]
        assert 1.3 * threshold <= found <= 2.0 * threshold, (name, threshold, found)


def test_both_sides_of_the_trade_off(oracle):
    for name, curve in oracle.group_fitness.items():
        axis, error = oracle.grid_axes[name], oracle.final_error[name]
        best = int(np.argmin(curve))
        # Too low: the weakest gear cannot lift the payload to the target and is far worse.
        assert error[0] > 0.5, f"{name}: the weakest gear should stall below the target"
        assert curve[0] > curve[best] + 0.5, name
        assert error[best] < 0.05, f"{name}: the optimum holds the target"
        # Too high: it still gets there, only slower, and the more so the higher the factor.
        assert np.all(error[best:] < 0.05), name
        high = curve[best + 2 :]
        assert high[-1] > curve[best] + 0.03 and np.all(np.diff(high[::5]) > 0), (name, axis[best])


def test_groups_are_independent(gearlift_cfg):
    """The outer-sum grid is exact: one arm's return does not depend on the other arm's factor."""
    designs = np.array([[2.0, 1.0], [2.0, 3.5]])
    returns, _ = scripted_returns(gearlift_cfg, designs)
    np.testing.assert_allclose(returns[0, :, 0], returns[1, :, 0], atol=1e-9)


def test_line_format(oracle):
    assert re.fullmatch(r"optimum: left=\d\.\d\d,right=\d\.\d\d", oracle.line())
