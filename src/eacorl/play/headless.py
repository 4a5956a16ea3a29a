"""Choose MuJoCo's OpenGL backend on a machine with no display.

MuJoCo fixes its backend when `mujoco` is first imported (from MUJOCO_GL), so this must run before anything
imports it: `eacorl.cli.main` calls it first. It imports nothing that imports MuJoCo.
"""

from __future__ import annotations

import os
import sys
from collections.abc import MutableMapping

OFFSCREEN_BACKENDS = ("osmesa", "egl")


def has_display(environ: MutableMapping[str, str] = os.environ) -> bool:
    """Whether a window can open: macOS and Windows always, Linux with an X or Wayland display, and no
    offscreen-only backend forced through MUJOCO_GL."""
    if environ.get("MUJOCO_GL", "").lower() in OFFSCREEN_BACKENDS:
        return False
    if sys.platform in ("darwin", "win32"):
        return True
    return bool(environ.get("DISPLAY") or environ.get("WAYLAND_DISPLAY"))


def default_gl_backend(environ: MutableMapping[str, str] = os.environ) -> None:
    """Set MUJOCO_GL=osmesa (software rendering) where there is no display and the user chose no backend."""
    if "MUJOCO_GL" in environ or has_display(environ):
        return
    # PyOpenGL must agree with MuJoCo on the platform; a user who picked EGL for PyOpenGL gets EGL.
    environ["MUJOCO_GL"] = "egl" if environ.get("PYOPENGL_PLATFORM", "").lower() == "egl" else "osmesa"
