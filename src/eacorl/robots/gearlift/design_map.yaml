# Gear-lift design map: one gear-ratio factor d per arm, in [0.5, 4.0]: tau_max = 2.5 N m * d,
# qdot_max = 12 rad/s / d; with the physical actuator model also armature 0.02 kg m^2 * d^2 and back-EMF
# damping tau_max / qdot_max. Both arms have the same motor and a 1:50 gearbox at d = 1.
# Holding a payload at the 60 deg target needs tau_max(d) >= m g L_com sin 60, i.e. d >= 1.02 (left) and
# 1.70 (right); the optimum lies well above (gearlift.xml explains the trade-off).
model: gearlift.xml
groups:
  - name: left
    joints: [left]
    bounds: [0.5, 4.0]
    law: gear_ratio
    actuators:
      - {name: left gearbox, kind: rotational, original: 50.0, joints: [left]}
  - name: right
    joints: [right]
    bounds: [0.5, 4.0]
    law: gear_ratio
    actuators:
      - {name: right gearbox, kind: rotational, original: 50.0, joints: [right]}
limits:
  left: {torque: 2.5, velocity: 12.0}
  right: {torque: 2.5, velocity: 12.0}
# kp: the drive saturates while the arm is more than tau_max / kp (0.03-0.13 rad) from its position
# target and holds within gravity / kp (0.03-0.06 rad) of it. kd = 6 makes the zero action brake ahead of the
# target (the PD torque turns negative at kd / kp = 80 ms before arrival), close to the oracle's braking.
pd_gains:
  left: {kp: 75.0, kd: 6.0}
  right: {kp: 75.0, kd: 6.0}
