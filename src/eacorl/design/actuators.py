"""The actuators of the design joints: the model's own used, or replaced (design map key `model_actuators`).

Either way each design joint ends with exactly one actuator, in eacorl's PD form in joint space (gear 1):

    force = clip(kp u - kp q - kd qd, -tau_max, tau_max),   u = q* + (kd / kp) qd*

so that the PD torque is computed and clipped inside MuJoCo at every physics substep, and a design's torque
limit is that actuator's force range. Actuators on other joints (or on tendons, sites) stay as the model
has them, and so do the model's sensors.

- replace (the default): the model's actuators on design joints are removed and a PD actuator pd_<joint>
  is added with the design map's kp, kd and torque; a sensor that read a removed actuator reads the new
  one, and keyframe controls of the remaining actuators stay theirs.
- use: the model's own actuator on each design joint (a motor or a position actuator) keeps its name and
  place and is converted in place to the PD form; its figures give the defaults. A motor's torque limit
  is |gear| times its force range or its gain times its control range (the tighter); its gains come from
  the design map (a motor has none). A position actuator keeps its kp and kv (times gear², in joint
  space) and gives its force range times |gear|. Its control range is dropped: u is a joint-space target,
  and the env clips q* to the joint range. A design map value for a figure the model gives is an error
  (one source per figure); velocity limits always come from the design map (no MuJoCo actuator has one).

A design joint's own actuator-force limit (MJCF actuatorfrcrange; MuJoCo makes one of a URDF joint's
effort) is dropped in both modes: it would clamp every design's torque at the original's. With `use` it
counts among the model's figures (the tighter side of its range, where tighter than the actuator's).

The actuator model (design.actuator_model, ActuatorModel below) says how a design's limits act. With
`motor`, the default, each PD actuator then becomes a drive with a voltage limit (to_motor_drive).
"""

from __future__ import annotations

import dataclasses
import math
from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from eacorl.design.errors import DesignError
from eacorl.design.model_file import compile_spec

_TOL = 1e-9
# Transmissions that put an actuator on a joint (in-parent only differs for ball and free joints).
_ON_JOINT = (mujoco.mjtTrn.mjTRN_JOINT, mujoco.mjtTrn.mjTRN_JOINTINPARENT)


@dataclass(frozen=True)
class ModelChange:
    """One change eacorl makes to a robot's model (`eacorl inspect` prints them)."""

    action: str  # e.g. 'actuator replaced', 'sensor added'
    detail: str

    def __str__(self) -> str:
        return f"{self.action}: {self.detail}"


@dataclass(frozen=True)
class Figures:
    """What a model actuator says about its joint: None where it says nothing."""

    torque: float | None
    kp: float | None
    kd: float | None
    source: str  # how, for inspect: e.g. '|gear| 150 x control range 1'


class ActuatorForm(ABC):
    """A kind of MuJoCo actuator that `model_actuators: use` can take over."""

    name: str

    @abstractmethod
    def matches(self, model: mujoco.MjModel, i: int) -> bool:
        """Whether compiled actuator i is of this form."""

    @abstractmethod
    def figures(self, model: mujoco.MjModel, i: int, where: str) -> Figures:
        """Its torque bound and gains in joint space."""


def _bound(model: mujoco.MjModel, i: int, field: str, where: str) -> float | None:
    """The symmetric bound of actuator i's force or control range, None if unlimited."""
    if not getattr(model, f"actuator_{field}limited")[i]:
        return None
    lo, hi = getattr(model, f"actuator_{field}range")[i]
    if abs(lo + hi) > _TOL * max(1.0, abs(hi)):
        raise DesignError(
            f"{where}: its {field} range [{lo:g}, {hi:g}] is not symmetric; a design joint's torque limit "
            "is one number (model_actuators: replace gives eacorl's own actuator)"
        )
    return float(hi)


def _plain(model: mujoco.MjModel, i: int) -> bool:
    """A joint transmission with no activation dynamics and a fixed gain."""
    return (
        mujoco.mjtTrn(model.actuator_trntype[i]) in _ON_JOINT
        and model.actuator_dyntype[i] == mujoco.mjtDyn.mjDYN_NONE
        and model.actuator_gaintype[i] == mujoco.mjtGain.mjGAIN_FIXED
    )


