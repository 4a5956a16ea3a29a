"""Reading a robot's model file (MJCF, or URDF that MuJoCo loads) into an MjSpec, with errors naming it."""

from __future__ import annotations

from pathlib import Path

import mujoco

from eacorl.design.errors import DesignError


def load_spec(path: Path) -> mujoco.MjSpec:
    """Parse a model file; a missing file or a file MuJoCo rejects becomes a DesignError naming it."""
    if not path.is_file():
        raise DesignError(f"model file '{path}' does not exist")
    try:
        return mujoco.MjSpec.from_file(str(path))
    except ValueError as err:
        raise DesignError(f"MuJoCo cannot load model file '{path}': {err}") from None


def compile_spec(spec: mujoco.MjSpec, what: str) -> mujoco.MjModel:
    """Compile a spec; MuJoCo's error becomes a DesignError that starts with `what` (the model, a design)."""
    try:
        return spec.compile()
    except ValueError as err:
        raise DesignError(f"MuJoCo cannot compile {what}: {err}") from None
