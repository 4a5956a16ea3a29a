<!--
  Circle tracking (task 'circle'): a two-link arm in the horizontal plane (hinge axes vertical, so gravity
  does no work) whose tip must follow a target around a circle of radius 0.15 m centred 0.4 m out from the
  shoulder, once a second. The target is a body of its own: a marker on a free hinge 'phase' about the
  circle's centre that spins at the circle's rate (no damping, no contacts, nothing acts on it), so its
  angle is the target's phase and the task reads the target from its site, with no clock of its own.

  The design: one gear factor per arm joint (design_map.yaml). Each joint's rotor inertia, reflected as
  J_m d^2, adds to what the joint's drive must accelerate, while the drive's copper loss for a joint torque
  tau falls as 1 / d^2 (eacorl.tasks.circle.oracle): the least-loss gearing of each joint balances the two,
  the classic inertia match, d^4 = mean(tau_load^2) / mean((J_m qdd)^2) along the circle.

  Actuators: none here; eacorl.envs.robot.Robot adds the design joints' drives. The arm's armature is J_m
  at d = 1; the gear-ratio law scales it by d^2. The phase hinge is no design joint: it has no drive.
-->
<mujoco model="circle_arm">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="implicitfast">
    <flag contact="disable"/>
  </option>

  <default>
    <geom type="capsule" size="0.015" rgba="0.6 0.6 0.65 1"/>
  </default>

  <worldbody>
    <light pos="0.3 0 1.5" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="1 1 0.05" rgba="0.9 0.9 0.9 1"/>
    <body name="upper_arm" pos="0 0 0.2">
      <joint name="shoulder" type="hinge" axis="0 0 1" armature="0.014"/>
      <geom name="upper_link" fromto="0 0 0 0.3 0 0" mass="0.6"/>
      <body name="forearm" pos="0.3 0 0">
        <joint name="elbow" type="hinge" axis="0 0 1" range="0.05 3.09" armature="0.010"/>
        <geom name="fore_link" fromto="0 0 0 0.3 0 0" mass="0.3"/>
        <geom name="hand" type="sphere" pos="0.3 0 0" size="0.025" mass="0.2" rgba="0.2 0.5 0.9 1"/>
        <site name="tip" pos="0.3 0 0"/>
      </body>
    </body>
    <body name="target_marker" pos="0.4 0 0.2">
      <joint name="phase" type="hinge" axis="0 0 1"/>
      <geom name="marker" type="sphere" pos="0.15 0 0" size="0.012" mass="0.01" rgba="0.9 0.3 0.2 0.6"/>
      <site name="target" pos="0.15 0 0"/>
    </body>
  </worldbody>

  <keyframe>
    <key name="home" qpos="0 1.5 0"/>
  </keyframe>
</mujoco>
