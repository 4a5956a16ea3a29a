"""Each limited design joint's stop torque, where playback's actuator demand asks for it: a lever resting on
its stop under gravity reads its weight's torque; a joint without a range has no sensor."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import torch

from eacorl.design.design_map import load_design_map
from eacorl.envs.batched_sim import BatchedSim
from eacorl.envs.robot import Robot

MASS, LEVER, GRAVITY = 2.0, 0.3, 9.81

# Axis -y: a positive angle raises the lever's mass. `rest` may not go below level (its stop at 0) and rests
# there under gravity; `free` has no range and swings.
XML = f"""<mujoco><option timestep="0.002" gravity="0 0 -{GRAVITY}"/><worldbody>
  <body name="rest"><joint name="rest" axis="0 -1 0" range="0 90" damping="0.5"/>
    <inertial pos="{LEVER} 0 0" mass="{MASS}" diaginertia="1e-4 1e-4 1e-4"/></body>
  <body name="free" pos="0 1 0"><joint name="free" axis="0 -1 0" damping="0.5"/>
    <inertial pos="{LEVER} 0 0" mass="{MASS}" diaginertia="1e-4 1e-4 1e-4"/></body>
</worldbody></mujoco>"""
MAP = """model: levers.xml
groups:
  - {name: arm, joints: [rest, free], bounds: [0.5, 2.0]}
limits:
  rest: {torque: 1.0, velocity: 10.0}
  free: {torque: 1.0, velocity: 10.0}
pd_gains:
  rest: {kp: 0.001, kd: 0.0}
  free: {kp: 0.001, kd: 0.0}
"""


def test_a_lever_resting_on_its_stop_reads_its_weight_and_a_joint_without_range_has_no_sensor(
    tmp_path: Path,
) -> None:
    (tmp_path / "levers.xml").write_text(XML)
    (tmp_path / "levers.yaml").write_text(MAP)
    design_map = load_design_map(str(tmp_path / "levers.yaml"))
    assert (Robot(design_map).limit_sensor_adr == -1).all()  # none in training: nothing reads them there
    robot = Robot(dataclasses.replace(design_map, stop_sensors=True))  # as playback's demand asks
    rest, free = robot.limit_sensor_adr
    assert rest >= 0 and free == -1  # MuJoCo refuses a limit sensor on a joint without a range
    sim = BatchedSim(robot, 1, decimation=10, num_threads=1)
    nv = robot.model.nv
    sim.set_state(torch.arange(1), torch.zeros((1, nv)), torch.zeros((1, nv)))
    control = torch.as_tensor(robot.control(np.zeros((1, 2)), np.zeros((1, 2))))  # target 0: no drive torque
    for _ in range(50):  # 1 s: the lever settles on its stop, level
        sim.step(control)
    q = sim.qpos[0, robot.qpos_adr].numpy()
    assert abs(q[0]) < 0.02  # on its stop (soft: pressed in a little)
    assert q[1] < -0.5  # the free lever fell past where a stop would have held it
    stop = sim.substep_sensordata[0, :, rest].numpy()
    np.testing.assert_allclose(stop, MASS * GRAVITY * LEVER, rtol=0.02)  # the stop carries the whole weight
