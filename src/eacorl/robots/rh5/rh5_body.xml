<!--
  RH5 chin-up humanoid: shared robot body (pelvis subtree), included inside <worldbody> by
  chinup_grip.xml and chinup_ring.xml. Not a stand-alone model.

  Dimensions, masses and limits after the RH5/RH5v2 URDFs of ARC-OPT/wbc (BSD-3-Clause),
  re-modelled by hand with primitive geometry: RH5v2's upper body (torso, head, arms) on RH5's
  legs and pelvis. Link masses are the URDF link masses (locked links lumped into their modelled
  parent), all multiplied by 55 / 53.72 = 1.0238 so that the robot weighs 55 kg. Inertias are
  diagonal approximations (URDF diagonal terms, scaled likewise; lumped bodies estimated with the
  parallel-axis rule). Joint axes are aligned with the body axes (the URDFs' ~15 deg mounting tilts
  of the RH5v2 shoulders are dropped); axis signs and ranges follow the URDFs, so mirror-symmetric
  postures have q_left = q_right for every joint except WristPitch (q_left = -q_right), as in
  rh5v2.urdf. Zero pose = URDF zero pose: standing upright, arms hanging.

  Modelled (17 actuated hinges): BodyPitch; LLHip3/LRHip3 (hip flexion); LLKnee/LRKnee;
  A{L,R}Shoulder1 (pitch), Shoulder2 (roll), Shoulder3 (yaw); A{L,R}Elbow; A{L,R}WristPitch,
  A{L,R}WristYaw.
  Locked (omitted, i.e. rigid at the URDF zero pose): hip yaw/roll (Hip1, Hip2), ankle
  pitch/roll, BodyRoll, BodyYaw, head pitch/roll/yaw, WristRoll, all finger joints. These are
  not in the design space (SPEC.md section 2) and the chin-up is a (near) symmetric motion in the
  sagittal/frontal planes that needs none of them; locking them halves the DoF count (speed).
  The parallel (series-parallel hybrid) mechanisms of RH5 are modelled in joint space, as the
  URDFs do.

  Armature (reflected rotor inertia, kg m^2) at the original gear ratios: rotor ~1e-5 kg m^2 of a
  frameless motor times N^2, with N ~ 100 for the 1:100 HarmonicDrive shoulders and an equivalent
  joint-space ratio of the screw drives of ~ 50-100 (hip, knee, body pitch), ~ 50 (elbow),
  ~ 30 (wrist). Values: hip/knee/body pitch 0.08, Shoulder1/2 0.05, Shoulder3 0.02, elbow 0.03,
  wrist 0.01. (Armature scales with the gear ratio squared; the loader may rescale it with d.)

  Collision bits (contype/conaffinity): 1 = feet vs floor, 2 = body (head, torso, upper arms) vs
  bar, 4 = hand ring vs bar (ring model only). All other geoms are visual only. Every body has an
  explicit <inertial>, so geoms carry no mass.
