"""Reading a robot's model file (MJCF, or URDF that MuJoCo loads) into an MjSpec, with errors naming it."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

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


def bake_total_mass(spec: mujoco.MjSpec) -> float | None:
    """Turn the compiler's `settotalmass` into the masses it implies, in the spec; return that total.

    MuJoCo rescales every mass and inertia to `settotalmass` after each compile, so a model compiled per
    design (link_length) would be scaled back to the original's total and lose the mass its law adds. Once
    baked, each compile keeps the original design's scale and nothing else. None: the model sets no total.
    """
    total = spec.compiler.settotalmass
    if total <= 0:
        return None
    spec.compiler.settotalmass = -1
    scale = total / float(np.sum(compile_spec(spec.copy(), "the model without its settotalmass").body_mass))
    for geom in spec.geoms:
        if np.isnan(geom.mass):
            geom.density *= scale
        else:
            geom.mass *= scale
    for body in spec.bodies:
        if body.explicitinertial:
            body.mass *= scale
            body.inertia = body.inertia * scale
            if not np.isnan(body.fullinertia[0]):
                body.fullinertia = body.fullinertia * scale
    return float(total)
