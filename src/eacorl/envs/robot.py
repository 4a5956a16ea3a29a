"""A robot: a model file MuJoCo loads (MJCF or URDF) plus its design map, compiled with PD actuators.

Nothing here is specific to a robot. The model file carries no actuators for the design joints; `Robot`
adds one PD actuator per design joint with MjSpec, so that PD torques are computed and clipped inside
MuJoCo at every physics substep (not once per policy step in Python):

    force = clip(kp u - kp q - kd qd, -tau_max, tau_max),   u = q* + (kd / kp) qd*

which is kp (q* - q) + kd (qd* - qd) for a position target q* and a velocity target qd*, as one control u.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import mujoco
import numpy as np

from eacorl.design.design_map import DesignMap
from eacorl.design.design_space import DesignError

_ACTUATED_JOINTS = (mujoco.mjtJoint.mjJNT_HINGE, mujoco.mjtJoint.mjJNT_SLIDE)


def load_spec(path: Path) -> mujoco.MjSpec:
    """Parse a model file; a missing file or a file MuJoCo rejects becomes a DesignError naming it."""
    if not path.is_file():
        raise DesignError(f"model file '{path}' does not exist")
    try:
        return mujoco.MjSpec.from_file(str(path))
    except ValueError as err:
        raise DesignError(f"MuJoCo cannot load model file '{path}': {err}") from None


class Robot:
    """The compiled model of a design map, with the index arrays of its design joints and task sites.

    Per-joint arrays are in the order of `design_map.space.joints`.
    """

    def __init__(
        self,
        design_map: DesignMap,
        model_path: Path | str | None = None,
        sites: Sequence[str] = (),
        home_key: str = "home",
    ) -> None:
        self.design_map = design_map
        self.space = design_map.space
        self.path = Path(model_path) if model_path is not None else design_map.model_path
        spec = load_spec(self.path)
        joints = self.space.joints
        self._check_joints(spec, joints)
        for joint, kp, kd, tau in zip(joints, design_map.kp, design_map.kd, design_map.torque, strict=True):
            if kp <= 0:
                # u = q* + (kd/kp) qd* needs kp > 0; a pure velocity servo would need another actuator form.
                raise DesignError(f"design joint '{joint}' has kp = {kp:g}; the PD controller needs kp > 0")
            spec.add_actuator(
                name=f"pd_{joint}",
                target=joint,
                trntype=mujoco.mjtTrn.mjTRN_JOINT,
                gaintype=mujoco.mjtGain.mjGAIN_FIXED,
                gainprm=[kp] + [0.0] * 9,
                biastype=mujoco.mjtBias.mjBIAS_AFFINE,
                biasprm=[0.0, -kp, -kd] + [0.0] * 7,
                forcelimited=mujoco.mjtLimited.mjLIMITED_TRUE,
                forcerange=[-tau, tau],
            )
        known_sites = [s.name for s in spec.sites]
        for site in sites:
            if site not in known_sites:
                raise DesignError(
                    f"model '{self.path}' has no site '{site}'; its sites: {', '.join(known_sites)}"
                )
            spec.add_sensor(
                name=f"pos_{site}",
                type=mujoco.mjtSensor.mjSENS_FRAMEPOS,
                objtype=mujoco.mjtObj.mjOBJ_SITE,
                objname=site,
            )
        try:
            self.model = spec.compile()
        except ValueError as err:
            raise DesignError(f"MuJoCo cannot compile model file '{self.path}': {err}") from None
        if self.model.nsensor != len(sites):
            raise DesignError(
                f"model '{self.path}' defines its own sensors; the env only reads the ones it adds"
            )
        m = self.model
        joint_ids = np.array([mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in joints])
        self.sites = tuple(sites)
        self.qpos_adr = m.jnt_qposadr[joint_ids].copy()
        self.dof_adr = m.jnt_dofadr[joint_ids].copy()
        self.actuator_ids = np.array(
            [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, f"pd_{j}") for j in joints]
        )
        self.site_ids = np.array(
            [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, s) for s in sites], dtype=int
        )
        # Joints without a range get infinite bounds, so target clipping and the limit term ignore them.
        limited = m.jnt_limited[joint_ids].astype(bool)
        self.q_range = np.where(limited[:, None], m.jnt_range[joint_ids], [-np.inf, np.inf])
        self.kp = design_map.kp
        self.kd = design_map.kd
        self.torque = design_map.torque
        self.velocity = design_map.velocity
        # Armature and passive damping at factor 1 are the model file's (the design map does not repeat them).
        self.armature = m.dof_armature[self.dof_adr].copy()
        self.damping = m.dof_damping[self.dof_adr].copy()
        key = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_KEY, home_key)
        self.home_qpos = (m.key_qpos[key] if key >= 0 else m.qpos0).copy()
        self.home_q = self.home_qpos[self.qpos_adr]
        self.timestep = float(m.opt.timestep)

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

    def joint_names(self) -> list[str]:
        m = self.model
        return [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, i) or f"<joint {i}>" for i in range(m.njnt)]

    def control(self, q_target: np.ndarray, qd_target: np.ndarray) -> np.ndarray:
        """The actuator control u [N, J] of position and velocity targets."""
        return q_target + (self.kd / self.kp) * qd_target
