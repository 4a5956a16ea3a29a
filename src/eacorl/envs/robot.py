"""A robot: a model file MuJoCo loads (MJCF or URDF) plus its design map, compiled with PD actuators.

Nothing here is specific to a robot. Each design joint gets exactly one actuator in eacorl's PD form, the
model's own converted in place or eacorl's added (the design map's `model_actuators`, see
eacorl.design.actuators), so that PD torques are computed and clipped inside MuJoCo at every physics
substep (not once per policy step in Python):

    force = clip(kp u - kp q - kd qd, -tau_max, tau_max),   u = q* + (kd / kp) qd*

which is kp (q* - q) + kd (qd* - qd) for a position target q* and a velocity target qd*, as one control u.
`Robot.control` turns targets into the whole control vector: u on the design joints' actuators
(`actuator_ids`), the home keyframe's control (else 0) on any other actuator of the model.

With the `motor` actuator model (the default; eacorl.design.actuators.ActuatorModel) the PD actuator of
every joint an actuator law scales becomes a drive with a voltage limit, MuJoCo's dcmotor, with the same
PD and control u; joints in no group keep the PD form.

A design's model (`design_model`) applies the design map's model laws: fields written into a copy of the
compiled model (mass, stiffness), or, where geometry changes (link_length), the robot's MjSpec edited and
compiled for that design. A simulator writes each design's actuator figures into it (`write_limits`).
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from pathlib import Path

import mujoco
import numpy as np

from eacorl.design.actuators import (
    ModelChange,
    actuator_mode,
    get_actuator_model,
    implicit_integrator,
    motor_constants,
)
from eacorl.design.design_map import DesignMap
from eacorl.design.design_space import DesignError
from eacorl.design.laws import ModelEdit, ScaledLimits
from eacorl.design.model_file import bake_total_mass, compile_spec, load_spec
from eacorl.envs.task import ContactSensor

__all__ = ["Robot", "load_spec"]  # load_spec: where scripts have always found it

_ACTUATED_JOINTS = (mujoco.mjtJoint.mjJNT_HINGE, mujoco.mjtJoint.mjJNT_SLIDE)


class Robot:
    """The compiled model of a design map, with the index arrays of its design joints and task sites.

    Per-joint arrays are in the order of `design_map.space.joints`. `changes` lists every change made to
    the model file's model (actuators added, replaced, used, kept; sensors added, retargeted, kept).
    """

    def __init__(
        self,
        design_map: DesignMap,
        model_path: Path | str | None = None,
        sites: Sequence[str] = (),
        home_key: str = "home",
        contact_sensors: Sequence[ContactSensor] = (),
    ) -> None:
        self.design_map = design_map
        self.space = design_map.space
        self.path = Path(model_path) if model_path is not None else design_map.model_path
        where = f"model file '{self.path}'"
        spec = load_spec(self.path)
        total_mass = bake_total_mass(spec)
        joints = self.space.joints
        self._check_joints(spec, joints)
        self.actuator_model = get_actuator_model(design_map.actuator_model, f"design map '{design_map.path}'")
        # Motor drives on the joints an actuator law scales (fixed joints: no law models their drive).
        self.motor_drives = self.actuator_model.voltage_limited & (self.space.joint_group >= 0)
        scale = design_map.torque_limit_scale
        installed = actuator_mode(design_map.model_actuators, f"design map '{design_map.path}'").install(
            spec,
            joints,
            design_map.torque * scale,  # NaN (the model's actuator gives it) stays NaN
            design_map.kp,
            design_map.kd,
            np.where(self.motor_drives, design_map.velocity, np.nan),
            where,
        )
        changes = list(installed.changes)
        if self.motor_drives.any():
            changes += implicit_integrator(spec)
        if total_mass is not None:
            changes.append(
                ModelChange(
                    "masses scaled", f"to the compiler's settotalmass {total_mass:g} kg, once, in the model"
                )
            )
        changes += [
            ModelChange(
                "sensor kept", f"'{s.name}' ({mujoco.mjtSensor(s.type).name.removeprefix('mjSENS_').lower()})"
            )
            for s in spec.sensors
        ]
        known_sites = [s.name for s in spec.sites]
        for site in sites:
            if site not in known_sites:
                raise DesignError(
                    f"model '{self.path}' has no site '{site}'; its sites: {', '.join(known_sites)}"
                )
            spec.add_sensor(
                name=f"eacorl_pos_{site}",
                type=mujoco.mjtSensor.mjSENS_FRAMEPOS,
                objtype=mujoco.mjtObj.mjOBJ_SITE,
                objname=site,
            )
            changes.append(ModelChange("sensor added", f"'eacorl_pos_{site}' (position of site {site})"))
        for sensor in contact_sensors:
            self._add_contact_sensor(spec, sensor)
            changes.append(ModelChange("sensor added", f"'eacorl_contact_{sensor.name}' (net contact force)"))
        self.model = compile_spec(spec, where)
        # With design_map.stop_sensors, each limited design joint's stop torque (the joint-limit constraint's
        # force), for the actuator demand of playback: which joints lean on their stops. Only a compiled model
        # says which joints are limited (a range may come from a default class or autolimits), and MuJoCo
        # refuses the sensor on any other joint.
        limited_joints = [
            j for j in joints if design_map.stop_sensors and self.model.jnt_limited[self.model.joint(j).id]
        ]
        for joint in limited_joints:
            spec.add_sensor(
                name=f"eacorl_limit_{joint}",
                type=mujoco.mjtSensor.mjSENS_JOINTLIMITFRC,
                objtype=mujoco.mjtObj.mjOBJ_JOINT,
                objname=joint,
            )
        if limited_joints:
            changes.append(
                ModelChange(
                    "sensor added",
                    f"'eacorl_limit_<joint>' (joint limit force) on the {len(limited_joints)} limited "
                    "design joints",
                )
            )
            self.model = compile_spec(spec, where)
        self.changes = tuple(changes)
        # The env reads its own sensors by address; sensors the model file defines stay as they are.
        sensor_adr = {
            self.model.sensor(i).name: int(self.model.sensor_adr[i]) for i in range(self.model.nsensor)
        }
        self.site_sensor_adr = np.array([sensor_adr[f"eacorl_pos_{s}"] for s in sites], dtype=int)
        self.contact_sensor_adr = np.array(
            [sensor_adr[f"eacorl_contact_{c.name}"] for c in contact_sensors], dtype=int
        )
        self.contact_sensors = tuple(contact_sensors)
        # [J] sensor data address of each design joint's stop torque; -1 for a joint without a range (all of
        # them without design_map.stop_sensors).
        self.limit_sensor_adr = np.array([sensor_adr.get(f"eacorl_limit_{j}", -1) for j in joints], dtype=int)
        m = self.model
        joint_ids = np.array([mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in joints])
        self.sites = tuple(sites)
        self.qpos_adr = m.jnt_qposadr[joint_ids].copy()
        self.dof_adr = m.jnt_dofadr[joint_ids].copy()
        self.actuator_ids = np.array([act.id for act in installed.actuators], dtype=int)
        self.site_ids = np.array(
            [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, s) for s in sites], dtype=int
        )
        # Joints without a range get infinite bounds, so target clipping and the limit term ignore them.
        limited = m.jnt_limited[joint_ids].astype(bool)
        self.q_range = np.where(limited[:, None], m.jnt_range[joint_ids], [-np.inf, np.inf])
        self.kp = installed.kp
        self.kd = installed.kd
        # A figure the model's actuator gave is scaled here; every simulator writes each design's limits,
        # tau_max(d) from this, into its model (write_limits), so the unscaled one installed never acts.
        self.torque = np.where(np.isnan(design_map.torque), installed.torque * scale, installed.torque)
        self.velocity = design_map.velocity
        # Armature and passive damping at factor 1 are the model file's (the design map does not repeat them).
        self.armature = m.dof_armature[self.dof_adr].copy()
        self.damping = m.dof_damping[self.dof_adr].copy()
        key = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_KEY, home_key)
        self.home_qpos = (m.key_qpos[key] if key >= 0 else m.qpos0).copy()
        self.home_q = self.home_qpos[self.qpos_adr]
        # The control of the model's other actuators (the design joints' is overwritten by `control`).
        self.ctrl0 = (m.key_ctrl[key] if key >= 0 else np.zeros(m.nu)).copy()
        self.timestep = float(m.opt.timestep)
        self._spec = spec
        self._edits: list[tuple[int, ModelEdit]] = [
            (gi, group.design_law.prepare(group, spec, m, f"{where}, group '{group.name}'"))
            for gi, group in self.space.model_groups
        ]
        self.compiles_per_design = any(edit.compiles for _, edit in self._edits)
        self.needs_set_const = any(edit.set_const for _, edit in self._edits)

    def design_model(self, design: np.ndarray) -> mujoco.MjModel:
        """A new model of `design` ([G] factors) with every model law applied (not the actuator limits).

        Built from the robot's own spec and model alone, so a design gives the same model whatever other
        designs are built beside it. The caller runs mj_setConst where `needs_set_const` (once, after
        writing its own fields).
        """
        design = self.space.validate(np.asarray(design, dtype=float))
        if self.compiles_per_design:
            spec = self._spec.copy()
            for gi, edit in self._edits:
                edit.edit_spec(spec, float(design[gi]))
            groups = [self.space.groups[gi] for gi, edit in self._edits if edit.compiles]
            laws = ", ".join(f"{g.law} (group {g.name})" for g in groups)
            described = ", ".join(f"{k}={v:g}" for k, v in self.space.as_dict(design).items())
            model = compile_spec(spec, f"the model of design {described} under the laws {laws}")
        else:
            model = copy.copy(self.model)
        for gi, edit in self._edits:
            edit.write_model(model, float(design[gi]))
        return model

    def write_limits(self, model: mujoco.MjModel, limits: ScaledLimits, k: int) -> None:
        """Write design k's actuator figures of `limits` into `model`, a design model of this robot.

        Its torque limits (a PD actuator's force range, a motor drive's constants) and, where the actuator
        model's rotor acts, the reflected armature and, with `physical`, the back-EMF damping on the joint.
        The caller then runs mj_setConst where the rotor acts: MuJoCo folds armature into the mass matrix
        (and the solver's weights) through constants only mj_setConst derives (dof_M0 among them); without
        it the written armature never acts on the motion. (MuJoCo's actuator_armature and actuator_damping,
        times gear^2 = 1, would act alike; the model file states the rotor as the joint's armature.)
        """
        drive, pd = self.motor_drives, ~self.motor_drives
        torque, velocity = limits.torque[k], limits.velocity[k]
        model.actuator_forcerange[self.actuator_ids[pd]] = np.stack([-torque[pd], torque[pd]], axis=1)
        resistance, constant = motor_constants(torque[drive], velocity[drive])
        model.actuator_gainprm[self.actuator_ids[drive], 0] = resistance
        model.actuator_gainprm[self.actuator_ids[drive], 1] = constant
        if self.actuator_model.rotor:
            model.dof_armature[self.dof_adr] = limits.armature[k]
        if self.actuator_model.rotor and not self.actuator_model.voltage_limited:
            model.dof_damping[self.dof_adr] = self.damping + limits.back_emf_damping[k]

    def drive_back_emf(self, limits: ScaledLimits) -> np.ndarray:
        """[n, J] the back-EMF damping K^2 / R = tau_max / qdot_max that each motor drive compensates inside
        its voltage limit; 0 for a PD actuator. The drive's torque before its back-EMF is then
        clip(pd_torque + drive_back_emf * qd, +-tau_max), and the joint gets that less drive_back_emf * qd."""
        return np.where(self.motor_drives, limits.torque / limits.velocity, 0.0)

    def _check_joints(self, spec: mujoco.MjSpec, joints: Sequence[str]) -> None:
        by_name = {j.name: j for j in spec.joints}
        for joint in joints:
            if joint not in by_name:
                raise DesignError(
                    f"design joint '{joint}' is not in model '{self.path}'; its joints: "
                    f"{', '.join(n for n in by_name if n)}"
                )
            if by_name[joint].type not in _ACTUATED_JOINTS:
                raise DesignError(
                    f"design joint '{joint}' in model '{self.path}' is not a hinge or slide joint"
                )

    def _add_contact_sensor(self, spec: mujoco.MjSpec, sensor: ContactSensor) -> None:
        kinds = {"geom": mujoco.mjtObj.mjOBJ_GEOM, "body": mujoco.mjtObj.mjOBJ_BODY}
        names = {"geom": {g.name for g in spec.geoms}, "body": {b.name for b in spec.bodies}}
        sides = []
        for side in ("1", "2"):
            given = [
                (kind, getattr(sensor, kind + side))
                for kind in ("geom", "body", "subtree")
                if getattr(sensor, kind + side) is not None
            ]
            if len(given) > 1:
                raise DesignError(f"contact sensor '{sensor.name}' names more than one object on side {side}")
            if given:
                kind, name = given[0]
                if name not in names["geom" if kind == "geom" else "body"]:
                    raise DesignError(
                        f"contact sensor '{sensor.name}': model '{self.path}' has no "
                        f"{'geom' if kind == 'geom' else 'body'} '{name}'"
                    )
                # A subtree is matched by its root body (MuJoCo's mjOBJ_XBODY).
                sides.append((mujoco.mjtObj.mjOBJ_XBODY if kind == "subtree" else kinds[kind], name))
            else:
                sides.append((mujoco.mjtObj.mjOBJ_UNKNOWN, ""))
        (objtype, objname), (reftype, refname) = sides
        spec.add_sensor(
            name=f"eacorl_contact_{sensor.name}",
            type=mujoco.mjtSensor.mjSENS_CONTACT,
            objtype=objtype,
            objname=objname,
            reftype=reftype,
            refname=refname,
            # data = force (bit mjCONDATA_FORCE), reduce = net force (3): one world-frame 3-vector.
            intprm=[1 << int(mujoco.mjtConDataField.mjCONDATA_FORCE), 3, 1],
        )

    def joint_names(self) -> list[str]:
        m = self.model
        return [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, i) or f"<joint {i}>" for i in range(m.njnt)]

    def control(self, q_target: np.ndarray, qd_target: np.ndarray) -> np.ndarray:
        """The whole actuator control [..., nu] of position and velocity targets [..., J]."""
        u = q_target + (self.kd / self.kp) * qd_target
        ctrl = np.empty((*u.shape[:-1], self.model.nu))
        ctrl[...] = self.ctrl0
        ctrl[..., self.actuator_ids] = u
        return ctrl
