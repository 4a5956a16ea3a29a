"""`eacorl play` renders a gear-lift run's best policy offscreen (OSMesa) to an MP4 and a filmstrip PNG.

It runs the real command in a fresh interpreter without MUJOCO_GL or DISPLAY, so that the headless default
is what picks the backend (MuJoCo fixes its backend on first import, which this test process has done).
"""

from __future__ import annotations

import ctypes.util
import os
import subprocess
import sys
from pathlib import Path

import pytest
from matplotlib import image
from tiny_runs import ONE_GENERATION

from eacorl.cli.main import main
from eacorl.play.headless import default_gl_backend
from eacorl.play.session import PlaySession


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="displays are X or Wayland on Linux only")
def test_headless_default_only_where_nothing_is_chosen() -> None:
    cases = [
        ({}, {"MUJOCO_GL": "osmesa"}),
        ({"PYOPENGL_PLATFORM": "egl"}, {"PYOPENGL_PLATFORM": "egl", "MUJOCO_GL": "egl"}),
        ({"MUJOCO_GL": "glfw"}, {"MUJOCO_GL": "glfw"}),
        ({"DISPLAY": ":0"}, {"DISPLAY": ":0"}),
    ]
    for env, expected in cases:
        default_gl_backend(env)
        assert env == expected


@pytest.mark.skipif(ctypes.util.find_library("OSMesa") is None, reason="no OSMesa (Debian: libosmesa6)")
def test_play_writes_an_mp4_and_a_filmstrip(tmp_path: Path) -> None:
    pytest.importorskip("imageio_ffmpeg")
    run = tmp_path / "run"
    assert (
        main(["codesign", "--task", "gearlift", "--preset", "default", "--out", str(run), *ONE_GENERATION])
        == 0
    )
    video = tmp_path / "lift.mp4"
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM", "DISPLAY")}
    args = [str(run), "--video", str(video), "--steps", "12", "--frames", "4", "--size", "160x120"]
    done = subprocess.run(
        [sys.executable, "-m", "eacorl.cli.main", "play", *args],
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    assert f"wrote {video}" in done.stdout
    data = video.read_bytes()
    assert len(data) > 1000 and data[4:8] == b"ftyp"  # an MP4 container
    assert not list(tmp_path.glob(".lift*")), "the video's temporary file is left behind"
    strip = tmp_path / "lift_filmstrip.png"
    pixels = image.imread(strip)
    assert pixels.shape[1] > 3 * pixels.shape[0]  # a row of 4 frames
    assert pixels[..., :3].std() > 0.05


def test_play_names_a_run_without_a_policy(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["play", str(tmp_path), "--video", str(tmp_path / "x.mp4")]) == 2
    assert "config file" in capsys.readouterr().err


def test_playback_ends_an_episode_on_its_last_pose_not_the_reset_one(tmp_path: Path) -> None:
    run = tmp_path / "run"
    assert (
        main(["codesign", "--task", "gearlift", "--preset", "default", "--out", str(run), *ONE_GENERATION])
        == 0
    )
    session = PlaySession(run)
    for _ in range(session.episode_steps - 1):
        session.step()
    last_time, last_qpos = session.data.time, session.data.qpos.copy()
    assert last_time == pytest.approx((session.episode_steps - 1) * session.dt)
    session.step()  # ends the episode: the env resets environment 0 to its start, at time 0
    assert session.episode_done
    assert session.env.sim.state[0, 0] == 0.0  # mjSTATE_FULLPHYSICS rows begin with the time
    assert session.data.time == last_time
    assert (session.data.qpos == last_qpos).all()
    session.step()  # the next episode is drawn again from its first step
    assert session.data.time == pytest.approx(session.dt)
