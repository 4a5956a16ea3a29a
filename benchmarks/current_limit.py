"""Why the `motor` drive has no current limit: RH5's knees at a leg factor d, their position target switched
between home +- 1 rad, with and without a force range of +-tau_max(d) on the drive, and under `limits`.

    python benchmarks/current_limit.py [--factor 4] [--seconds 4]

The robot hangs from the bar by the chin-up model's grip; every other joint holds its home pose. Prints,
per variant, the knees' speed as a multiple of qdot_max(d): its peak over every physics step, its peak over
the steps but the first after each switch of the target, and the share of steps above 1.1 qdot_max(d); and
the drive's peak torque (the actuator force) as a multiple of tau_max(d). docs/concepts/actuators.md quotes
these figures.
"""

from __future__ import annotations

import argparse

import mujoco
import numpy as np

from eacorl.design.design_map import design_map_for
from eacorl.envs.robot import Robot

KNEES = ("LLKnee", "LRKnee")


def measure(actuator_model: str, factor: float, seconds: float, force_range: bool) -> dict[str, float]:
    design_map = design_map_for("rh5", None, actuator_model)
    robot = Robot(design_map)
    space = robot.space
    design = space.original().copy()
    design[space.names.index("leg")] = factor
    limits = space.scaled_limits(design[None], robot.torque, robot.velocity, robot.armature)
    model = robot.design_model(design)
    robot.write_limits(model, limits, 0)
    knees = np.array([space.joints.index(name) for name in KNEES])
    acts = robot.actuator_ids[knees]
    if force_range:
        model.actuator_forcelimited[acts] = 1
        model.actuator_forcerange[acts] = np.stack([-limits.torque[0, knees], limits.torque[0, knees]], 1)
    data = mujoco.MjData(model)
    mujoco.mj_setConst(model, data)
    data.qpos[:] = robot.home_qpos
    mujoco.mj_forward(model, data)
    dofs, qd_max, tau_max = robot.dof_adr[knees], limits.velocity[0, knees], limits.torque[0, knees]
    switch = round(0.5 / model.opt.timestep)
    speeds, torques = [], []
    for step in range(round(seconds / model.opt.timestep)):
        sign = 1.0 if (step // switch) % 2 == 0 else -1.0
        q_target = robot.home_q.copy()
        q_target[knees] += sign
        data.ctrl[:] = robot.control(q_target, np.zeros_like(q_target))
        mujoco.mj_step(model, data)
        if not np.all(np.isfinite(data.qvel)):
            raise SystemExit(f"{actuator_model}: the simulation diverged at t = {data.time:.3f} s")
        speeds.append(np.max(np.abs(data.qvel[dofs]) / qd_max))
        torques.append(np.max(np.abs(data.actuator_force[acts]) / tau_max))
    speed = np.array(speeds)
    after_first = np.arange(len(speed)) % switch != 0
    return {
        "peak": float(speed.max()),
        "peak_after_first": float(speed[after_first].max()),
        "above": float(np.mean(speed > 1.1)),
        "torque": float(max(torques)),
    }


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--factor", type=float, default=4.0, help="the leg group's factor d")
    parser.add_argument("--seconds", type=float, default=4.0)
    args = parser.parse_args()
    print(f"mujoco {mujoco.__version__}; leg factor d = {args.factor:g}; target home +- 1 rad, 0.5 s each")
    variants = (
        ("motor", False, "motor (dcmotor, no current limit)"),
        ("motor", True, "motor with a force range of +-tau_max(d)"),
        ("limits", False, "limits (clipped PD)"),
    )
    for model_name, force_range, label in variants:
        m = measure(model_name, args.factor, args.seconds, force_range)
        print(
            f"{label}: knee speed peak {m['peak']:.2f} x qdot_max(d), {m['peak_after_first']:.2f} x but the "
            f"first step after each switch, {m['above']:.1%} of steps above 1.1 x; "
            f"peak drive torque {m['torque']:.2f} x tau_max(d)"
        )


if __name__ == "__main__":
    main()
