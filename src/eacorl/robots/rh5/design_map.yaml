# RH5 chin-up design map: joint groups of SPEC.md section 2 (leg, shoulder, elbow, wrist), each
# scaled by one gear-ratio factor d in [0.5, 4.0]: tau_max = tau_default * d, qdot_max = qdot_default / d.
# Hardware units: a rotational ratio is multiplied by d (1:100 -> 1:100 d), a screw pitch (mm) divided by d.
model: chinup_grip.xml
groups:
  - name: leg
    joints: [BodyPitch, LLHip3, LRHip3, LLKnee, LRKnee]
    bounds: [0.5, 4.0]
    law: gear_ratio
    actuators:
      - {name: body pitch, kind: linear, original: 5.0, joints: [BodyPitch]}
      - {name: hip pitch, kind: linear, original: 10.0, joints: [LLHip3, LRHip3]}
      - {name: knee, kind: linear, original: 10.0, joints: [LLKnee, LRKnee]}
  - name: shoulder
    joints: [ALShoulder1, ALShoulder2, ALShoulder3, ARShoulder1, ARShoulder2, ARShoulder3]
    bounds: [0.5, 4.0]
    law: gear_ratio
    actuators:
      - {name: shoulder, kind: rotational, original: 100.0, joints: [ALShoulder1, ALShoulder2, ALShoulder3, ARShoulder1, ARShoulder2, ARShoulder3]}
  - name: elbow
    joints: [ALElbow, ARElbow]
    bounds: [0.5, 4.0]
    law: gear_ratio
    actuators:
      - {name: elbow, kind: linear, original: 2.0, joints: [ALElbow, ARElbow]}
  - name: wrist
    joints: [ALWristPitch, ALWristYaw, ARWristPitch, ARWristYaw]
    bounds: [0.5, 4.0]
    law: gear_ratio
    actuators:
      - {name: wrist pitch/yaw, kind: linear, original: 1.0, joints: [ALWristPitch, ALWristYaw, ARWristPitch, ARWristYaw]}
# Default joint limits at factor 1: torque N m, velocity rad/s. Arms and BodyPitch from rh5v2.urdf
# (the upper body, including its waist actuator, is RH5v2's: 400 / 3.14 rather than RH5's
# 140 / 2.32); Hip3 and Knee from rh5.urdf (the legs are RH5's).
limits:
  BodyPitch: {torque: 400.0, velocity: 3.1416}
  LLHip3: {torque: 378.0, velocity: 2.247}
  LRHip3: {torque: 378.0, velocity: 2.247}
  LLKnee: {torque: 325.0, velocity: 2.247}
  LRKnee: {torque: 325.0, velocity: 2.247}
  ALShoulder1: {torque: 157.0, velocity: 3.6}
  ALShoulder2: {torque: 157.0, velocity: 3.6}
  ALShoulder3: {torque: 28.0, velocity: 5.7}
  ARShoulder1: {torque: 157.0, velocity: 3.6}
  ARShoulder2: {torque: 157.0, velocity: 3.6}
  ARShoulder3: {torque: 28.0, velocity: 5.7}
  ALElbow: {torque: 110.13, velocity: 7.075}
  ARElbow: {torque: 110.13, velocity: 7.075}
  ALWristPitch: {torque: 43.135, velocity: 9.255}
  ALWristYaw: {torque: 44.635, velocity: 7.725}
  ARWristPitch: {torque: 43.135, velocity: 9.255}
  ARWristYaw: {torque: 44.635, velocity: 7.725}
# PD gains of the position/velocity-target controller (tau = kp (q* - q) + kd (qd* - qd), clipped
# to tau_max(d)). kp ~ 2.5 tau_max(d=1) per rad: a 0.1 rad error gives ~25 % of the torque limit;
# kd ~ kp / 20. Stable at the 5 ms step with the model's armature (implicitfast).
pd_gains:
  BodyPitch: {kp: 1000.0, kd: 50.0}
  LLHip3: {kp: 900.0, kd: 45.0}
  LRHip3: {kp: 900.0, kd: 45.0}
  LLKnee: {kp: 800.0, kd: 40.0}
  LRKnee: {kp: 800.0, kd: 40.0}
  ALShoulder1: {kp: 400.0, kd: 20.0}
  ALShoulder2: {kp: 400.0, kd: 20.0}
  ALShoulder3: {kp: 70.0, kd: 3.5}
  ARShoulder1: {kp: 400.0, kd: 20.0}
  ARShoulder2: {kp: 400.0, kd: 20.0}
  ARShoulder3: {kp: 70.0, kd: 3.5}
  ALElbow: {kp: 280.0, kd: 14.0}
  ARElbow: {kp: 280.0, kd: 14.0}
  ALWristPitch: {kp: 110.0, kd: 5.5}
  ALWristYaw: {kp: 110.0, kd: 5.5}
  ARWristPitch: {kp: 110.0, kd: 5.5}
  ARWristYaw: {kp: 110.0, kd: 5.5}
