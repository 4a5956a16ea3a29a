"""`eacorl inspect MODEL --design-map MAP`: check that a robot is co-designable and show what a design does.

Loads MODEL (MJCF, or URDF MuJoCo loads) with the design map's PD actuators exactly as the environments do,
then prints the design groups, the model's joints and each design joint's default and scaled limits. Any
problem (a missing file, a model MuJoCo rejects, an unknown joint, a joint in two groups) is a DesignError,
which `eacorl` reports in one line with exit code 2.
"""

from __future__ import annotations

import argparse

import mujoco

from eacorl.design.design_map import load_design_map
from eacorl.envs.robot import Robot

_JOINT_TYPES = {
    mujoco.mjtJoint.mjJNT_FREE: "free",
    mujoco.mjtJoint.mjJNT_BALL: "ball",
    mujoco.mjtJoint.mjJNT_SLIDE: "slide",
    mujoco.mjtJoint.mjJNT_HINGE: "hinge",
}


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "inspect",
        help="load a robot model with its design map and print groups, joints, limits",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("model", help="model file (MJCF .xml, or URDF that MuJoCo loads)")
    p.add_argument(
        "--design-map", required=True, help="design map (.yaml) or the name of a shipped robot (rh5)"
    )
    p.add_argument(
        "--design",
        default=None,
        help="factors, one per group in order (e.g. 2,1,1.5,3) or by name (leg=2,...); default: all 1",
    )
    p.add_argument(
        "--physical",
        action="store_true",
        help="physical actuator model: also scale armature (d^2) and add back-EMF damping",
    )
    p.set_defaults(func=inspect)


def inspect(args: argparse.Namespace) -> int:
    design_map = load_design_map(args.design_map, model=args.model, physical_actuators=args.physical)
    robot = Robot(design_map)
    space = design_map.space
    design = space.parse(args.design) if args.design else space.original()
    scaled = space.scaled_limits(design[None], robot.torque, robot.velocity, robot.armature)
    m = robot.model
    print(f"model: {robot.path} (nq={m.nq}, nv={m.nv}, {m.njnt} joints, {m.nu} PD actuators added)")
    print(f"design groups ({space.dim}):")
    for group in space.groups:
        print(
            f"  {group.name}: bounds [{group.lower:g}, {group.upper:g}], law {group.law}, "
            f"joints {', '.join(group.joints)}"
        )
    owner = {joint: group.name for group in space.groups for joint in group.joints}
    print("model joints:")
    for i, name in enumerate(robot.joint_names()):
        kind = _JOINT_TYPES.get(mujoco.mjtJoint(m.jnt_type[i]), "?")
        span = f"[{m.jnt_range[i, 0]:.4g}, {m.jnt_range[i, 1]:.4g}]" if m.jnt_limited[i] else "unlimited"
        print(f"  {name:<16} {kind:<6} {span:<22} {owner.get(name, '-')}")
    print("design: " + ", ".join(f"{k}={v:g}" for k, v in space.as_dict(design).items()))
    header = (
        f"{'joint':<16} {'group':<10} {'kp':>8} {'kd':>7}  {'torque N·m':>20}  {'velocity rad/s':>20}  "
        f"{'armature':>20}  {'back-EMF damping':>16}"
    )
    print(header)
    print("-" * len(header))
    for j, joint in enumerate(space.joints):
        print(
            f"{joint:<16} {owner[joint]:<10} {robot.kp[j]:>8.4g} {robot.kd[j]:>7.4g}  "
            f"{robot.torque[j]:>9.5g} -> {scaled.torque[0, j]:<8.5g}  "
            f"{robot.velocity[j]:>9.5g} -> {scaled.velocity[0, j]:<8.5g}  "
            f"{robot.armature[j]:>9.4g} -> {scaled.armature[0, j]:<8.4g}  "
            f"{scaled.back_emf_damping[0, j]:>16.4g}"
        )
    return 0
