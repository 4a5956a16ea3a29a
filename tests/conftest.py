"""Shared test fixtures."""

from __future__ import annotations

import os

# Every Ray process a test starts (a local instance, a cluster's nodes, a driver run as a subprocess) binds
# to 127.0.0.1, not this machine's network address: read when Ray is imported, and inherited by its
# processes. Without it, Ray on Linux listens on every interface.
os.environ["RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"] = "0"

import numpy as np
import pytest

from eacorl.design.design_space import DesignGroup, DesignSpace, HardwareActuator
from eacorl.utils import registry


@pytest.fixture
def two_group_space() -> DesignSpace:
    """A small space with two groups on different bounds."""
    return DesignSpace(
        [
            DesignGroup(
                "arm",
                ("a1", "a2"),
                0.5,
                4.0,
                actuators=(HardwareActuator("arm", "rotational", 100.0, ("a1", "a2")),),
            ),
            DesignGroup(
                "leg", ("l1",), 1.0, 3.0, actuators=(HardwareActuator("leg", "linear", 10.0, ("l1",)),)
            ),
        ]
    )


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(0)


@pytest.fixture
def own_registries(monkeypatch):
    """What a test registers in code stays in it (every registry: the entries of eacorl.utils.registry)."""
    monkeypatch.setattr(
        registry, "_IN_CODE", {group: dict(found) for group, found in registry._IN_CODE.items()}
    )
    for instance in registry.Registry.instances:
        monkeypatch.setattr(instance, "_loaded", dict(instance._loaded))
