"""The physical actuator model acts on the motion: reflected rotor inertia (armature d^2) and back-EMF.

Two flywheels, each its own design group, spun up by a saturated drive from rest. The checks are what
MuJoCo computes (accelerations, velocities after a spin-up), not the model fields the design writes:
MuJoCo folds armature into the mass matrix through constants (mj_setConst), so a written field alone can
be ignored by the physics.
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest
import torch

from eacorl.design.design_map import load_design_map
from eacorl.envs.batched_sim import BatchedSim
from eacorl.envs.robot import Robot

LOADS = (0.00968, 0.00392)  # kg m^2 about each wheel's axis
ARMATURE, DAMPING, TORQUE, SPEED = 0.002, 0.001, 0.1, 10.0  # at factor 1

WHEELS_XML = f"""
<mujoco model="flywheels">
  <option timestep="0.001" gravity="0 0 0"/>
  <worldbody>
    <body name="a"><joint name="a" type="hinge" axis="0 0 1" armature="{ARMATURE}" damping="{DAMPING}"/>
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 {LOADS[0]}"/></body>
    <body name="b" pos="1 0 0">
      <joint name="b" type="hinge" axis="0 0 1" armature="{ARMATURE}" damping="{DAMPING}"/>
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 {LOADS[1]}"/></body>
  </worldbody>
</mujoco>
"""

WHEELS_MAP = f"""
model: wheels.xml
groups:
  - {{name: a, joints: [a], bounds: [0.5, 4.0]}}
  - {{name: b, joints: [b], bounds: [0.5, 4.0]}}
limits:
  a: {{torque: {TORQUE}, velocity: {SPEED}}}
  b: {{torque: {TORQUE}, velocity: {SPEED}}}
pd_gains:
  a: {{kp: 1.0, kd: 0.0}}
  b: {{kp: 1.0, kd: 0.0}}
"""
DESIGNS = np.array([[4.0, 1.0], [1.0, 4.0], [0.5, 2.0]])


@pytest.fixture
def wheels(tmp_path: Path) -> BatchedSim:
    (tmp_path / "wheels.xml").write_text(WHEELS_XML)
    (tmp_path / "wheels.yaml").write_text(WHEELS_MAP)
    robot = Robot(load_design_map(str(tmp_path / "wheels.yaml"), physical_actuators=True))
    sim = BatchedSim(robot, len(DESIGNS), decimation=100, num_threads=1)
    sim.set_designs(DESIGNS)
    return sim


def _full_drive(sim: BatchedSim) -> torch.Tensor:
    """A position target far ahead: the PD drive saturates at +tau_max(d) whatever the state."""
    return torch.as_tensor(sim.robot.control(np.full((sim.num_envs, 2), 1e6), np.zeros((sim.num_envs, 2))))


def test_reflected_inertia_sets_the_acceleration_under_a_known_torque(wheels: BatchedSim) -> None:
    for model, design in zip(wheels.models, DESIGNS, strict=True):
        data = mujoco.MjData(model)
        data.ctrl[:] = _full_drive(wheels)[0].numpy()
        mujoco.mj_forward(model, data)
        expected = TORQUE * design / (np.array(LOADS) + ARMATURE * design**2)
        np.testing.assert_allclose(data.qacc, expected, rtol=1e-9)


def test_spin_up_follows_the_torque_speed_line(wheels: BatchedSim) -> None:
    """J w' = tau_max - c w with c = passive + back-EMF damping tau_max / qdot_max: after 0.1 s,
    w = (tau_max / c) (1 - exp(-c t / J)); the drive's speed never passes tau_max / c < qdot_max."""
    n = wheels.num_envs
    wheels.set_state(torch.arange(n), torch.zeros((n, 2)), torch.zeros((n, 2)))
    wheels.step(_full_drive(wheels))  # 100 steps of 1 ms
    tau = TORQUE * DESIGNS
    inertia = np.array(LOADS) + ARMATURE * DESIGNS**2
    c = DAMPING + tau / (SPEED / DESIGNS)
    t = 0.1
    expected = tau / c * (1.0 - np.exp(-c * t / inertia))
    np.testing.assert_allclose(wheels.qvel.numpy(), expected, rtol=0.01)
    assert np.all(wheels.qvel.numpy() < SPEED / DESIGNS)