class MotorForm(ActuatorForm):
    name = "motor"

    def matches(self, model: mujoco.MjModel, i: int) -> bool:
        return _plain(model, i) and model.actuator_biastype[i] == mujoco.mjtBias.mjBIAS_NONE

    def figures(self, model: mujoco.MjModel, i: int, where: str) -> Figures:
        gear = abs(float(model.actuator_gear[i, 0]))
        gain = abs(float(model.actuator_gainprm[i, 0]))
        force, ctrl = _bound(model, i, "force", where), _bound(model, i, "ctrl", where)
        bounds = {}  # how the torque is bounded -> the bound (N·m); the tighter one counts
        if force is not None:
            bounds[f"|gear| {gear:g} x force range {force:g}"] = gear * force
        if ctrl is not None:
            bounds[f"|gear| {gear:g} x gain {gain:g} x control range {ctrl:g}"] = gear * gain * ctrl
        if not bounds:
            return Figures(None, None, None, "unbounded")
        source = min(bounds, key=bounds.__getitem__)
        return Figures(bounds[source], None, None, source)


class PositionForm(ActuatorForm):
    name = "position"

    def matches(self, model: mujoco.MjModel, i: int) -> bool:
        kp = model.actuator_gainprm[i, 0]
        bias = model.actuator_biasprm[i]
        return (
            _plain(model, i)
            and model.actuator_biastype[i] == mujoco.mjtBias.mjBIAS_AFFINE
            and kp > 0
            and bias[0] == 0
            and abs(bias[1] + kp) <= _TOL * kp
        )

    def figures(self, model: mujoco.MjModel, i: int, where: str) -> Figures:
        # force = kp (u - g q) - kv g qd on the actuator, times g on the joint: joint gains g² kp, g² kv.
        gear = float(model.actuator_gear[i, 0])
        kp = gear**2 * float(model.actuator_gainprm[i, 0])
        kd = gear**2 * -float(model.actuator_biasprm[i, 2])
        force = _bound(model, i, "force", where)
        torque = None if force is None else abs(gear) * force
        source = "unbounded" if force is None else f"|gear| {abs(gear):g} x force range {force:g}"
        return Figures(torque, kp, kd, f"kp, kv x gear²; torque {source}")


FORMS: tuple[ActuatorForm, ...] = (MotorForm(), PositionForm())


# What each transmission type drives, to name it.
_TRN_OBJECTS = {
    mujoco.mjtTrn.mjTRN_JOINT: mujoco.mjtObj.mjOBJ_JOINT,
    mujoco.mjtTrn.mjTRN_JOINTINPARENT: mujoco.mjtObj.mjOBJ_JOINT,
    mujoco.mjtTrn.mjTRN_TENDON: mujoco.mjtObj.mjOBJ_TENDON,
    mujoco.mjtTrn.mjTRN_SITE: mujoco.mjtObj.mjOBJ_SITE,
    mujoco.mjtTrn.mjTRN_SLIDERCRANK: mujoco.mjtObj.mjOBJ_SITE,
    mujoco.mjtTrn.mjTRN_BODY: mujoco.mjtObj.mjOBJ_BODY,
}


def describe(model: mujoco.MjModel, i: int) -> str:
    """An actuator as inspect names it: its form, its name (or index) and what it drives."""
    form = next((f.name for f in FORMS if f.matches(model, i)), "general")
    name = model.actuator(i).name or f"#{i}"
    trn = mujoco.mjtTrn(model.actuator_trntype[i])
    target = mujoco.mj_id2name(model, _TRN_OBJECTS[trn], model.actuator_trnid[i, 0])
    return f"{form} actuator '{name}' on {trn.name.removeprefix('mjTRN_').lower()} {target}"


@dataclass(frozen=True)
class Installed:
    """The design joints' actuators after a mode has installed them, with their resolved figures [J]."""

    actuators: tuple[mujoco.MjsActuator, ...]  # spec elements, in design-joint order
    torque: np.ndarray
    kp: np.ndarray
    kd: np.ndarray
    changes: tuple[ModelChange, ...]


