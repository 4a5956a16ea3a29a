"""Reward terms, success and config validation of the gear-lift task."""

from __future__ import annotations

import math

import numpy as np
import pytest

from eacorl.config.schema import ConfigError
from eacorl.tasks.gearlift.config import GearliftCfg
from eacorl.tasks.gearlift.task import joint_reward_terms


def test_reward_is_best_at_the_target():
    cfg = GearliftCfg()
    q = np.array([[cfg.target_angle] * 2, [cfg.target_angle - 0.1] * 2, [0.0, 0.0], [2.5, 2.5]])
    terms = joint_reward_terms(cfg, q)
    weights = {"target": cfg.rewards.target, "error": cfg.rewards.error}
    reward = sum(weights[name] * term.sum(axis=1) for name, term in terms.items())
    assert np.all(np.diff(reward[:3]) < 0)  # the farther below the target, the lower
    assert reward[0] > reward[3]  # above it is no better
    np.testing.assert_allclose(terms["target"][0], 1.0)
    np.testing.assert_allclose(terms["error"][0], 0.0, atol=1e-12)


@pytest.mark.parametrize(
    ("field", "value"),
    [("target_angle", 0.0), ("target_angle", math.pi), ("tracking_sigma", 0.0), ("init_joint_noise", -0.1)],
)
def test_config_rejects_bad_values(field, value):
    with pytest.raises(ConfigError, match=field):
        GearliftCfg(**{field: value})
