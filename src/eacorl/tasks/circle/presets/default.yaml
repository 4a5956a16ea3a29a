# Circle tracking (eacorl.tasks.circle): one gear factor per arm joint, whose least-loss values are known
# in closed form (`eacorl sweep --task circle --oracle`). Sized for a few minutes on a 2-core CPU.
design:
  bounds: [0.5, 4.0]
  actuator_model: motor       # the oracle's loss is the dcmotor's copper loss, with its rotor
evolution:
  population_size: 8
  parents: 4
  initial_sigma: 0.3
  generations: 20
env:
  num_envs: 128              # 16 rollouts per design
  decimation: 10             # 20 ms policy step (2 ms physics)
  episode_length_s: 2.0      # two turns of the circle
ppo:
  num_steps_per_env: 24
  learning_rate: 1.0e-3
  entropy_coef: 0.0
  init_noise_std: 0.3
  actor_hidden_dims: [64, 64]
  critic_hidden_dims: [64, 64]
  design_encoder_dims: [16]
  design_latent_dim: 4
codesign:
  base_iterations: 150
  adaptation_iterations: 15
  adaptation_learning_rate: 3.0e-4
