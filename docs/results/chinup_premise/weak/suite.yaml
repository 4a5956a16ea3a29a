# The four methods on chinup-weak at RH5's torque limits x 0.6 (the task's scale in eacorl 0.2.0, now 0.5: the override keeps 0.6), 3 seeds, quick preset, no specialists
methods: [ea-corl, pt-ft, fixed, random-search]
seeds: 3
tasks:
  - task: chinup-weak
    preset: quick
    overrides: [design.torque_limit_scale=0.6, env.num_threads=1, ppo.update_torch_threads=1]
