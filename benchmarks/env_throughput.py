"""Throughput of the batched RH5 chin-up environment; every figure on its own line as `name: value`.

- raw_physics_steps_per_s: the grip model (with the env's PD actuators) stepped by mujoco.rollout on all
  cores and nothing else: one rollout call per `--raw-chunk` physics steps from the last state, holding the
  home pose.
- env_physics_steps_per_s / env_policy_steps_per_s: the full CodesignVecEnv step (actions -> PD targets ->
  `decimation` physics substeps -> observations -> rewards -> resets) with `--designs` designs, random
  actions (the policy network is not timed).
- env_vs_raw_ratio = env / raw physics steps per second (target >= 0.75).
- grip_vs_ring_cost_ratio = time per physics step of the grip model / the collision-ring model (median of
  `--rounds` interleaved timings), both
  driven by the same control sequence (an arm pull about home) from the same start states: the WHOLE
  step, robot included (target <= 0.5).
- grip_vs_ring_marginal_cost_ratio = (t_grip - t_nograsp) / (t_ring - t_nograsp): the cost of the grip
  alone vs the ring alone, with t_nograsp the ring model with its ring geoms made non-colliding (the same
  robot with no hand-bar interaction at all). Printed because the robot's own dynamics are most of a step,
  so the whole-step ratio cannot show the grip's saving by itself.
"""

from __future__ import annotations

import argparse
import os
import time
from collections.abc import Callable

import mujoco
import mujoco.rollout
import numpy as np
import torch

from eacorl.config.schema import CmaesCfg, EnvCfg, RunCfg
from eacorl.design.design_map import design_map_for
from eacorl.envs.robot import Robot, load_spec
from eacorl.tasks.chinup.env import RING_MODEL, make_env
from eacorl.tasks.chinup.task import SITES


