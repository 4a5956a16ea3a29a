"""A video or figure written beside results replaces the old file only once it is whole."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from matplotlib import image
from matplotlib.figure import Figure

from eacorl.play.media import Mp4Writer
from eacorl.utils.atomic import atomic_save_figure


def _frames(value: int) -> list[np.ndarray]:
    return [np.full((48, 64, 3), value, dtype=np.uint8) for _ in range(5)]


def test_an_interrupted_video_leaves_the_previous_one(tmp_path: Path) -> None:
    pytest.importorskip("imageio_ffmpeg")
    video = tmp_path / "walk.mp4"
    with Mp4Writer(video, 25.0, 64, 48) as writer:
        for frame in _frames(200):
            writer.write(frame)
    complete = video.read_bytes()
    assert complete[4:8] == b"ftyp" and writer.frames == 5
    with pytest.raises(KeyboardInterrupt), Mp4Writer(video, 25.0, 64, 48) as writer:
        writer.write(_frames(10)[0])
        raise KeyboardInterrupt
    assert video.read_bytes() == complete
    assert sorted(p.name for p in tmp_path.iterdir()) == ["walk.mp4"]


def test_a_figure_that_fails_to_save_leaves_the_previous_one(tmp_path: Path) -> None:
    path = tmp_path / "suite.png"
    fig = Figure(figsize=(2, 1))
    fig.add_subplot().plot([0, 1], [1, 0])
    atomic_save_figure(fig, path, dpi=50)
    saved = path.read_bytes()
    assert image.imread(path).shape[:2] == (50, 100)

    class Unsavable(Figure):
        def savefig(self, fname, **kwargs):  # type: ignore[no-untyped-def]
            fname.write(b"\x89PNG half")
            raise OSError("disk full")

    with pytest.raises(OSError, match="disk full"):
        atomic_save_figure(Unsavable(), path, dpi=50)
    assert path.read_bytes() == saved
    assert sorted(p.name for p in tmp_path.iterdir()) == ["suite.png"]
