# The CPU benchmark: every method on eight tasks, and each run's best design judged by specialists, fresh
# policies trained on it alone (`verify`: the same budget for every design of a task; the original design's
# are those of the `fixed` runs).
#   with a known optimum (`eacorl sweep --task T --oracle`, so the report gives each run's distance to it):
#     gearlift, gearlift-heavy, whose fitness is the physics alone (a saturated push); swingup and circle,
#     whose optimum only a good controller reaches (the suite `oracle` runs these two alone);
#   without one: the guide's reach task and the strider example (pip install -e examples/reach -e
#     examples/strider), Gymnasium's HalfCheetah (pip install 'eacorl[gymnasium]'), the RH5 chin-up.
# Every run takes 1 thread, so a 2-core machine runs two at once, in this order. A run with its specialists,
# two at a time on a 2-core machine (measured beside test runs, docs/results/benchmark_cpu): gear-lift 2-5
# min, reach 1-2 min, strider 14-20 min; estimated: cheetah 5-10 min, chin-up `quick` 25-30 min; swingup
# and circle 5 min a run alone (8-9 hours for the two, see oracle.yaml); about 24 hours in all, resumable: the same command on the same --out continues where it stopped, and on a copy of
# an `--export` of it on another machine.
methods: [ea-corl, pt-ft, fixed, random-search]
seeds: 10
tasks:
  - task: gearlift
    overrides: [env.num_threads=1]
    verify: {iterations: 60, seeds: 3}     # the base policy's budget
  - task: gearlift-heavy
    overrides: [env.num_threads=1]
    verify: {iterations: 60, seeds: 3}
  - task: swingup
    overrides: [env.num_threads=1, ppo.update_torch_threads=1]
    verify: {iterations: 150, seeds: 3}     # the base policy's budget
  - task: circle
    overrides: [env.num_threads=1, ppo.update_torch_threads=1]
    verify: {iterations: 150, seeds: 3}
  - task: reach
    overrides: [env.num_threads=1]
    verify: {iterations: 100, seeds: 3}
  - task: strider
    overrides: [env.num_threads=1]
    verify: {iterations: 250, seeds: 3}
  - task: cheetah
    overrides: [env.num_threads=1]
    verify: {iterations: 200, seeds: 3}
  - task: chinup
    preset: quick
    seeds: 6
    overrides: [env.num_threads=1, ppo.update_torch_threads=1]
    # 5 specialists a design: the fewest at which one design whose specialists all succeed and another whose
    # specialists succeed once differ by Fisher's exact test (p = 0.048; with 4, p = 0.14), and 5 of 5's
    # Wilson 95 % interval [0.57, 1] excludes a coin flip. The chin-up's success hinges on the training
    # seed (2 specialists decided nothing there: benchmark_cpu, 2026-12-24).
    verify: {iterations: 300, seeds: 5}
