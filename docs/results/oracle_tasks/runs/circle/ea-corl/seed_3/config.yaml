task: circle
seed: 3
device: cpu
design:
  robot: circle
  bounds:
  - 0.5
  - 4.0
  actuator_model: motor
  costs: []
  torque_limit_scale: 1.0
evolution:
  population_size: 8
  parents: 4
  initial_mean: 0.2
  initial_sigma: 0.3
  generations: 20
codesign:
  method: ea-corl
  optimizer: cmaes
  fitness: mean-return
  fitness_metric: null
  fitness_metric_better: higher
  base_iterations: 150
  adaptation_iterations: 15
  adaptation_learning_rate: 0.0003
  pretrain_resample_interval: 50
  penalty_curriculum_iterations: 0
  fixed_design: null
  objectives:
  - fitness
ppo:
  num_steps_per_env: 24
  learning_rate: 0.001
  schedule: adaptive
  desired_kl: 0.01
  num_learning_epochs: 5
  num_mini_batches: 4
  clip_param: 0.2
  gamma: 0.99
  lam: 0.95
  entropy_coef: 0.0
  value_loss_coef: 1.0
  max_grad_norm: 1.0
  init_noise_std: 0.3
  actor_hidden_dims:
  - 64
  - 64
  critic_hidden_dims:
  - 64
  - 64
  design_encoder_dims:
  - 16
  design_latent_dim: 4
  activation: elu
  empirical_normalization: true
  torch_threads: 1
  update_torch_threads: 1
env:
  num_envs: 128
  num_threads: 1
  decimation: 10
  episode_length_s: 2.0
sim:
  backend: auto
  nconmax: null
  njmax: null
task_cfg:
  rewards:
    tracking: -1.0
    copper_loss: -0.01
  period: 1.0
  init_joint_noise: 0.02
  action_scale: 1.0
  velocity_scale: 2.0
  clip_actions: 3.0
  success_radius: 0.02
