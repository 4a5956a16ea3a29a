# The swing-up pendulum's one design factor: the gear ratio d of its hinge's drive, tau_max = 0.6 d N m,
# qdot_max = 19 / d rad/s (the no-load speed), armature 0.005 d^2 kg m^2 (pendulum.xml: why these figures
# give an interior optimum). The hardware: a 1:50 gearbox at d = 1.
model: pendulum.xml
groups:
  - name: hinge
    joints: [hinge]
    bounds: [0.5, 4.0]
    law: gear_ratio
    actuators:
      - {name: hinge gearbox, kind: rotational, original: 50.0, joints: [hinge]}
limits:
  hinge: {torque: 0.6, velocity: 19.0}
# A stiff PD: 0.1 rad of position error already asks for more than the largest tau_max (2.4 N m), so the
# policy's position target works as a torque command that saturates the drive in either direction.
pd_gains:
  hinge: {kp: 40.0, kd: 0.1}
