# A scaled-down chin-up co-design that finishes on a 2-core CPU. Same method and code path as `paper`.
cmaes:
  population_size: 8
  generations: 8
  parents: 4
env:
  num_envs: 64             # N_exp = 8 rollouts per design
ppo:
  actor_hidden_dims: [128, 64]
  critic_hidden_dims: [128, 64]
codesign:
  base_iterations: 150
  adaptation_iterations: 20
  adaptation_learning_rate: 1.0e-4
  pretrain_resample_interval: 10
