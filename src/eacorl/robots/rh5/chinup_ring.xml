<!--
  RH5 chin-up, RING model: benchmark baseline in the style of the original (Isaac Gym) setup.
  Dimensions, masses and limits after the RH5/RH5v2 URDFs of ARC-OPT/wbc (BSD-3-Clause); same
  robot as chinup_grip.xml (rh5_body.xml: 55 kg, 17 modelled hinges, all other DoFs locked at the
  URDF zero pose). No carriages and no grip constraints: each hand carries a "hollow cylinder" of 10 capsules
  (radius 8 mm, 80 mm long, parallel to the bar, on a 31 mm circle: bar radius 16 mm + 7 mm
  clearance) around the bar, colliding only with the bar (contype 4 / bar conaffinity 4).
  Capsule-cylinder pairs go through the general convex collider (no analytic pair), so the grip
  costs real collision work; use it for comparison only.
  No actuators here: the project's loader adds them with MjSpec.
-->
<mujoco model="rh5_chinup_ring">
  <compiler angle="radian" autolimits="true"/>
  <!-- same options as the grip model (see there) -->
  <option timestep="0.005" integrator="implicitfast" iterations="20" ls_iterations="10"/>
  <size memory="8M"/>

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
      <!-- ring model: the hand's hollow cylinder collides with the bar only -->
      <default class="ring"><geom type="capsule" size="0.008" contype="4" conaffinity="0" group="0" friction="0.5 0.005 0.0001" rgba="0.9 0.6 0.1 1"/></default>
    </default>
  </default>

  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.2 0.3 0.4" rgb2="0.3 0.4 0.5" width="256" height="256"/>
    <material name="grid" texture="grid" texrepeat="4 4" reflectance="0.1"/>
  </asset>

  <worldbody>
    <light pos="0 0 4" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="5 5 0.1" material="grid" contype="0" conaffinity="1"/>
    <body name="bar" pos="0.244092 0 2.237748">
      <geom name="bar" type="cylinder" fromto="0 -1 0 0 1 0" size="0.016" contype="0" conaffinity="6" rgba="0.6 0.6 0.6 1"/>
    </body>

    <include file="rh5_body.xml"/>
  </worldbody>

  <keyframe>
    <!-- root(7), LLHip3 LLKnee LRHip3 LRKnee BodyPitch, left arm S1 S2 S3 Elbow WP WY, right arm -->
    <key name="home" qpos="0 0 0.91979 1 0 0 0  -0.05 0.05 -0.05 0.05 0  -2.88 0.2 0 -0.15 0 0  -2.88 0.2 0 -0.15 0 0"/>
  </keyframe>
</mujoco>
