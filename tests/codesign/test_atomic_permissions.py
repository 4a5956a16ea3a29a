"""Files of a run folder are written with the permissions of any new file (the umask), not privately."""

from __future__ import annotations

import os
import stat
from pathlib import Path

from eacorl.utils.atomic import atomic_write_text


def test_atomic_write_follows_the_umask(tmp_path: Path) -> None:
    old = os.umask(0o022)
    try:
        atomic_write_text(tmp_path / "best.json", "{}\n")
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "best.json").stat().st_mode) == 0o644
    assert (tmp_path / "best.json").read_text() == "{}\n"
