# Issue 34 item 4, this session's share: the four methods on chinup-weak (RH5's torque limits x 0.6), 3 seeds, quick preset, no specialists
methods: [ea-corl, pt-ft, fixed, random-search]
seeds: 3
tasks:
  - task: chinup-weak
    preset: quick
    overrides: [env.num_threads=1, ppo.update_torch_threads=1]
