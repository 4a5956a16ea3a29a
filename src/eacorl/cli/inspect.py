"""`eacorl inspect MODEL --design-map MAP`: check that a robot is co-designable and show what a design does.

Loads MODEL (MJCF, or URDF MuJoCo loads) with the design map's actuators exactly as the environments do,
then prints every change eacorl makes to the model (actuators added, replaced, used or kept; sensors added,
retargeted or kept), the design groups and their laws, the model's joints, each design joint's default and
scaled limits, and the design's hardware values with the model MuJoCo builds for it. Any problem (a missing
file, a model MuJoCo rejects, an unknown joint or body, a joint in two groups, a design that does not
compile) is a DesignError, which `eacorl` reports in one line with exit code 2.
"""

from __future__ import annotations

import argparse
import dataclasses
from collections import Counter
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from eacorl.design.actuators import ACTUATOR_MODELS, DEFAULT_ACTUATOR_MODEL
from eacorl.design.body_laws import LinkLengthLaw, joint_to_joint
from eacorl.design.design_map import load_design_map
from eacorl.design.hardware import hardware_values

if TYPE_CHECKING:  # the command line starts without torch, which Robot imports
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
        "--actuator-model",
        default=DEFAULT_ACTUATOR_MODEL,
        choices=list(ACTUATOR_MODELS),
        help="how the limits act, as design.actuator_model (default: %(default)s)",
    )
    p.add_argument(
        "--torque-limit-scale",
        type=float,
        default=1.0,
        help="every default torque limit times this, as design.torque_limit_scale (chinup-weak: 0.5)",
    )
    p.set_defaults(func=inspect)


def inspect(args: argparse.Namespace) -> int:
    from eacorl.envs.robot import Robot

    design_map = dataclasses.replace(
        load_design_map(args.design_map, model=args.model, actuator_model=args.actuator_model),
        torque_limit_scale=args.torque_limit_scale,
    )
    robot = Robot(design_map)
    space = design_map.space
    design = space.parse(args.design) if args.design else space.original()
    scaled = space.scaled_limits(design[None], robot.torque, robot.velocity, robot.armature)
    m = robot.model
    counts = Counter(change.action for change in robot.changes)
    summary = ", ".join(f"{n} {action}" for action, n in counts.items() if action.startswith("actuator"))
    print(f"model: {robot.path} (nq={m.nq}, nv={m.nv}, {m.njnt} joints, nu={m.nu}: {summary})")
    print(f"model_actuators: {design_map.model_actuators}; changes to the model:")
    for change in robot.changes:
        print(f"  {change}")
    print(f"design groups ({space.dim}):")
    for group in space.groups:
        print(
            f"  {group.name}: bounds [{group.lower:g}, {group.upper:g}], law {group.law}, "
            f"{group.design_law.targets.value} {', '.join(group.targets)}"
        )
    for law in dict.fromkeys(g.design_law for g in space.groups):
        print(f"  law {law.name}: {law.meaning}")
    # The group that scales each design joint's drive, and every group acting on any joint.
    owner = dict(
        zip(space.joints, [space.names[g] if g >= 0 else "(fixed)" for g in space.joint_group], strict=True)
    )
    acting: dict[str, list[str]] = {}
    for group in space.groups:
        for joint in group.joints:
            acting.setdefault(joint, []).append(group.name)
    for joint in space.fixed_joints:
        acting.setdefault(joint, []).append("(fixed)")
    print("model joints:")
    for i, name in enumerate(robot.joint_names()):
        kind = _JOINT_TYPES.get(mujoco.mjtJoint(m.jnt_type[i]), "?")
        span = f"[{m.jnt_range[i, 0]:.4g}, {m.jnt_range[i, 1]:.4g}]" if m.jnt_limited[i] else "unlimited"
        print(f"  {name:<16} {kind:<6} {span:<22} {', '.join(acting.get(name, ['-']))}")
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
    values = hardware_values(space, design)
    print("hardware:" if values else "hardware: none named in the design map")
    for value in values:
        print(
            f"  {value.actuator} ({value.group}, {value.law}): {value.format(value.original)} -> "
            f"{value.format(value.designed)}  [{value.unit}]"
        )
    _print_design_model(robot, design)
    return 0


def _print_design_model(robot: Robot, design: np.ndarray) -> None:
    """What MuJoCo builds for the design, against factor 1, where a model law changes it."""
    if not robot.space.model_groups:
        return
    model = robot.design_model(design)
    if robot.needs_set_const:
        mujoco.mj_setConst(model, mujoco.MjData(model))
    base = robot.model
    how = "compiled for the design" if robot.compiles_per_design else "fields written"
    total = f"{base.body_subtreemass[0]:.5g} -> {model.body_subtreemass[0]:.5g} kg"
    print(f"the design's model ({how}): total mass {total}")
    for _, group in robot.space.model_groups:
        for name in group.bodies:
            b = base.body(name).id
            length = ""
            before = joint_to_joint(base, name) if isinstance(group.design_law, LinkLengthLaw) else None
            if before is not None:  # a leaf has no child joint: its length is its hardware value's
                length = f", joint to joint {before:.5g} -> {joint_to_joint(model, name):.5g} m"
            print(f"  body {name}: mass {base.body_mass[b]:.5g} -> {model.body_mass[b]:.5g} kg{length}")
        for name in group.joints:
            jid = base.joint(name).id
            print(
                f"  joint {name}: stiffness {base.jnt_stiffness[jid]:.5g} -> {model.jnt_stiffness[jid]:.5g}"
            )
