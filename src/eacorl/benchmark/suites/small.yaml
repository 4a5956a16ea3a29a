# A small benchmark for one session on a 2-core machine: every method on the two gear-lift tasks (each with
# a known optimum), 6 seeds (the fewest at which a Mann-Whitney test of 6 pairs can pass Holm's correction:
# smallest p 0.0022, times 6), half the default preset's generations. Each run takes 1 thread, two at once;
# 48 runs. A run took 3.6 min (66 s of CPU) on a 2-core machine busy with other jobs: about 30-40 min in
# all on an idle one.
methods: [ea-corl, pt-ft, fixed, random-search]
seeds: 6
tasks:
  - task: gearlift
    overrides: [env.num_threads=1, evolution.generations=20]
  - task: gearlift-heavy
    overrides: [env.num_threads=1, evolution.generations=20]
