# RH5 at torque limits x 0.5 (the robot of chinup-weak: chinup + design.torque_limit_scale=0.5): the original design (fixed) and EA-CoRL, 3 seeds, quick preset
methods: [fixed, ea-corl]
seeds: 3
tasks:
  - task: chinup
    preset: quick
    overrides: [design.torque_limit_scale=0.5, env.num_threads=1, ppo.update_torch_threads=1]
