"""RH5's figures in eacorl's design map and model against the public RH5 and RH5v2 URDFs: prints a markdown
table per design joint of the range, torque limit and speed limit each states, and the total masses.

    python benchmarks/rh5_figures.py URDF_DIR

URDF_DIR holds `rh5.urdf` and `rh5v2.urdf` (ARC-OPT/wbc); eacorl ships neither, so the folder is an argument.
A figure no URDF states (the armature, the PD gains) is printed as "not known".
"""

from __future__ import annotations

import argparse
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import mujoco

from eacorl.design.design_map import load_design_map


def urdf_joints(path: Path) -> dict[str, dict[str, float]]:
    """Every revolute joint's limit attributes (lower, upper, effort, velocity), by joint name."""
    root = ET.parse(path).getroot()
    return {
        joint.get("name"): {k: float(v) for k, v in joint.find("limit").attrib.items()}
        for joint in root.findall("joint")
        if joint.get("type") == "revolute" and joint.find("limit") is not None
    }


def urdf_mass(path: Path) -> float:
    root = ET.parse(path).getroot()
    return sum(float(m.get("value")) for m in root.iterfind("link/inertial/mass"))


def _cell(ours: float, theirs: dict[str, float], key: str) -> str:
    mark = "" if abs(ours - theirs[key]) <= 1e-3 * max(1.0, abs(ours)) else " ≠"
    return f"{theirs[key]:g}{mark}"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("urdf_dir", type=Path, help="folder with rh5.urdf and rh5v2.urdf")
    args = parser.parse_args(argv)
    try:
        v1, v2 = (urdf_joints(args.urdf_dir / name) for name in ("rh5.urdf", "rh5v2.urdf"))
    except (OSError, ET.ParseError) as exc:
        print(f"rh5_figures: {exc}", file=sys.stderr)
        return 2
    design_map = load_design_map("rh5")
    model = mujoco.MjModel.from_xml_path(str(design_map.model_path))
    print("| joint | ours: range, τ, q̇, armature | rh5v2.urdf: range, τ, q̇ | rh5.urdf: range, τ, q̇ |")
    print("| --- | --- | --- | --- |")
    groups = {joint: group.name for group in design_map.space.groups for joint in group.joints}
    for i, name in enumerate(design_map.space.joints):
        joint = model.joint(name)
        lo, hi = joint.range
        torque, velocity = design_map.torque[i], design_map.velocity[i]
        armature = model.dof_armature[joint.dofadr[0]]
        ours = f"[{lo:g}, {hi:g}], {torque:g}, {velocity:g}, {armature:g} (not known)"
        cells = []
        for urdf in (v2, v1):
            theirs = urdf.get(name)
            cells.append(
                "not stated"
                if theirs is None
                else f"[{_cell(lo, theirs, 'lower')}, {_cell(hi, theirs, 'upper')}], "
                f"{_cell(torque, theirs, 'effort')}, {_cell(velocity, theirs, 'velocity')}"
            )
        print(f"| {name} ({groups[name]}) | {ours} | {cells[0]} | {cells[1]} |")
    robot_mass = model.body_subtreemass[model.body("pelvis").id]
    print()
    v1_mass, v2_mass = (urdf_mass(args.urdf_dir / name) for name in ("rh5.urdf", "rh5v2.urdf"))
    print(
        f"Total mass: ours {robot_mass:.2f} kg (the robot, without the bar); rh5.urdf {v1_mass:.2f} kg; "
        f"rh5v2.urdf {v2_mass:.2f} kg (with its stand). ≠: differs from ours; armature: no URDF states it."
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
