# The circle-tracking arm's design: one gear factor per joint, tau_max = tau0 d, qdot_max = qdot0 / d,
# armature J_m d^2 (arm.xml: J_m at d = 1). Both drives are strong and fast enough for the circle at every
# factor of [0.5, 4.0]; what the factor changes is the copper loss of the torques the circle needs
# (eacorl.tasks.circle.oracle). The hardware: 1:50 gearboxes at d = 1.
model: arm.xml
groups:
  - name: shoulder
    joints: [shoulder]
    bounds: [0.5, 4.0]
    law: gear_ratio
    actuators:
      - {name: shoulder gearbox, kind: rotational, original: 50.0, joints: [shoulder]}
  - name: elbow
    joints: [elbow]
    bounds: [0.5, 4.0]
    law: gear_ratio
    actuators:
      - {name: elbow gearbox, kind: rotational, original: 50.0, joints: [elbow]}
limits:
  shoulder: {torque: 4.0, velocity: 40.0}
  elbow: {torque: 2.0, velocity: 60.0}
pd_gains:
  shoulder: {kp: 60.0, kd: 1.0}
  elbow: {kp: 30.0, kd: 0.5}
