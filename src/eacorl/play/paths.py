"""Where playback writes inside a run folder (no MuJoCo import: the report reads these paths)."""

from __future__ import annotations

from pathlib import Path


def play_dir(run: Path) -> Path:
    return run / "play"


def filmstrip_path(run: Path) -> Path:
    """Where `eacorl play RUN` (best design, default paths) puts the filmstrip the report shows."""
    return play_dir(run) / "best_filmstrip.png"
