# The oracle benchmark: every method on the two tasks whose best design depends on the control and is known
# independently of RL (`eacorl sweep --task T --oracle`, so the report gives each run's distance to it):
#   swingup: a geared pendulum's fastest swing-up on the motor model, by minimum-time trajectory
#     optimisation (CasADi + IPOPT: pip install 'eacorl[oracle]'); optimum hinge = 1.650 (2.632 s);
#   circle: a two-link arm tracking a circle, least copper loss in closed form (the inertia match);
#     optimum shoulder = 2.019, elbow = 1.324.
# Each run's best design is judged by specialists (`verify`, the same budget for every design of a task).
# Every run takes 1 thread, so a 2-core machine runs two at once. Budget: the tasks' default presets (20
# generations of 8 designs, 150 base + 15 adaptation PPO iterations). One ea-corl run of swingup (2.4 M env
# steps) took 5.0 min alone on an idle 2-core machine (seed 1), and 33 min (seed 0; circle 32 min, 1.6 M
# steps) two at a time beside other jobs (load ~20). Estimated on an idle 2-core machine, two at a time: 80
# runs about 4 hours, their specialists (3 of 150 iterations each) about as much again: 8-9 hours in all.
# Resumable: the same command on the same --out continues where it stopped.
methods: [ea-corl, pt-ft, fixed, random-search]
seeds: 10
tasks:
  - task: swingup
    overrides: [env.num_threads=1, ppo.update_torch_threads=1]
    verify: {iterations: 150, seeds: 3}     # the base policy's budget
  - task: circle
    overrides: [env.num_threads=1, ppo.update_torch_threads=1]
    verify: {iterations: 150, seeds: 3}
