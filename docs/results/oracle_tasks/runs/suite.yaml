# Issue 34 item 1, this session's share: EA-CoRL's 10 seeds on the oracle tasks (the shipped oracle suite continues them)
methods: [ea-corl]
seeds: 10
tasks:
  - task: swingup
    overrides: [env.num_threads=1, ppo.update_torch_threads=1]
  - task: circle
    overrides: [env.num_threads=1, ppo.update_torch_threads=1]