def _to_pd(act: mujoco.MjsActuator, kp: float, kd: float, torque: float) -> None:
    """Make `act` eacorl's PD actuator on its joint (see the module docstring)."""
    act.gear = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    act.gaintype = mujoco.mjtGain.mjGAIN_FIXED
    act.gainprm = [kp] + [0.0] * 9
    act.biastype = mujoco.mjtBias.mjBIAS_AFFINE
    act.biasprm = [0.0, -kp, -kd] + [0.0] * 7
    act.dyntype = mujoco.mjtDyn.mjDYN_NONE
    act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
    act.forcerange = [-torque, torque]
    act.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE


def _on_joints(spec: mujoco.MjSpec, joints: Sequence[str]) -> dict[str, list[int]]:
    """Indices (in spec order) of the joint-transmission actuators on each design joint."""
    found: dict[str, list[int]] = {j: [] for j in joints}
    for i, act in enumerate(spec.actuators):
        if act.trntype in _ON_JOINT and act.target in found:
            found[act.target].append(i)
    return found


def _release_joint_limit(spec: mujoco.MjSpec, model: mujoco.MjModel, joint: str) -> ModelChange | None:
    """Drop a design joint's own actuator-force limit (MJCF actuatorfrcrange; URDF effort becomes one).

    It clamps the sum of the joint's actuator forces after the actuator's own force range, so it would cap
    every design's torque at the original's; the design's limit takes its place.
    """
    jid = model.joint(joint).id
    if not model.jnt_actfrclimited[jid]:
        return None
    spec.joint(joint).actfrclimited = mujoco.mjtLimited.mjLIMITED_FALSE
    lo, hi = model.jnt_actfrcrange[jid]
    return ModelChange(
        "joint limit dropped",
        f"joint {joint}'s actuator force range [{lo:g}, {hi:g}] (the design's torque limit replaces it)",
    )


def _pd_checked(joint: str, kp: float, kd: float, torque: float) -> None:
    if not (math.isfinite(kp) and kp > 0):
        # u = q* + (kd/kp) qd* needs kp > 0; a pure velocity servo would need another actuator form.
        raise DesignError(f"design joint '{joint}' has kp = {kp:g}; the PD controller needs kp > 0")
    if not (math.isfinite(kd) and math.isfinite(torque) and torque > 0):
        raise DesignError(
            f"design joint '{joint}': kd = {kd:g}, torque = {torque:g} must be finite, torque > 0"
        )


class ActuatorMode(ABC):
    """How the design joints get their actuators."""

    name: str
    figures_from_model: bool  # the model's actuators give torque, kp, kd (the design map may leave them out)

    @abstractmethod
    def install(
        self,
        spec: mujoco.MjSpec,
        joints: Sequence[str],
        torque: np.ndarray,
        kp: np.ndarray,
        kd: np.ndarray,
        motor_speed: np.ndarray,
        where: str,
    ) -> Installed:
        """Edit `spec` so that each design joint has its one PD actuator; NaN figures: the model's.

        `spec` is the model file's; its joint-space PD figures [J] come from the design map. motor_speed [J]:
        the no-load speed of each joint whose PD actuator becomes a motor drive (to_motor_drive); NaN: it
        stays PD.
        """


def _kept(model: mujoco.MjModel, skip: set[int]) -> list[ModelChange]:
    return [ModelChange("actuator kept", describe(model, i)) for i in range(model.nu) if i not in skip]


