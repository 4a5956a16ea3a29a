# The gear-lift validation co-design (eacorl.tasks.gearlift): two arms, one gear factor each, whose best
# factors are known from `eacorl sweep --task gearlift --oracle`. Sized to find them within 10% in a few
# minutes on a 2-core CPU: the zero action (a PD pull towards the target) already ranks the designs like
# the oracle, so a small policy, a short base training and brief adaptations are enough.
design:
  robot: gearlift
  bounds: [0.5, 4.0]
  actuator_model: physical   # armature ~ d^2 and the torque-speed envelope: the trade-off comes from these
cmaes:
  population_size: 8
  parents: 4
  initial_mean: 0.2          # factor 1.2 in both groups: too weak to lift the right payload to the target
  initial_sigma: 0.3
  generations: 12
env:
  num_envs: 128              # N_exp = 16 rollouts per design
  decimation: 4              # 20 ms policy step
  episode_length_s: 1.5      # the lift takes 0.3-0.6 s; the rest is the hold
ppo:
  num_steps_per_env: 24
  learning_rate: 1.0e-3
  entropy_coef: 0.002
  init_noise_std: 0.2        # exploration around the zero action, which is already a good lift
  actor_hidden_dims: [32, 32]
  critic_hidden_dims: [32, 32]
  design_encoder_dims: [16]
  design_latent_dim: 4
codesign:
  base_iterations: 80
  adaptation_iterations: 10
  adaptation_learning_rate: 3.0e-4
