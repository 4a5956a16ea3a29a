# Gear-lift design map: one gear-ratio factor d per group, in [0.5, 4.0], scaling both of its joints:
# tau_max = tau0 * d, qdot_max = qdot0 / d; with the physical actuator model also armature * d^2 and
# back-EMF damping tau_max / qdot_max (the no-load speed is qdot0 / d). Lift motors: 2 N m, 40 rad/s, so
# the lift reaches its stop only for d >= d_tau = m g L / 2 N m = 1.50 (left) and 2.61 (right). Swing
# motors: 2 N m, 8 rad/s, so the 3 rad swing takes about 3 d / 8 s. The optimum sits just above d_tau
# (gearlift.xml explains the trade-off).
model: gearlift.xml
groups:
  - name: left
    joints: [left_lift, left_swing]
    bounds: [0.5, 4.0]
    law: gear_ratio
    actuators:
      - {name: left gearboxes, kind: rotational, original: 50.0, joints: [left_lift, left_swing]}
  - name: right
    joints: [right_lift, right_swing]
    bounds: [0.5, 4.0]
    law: gear_ratio
    actuators:
      - {name: right gearboxes, kind: rotational, original: 50.0, joints: [right_lift, right_swing]}
limits:
  left_lift: {torque: 2.0, velocity: 40.0}
  left_swing: {torque: 2.0, velocity: 8.0}
  right_lift: {torque: 2.0, velocity: 40.0}
  right_swing: {torque: 2.0, velocity: 8.0}
# The home position target lies 0.3 rad past each stop: kp * 0.3 = 90 N m exceeds the largest tau_max (8 N m)
# plus the kd braking at any reachable speed, so the zero action saturates the drive all the way into the
# stop. kd is small because braking is never wanted: the stops end every motion.
pd_gains:
  left_lift: {kp: 300.0, kd: 0.2}
  left_swing: {kp: 300.0, kd: 0.2}
  right_lift: {kp: 300.0, kd: 0.2}
  right_swing: {kp: 300.0, kd: 0.2}