class ReplaceMode(ActuatorMode):
    name = "replace"
    figures_from_model = False

    def install(
        self,
        spec: mujoco.MjSpec,
        joints: Sequence[str],
        torque: np.ndarray,
        kp: np.ndarray,
        kd: np.ndarray,
        motor_speed: np.ndarray,
        where: str,
    ) -> Installed:
        original = compile_spec(spec.copy(), where)  # to describe the model's actuators as MuJoCo reads them
        on_joint = _on_joints(spec, joints)
        removed = {i for found in on_joint.values() for i in found}
        actuators = list(spec.actuators)
        kept = [i for i in range(len(actuators)) if i not in removed]
        # Keys hold one control per actuator by position: keep the remaining actuators' own, 0 for the new.
        for key in spec.keys:
            if len(key.ctrl):
                key.ctrl = np.r_[np.asarray(key.ctrl)[kept], np.zeros(len(joints))]
        changes = _kept(original, removed)
        added = []
        for joint, k, d, tau, speed in zip(joints, kp, kd, torque, motor_speed, strict=True):
            _pd_checked(joint, k, d, tau)
            released = _release_joint_limit(spec, original, joint)
            changes += [released] if released else []
            old = on_joint[joint]
            new_name = f"pd_{joint}"
            for i in old:
                for sensor in spec.sensors:
                    if sensor.objtype == mujoco.mjtObj.mjOBJ_ACTUATOR and sensor.objname == actuators[i].name:
                        sensor.objname = new_name
                        changes.append(
                            ModelChange(
                                "sensor retargeted",
                                f"'{sensor.name}' reads '{new_name}' (was {actuators[i].name})",
                            )
                        )
            act = spec.add_actuator(name=new_name, target=joint, trntype=mujoco.mjtTrn.mjTRN_JOINT)
            _to_pd(act, float(k), float(d), float(tau))
            added.append(act)
            pd = f"PD actuator '{new_name}' on joint {joint} (kp {k:g}, kd {d:g}, |torque| <= {tau:g})"
            pd += _as_motor_drive(act, float(k), float(d), float(tau), float(speed))
            replaced = ", ".join(describe(original, i) for i in old)
            changes.append(
                ModelChange("actuator replaced", f"{replaced} -> {pd}")
                if old
                else ModelChange("actuator added", pd)
            )
        for i in sorted(removed, reverse=True):
            spec.delete(actuators[i])
        return Installed(
            tuple(added),
            np.asarray(torque, float),
            np.asarray(kp, float),
            np.asarray(kd, float),
            tuple(changes),
        )


def _with_joint_limit(figures: Figures, model: mujoco.MjModel, joint: str) -> Figures:
    """The actuator's figures with the joint's own actuator-force limit, where tighter, as its torque."""
    jid = model.joint(joint).id
    if not model.jnt_actfrclimited[jid]:
        return figures
    bound = float(np.min(np.abs(model.jnt_actfrcrange[jid])))
    if figures.torque is not None and figures.torque <= bound:
        return figures
    return dataclasses.replace(
        figures, torque=bound, source=f"{figures.source}; joint actuator force range {bound:g}"
    )


def _merge(joint: str, field: str, section: str, model: float | None, given: float, what: str) -> float:
    """One source per figure: the model's actuator or the design map, never both, never neither."""
    if model is not None and math.isfinite(given):
        raise DesignError(
            f"design joint '{joint}': {field} {given:g} in the design map, and {model:g} from {what}; "
            "with model_actuators: use the model's counts: remove it from the design map"
        )
    if model is None and not math.isfinite(given):
        raise DesignError(
            f"design joint '{joint}': {what} gives no {field}; give it in the design map "
            f"({section}: {joint}: {{{field}: ...}})"
        )
    return model if model is not None else given


