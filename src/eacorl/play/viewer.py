"""Interactive playback in MuJoCo's viewer, in real time, until the window is closed (or `steps` are done)."""

from __future__ import annotations

import time

import mujoco.viewer

from eacorl.play.session import PlaySession


def play_interactive(session: PlaySession, steps: int | None) -> None:
    with mujoco.viewer.launch_passive(session.model, session.data) as viewer:
        done = 0
        while viewer.is_running() and (steps is None or done < steps):
            started = time.monotonic()
            session.step()
            viewer.sync()
            done += 1
            time.sleep(max(0.0, session.dt - (time.monotonic() - started)))
