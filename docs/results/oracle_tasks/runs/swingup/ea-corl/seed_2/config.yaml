task: swingup
seed: 2
device: cpu
design:
  robot: swingup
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
  num_steps_per_env: 32
  learning_rate: 0.001
  schedule: adaptive
  desired_kl: 0.01
  num_learning_epochs: 5
  num_mini_batches: 4
  clip_param: 0.2
  gamma: 0.99
  lam: 0.95
  entropy_coef: 0.005
  value_loss_coef: 1.0
  max_grad_norm: 1.0
  init_noise_std: 1.0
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
  episode_length_s: 5.0
sim:
  backend: auto
  nconmax: null
  njmax: null
task_cfg:
  rewards:
    upright: 1.0
    energy: 0.5
  init_joint_noise: 0.05
  action_scale: 1.0
  velocity_scale: 1.0
  clip_actions: 5.0
  success_angle: 0.2
  success_speed: 1.0
  oracle_intervals: 100
  oracle_max_time: 10.0
