"""Frames to files: an H.264 MP4 through imageio-ffmpeg (the `video` extra) and a filmstrip PNG."""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from types import TracebackType
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from eacorl.config.schema import ConfigError
from eacorl.utils.atomic import atomic_save_figure


def video_writer_available() -> bool:
    try:
        import imageio_ffmpeg  # noqa: F401
    except ImportError:
        return False
    return True


class Mp4Writer:
    """Streams frames to an MP4 as they are rendered, so a long episode never sits in memory; into a
    temporary file beside `path`, renamed over it once the video is complete (an interrupted video leaves
    the previous one)."""

    def __init__(self, path: Path, fps: float, width: int, height: int) -> None:
        try:
            import imageio_ffmpeg
        except ImportError:
            raise ConfigError(
                "--video needs an MP4 writer: pip install 'eacorl[video]' (imageio-ffmpeg)"
            ) from None
        path.parent.mkdir(parents=True, exist_ok=True)
        self.path = path
        # ffmpeg takes the container from the suffix, so the temporary name ends as the final one does.
        self._partial = path.with_name(f".{path.stem}.partial{path.suffix}")
        # yuv420p plays everywhere and needs even sizes; a macro block of 2 keeps the asked size (the
        # default, 16, would rescale frames).
        self._gen: Any = imageio_ffmpeg.write_frames(
            str(self._partial),
            (width, height),
            fps=fps,
            codec="libx264",
            pix_fmt_out="yuv420p",
            macro_block_size=2,
        )
        self._gen.send(None)
        self.frames = 0

    def write(self, frame: np.ndarray) -> None:
        self._gen.send(np.ascontiguousarray(frame))
        self.frames += 1

    def __enter__(self) -> Mp4Writer:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        try:
            self._gen.close()
        except BaseException:
            self._partial.unlink(missing_ok=True)
            raise
        if exc_type is None:
            os.replace(self._partial, self.path)
        else:
            self._partial.unlink(missing_ok=True)


def save_filmstrip(frames: Sequence[np.ndarray], times: Sequence[float], title: str, path: Path) -> Path:
    """A row of frames, each labelled with its time in the episode."""
    height, width = frames[0].shape[:2]
    panel = 2.2  # inches per frame
    # A bare Figure (no pyplot): files only, no window and no global figure state, on any machine.
    fig = Figure(figsize=(panel * len(frames), panel * height / width + 0.8))
    axes = fig.subplots(1, len(frames), squeeze=False)
    for ax, frame, t in zip(axes[0], frames, times, strict=True):
        ax.imshow(frame)
        ax.set_title(f"t = {t:.2f} s", fontsize=10)
        ax.set_axis_off()
    fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_save_figure(fig, path, dpi=110)
    return path