class UseMode(ActuatorMode):
    name = "use"
    figures_from_model = True

    def install(
        self,
        spec: mujoco.MjSpec,
        joints: Sequence[str],
        torque: np.ndarray,
        kp: np.ndarray,
        kd: np.ndarray,
        motor_speed: np.ndarray,
        where: str,
    ) -> Installed:
        original = compile_spec(spec.copy(), where)  # MuJoCo's resolved figures (limits, dampratio)
        on_joint = _on_joints(spec, joints)
        actuators = list(spec.actuators)
        figures: dict[str, list[float]] = {"torque": [], "kp": [], "kd": []}
        used, changes = [], []
        for j, joint in enumerate(joints):
            found = on_joint[joint]
            if len(found) != 1:
                raise DesignError(
                    f"design joint '{joint}' has {len(found)} actuators on it in the model; model_actuators: "
                    "use needs exactly one (replace gives eacorl's own)"
                )
            i = found[0]
            what = describe(original, i)
            form = next((f for f in FORMS if f.matches(original, i)), None)
            if form is None:
                raise DesignError(
                    f"design joint '{joint}': {what} is neither a motor nor a position actuator (with a "
                    "joint transmission and no activation dynamics); model_actuators: replace adds eacorl's"
                )
            got = _with_joint_limit(
                form.figures(original, i, f"design joint '{joint}', {what}"), original, joint
            )
            released = _release_joint_limit(spec, original, joint)
            changes += [released] if released else []
            values = {
                field: _merge(joint, field, section, getattr(got, field), float(given[j]), what)
                for field, section, given in (
                    ("torque", "limits", torque),
                    ("kp", "pd_gains", kp),
                    ("kd", "pd_gains", kd),
                )
            }
            _pd_checked(joint, values["kp"], values["kd"], values["torque"])
            for field, value in values.items():
                figures[field].append(value)
            _to_pd(actuators[i], values["kp"], values["kd"], values["torque"])
            drive = _as_motor_drive(
                actuators[i], values["kp"], values["kd"], values["torque"], float(motor_speed[j])
            )
            used.append(actuators[i])
            changes.append(
                ModelChange(
                    "actuator used",
                    f"{what} ({got.source}) converted in place to the PD form: kp {values['kp']:g}, "
                    f"kd {values['kd']:g}, |torque| <= {values['torque']:g}{drive}",
                )
            )
        changes += _kept(original, {i for found in on_joint.values() for i in found})
        return Installed(tuple(used), *(np.array(figures[f]) for f in ("torque", "kp", "kd")), tuple(changes))


ACTUATOR_MODES: dict[str, ActuatorMode] = {mode.name: mode for mode in (ReplaceMode(), UseMode())}


def actuator_mode(name: str, where: str) -> ActuatorMode:
    if name not in ACTUATOR_MODES:
        raise DesignError(f"{where}: model_actuators '{name}' is not one of {list(ACTUATOR_MODES)}")
    return ACTUATOR_MODES[name]


@dataclass(frozen=True)
class ActuatorModel:
    """How a design's torque limit tau_max(d) and speed limit qdot_max(d) act in the physics.

    - limits: the original's literal reading. The PD torque is clipped at +-tau_max(d); qdot_max(d) only
      clips the velocity target and scores the speed penalty, so nothing in the physics holds a joint to it.
    - physical: limits, plus the rotor's reflected inertia (the law's armature: d^2 for a gear ratio) and a
      passive joint damping tau_max / qdot_max (back-EMF): the saturated drive's torque falls linearly to 0
      at qdot_max, but the damping also acts below saturation and slows every tracking motion.
    - motor (the default): the rotor's reflected inertia, and each PD actuator becomes MuJoCo's dcmotor,
      a current-controlled drive with a voltage limit (to_motor_drive). It delivers the PD torque exactly
      while the voltage that torque needs is within the limit; beyond it, the torque is on the line from
      tau_max(d) at rest to 0 at the no-load speed qdot_max(d). Braking against the motion gets the
      back-EMF on top of tau_max, as in `physical`: a current limit at +-tau_max (an actuator force range)
      drops MuJoCo's implicit derivative of the drive whenever it binds (measured; as the changelog of
      MuJoCo 4.1 says of a joint's actuatorfrcrange), and integrated explicitly the back-EMF tau_max /
      qdot_max is unstable at a 5 ms step for large factors (RH5's knee at d = 4 chatters at up to 6.2
      qdot_max with a force range; benchmarks/current_limit.py). Unclipped, MuJoCo integrates the
      back-EMF implicitly, and MuJoCo Warp computes the dcmotor (force and derivative) as C MuJoCo does:
      nothing of it is hand-written but its constants (motor_constants). Fixed joints (in no group) keep
      the PD.
    """

    name: str
    rotor: bool  # the rotor acts: the law's reflected inertia, and the torque-speed line tau_max / qdot_max
    voltage_limited: bool  # the line is the drive's own voltage limit; else a passive joint damping


