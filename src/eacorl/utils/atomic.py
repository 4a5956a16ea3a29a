"""Atomic file writes: a reader (or a resumed run) sees the old file or the new one, never half of one."""

from __future__ import annotations

import io
import json
import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any, BinaryIO

from PIL import Image  # matplotlib's own dependency


def atomic_write(path: str | os.PathLike, write: Callable[[BinaryIO], None]) -> None:
    """Write via `write(file)` into a temporary file beside `path`, fsync it, then rename it over `path`.

    `write` fills a buffer first: a full disk is then an OSError (ENOSPC, EFBIG) of this write, which a
    library writing to the file itself would have turned into its own error (torch: a RuntimeError)."""
    path = Path(path)
    buffer = io.BytesIO()
    write(buffer)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        # mkstemp makes the file private (0600); a run folder is read by others (a cluster's shared disk).
        os.fchmod(fd, 0o666 & ~_umask())
        with os.fdopen(fd, "wb") as f:
            f.write(buffer.getbuffer())
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except OSError as err:
        Path(tmp).unlink(missing_ok=True)
        if err.filename is not None:
            raise
        raise OSError(err.errno, err.strerror, str(path)) from err  # a full disk's error names the file
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic_write_bytes(path: str | os.PathLike, data: bytes) -> None:
    atomic_write(path, lambda f: f.write(data))


def atomic_write_text(path: str | os.PathLike, text: str) -> None:
    atomic_write_bytes(path, text.encode())


def atomic_write_json(path: str | os.PathLike, obj: Any) -> None:
    atomic_write_text(path, json.dumps(obj, indent=2, sort_keys=False) + "\n")


def atomic_save_figure(fig: Any, path: str | os.PathLike, dpi: int) -> None:
    """Save a matplotlib figure atomically, in the format that its suffix names; an opaque PNG as a
    256-colour palette PNG where that is smaller (a plot's few flat colours survive it unchanged to the eye,
    and a study's figures stay a third of the size in git)."""
    path = Path(path)
    if path.suffix.lower() != ".png":
        atomic_write(path, lambda f: fig.savefig(f, format=path.suffix.lstrip("."), dpi=dpi))
        return
    rendered = io.BytesIO()
    fig.savefig(rendered, format="png", dpi=dpi)
    atomic_write_bytes(path, _palette_png(rendered.getvalue()))


def _palette_png(png: bytes) -> bytes:
    with Image.open(io.BytesIO(png)) as image:
        image.load()
        if image.mode == "RGBA" and image.getchannel("A").getextrema()[0] < 255:
            return png  # transparency would be lost
        palette = image.convert("RGB").quantize(
            colors=256, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE
        )
    out = io.BytesIO()
    palette.save(out, "PNG", optimize=True)
    return out.getvalue() if out.tell() < len(png) else png
