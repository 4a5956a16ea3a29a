# The chin-up under the range rule (task_cfg.success_range_tolerance=0.01 rad: a step with a design joint more than that beyond its range is no success and pays no chin-up term), the original design, 3 seeds, quick preset
methods: [fixed]
seeds: 3
tasks:
  - task: chinup
    preset: quick
    overrides: [task_cfg.success_range_tolerance=0.01, env.num_threads=1, ppo.update_torch_threads=1]
