"""Shared fixtures of the swing-up tests."""

from __future__ import annotations

import pytest

from eacorl.config import load_config
from eacorl.config.schema import RunCfg


@pytest.fixture(scope="session")
def swingup_cfg() -> RunCfg:
    return load_config("swingup", "default", overrides=["env.num_threads=1"])
