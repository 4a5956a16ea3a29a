"""A small two-joint arm (not shipped): model file and design map written to the test's tmp dir."""

from __future__ import annotations

from pathlib import Path

import pytest

ARM_XML = """
<mujoco model="test_arm">
  <compiler angle="radian"/>
  <option timestep="0.002"/>
  <worldbody>
    <body name="upper" pos="0 0 1">
      <joint name="shoulder" type="hinge" axis="0 1 0" range="-3 3" armature="0.01" damping="0.1"/>
      <inertial pos="0.5 0 0" mass="1" diaginertia="0.01 0.01 0.01"/>
      <geom type="capsule" fromto="0 0 0 0.5 0 0" size="0.02" contype="0" conaffinity="0"/>
      <body name="fore" pos="0.5 0 0">
        <joint name="elbow" type="hinge" axis="0 1 0" range="-2 2" armature="0.005"/>
        <inertial pos="0.1 0 0" mass="0.01" diaginertia="1e-4 1e-4 1e-4"/>
        <site name="tip" pos="0.2 0 0"/>
      </body>
    </body>
  </worldbody>
  <keyframe><key name="home" qpos="0 0"/></keyframe>
</mujoco>
"""

ARM_MAP = """
model: arm.xml
groups:
  - {name: shoulder, joints: [shoulder], bounds: [0.5, 4.0]}
  - {name: elbow, joints: [elbow], bounds: [0.5, 4.0]}
limits:
  shoulder: {torque: 4.0, velocity: 10.0}
  elbow: {torque: 1.0, velocity: 20.0}
pd_gains:
  shoulder: {kp: 200.0, kd: 5.0}
  elbow: {kp: 20.0, kd: 0.5}
"""


@pytest.fixture
def arm_map(tmp_path: Path) -> Path:
    """Design map of the arm: the shoulder holds 1 kg at 0.5 m (4.9 N·m against gravity, limit 4 N·m)."""
    (tmp_path / "arm.xml").write_text(ARM_XML)
    path = tmp_path / "arm.yaml"
    path.write_text(ARM_MAP)
    return path
