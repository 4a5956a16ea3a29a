<!--
  Gear-lift validation robot: two independent drive groups side by side ('left', 'right'). Each group has
  two joints whose gearboxes are scaled by the same design factor d (as RH5's leg group scales several
  joints): a 'lift' arm in the vertical plane and a 'swing' link in the horizontal plane.

  lift (hinge about the world y axis): a light 0.25 m link (0.05 kg) carrying a payload (1.2 kg left,
  2.1 kg right), starting hanging down (q = 0). Its target is the hard stop at 90 deg (horizontal), where
  the gravity torque m g L is largest: 3.00 N m (left) and 5.21 N m (right). With the 2 N m motor of
  design_map.yaml, d_tau = m g L / 2 N m = 1.50 (left) and 2.61 (right): below d_tau the arm stalls (or,
  carried by its momentum, touches the stop and falls back) at asin(d / d_tau) short of the stop, far from
  the target; above d_tau it reaches the stop and the stop holds it while the drive keeps pushing.
  swing (hinge about the vertical axis, no gravity load): a light link starting at q = 0 whose target is the
  hard stop 3 rad away. Its no-load speed 8 rad/s / d caps the travel: it takes about 3 d / 8 s, so its
  error integral rises linearly with d (the acceleration time, with armature 0.002 d^2, is a few ms).

  Why the optimum is interior and sharp: the sum of both errors is a cliff below d_tau (the lift stalls)
  and a linear rise above it (the swing slows, and so does the lift, whose no-load speed is 40 rad/s / d):
  the minimum sits just above d_tau, about 1.52 (left) and 2.62 (right), with linear sides rather than the
  flat quadratic bottom of smooth trade-offs.

  Hard stops: the upper limit of a fixed tendon '<joint>_stop' on each design joint (the task's target,
  read from here). The joint ranges themselves, which bound the PD position target, end 0.3 rad beyond the
  stops, and keyframe 'home' (the nominal position target) lies at those ends: the zero action commands a
  target past the stop, so the PD drive saturates all the way and keeps pushing into the stop, which is the
  best-effort controller of the oracle. A stop (not the PD) holding the arm leaves no precision to learn.
  Contacts are off (the groups cannot touch), so the groups are independent and the fitness is a sum of
  one curve per group (eacorl.tasks.gearlift.oracle relies on it).

  Actuators: none here; eacorl.envs.robot.Robot adds the PD actuators of design_map.yaml.
-->
<mujoco model="gearlift">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.005" integrator="implicitfast">
    <flag contact="disable"/>
  </option>

  <default>
    <joint type="hinge" damping="0"/>
    <!-- Stiff, overdamped stops: a saturated drive pushing into one penetrates it by under 0.01 rad, and an
         arm hitting one at speed does not bounce back (a rebound made the return jagged in d). -->
    <tendon solreflimit="0.01 2" solimplimit="0.95 0.99 0.001"/>
    <default class="lift">
      <joint axis="0 1 0" range="-0.3 1.8707963" armature="0.0005"/>
    </default>
    <default class="swing">
      <joint axis="0 0 1" range="-0.3 3.3" armature="0.002"/>
    </default>
    <geom type="capsule" size="0.015" rgba="0.6 0.6 0.65 1"/>
  </default>

  <worldbody>
    <light pos="0 0 3" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="1 1 0.05" rgba="0.9 0.9 0.9 1"/>

    <body name="left_lift_arm" pos="0 0.3 0.6">
      <joint name="left_lift" class="lift"/>
      <geom name="left_lift_link" fromto="0 0 0 0 0 -0.25" mass="0.05"/>
      <geom name="left_payload" type="sphere" pos="0 0 -0.25" size="0.05" mass="1.2" rgba="0.2 0.5 0.9 1"/>
      <site name="left_payload" pos="0 0 -0.25"/>
    </body>
    <body name="left_swing_arm" pos="0.4 0.3 0.2">
      <joint name="left_swing" class="swing"/>
      <geom name="left_swing_link" fromto="0 0 0 0.2 0 0" mass="0.1"/>
    </body>

    <body name="right_lift_arm" pos="0 -0.3 0.6">
      <joint name="right_lift" class="lift"/>
      <geom name="right_lift_link" fromto="0 0 0 0 0 -0.25" mass="0.05"/>
      <geom name="right_payload" type="sphere" pos="0 0 -0.25" size="0.05" mass="2.1" rgba="0.9 0.4 0.2 1"/>
      <site name="right_payload" pos="0 0 -0.25"/>
    </body>
    <body name="right_swing_arm" pos="0.4 -0.3 0.2">
      <joint name="right_swing" class="swing"/>
      <geom name="right_swing_link" fromto="0 0 0 0.2 0 0" mass="0.1"/>
    </body>
  </worldbody>

  <tendon>
    <fixed name="left_lift_stop" range="-0.3 1.5707963"><joint joint="left_lift" coef="1"/></fixed>
    <fixed name="left_swing_stop" range="-0.3 3.0"><joint joint="left_swing" coef="1"/></fixed>
    <fixed name="right_lift_stop" range="-0.3 1.5707963"><joint joint="right_lift" coef="1"/></fixed>
    <fixed name="right_swing_stop" range="-0.3 3.0"><joint joint="right_swing" coef="1"/></fixed>
  </tendon>

  <keyframe>
    <key name="home" qpos="1.8707963 3.3 1.8707963 3.3"/>
  </keyframe>
</mujoco>
