# A scaled-down chin-up co-design that finishes on a 2-core CPU in under 20 minutes. Same method and code
# path as `paper`: 10 generations of 8 designs, 32 rollouts per design, a 300-iteration base policy and
# 50 adaptation iterations per generation.
cmaes:
  population_size: 8
  generations: 10
  parents: 4
env:
  num_envs: 256            # N_exp = 32 rollouts per design
ppo:
  actor_hidden_dims: [128, 64]
  critic_hidden_dims: [128, 64]
  num_learning_epochs: 4   # large batches (6144 samples): four epochs keep the update under the sim's cost
codesign:
  base_iterations: 300
  adaptation_iterations: 50
  adaptation_learning_rate: 1.0e-4   # 10x the paper's: 50 iterations must be enough to adapt
  pretrain_resample_interval: 25