-->
<mujoco>
  <body name="pelvis" pos="0 0 0.91979" childclass="rh5">
    <freejoint name="root"/>
    <!-- RH5_Root_Link + locked hip yaw/roll links (Hip1, Hip2) of both legs -->
    <inertial pos="0.066 0 0.077" mass="10.77" diaginertia="0.11 0.045 0.11"/>
    <site name="imu" pos="0 0 0" size="0.01"/>
    <geom name="pelvis" type="box" pos="0.06 0 0.06" size="0.09 0.14 0.08"/>

    <!-- ===== legs (rh5.urdf) ===== -->
    <body name="thigh_l" pos="0.0735 0.1104 0.0143">
      <joint name="LLHip3" class="leg" range="-1.49563 0.28858"/>
      <inertial pos="0.0075 0 -0.199" mass="2.496" diaginertia="0.0274 0.0301 0.0055"/>
      <geom type="capsule" fromto="0 0 0 0 0 -0.4113" size="0.06"/>
      <body name="shank_l" pos="0 0 -0.4113">
        <joint name="LLKnee" class="leg" range="0 2.67012"/>
        <inertial pos="0.002 0 -0.119" mass="2.425" diaginertia="0.0204 0.0157 0.0074"/>
        <geom type="capsule" fromto="0 0 0 0 0 -0.42" size="0.05"/>
        <!-- foot: ankle pitch/roll locked; ankle links + foot FT lumped. The sole that touches the floor is a
             capsule from heel to toe (2 contacts where a box makes 4: 16 constraint rows fewer, ~13 % of
             a physics step); the box is only drawn. -->
        <body name="foot_l" pos="0 0 -0.42">
          <inertial pos="0.016 0 -0.067" mass="1.341" diaginertia="0.0020 0.0075 0.0075"/>
          <geom name="foot_l" class="foot" fromto="-0.05 0 -0.0733 0.11 0 -0.0733" size="0.03"/>
          <geom type="box" pos="0.03 0 -0.0733" size="0.11 0.05 0.03" rgba="0.3 0.3 0.35 1"/>
          <site name="foot_l" pos="0.03 0 -0.1033" size="0.01"/>
        </body>
      </body>
    </body>
    <body name="thigh_r" pos="0.0735 -0.1104 0.0143">
      <joint name="LRHip3" class="leg" range="-1.49563 0.28858"/>
      <inertial pos="0.0075 0 -0.199" mass="2.496" diaginertia="0.0274 0.0301 0.0055"/>
      <geom type="capsule" fromto="0 0 0 0 0 -0.4113" size="0.06"/>
      <body name="shank_r" pos="0 0 -0.4113">
        <joint name="LRKnee" class="leg" range="0 2.67012"/>
        <inertial pos="0.002 0 -0.119" mass="2.425" diaginertia="0.0204 0.0157 0.0074"/>
        <geom type="capsule" fromto="0 0 0 0 0 -0.42" size="0.05"/>
        <body name="foot_r" pos="0 0 -0.42">
          <inertial pos="0.016 0 -0.067" mass="1.341" diaginertia="0.0020 0.0075 0.0075"/>
          <geom name="foot_r" class="foot" fromto="-0.05 0 -0.0733 0.11 0 -0.0733" size="0.03"/>
          <geom type="box" pos="0.03 0 -0.0733" size="0.11 0.05 0.03" rgba="0.3 0.3 0.35 1"/>
          <site name="foot_r" pos="0.03 0 -0.1033" size="0.01"/>
        </body>
      </body>
    </body>

    <!-- ===== upper body (rh5v2.urdf), mounted at RH5's BodyPitch joint ===== -->
    <body name="torso" pos="0.048 0 0.217">
      <joint name="BodyPitch" class="leg" range="-0.34 0.52"/>
      <!-- BodyPitch/Roll/Yaw links (roll, yaw locked), head (locked), arm bases, sensors.
           rh5v2.urdf puts the 9.6 kg BodyYaw_Link COM at (0.178, 0, -0.008), i.e. in front of
           the waist at waist height, which looks like a frame error; it is placed at z = 0.20 on
           the torso axis instead. -->
      <inertial pos="0.003 0 0.279" mass="17.66" diaginertia="0.67 0.56 0.20"/>
      <geom name="torso" class="body_bar" type="box" pos="0 0 0.22" size="0.10 0.15 0.17"/>
      <geom name="neck" type="capsule" fromto="0 0 0.39 0.01 0 0.52" size="0.04"/>
      <geom name="head" class="body_bar" type="sphere" pos="0.025 0 0.623" size="0.11"/>
      <site name="head" pos="0.025 0 0.623" size="0.02"/>

      <!-- left arm -->
      <body name="shoulder1_l" pos="0.002 0.227 0.376">
        <joint name="ALShoulder1" class="shoulder" axis="0 1 0" range="-3.0543 3.0543"/>
        <inertial pos="0 0 0" mass="1.640" diaginertia="0.0016 0.0016 0.0012"/>
        <geom type="sphere" size="0.06"/>
        <body name="shoulder2_l">
          <joint name="ALShoulder2" class="shoulder" axis="1 0 0" range="-0.248 1.845"/>
          <inertial pos="0 0 0" mass="0.521" diaginertia="0.001 0.001 0.001"/>
          <body name="upperarm_l">
            <joint name="ALShoulder3" class="shoulder3" axis="0 0 -1" range="-3.0543 3.0543"/>
            <inertial pos="0 0 -0.12" mass="1.263" diaginertia="0.0060 0.0060 0.0010"/>
            <geom name="upperarm_l" class="body_bar" type="capsule" fromto="0 0 -0.05 0 0 -0.351" size="0.045"/>
            <body name="forearm_l" pos="0 0 -0.351">
              <!-- elbow link + locked wrist roll link -->
              <joint name="ALElbow" class="elbow" axis="1 0 0" range="-1.78 0.01"/>
              <inertial pos="0 0 -0.11" mass="1.371" diaginertia="0.0060 0.0060 0.0010"/>
              <geom type="capsule" fromto="0 0 0 0 0 -0.26" size="0.04"/>
              <body name="wrist_l" pos="0 0 -0.287">
                <joint name="ALWristPitch" class="wrist" axis="1 0 0" range="-0.7 1.57"/>
                <inertial pos="0 0 0" mass="0.111" diaginertia="1e-4 1e-4 1e-4"/>
                <body name="hand_l">
                  <!-- wrist FT + hand + fingers (locked); mean of the left/right hands -->
                  <joint name="ALWristYaw" class="wrist" axis="0 -1 0" range="-0.475 0.585"/>
                  <inertial pos="0 0 -0.06" mass="2.115" diaginertia="0.004 0.004 0.002"/>
                  <geom name="hand_l" type="box" pos="0 0 -0.085" size="0.025 0.045 0.06"/>
                  <!-- grip point: on the bar axis when gripping; frame world-aligned at 'home' -->
                  <site name="grip_l" pos="0 0 -0.12" quat="0.130383 -0.0032603 0.9911485 -0.0247839" size="0.012"/>
                  <!-- two points on the bar axis, 6 cm apart: the connects of chinup_grip.xml -->
                  <site name="grip_l_a" pos="0.000000 0.029963 -0.121499" size="0.005"/>
                  <site name="grip_l_b" pos="0.000000 -0.029963 -0.118501" size="0.005"/>
                  <frame pos="0 0 -0.12" quat="0.130383 -0.0032603 0.9911485 -0.0247839">
                    <geom class="ring" fromto=" 0.0310  -0.04  0.0000  0.0310 0.04  0.0000"/>
                    <geom class="ring" fromto=" 0.0251  -0.04  0.0182  0.0251 0.04  0.0182"/>
                    <geom class="ring" fromto=" 0.0096  -0.04  0.0295  0.0096 0.04  0.0295"/>
                    <geom class="ring" fromto="-0.0096  -0.04  0.0295 -0.0096 0.04  0.0295"/>
                    <geom class="ring" fromto="-0.0251  -0.04  0.0182 -0.0251 0.04  0.0182"/>
                    <geom class="ring" fromto="-0.0310  -0.04  0.0000 -0.0310 0.04  0.0000"/>
                    <geom class="ring" fromto="-0.0251  -0.04 -0.0182 -0.0251 0.04 -0.0182"/>
                    <geom class="ring" fromto="-0.0096  -0.04 -0.0295 -0.0096 0.04 -0.0295"/>
                    <geom class="ring" fromto=" 0.0096  -0.04 -0.0295  0.0096 0.04 -0.0295"/>
                    <geom class="ring" fromto=" 0.0251  -0.04 -0.0182  0.0251 0.04 -0.0182"/>
                  </frame>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>

      <!-- right arm (mirror; axis signs as in rh5v2.urdf) -->
      <body name="shoulder1_r" pos="0.002 -0.227 0.376">
        <joint name="ARShoulder1" class="shoulder" axis="0 1 0" range="-3.0543 3.0543"/>
        <inertial pos="0 0 0" mass="1.640" diaginertia="0.0016 0.0016 0.0012"/>
        <geom type="sphere" size="0.06"/>
        <body name="shoulder2_r">
          <joint name="ARShoulder2" class="shoulder" axis="-1 0 0" range="-0.248 1.845"/>
          <inertial pos="0 0 0" mass="0.521" diaginertia="0.001 0.001 0.001"/>
          <body name="upperarm_r">
            <joint name="ARShoulder3" class="shoulder3" axis="0 0 1" range="-3.0543 3.0543"/>
            <inertial pos="0 0 -0.12" mass="1.263" diaginertia="0.0060 0.0060 0.0010"/>
            <geom name="upperarm_r" class="body_bar" type="capsule" fromto="0 0 -0.05 0 0 -0.351" size="0.045"/>
            <body name="forearm_r" pos="0 0 -0.351">
              <joint name="ARElbow" class="elbow" axis="-1 0 0" range="-1.78 0.01"/>
              <inertial pos="0 0 -0.11" mass="1.371" diaginertia="0.0060 0.0060 0.0010"/>
              <geom type="capsule" fromto="0 0 0 0 0 -0.26" size="0.04"/>
              <body name="wrist_r" pos="0 0 -0.287">
                <joint name="ARWristPitch" class="wrist" axis="1 0 0" range="-0.7 1.57"/>
                <inertial pos="0 0 0" mass="0.111" diaginertia="1e-4 1e-4 1e-4"/>
                <body name="hand_r">
                  <joint name="ARWristYaw" class="wrist" axis="0 -1 0" range="-0.475 0.585"/>
                  <inertial pos="0 0 -0.06" mass="2.115" diaginertia="0.004 0.004 0.002"/>
                  <geom name="hand_r" type="box" pos="0 0 -0.085" size="0.025 0.045 0.06"/>
                  <site name="grip_r" pos="0 0 -0.12" quat="0.130383 0.0032603 0.9911485 0.0247839" size="0.012"/>
                  <!-- two points on the bar axis, 6 cm apart: the connects of chinup_grip.xml -->
                  <site name="grip_r_a" pos="0.000000 0.029963 -0.118501" size="0.005"/>
                  <site name="grip_r_b" pos="0.000000 -0.029963 -0.121499" size="0.005"/>
                  <frame pos="0 0 -0.12" quat="0.130383 0.0032603 0.9911485 0.0247839">
                    <geom class="ring" fromto=" 0.0310  -0.04  0.0000  0.0310 0.04  0.0000"/>
                    <geom class="ring" fromto=" 0.0251  -0.04  0.0182  0.0251 0.04  0.0182"/>
                    <geom class="ring" fromto=" 0.0096  -0.04  0.0295  0.0096 0.04  0.0295"/>
                    <geom class="ring" fromto="-0.0096  -0.04  0.0295 -0.0096 0.04  0.0295"/>
                    <geom class="ring" fromto="-0.0251  -0.04  0.0182 -0.0251 0.04  0.0182"/>
                    <geom class="ring" fromto="-0.0310  -0.04  0.0000 -0.0310 0.04  0.0000"/>
                    <geom class="ring" fromto="-0.0251  -0.04 -0.0182 -0.0251 0.04 -0.0182"/>
                    <geom class="ring" fromto="-0.0096  -0.04 -0.0295 -0.0096 0.04 -0.0295"/>
                    <geom class="ring" fromto=" 0.0096  -0.04 -0.0295  0.0096 0.04 -0.0295"/>
                    <geom class="ring" fromto=" 0.0251  -0.04 -0.0182  0.0251 0.04 -0.0182"/>
                  </frame>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </body>
</mujoco>
