<!--
  Gear-lift validation robot: two independent single-joint arms side by side, each driven by the same
  motor through its own gearbox (design group 'left' or 'right'), each lifting a 0.9 kg payload from
  hanging straight down (q = 0) to 60 deg (q = pi/3, the task's target) as fast as possible and holding it.

  Every design joint is a hinge about the world y axis at the shoulder; q > 0 swings the arm (towards -x) and
  up. The arms share no body and cannot touch (contacts are off), so the lifts are independent and the
  fitness of a design is the sum of one function per group (eacorl.tasks.gearlift.oracle relies on it).

  Links: capsules of 0.2 kg, 0.3 m (left) and 0.5 m (right), payload at the tip. Inertia about the shoulder
  0.087 (left) and 0.242 kg m^2 (right); gravity torque at the target m g L_com sin 60: 2.55 and 4.25 N m,
  so holding needs d >= 1.02 (left) and 1.70 (right) with the 2.5 N m motor of design_map.yaml.

  Why the optimum is interior and well above that threshold: armature 0.02 kg m^2 is the reflected rotor
  inertia at factor 1; with the physical actuator model it is 0.02 d^2, equal to the arm's own inertia at
  d ~ 2.1 (left) and 3.5 (right), and the no-load speed 12 rad/s / d (back-EMF damping tau_max / qdot_max,
  added to the joint damping, zero here) caps the swing speed. Too low a factor cannot lift the payload to
  the target (d < threshold) or accelerates it slowly; too high a factor is slow (speed cap, inertia). The
  oracle's optimum is about 1.65 (left) and 2.40 (right): 1.6 and 1.4 x the holding thresholds.

  Actuators: none here; eacorl.envs.robot.Robot adds the PD actuators of design_map.yaml.
  Keyframe 'home' is the PD controller's nominal pose (the target): a zero position action commands the
  target angle. Episodes start hanging down (the task's reset, not the keyframe).
-->
<mujoco model="gearlift">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.005" integrator="implicitfast">
    <flag contact="disable"/>
  </option>

  <default>
    <!-- A soft, critically damped stop: an arm at a joint limit does not bounce back (no pumping). -->
    <joint type="hinge" axis="0 1 0" range="-0.3 2.6" armature="0.02" damping="0" solreflimit="0.02 1"/>
    <geom type="capsule" size="0.02" rgba="0.6 0.6 0.65 1"/>
  </default>

  <worldbody>
    <light pos="0 0 3" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="1 1 0.05" rgba="0.9 0.9 0.9 1"/>
    <geom name="stand" type="box" pos="0 0 0.6" size="0.03 0.45 0.03" rgba="0.3 0.3 0.3 1"/>

    <body name="left_arm" pos="0 0.3 0.6">
      <joint name="left"/>
      <geom name="left_link" fromto="0 0 0 0 0 -0.3" mass="0.2"/>
      <geom name="left_payload" type="sphere" pos="0 0 -0.3" size="0.05" mass="0.9" rgba="0.2 0.5 0.9 1"/>
      <site name="left_payload" pos="0 0 -0.3"/>
    </body>

    <body name="right_arm" pos="0 -0.3 0.6">
      <joint name="right"/>
      <geom name="right_link" fromto="0 0 0 0 0 -0.5" mass="0.2"/>
      <geom name="right_payload" type="sphere" pos="0 0 -0.5" size="0.05" mass="0.9" rgba="0.9 0.4 0.2 1"/>
      <site name="right_payload" pos="0 0 -0.5"/>
    </body>
  </worldbody>

  <keyframe>
    <key name="home" qpos="1.0471976 1.0471976"/>
  </keyframe>
</mujoco>
