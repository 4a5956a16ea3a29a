"""The checkpoint format, and the errors of a run folder that cannot be used.

Format 1: a checkpoint directory lists every file it holds in manifest.json, with its size and SHA-256,
beside the format number, so that a damaged file (a truncated copy, a disk error) is found and named before
anything deserialises it. Format 0 (eacorl before checkpoint versions) has no manifest and keeps CMA-ES as
a pickled eacorl object, cmaes.pkl; it is still read (eacorl.evolution.legacy).
"""

from __future__ import annotations

import contextlib
import errno
import hashlib
import json
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from eacorl.utils.atomic import atomic_write_json
from eacorl.utils.errors import ConfigError

FORMAT = 1
MANIFEST = "manifest.json"


class RunFolderError(ConfigError):
    """A run folder that cannot be used as asked; the message names the folder or file and what to do."""


class CheckpointError(RunFolderError):
    """A checkpoint file that cannot be read (missing, truncated, damaged)."""

    def __init__(self, path: str | Path, reason: str) -> None:
        self.path = Path(path)
        super().__init__(f"checkpoint file '{path}' cannot be read: {reason}")


class CheckpointFormatError(RunFolderError):
    """A checkpoint this eacorl cannot read as it is: another format, or another optimizer's state."""


class FolderFullError(RunFolderError):
    """A folder whose writes failed for lack of space: a full disk, a quota, a file-size limit."""


# The errors of a write that found no space: ENOSPC a full disk, EDQUOT a quota, EFBIG a file-size limit.
NO_SPACE = frozenset({errno.ENOSPC, errno.EDQUOT, errno.EFBIG})


@contextlib.contextmanager
def space_for(folder: str | Path, then: str) -> Iterator[None]:
    """Writes into `folder`; one that finds no space is a FolderFullError naming the folder, the file and
    `then` (what is kept, and what to do once there is space again)."""
    try:
        yield
    except OSError as err:
        if err.errno not in NO_SPACE:
            raise
        file = f" (writing '{err.filename}')" if err.filename else ""
        raise FolderFullError(f"folder '{folder}': {err.strerror}{file}; {then}") from None


def write_manifest(directory: Path) -> None:
    """List every file of `directory` (written last, so that its presence marks a complete checkpoint)."""
    files = {p.name: _describe(p) for p in sorted(directory.iterdir()) if p.is_file() and p.name != MANIFEST}
    atomic_write_json(directory / MANIFEST, {"format": FORMAT, "files": files})


def verify_checkpoint(directory: Path, optimizer_state: str) -> int:
    """The checkpoint's format, once every file its manifest lists is there and intact.

    `optimizer_state` is the name of the optimizer's state file: a directory that has one but no manifest
    is a format-1 checkpoint that lost its manifest, not a format-0 one.
    """
    path = directory / MANIFEST
    if not path.exists():
        if (directory / optimizer_state).exists():
            raise CheckpointError(path, "missing")
        return 0
    manifest = read_json(path)
    version = manifest.get("format") if isinstance(manifest, dict) else None
    if not isinstance(version, int) or not isinstance(manifest.get("files"), dict):
        raise CheckpointError(path, "not a manifest (no format number or file list)")
    if version > FORMAT:
        raise CheckpointFormatError(
            f"checkpoint '{directory}' has format {version}, and this eacorl reads formats 0 to {FORMAT}: "
            "continue the run with the newer eacorl that wrote it"
        )
    for name, expected in manifest["files"].items():
        file = directory / name
        if not file.is_file():
            raise CheckpointError(file, "missing")
        found = _describe(file)
        if found["bytes"] != expected.get("bytes"):
            raise CheckpointError(file, f"{found['bytes']} bytes where {expected.get('bytes')} were written")
        if found["sha256"] != expected.get("sha256"):
            raise CheckpointError(file, "its content differs from what was written (SHA-256)")
    return version


def read_json(path: Path) -> Any:
    try:
        return json.loads(path.read_text())
    except FileNotFoundError:
        raise CheckpointError(path, "missing") from None
    except (OSError, ValueError) as err:
        raise CheckpointError(path, f"{type(err).__name__}: {err}") from err


def read_bytes(path: Path) -> bytes:
    try:
        return path.read_bytes()
    except FileNotFoundError:
        raise CheckpointError(path, "missing") from None
    except OSError as err:
        raise CheckpointError(path, f"{type(err).__name__}: {err}") from err


def _describe(path: Path) -> dict[str, Any]:
    data = path.read_bytes()
    return {"bytes": len(data), "sha256": hashlib.sha256(data).hexdigest()}
