"""The fault tests import what they share (faults.py) from this folder, and share one run never killed."""

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))

from faults import TINY


@pytest.fixture(scope="session")
def reference(tmp_path_factory) -> Path:
    """The tiny co-design of faults.TINY, run to its end without a fault."""
    from eacorl.cli.main import main

    run = tmp_path_factory.mktemp("reference") / "run"
    assert main(["codesign", "--out", str(run), *TINY]) == 0
    return run
