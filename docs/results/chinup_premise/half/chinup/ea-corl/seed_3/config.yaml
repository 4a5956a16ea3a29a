# eacorl run config: every field of the run; it ends with the line below
task: chinup
seed: 3
device: cpu
design:
  robot: rh5
  bounds:
  - 0.5
  - 4.0
  actuator_model: motor
  costs: []
  torque_limit_scale: 0.5
evolution:
  population_size: 8
  parents: 4
  initial_mean: 0.2
  initial_sigma: 0.3
  generations: 10
codesign:
  method: ea-corl
  optimizer: cmaes
  fitness: success-then-return
  fitness_metric: null
  fitness_metric_better: higher
  base_iterations: 300
  adaptation_iterations: 50
  adaptation_learning_rate: 0.0001
  pretrain_resample_interval: 25
  penalty_curriculum_iterations: 200
  fixed_design: null
  objectives:
  - fitness
ppo:
  num_steps_per_env: 24
  learning_rate: 0.001
  schedule: adaptive
  desired_kl: 0.01
  num_learning_epochs: 2
  num_mini_batches: 4
  clip_param: 0.2
  gamma: 0.99
  lam: 0.95
  entropy_coef: 0.005
  value_loss_coef: 1.0
  max_grad_norm: 1.0
  init_noise_std: 0.5
  actor_hidden_dims:
  - 128
  - 64
  critic_hidden_dims:
  - 128
  - 64
  design_encoder_dims:
  - 64
  design_latent_dim: 16
  activation: elu
  empirical_normalization: true
  torch_threads: 1
  update_torch_threads: 1
env:
  num_envs: 256
  num_threads: 1
  decimation: 4
  episode_length_s: 5.0
sim:
  backend: auto
  nconmax: null
  njmax: null
task_cfg:
  grip: constraint
  rewards:
    chin_up: 30.0
    head_height: 50.0
    body_bar_load: -10.0
    hollow_cylinder: -2.0
    base_position: -2.0
    joint_regularisation: -0.5
    orientation: -0.5
    torque: -1.0e-06
    joint_acceleration: -1.0e-06
    action_rate: -0.0001
    joint_position_limit: -0.2
    joint_velocity_limit: -0.2
    joint_torque_limit: -0.2
  goal_above_bar: 0.15
  init_joint_noise: 0.05
  soft_torque_limit: 0.9
  action_scale: 1.0
  velocity_scale: 2.0
  clip_actions: 10.0
  scale_rewards_by_dt: true
  fall_height: 0.3
  hand_off_bar: 0.1
  feet_off_floor: 0.02
  max_body_bar_load: 0.05
  success_range_tolerance: null
  bar_geom: bar
  robot_root_body: pelvis
  hand_bodies:
  - hand_l
  - hand_r
  mirror_pairs:
  - - LLHip3
    - LRHip3
    - 1.0
  - - LLKnee
    - LRKnee
    - 1.0
  - - ALShoulder1
    - ARShoulder1
    - 1.0
  - - ALShoulder2
    - ARShoulder2
    - 1.0
  - - ALShoulder3
    - ARShoulder3
    - 1.0
  - - ALElbow
    - ARElbow
    - 1.0
  - - ALWristPitch
    - ARWristPitch
    - -1.0
  - - ALWristYaw
    - ARWristYaw
    - 1.0
# end of the run config
