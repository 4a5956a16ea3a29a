# The four methods, 6 seeds, on the robot of chinup-weak (RH5 x 0.5); continues suite.yaml's runs in the same folder (started, not finished)
methods: [ea-corl, fixed, pt-ft, random-search]
seeds: 6
tasks:
  - task: chinup
    preset: quick
    overrides: [design.torque_limit_scale=0.5, env.num_threads=1, ppo.update_torch_threads=1]
