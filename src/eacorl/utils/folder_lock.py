"""One writer per run folder: an exclusive flock on FOLDER/.lock while a process writes the folder.

The kernel drops an flock when the file is closed, which happens however the process ends (SIGKILL
included), so a killed run never leaves its folder locked; the lock file itself stays and means nothing.
"""

from __future__ import annotations

import fcntl
import os
from pathlib import Path

from eacorl.utils.checkpoint import RunFolderError

LOCK_FILE = ".lock"


class RunLockedError(RunFolderError):
    """Another process is writing the run folder."""


class FolderLock:
    """Re-entrant within one object: a nested `acquire` only counts, so that a caller that holds the folder
    can call code that takes it again. Two objects on one folder exclude each other, even in one process."""

    def __init__(self, folder: str | Path) -> None:
        self.folder = Path(folder)
        self.path = self.folder / LOCK_FILE
        self._fd: int | None = None
        self._depth = 0

    def acquire(self) -> None:
        if self._fd is not None:
            self._depth += 1
            return
        self.folder.mkdir(parents=True, exist_ok=True)
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.read(fd, 32).decode(errors="replace").strip() or "unknown"
            os.close(fd)
            raise RunLockedError(
                f"run folder '{self.folder}' is being written by another process (pid {holder}); "
                "nothing was changed: wait for it to end, or stop it and then `eacorl resume` the folder"
            ) from None
        # The holder's pid, for the message above; written only while this process holds the lock.
        os.ftruncate(fd, 0)
        os.write(fd, f"{os.getpid()}\n".encode())
        self._fd = fd
        self._depth = 1

    def release(self) -> None:
        if self._fd is None:
            raise RuntimeError(f"release() of '{self.path}' without acquire()")
        self._depth -= 1
        if self._depth == 0:
            os.close(self._fd)  # closing drops the flock
            self._fd = None
