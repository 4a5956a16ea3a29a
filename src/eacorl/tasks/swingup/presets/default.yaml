# The geared pendulum swing-up co-design (eacorl.tasks.swingup): one gear factor, whose fastest swing-up is
# known from `eacorl sweep --task swingup --oracle`. Sized for a few minutes on a 2-core CPU.
design:
  bounds: [0.5, 4.0]
  actuator_model: motor       # the oracle models this one: torque-speed line and reflected rotor inertia
evolution:
  population_size: 8
  parents: 4
  initial_sigma: 0.3
  generations: 20
env:
  num_envs: 128              # 16 rollouts per design
  decimation: 10             # 20 ms policy step (2 ms physics)
  episode_length_s: 5.0      # the fastest swing-up takes about 3 s
ppo:
  num_steps_per_env: 32
  learning_rate: 1.0e-3
  entropy_coef: 0.005
  init_noise_std: 1.0
  actor_hidden_dims: [64, 64]
  critic_hidden_dims: [64, 64]
  design_encoder_dims: [16]
  design_latent_dim: 4
codesign:
  base_iterations: 150
  adaptation_iterations: 15
  adaptation_learning_rate: 3.0e-4