def raw_physics(robot: Robot, num_envs: int, total_steps: int, chunk: int, nthread: int) -> float:
    m = robot.model
    runner = mujoco.rollout.Rollout(nthread=nthread)
    data = [mujoco.MjData(m) for _ in range(nthread)]
    nstate = mujoco.mj_stateSize(m, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    state = np.zeros((num_envs, nstate))
    state[:, 1 : 1 + m.nq] = robot.home_qpos
    control = np.tile(robot.control(robot.home_q, np.zeros_like(robot.home_q)), (num_envs, chunk, 1))
    out = np.empty((num_envs, chunk, nstate))
    sensors = np.empty((num_envs, chunk, m.nsensordata))
    models = [m] * num_envs
    calls = max(1, total_steps // chunk)
    # Warm-up: the first calls of a process run markedly slower (thread pool, caches), measured ~35 %.
    runner.rollout(models, data, state, control, skip_checks=True, nstep=chunk, state=out, sensordata=sensors)
    start = time.perf_counter()
    for _ in range(calls):
        runner.rollout(
            models, data, state, control, skip_checks=True, nstep=chunk, state=out, sensordata=sensors
        )
        state[:] = out[:, -1]
    return num_envs * chunk * calls / (time.perf_counter() - start)


def env_throughput(args: argparse.Namespace) -> Callable[[], float]:
    """A timer of the full environment: each call returns policy steps/s over `args.steps` steps."""
    cfg = RunCfg(
        env=EnvCfg(num_envs=args.num_envs, num_threads=args.threads),
        cmaes=CmaesCfg(population_size=args.designs, parents=1),
    )
    env = make_env(cfg, design_map_for("rh5", (0.5, 4.0), "limits"))
    rng = np.random.default_rng(0)
    env.set_designs(env.sim.robot.space.sample_uniform(rng, args.designs))
    actions = torch.from_numpy(
        rng.normal(0.0, 0.3, (args.steps, args.num_envs, env.num_actions)).astype(np.float32)
    )
    env.step(actions[0])  # warm-up

    def policy_steps_per_s() -> float:
        start = time.perf_counter()
        for t in range(args.steps):
            env.step(actions[t])
        return args.num_envs * args.steps / (time.perf_counter() - start)

    return policy_steps_per_s


def time_per_step(robot: Robot, num_envs: int, nstep: int, nthread: int) -> float:
    """Seconds per physics step under an open-loop elbow/shoulder pull about home (one rollout call)."""
    m = robot.model
    runner = mujoco.rollout.Rollout(nthread=nthread)
    data = [mujoco.MjData(m) for _ in range(nthread)]
    state = np.zeros((num_envs, mujoco.mj_stateSize(m, mujoco.mjtState.mjSTATE_FULLPHYSICS)))
    state[:, 1 : 1 + m.nq] = robot.home_qpos
    joints = robot.space.joints
    phase = np.sin(np.linspace(0.0, np.pi, nstep))[:, None]
    q_target = np.tile(robot.home_q, (nstep, 1))
    for name, amplitude in (("ALElbow", -1.0), ("ARElbow", -1.0), ("ALShoulder1", 0.4), ("ARShoulder1", 0.4)):
        q_target[:, joints.index(name)] += amplitude * phase[:, 0]
    control = np.broadcast_to(
        robot.control(q_target, np.zeros_like(q_target)), (num_envs, nstep, m.nu)
    ).copy()
    start = time.perf_counter()
    runner.rollout([m] * num_envs, data, state, control)
    return (time.perf_counter() - start) / (num_envs * nstep)


def nograsp_robot(ring: Robot) -> Robot:
    """The ring model with its ring geoms non-colliding: no hand-bar interaction at all."""
    spec = load_spec(ring.path)
    for geom in spec.geoms:
        if geom.classname.name == "ring":
            geom.contype = 0
            geom.conaffinity = 0
    path = ring.path.with_name(".nograsp_benchmark.xml")
    path.write_text(spec.to_xml())
    try:
        return Robot(ring.design_map, path, sites=SITES)
    finally:
        path.unlink()


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--num-envs", type=int, default=1024)
    parser.add_argument("--designs", type=int, default=8, help="population size (designs in the env)")
    parser.add_argument("--steps", type=int, default=60, help="policy steps of the env measurement")
    parser.add_argument("--raw-chunk", type=int, default=40, help="physics steps per raw rollout call")
    parser.add_argument(
        "--grip-steps", type=int, default=100, help="physics steps of the grip/ring comparison"
    )
    parser.add_argument(
        "--rounds", type=int, default=7, help="interleaved timing rounds; medians are printed"
    )
    parser.add_argument("--threads", type=int, default=0, help="rollout threads; 0 = every core")
    args = parser.parse_args()
    nthread = args.threads or os.cpu_count() or 1

    design_map = design_map_for("rh5", (0.5, 4.0), "limits")
    grip = Robot(design_map, sites=SITES)
    decimation = EnvCfg().decimation
    print(f"cores: {nthread}")
    print(f"num_envs: {args.num_envs}")
    print(f"designs: {args.designs}")
    env_policy_steps_per_s = env_throughput(args)
    # Timings drift by 10-20 % between seconds here: raw and env are timed in interleaved rounds, the
    # grip/ring/no-grasp models below likewise, and every figure is a median over the rounds (ratios:
    # of per-round ratios, both measured at the same moment).
    raw, env_policy = np.array(
        [
            (
                raw_physics(grip, args.num_envs, args.steps * decimation, args.raw_chunk, nthread),
                env_policy_steps_per_s(),
            )
            for _ in range(args.rounds)
        ]
    ).T
    env_physics = env_policy * decimation
    print(f"raw_physics_steps_per_s: {np.median(raw):.0f}")
    print(f"env_physics_steps_per_s: {np.median(env_physics):.0f}")
    print(f"env_policy_steps_per_s: {np.median(env_policy):.0f}")
    print(f"env_vs_raw_ratio: {np.median(env_physics / raw):.3f}")

    ring = Robot(design_map, design_map.model_path.with_name(RING_MODEL), sites=SITES)
    models = {"grip": grip, "ring": ring, "nograsp": nograsp_robot(ring)}
    for model in models.values():  # warm-up: a process's first rollout calls run markedly slower
        time_per_step(model, args.num_envs, args.grip_steps, nthread)
    rounds = np.array(
        [
            [time_per_step(model, args.num_envs, args.grip_steps, nthread) for model in models.values()]
            for _ in range(args.rounds)
        ]
    )
    t_grip, t_ring, t_none = rounds.T
    for name, times in zip(models, rounds.T, strict=True):
        print(f"{name}_us_per_step: {np.median(times) * 1e6 * nthread:.2f}")
    print(f"grip_vs_ring_cost_ratio: {np.median(t_grip / t_ring):.3f}")
    print(f"grip_vs_ring_marginal_cost_ratio: {np.median((t_grip - t_none) / (t_ring - t_none)):.3f}")


if __name__ == "__main__":
    main()
