<!--
  RH5 chin-up, GRIP model (default). Dimensions, masses and limits after the RH5/RH5v2 URDFs of
  ARC-OPT/wbc (BSD-3-Clause); robot body in rh5_body.xml (see its header: 55 kg total, link masses
  scaled by 55/53.72 from the URDFs; 17 modelled hinges, all other DoFs locked at the URDF zero
  pose).

  Grip: each hand holds on to a light "carriage" at the bar axis that slides along the bar
  (grip_slide_*), with two site-to-site connects (independent of qpos0) between two points of the hand
  on the bar axis, 6 cm apart (grip_*_a, grip_*_b), and their twins on the carriage. Two points on a line
  leave exactly one rotation free, about that line: the hand slides along and turns about the bar but
  never leaves it and cannot tilt about the other axes (a real closed grip, so the wrist joints stay
  meaningful), without any hand-bar collision. Same 6 constraint rows per hand as a weld, one DoF fewer
  than a carriage that slides and turns (the turning is the connects' free rotation). The hand's grip
  sites lie on world y at keyframe 'home', so the connects are satisfied there.
  The carriage joints are passive (not actuated; the task code excludes grip_*), lightly damped.

  No actuators here: the project's loader adds the PD actuators of the 17 joints with MjSpec.
-->
<mujoco model="rh5_chinup_grip">
  <compiler angle="radian" autolimits="true"/>
  <!-- 5 ms steps are stable with kp up to ~1000 N m/rad thanks to armature and implicitfast
       (the PD damping is integrated implicitly). Few solver iterations suffice (Newton). -->
  <option timestep="0.005" integrator="implicitfast" iterations="20" ls_iterations="10">
    <flag warmstart="enable"/>
  </option>
  <size memory="4M"/>

  <default>
    <default class="rh5">
      <geom contype="0" conaffinity="0" group="1" rgba="0.75 0.75 0.8 1"/>
      <joint damping="0.1" frictionloss="0"/>
      <site group="3" rgba="1 0.2 0.2 1"/>
      <default class="leg"><joint axis="0 1 0" armature="0.08"/></default>
      <default class="shoulder"><joint armature="0.05"/></default>
      <default class="shoulder3"><joint armature="0.02"/></default>
      <default class="elbow"><joint armature="0.03"/></default>
      <default class="wrist"><joint armature="0.01"/></default>
      <default class="foot"><geom type="capsule" contype="1" conaffinity="0" group="0" friction="1.0 0.01 0.001" rgba="0.3 0.3 0.35 1"/></default>
      <default class="body_bar"><geom contype="2" conaffinity="0" group="0"/></default>
      <!-- grip model: the ring capsules are inert visual markers (no contact, no mass) -->
      <default class="ring"><geom type="capsule" size="0.008" contype="0" conaffinity="0" group="4" rgba="0.9 0.6 0.1 0.4"/></default>
    </default>
    <default class="carriage">
      <joint damping="0.05" armature="1e-4"/>
    </default>
  </default>

  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.2 0.3 0.4" rgb2="0.3 0.4 0.5" width="256" height="256"/>
    <material name="grid" texture="grid" texrepeat="4 4" reflectance="0.1"/>
  </asset>

  <worldbody>
    <light pos="0 0 4" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="5 5 0.1" material="grid" contype="0" conaffinity="1"/>
    <!-- high bar along world y, in front of the shoulders (x_bar > x_pelvis) -->
    <body name="bar" pos="0.244092 0 2.237748">
      <geom name="bar" type="cylinder" fromto="0 -1 0 0 1 0" size="0.016" contype="0" conaffinity="2" rgba="0.6 0.6 0.6 1"/>
    </body>

    <include file="rh5_body.xml"/>

    <body name="grip_carriage_l" pos="0.244092 0.317074 2.237748" childclass="carriage">
      <joint name="grip_slide_l" type="slide" axis="0 1 0" range="-1.267 0.633"/>
      <inertial pos="0 0 0" mass="0.02" diaginertia="1e-5 1e-5 1e-5"/>
      <site name="grip_bar_l_a" pos="0 0.03 0" size="0.005"/>
      <site name="grip_bar_l_b" pos="0 -0.03 0" size="0.005"/>
    </body>
    <body name="grip_carriage_r" pos="0.244092 -0.317074 2.237748" childclass="carriage">
      <joint name="grip_slide_r" type="slide" axis="0 1 0" range="-0.633 1.267"/>
      <inertial pos="0 0 0" mass="0.02" diaginertia="1e-5 1e-5 1e-5"/>
      <site name="grip_bar_r_a" pos="0 0.03 0" size="0.005"/>
      <site name="grip_bar_r_b" pos="0 -0.03 0" size="0.005"/>
    </body>
  </worldbody>

  <equality>
    <!-- stiff, nearly hard connects (solref timeconst = 2 dt, solimp near 1): < 1 mm residual while
         hanging the full 55 kg; the default (0.9, 0.95) lets the hands sag ~25 mm -->
    <connect name="grip_l_a" site1="grip_l_a" site2="grip_bar_l_a" solref="0.01 1" solimp="0.99 0.999 0.001"/>
    <connect name="grip_l_b" site1="grip_l_b" site2="grip_bar_l_b" solref="0.01 1" solimp="0.99 0.999 0.001"/>
    <connect name="grip_r_a" site1="grip_r_a" site2="grip_bar_r_a" solref="0.01 1" solimp="0.99 0.999 0.001"/>
    <connect name="grip_r_b" site1="grip_r_b" site2="grip_bar_r_b" solref="0.01 1" solimp="0.99 0.999 0.001"/>
  </equality>

  <keyframe>
    <!-- root(7), LLHip3 LLKnee LRHip3 LRKnee BodyPitch, left arm S1 S2 S3 Elbow WP WY, right arm, carriages -->
    <key name="home" qpos="0 0 0.91979 1 0 0 0  -0.05 0.05 -0.05 0.05 0  -2.88 0.2 0 -0.15 0 0  -2.88 0.2 0 -0.15 0 0  0 0"/>
  </keyframe>
</mujoco>
