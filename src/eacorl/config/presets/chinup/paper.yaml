# The original study's hyper-parameters (SPEC.md section 1), exactly. Runs the same code path as `quick`;
# on a 2-core CPU it takes far longer than the original's four days on one GPU.
design:
  bounds: [0.5, 4.0]
  # actuator_model is the default, motor: a joint cannot outrun qdot_max(d) in the physics
  # (docs/concepts/actuators.md). The original's literal reading: design.actuator_model=limits.
evolution:
  population_size: 50      # N_pop
  generations: 50          # N_evol
  initial_mean: 0.2        # theta0 (normalised: factor 1.2)
  initial_sigma: 0.3       # sigma0 (normalised)
  parents: 10              # CMA_mu
env:
  num_envs: 4000           # N_env, so N_exp = 80
codesign:
  fitness: mean-return          # J_pop = -mean return
  adaptation_iterations: 2500   # N_train
  base_iterations: 5000
  adaptation_learning_rate: 1.0e-5
