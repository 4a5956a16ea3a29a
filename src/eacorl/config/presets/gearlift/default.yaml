# The gear-lift validation co-design (eacorl.tasks.gearlift): two arms, one gear factor each, whose best
# factors are known from `eacorl sweep --task gearlift --oracle`. Sized to find them within 10% in a few
# minutes on a 2-core CPU.
design:
  robot: gearlift
  bounds: [0.5, 4.0]
  actuator_model: physical   # armature ~ d^2 and the torque-speed envelope: the trade-off comes from these
cmaes:
  population_size: 8
  parents: 4
  initial_mean: 0.2          # factor 1.2 in both groups: too weak to hold either payload
  initial_sigma: 0.3
  generations: 14
env:
  num_envs: 256              # N_exp = 32 rollouts per design
  decimation: 4              # 20 ms policy step
  episode_length_s: 3.0
ppo:
  num_steps_per_env: 24
  learning_rate: 1.0e-3
  entropy_coef: 0.002
  init_noise_std: 0.5
  actor_hidden_dims: [64, 64]
  critic_hidden_dims: [64, 64]
  design_encoder_dims: [16]
  design_latent_dim: 4
codesign:
  base_iterations: 150
  adaptation_iterations: 20
  adaptation_learning_rate: 3.0e-4
