# A scaled-down chin-up co-design that finishes on a 2-core CPU in under 20 minutes. Same method and code
# path as `paper`: 10 generations of 8 designs, 32 rollouts per design, a 300-iteration base policy and
# 50 adaptation iterations per generation.
#
# At this budget the original reward (the `paper` preset) only teaches the robot to hang still: its
# regularisation penalties (torque, joint acceleration, limits, ...) make every exploratory pull cost more
# than the chin-up term pays for the height gained. So this preset (docs/concepts/tasks.md, "The presets"):
#   - adds a head-height term (50 per m the head rises above its start height, not in the original): the
#     chin-up term's exp(-d^2) pays only ~12 % more with the head at the bar than 0.23 m under it, and
#     without more slope there the policy pulls to ~0.2 m under the bar and holds instead of swinging over;
#   - weighs the eight regularisation terms at 1/10 of the original (the task terms chin_up,
#     hollow_cylinder and base_position keep theirs); its fitness is therefore not comparable with `paper`;
#   - ramps those penalties in over the base policy's first 200 iterations (penalty curriculum);
#   - explores with larger moves: policy noise 0.5 (std) on targets of 1 rad per unit action.
evolution:
  population_size: 8
  generations: 10
  parents: 4
env:
  num_envs: 256            # N_exp = 32 rollouts per design
ppo:
  actor_hidden_dims: [128, 64]
  critic_hidden_dims: [128, 64]
  num_learning_epochs: 2   # large batches (6144 samples): a third cheaper than 3 epochs (benchmark: 0.67 vs 0.63)
  init_noise_std: 0.5
  update_torch_threads: 0  # the update on every core: ~35 % faster alone; set 1 if other jobs share the cores
codesign:
  fitness: success-then-return   # chin-ups first (success in >= 50 % of a design's episodes), then return
  base_iterations: 300
  adaptation_iterations: 50
  adaptation_learning_rate: 1.0e-4   # 10x the paper's: 50 iterations must be enough to adapt
  pretrain_resample_interval: 25
  penalty_curriculum_iterations: 200
task_cfg:
  action_scale: 1.0
  rewards:
    head_height: 50.0
    joint_regularisation: -0.5
    orientation: -0.5
    torque: -1.0e-6
    joint_acceleration: -1.0e-6
    action_rate: -1.0e-4
    joint_position_limit: -0.2
    joint_velocity_limit: -0.2
    joint_torque_limit: -0.2
