# The original design with its speed limits enforced by damping (design.actuator_model=physical), 3 seeds, quick preset
methods: [fixed]
seeds: 3
tasks:
  - task: chinup
    preset: quick
    overrides: [design.actuator_model=physical, env.num_threads=1, ppo.update_torch_threads=1]
