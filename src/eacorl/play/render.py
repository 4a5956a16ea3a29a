"""Offscreen frames of a MuJoCo scene, with a camera that frames the robot from the side."""

from __future__ import annotations

from types import TracebackType

import mujoco
import numpy as np


class RenderError(RuntimeError):
    """No offscreen OpenGL context could be made; the message says how to get one."""


def free_camera(model: mujoco.MjModel, data: mujoco.MjData) -> mujoco.MjvCamera:
    """A three-quarter front view of every body at the current pose, all of them in frame.

    The camera stays put while the episode plays, so that the motion shows against the scene (the bar).
    """
    camera = mujoco.MjvCamera()
    camera.type = mujoco.mjtCamera.mjCAMERA_FREE
    bodies = data.xpos[1:] if model.nbody > 1 else data.xpos
    low, high = bodies.min(axis=0), bodies.max(axis=0)
    camera.lookat[:] = (low + high) / 2
    # Half the larger of the height and length of the bodies, with a margin, fills the vertical field of view.
    half = 0.75 * max(high[2] - low[2], high[0] - low[0], 0.5)
    camera.distance = half / np.tan(np.radians(model.vis.global_.fovy / 2))
    # From the front and to one side: a bar along y reads as a bar, and arms and legs do not overlap.
    camera.azimuth = 150.0
    camera.elevation = -10.0
    return camera


class Offscreen:
    """mujoco.Renderer as a context manager: it is closed explicitly (its destructor fails at exit)."""

    def __init__(self, model: mujoco.MjModel, width: int, height: int, camera: str | None = None) -> None:
        # The offscreen buffer is sized by the model; grow it to the requested frame (drawing-only fields).
        model.vis.global_.offwidth = max(int(model.vis.global_.offwidth), width)
        model.vis.global_.offheight = max(int(model.vis.global_.offheight), height)
        if camera is not None and mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, camera) < 0:
            names = [model.camera(i).name for i in range(model.ncam)]
            raise RenderError(f"the model has no camera '{camera}'; its cameras: {names or 'none'}")
        try:
            self.renderer = mujoco.Renderer(model, height, width)
        except Exception as err:  # glfw, EGL and OSMesa each fail in their own way
            raise RenderError(
                f"cannot render offscreen ({type(err).__name__}: {err}); on a machine without a display set "
                "MUJOCO_GL=osmesa (Debian: apt-get install libosmesa6) or MUJOCO_GL=egl before starting"
            ) from None
        self.camera: mujoco.MjvCamera | str | None = camera

    def render(self, data: mujoco.MjData) -> np.ndarray:
        """[height, width, 3] uint8 frame of `data`; the free camera is placed on the first frame."""
        if self.camera is None:
            self.camera = free_camera(self.renderer.model, data)
        self.renderer.update_scene(data, self.camera)
        return self.renderer.render()

    def __enter__(self) -> Offscreen:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.renderer.close()