ACTUATOR_MODELS: dict[str, ActuatorModel] = {
    model.name: model
    for model in (
        ActuatorModel("limits", rotor=False, voltage_limited=False),
        ActuatorModel("physical", rotor=True, voltage_limited=False),
        ActuatorModel("motor", rotor=True, voltage_limited=True),
    )
}
DEFAULT_ACTUATOR_MODEL = "motor"
# The drive's voltage limit (V): a unit, since only tau_max = K V / R and qdot_max = V / K act.
MOTOR_VOLTAGE = 1.0


def get_actuator_model(name: str, where: str) -> ActuatorModel:
    if name not in ACTUATOR_MODELS:
        raise DesignError(f"{where}: actuator_model '{name}' is not one of {list(ACTUATOR_MODELS)}")
    return ACTUATOR_MODELS[name]


def motor_constants(torque: np.ndarray, velocity: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Winding resistance R and motor constant K (dcmotor gainprm[0] and [1]) of drives that give `torque`
    at rest and reach `velocity` with no load at the voltage limit: K = V / qdot_max, R = K V / tau_max (as
    MuJoCo's compiler reads a dcmotor's `nominal`)."""
    constant = MOTOR_VOLTAGE / np.asarray(velocity, dtype=float)
    return constant * MOTOR_VOLTAGE / np.asarray(torque, dtype=float), constant


def to_motor_drive(act: mujoco.MjsActuator, kp: float, kd: float, torque: float, velocity: float) -> None:
    """Make eacorl's PD actuator `act` a dcmotor with the same PD in its on-board controller.

    Its one control is the position setpoint u (input 'pos'; the velocity setpoint is 0), so the commanded
    torque is kp u - kp q - kd qd as before. The driver adds the back-EMF K qd to the voltage it applies,
    (R / K) tau + K qd, clamped to +-V: the torque is delivered exactly inside the limit, and is
    (K / R) (+-V - K qd) beyond it. No force range: the voltage limit is the torque limit (ActuatorModel).
    """
    resistance, constant = motor_constants(torque, velocity)
    act.set_to_dcmotor(
        motorconst=[float(constant), 0.0],
        resistance=float(resistance),
        controller=[kp, 0.0, kd, 0.0, 0.0, MOTOR_VOLTAGE],
        ctrlspec=int(mujoco.mjtCtrlInput.mjINPUT_POS),
    )
    act.forcelimited = mujoco.mjtLimited.mjLIMITED_FALSE


# The integrators that integrate an actuator's velocity derivative (a dcmotor's back-EMF) implicitly.
_IMPLICIT = (mujoco.mjtIntegrator.mjINT_IMPLICIT, mujoco.mjtIntegrator.mjINT_IMPLICITFAST)


def implicit_integrator(spec: mujoco.MjSpec) -> list[ModelChange]:
    """Step a model that uses Euler or RK4 with implicitfast instead, for its motor drives.

    A drive's back-EMF is a damping of the actuator, (tau_max / qdot_max) qdot, that MuJoCo integrates
    implicitly only with the implicit integrators (Euler does so for joint damping, not for an actuator's):
    stepped explicitly it diverges for high factors (measured: Gymnasium's half_cheetah, whose option is
    Euler at 10 ms, blew up at d = 4 on a back thigh of qdot_max 2 rad/s, and ran to 1.36 qdot_max at d = 1).
    """
    current = mujoco.mjtIntegrator(spec.option.integrator)
    if current in _IMPLICIT:
        return []
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    name = current.name.removeprefix("mjINT_").lower()
    return [
        ModelChange(
            "integrator changed",
            f"{name} -> implicitfast: the motor drives' back-EMF must be integrated implicitly",
        )
    ]


def _as_motor_drive(act: mujoco.MjsActuator, kp: float, kd: float, torque: float, speed: float) -> str:
    """Make PD actuator `act` a motor drive of no-load speed `speed` (NaN: leave it); what it became."""
    if math.isnan(speed):
        return ""
    to_motor_drive(act, kp, kd, torque, speed)
    return f", made a motor drive (MuJoCo dcmotor): torque {torque:g} at rest, 0 at no-load speed {speed:g}"
