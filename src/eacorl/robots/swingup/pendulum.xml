<!--
  Geared pendulum swing-up (task 'swingup'): one hinge about the world y axis, driven through a gearbox
  whose factor d is the design (design_map.yaml). A 1 kg bob on a light 0.25 m rod hangs at q = 0; upright
  is q = +-pi. The rod's hinge has no range: the pendulum may swing over the top and wind around.

  The trade-off the gearbox sets (with design.actuator_model motor, the default): the drive gives
  tau_max(d) = 0.6 d N m at rest, falling linearly to 0 at the no-load speed 19 / d rad/s, and its rotor
  adds J_m d^2 = 0.005 d^2 kg m^2 to the pendulum's 0.063 kg m^2. The bob's gravity torque peaks at
  m g l = 2.48 N m, more than any design's tau_max (2.4 N m at d = 4), so every design pumps: a low gear
  is weak and needs many swings, a high one brakes the swing (its no-load speed falls below the 9 rad/s
  the bob needs at the bottom to reach the top) and carries a heavy rotor. The fastest swing-up lies
  between: d = 1.66, 2.63 s (eacorl.tasks.swingup.oracle computes it). No joint damping, no contacts.

  Actuators: none here; eacorl.envs.robot.Robot adds the design joint's PD (a dcmotor with design.actuator_model
  motor). The armature below is J_m at d = 1; the gear-ratio law scales it by d^2.
-->
<mujoco model="swingup_pendulum">
  <compiler angle="radian" autolimits="true"/>
  <!-- 2 ms: the oracle's continuous dynamics and the simulation agree to a few ms over a swing-up. -->
  <option timestep="0.002" integrator="implicitfast">
    <flag contact="disable"/>
  </option>

  <worldbody>
    <light pos="0 -1 2" dir="0 1 -1"/>
    <geom name="floor" type="plane" size="1 1 0.05" pos="0 0 0" rgba="0.9 0.9 0.9 1"/>
    <geom name="mount" type="cylinder" fromto="0 0.04 0.5 0 0.08 0.5" size="0.03" rgba="0.3 0.3 0.35 1"/>
    <body name="pendulum" pos="0 0 0.5">
      <joint name="hinge" type="hinge" axis="0 1 0" damping="0" armature="0.005"/>
      <geom name="rod" type="capsule" fromto="0 0 0 0 0 -0.25" size="0.008" mass="0.02" rgba="0.6 0.6 0.65 1"/>
      <geom name="bob" type="sphere" pos="0 0 -0.25" size="0.03" mass="1.0" rgba="0.9 0.4 0.2 1"/>
      <site name="bob" pos="0 0 -0.25"/>
    </body>
  </worldbody>

  <keyframe>
    <key name="home" qpos="0"/>
  </keyframe>
</mujoco>
