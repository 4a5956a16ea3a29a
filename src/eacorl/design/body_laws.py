"""Design laws on bodies: link length (a model compiled per design) and mass (fields and mj_setConst).

Link length stretches each named body by the factor s along its link, from the body's joint j towards its
child's joint. A body's joint is the point its hinge and ball joints share (slide and free joints turn about
no point); a body without one is welded to its parent at its origin, which serves as its joint, and so for
a child. Every point p of the body maps to j + A (p - j) with A = I + (s - 1) u u^T and u the unit axis of
the link (in the body's frame): geom centres, sites, joints, cameras and lights move out along u,
perpendicular offsets stay, and each child's joint is such a point: the child moves as a whole (its own
geometry unchanged) so that its joint lands where the stretched body ends. The length is joint to joint:
the distance along u to the farthest child joint ahead (a body with none: to the farthest end of its geoms).

By default u points from the body's joint to its child's. Several children may share the link when their
joints lie in one direction from the body's (within 1 degree; the farthest sets the axis); children in
different directions, or none away from the body's joint, need the group's 'axis'. With an axis every
child's joint moves as the body's points do: a child across the axis stays, one ahead moves out. A body
whose hinge and ball joints are at different points cannot be paired joint to joint with its child (nor a
child whose joints are), and is a DesignError.

Geoms keep their cross-section: the size along u grows by s (a capsule's or cylinder's half-length when
its axis is u, a box's or ellipsoid's half-size on the axis along u), sizes across u stay, spheres keep their
radius. A geom axis within 1 degree of along or across u counts as exactly so (stock models round their
angles). A body's own position (its parent's length) does not change.

Mass follows a link of constant linear density. An explicit <inertial> gets mass s m, its centre
j + A (c - j) and the inertia of the stretched mass: with the second moments C = tr(I)/2 - I about the
centre of mass, C' = s A C A^T and I' = tr(C') - C' (a thin rod along u: m L^2 / 12 -> (s m) (s L)^2 / 12;
about u: s I). A body whose inertia MuJoCo derives from its geoms gets what the compiler derives from the
stretched geoms (a geom given by its mass keeps its density).

The mass law multiplies a body's mass and inertia by the factor (a denser material, the same shape) in the
compiled model and lets mj_setConst re-derive what depends on them (subtree masses, dof_M0, the solver's
inverse weights), as a compile would.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from eacorl.design.errors import DesignError
from eacorl.design.laws import DesignGroup, LawOptions, ModelEdit, ModelLaw, Targets, body_id, bound_figures
from eacorl.design.quantities import HardwareValue

_TOL = 1e-6  # lengths (m) that count as zero
# A geom's axis counts as along (or across) the link axis within this angle: stock models place capsules by
# rounded angles (half_cheetah's shin is 0.37 degrees off the line to its foot); it is stretched as if exact.
_ALIGNED_DEG = 1.0
_COS_ALIGNED = math.cos(math.radians(_ALIGNED_DEG))
_SIN_ALIGNED = math.sin(math.radians(_ALIGNED_DEG))
_GEOM = mujoco.mjtGeom
# Volume of a primitive from its size: a geom given by mass keeps its density when stretched.
_VOLUME: dict[int, Callable[[np.ndarray], float]] = {
    _GEOM.mjGEOM_SPHERE: lambda s: 4 / 3 * math.pi * s[0] ** 3,
    _GEOM.mjGEOM_CAPSULE: lambda s: math.pi * s[0] ** 2 * (2 * s[1] + 4 / 3 * s[0]),
    _GEOM.mjGEOM_CYLINDER: lambda s: 2 * math.pi * s[0] ** 2 * s[1],
    _GEOM.mjGEOM_BOX: lambda s: 8 * s[0] * s[1] * s[2],
    _GEOM.mjGEOM_ELLIPSOID: lambda s: 4 / 3 * math.pi * s[0] * s[1] * s[2],
}


def _round_axis(u_local: float) -> str:
    """'along', 'across' or 'oblique': where one of a geom's axes lies against the link axis."""
    c = abs(u_local)
    return "along" if c >= _COS_ALIGNED else "across" if c <= _SIN_ALIGNED else "oblique"


def _axial(u_local: np.ndarray, where: str) -> int | None:
    """Capsule, cylinder: the half-length (size[1], local z) grows when z is along u; across u it stays."""
    side = _round_axis(u_local[2])
    if side == "oblique":
        angle = math.degrees(math.acos(min(abs(u_local[2]), 1.0)))
        raise DesignError(
            f"{where}: its axis is {angle:.1f} degrees off the link axis (over {_ALIGNED_DEG:g} from along "
            "or across it; a stretched one is no capsule): give the group an 'axis' along it"
        )
    return 1 if side == "along" else None


def _principal(u_local: np.ndarray, where: str) -> int | None:
    """Box, ellipsoid: the half-size on the local axis along u grows; the link axis must be one of them."""
    along = [i for i in range(3) if _round_axis(u_local[i]) == "along"]
    if not along:
        raise DesignError(
            f"{where}: none of its axes is within {_ALIGNED_DEG:g} degrees of the link axis (a stretched one "
            "is no box): give the group an 'axis' along one of them"
        )
    return along[0]


# Which size index a stretch along u scales, per geom type (None: none); other types cannot be stretched.
_STRETCH: dict[int, Callable[[np.ndarray, str], int | None]] = {
    _GEOM.mjGEOM_SPHERE: lambda u_local, where: None,
    _GEOM.mjGEOM_CAPSULE: _axial,
    _GEOM.mjGEOM_CYLINDER: _axial,
    _GEOM.mjGEOM_BOX: _principal,
    _GEOM.mjGEOM_ELLIPSOID: _principal,
}


@dataclass(frozen=True)
class _Geom:
    pos: np.ndarray
    quat: np.ndarray
    size: np.ndarray
    grows: int | None  # the size index that grows with s
    volume: Callable[[np.ndarray], float]
    mass: float | None  # its explicit mass, when the body's inertia comes from its geoms


@dataclass(frozen=True)
class _Inertial:
    mass: float
    ipos: np.ndarray
    second_moments: np.ndarray  # C = tr(I)/2 - I about the centre of mass, body frame


# The joints that turn about a point, as ints: an entry of a compiled model's jnt_type is no mjtJoint.
_PIVOTS = {int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_BALL)}


def _rotation(quat: np.ndarray) -> np.ndarray:
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, quat)
    return rot.reshape(3, 3)


def _body_name(model: mujoco.MjModel, bid: int) -> str:
    return model.body(bid).name or f"#{bid}"


def _joint(model: mujoco.MjModel, bid: int, where: str) -> np.ndarray:
    """Where a body turns on its parent, in its frame: the anchor its hinge and ball joints share, else its
    origin (it is welded there, or its slide and free joints move it without turning about a point)."""
    first = model.body_jntadr[bid]
    pivots = [j for j in range(first, first + model.body_jntnum[bid]) if int(model.jnt_type[j]) in _PIVOTS]
    if not pivots:
        return np.zeros(3)
    anchors = model.jnt_pos[pivots]
    if np.ptp(anchors, axis=0).max() > _TOL:
        listed = ", ".join(f"'{model.joint(j).name}' at {model.jnt_pos[j].round(4).tolist()}" for j in pivots)
        raise DesignError(
            f"{where}: its joints cannot be paired with a link's other end: {listed} are at different "
            "points (link_length stretches a link from the one point its hinge and ball joints share)"
        )
    return anchors[0].copy()


def _children(model: mujoco.MjModel, bid: int) -> list[int]:
    return [int(c) for c in np.flatnonzero(model.body_parentid == bid) if c != bid]


def _child_joint(model: mujoco.MjModel, child: int, where: str) -> np.ndarray:
    """A child body's joint in its parent's frame."""
    where = f"{where}, child body '{_body_name(model, child)}'"
    return model.body_pos[child] + _rotation(model.body_quat[child]) @ _joint(model, child, where)


def joint_to_joint(model: mujoco.MjModel, body: str) -> float | None:
    """How far a body's joint is from its farthest child's joint in a compiled model (m); None: no child."""
    bid = model.body(body).id
    joint = _joint(model, bid, f"body '{body}'")
    ends = [_child_joint(model, c, f"body '{body}'") for c in _children(model, bid)]
    return max((float(np.linalg.norm(end - joint)) for end in ends), default=None)


@dataclass(frozen=True)
class BodyStretch:
    """What stretching one body changes, read once from the robot's spec and compiled model."""

    body: str
    joint: np.ndarray  # where the link starts, body frame: it stays
    axis: np.ndarray  # unit, body frame
    length: float  # joint to joint at factor 1 (m)
    children: tuple[np.ndarray, ...]  # each child's frame, body frame
    child_joints: tuple[np.ndarray, ...]  # each child's joint, body frame
    geoms: tuple[_Geom, ...]
    points: Mapping[str, tuple[np.ndarray, ...]]  # sites, joints, cameras, lights: positions
    inertial: _Inertial | None  # None: the compiler derives the inertia from the geoms

    @classmethod
    def plan(
        cls, spec: mujoco.MjSpec, model: mujoco.MjModel, name: str, axis: tuple[float, ...] | None, where: str
    ) -> BodyStretch:
        bid = body_id(model, name, where)
        body = spec.body(name)
        where = f"{where}, body '{name}'"
        if body.frames:
            raise DesignError(f"{where}: holds <frame> elements, which link_length does not stretch")
        joint = _joint(model, bid, where)
        children = [c.id for c in body.bodies]
        child_joints = [_child_joint(model, c, where) for c in children]
        u = cls._axis(model, children, [end - joint for end in child_joints], axis, where)
        from_geoms = (
            not body.explicitinertial
            or spec.compiler.inertiafromgeom == mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_TRUE
        )
        geoms = tuple(
            cls._geom(model, g, u, from_geoms, f"{where}, geom '{g.name or f'#{i}'}'")
            for i, g in enumerate(body.geoms)
        )
        along = [float(u @ (end - joint)) for end in child_joints]
        ahead = [d for d in along if d > _TOL]
        reach = [
            float(u @ (g.pos - joint)) + (g.size[g.grows] if g.grows is not None else 0.0) for g in geoms
        ]
        length = max(ahead) if ahead else max(reach, default=0.0)
        if length <= _TOL:
            raise DesignError(f"{where}: nothing of it reaches out along its axis {u.round(4).tolist()}")
        inertial = None
        if not from_geoms:
            rot = _rotation(model.body_iquat[bid])
            inertia = rot @ np.diag(model.body_inertia[bid]) @ rot.T
            inertial = _Inertial(
                float(model.body_mass[bid]),
                model.body_ipos[bid].copy(),
                np.trace(inertia) / 2 * np.eye(3) - inertia,
            )
        points = {
            kind: tuple(np.array(e.pos, dtype=float) for e in getattr(body, kind))
            for kind in ("sites", "joints", "cameras", "lights")
        }
        return cls(
            name,
            joint,
            u,
            length,
            tuple(np.array(c.pos, dtype=float) for c in body.bodies),
            tuple(child_joints),
            geoms,
            points,
            inertial,
        )

    @staticmethod
    def _axis(
        model: mujoco.MjModel,
        children: list[int],
        offsets: list[np.ndarray],
        axis: tuple[float, ...] | None,
        where: str,
    ) -> np.ndarray:
        """The group's axis, or the direction from the body's joint to its children's joints."""
        if axis is not None:
            return np.asarray(axis, dtype=float)
        distances = [float(np.linalg.norm(o)) for o in offsets]
        away = [(c, o / n) for c, o, n in zip(children, offsets, distances, strict=True) if n > _TOL]
        if not away:
            held = (
                f"{len(children)} child bodies, none with its joint away from its own"
                if children
                else "no child body"
            )
            raise DesignError(f"{where}: has {held}; the group needs an 'axis' (in the body's frame)")
        u = offsets[int(np.argmax(distances))] / max(distances)
        if any(d @ u < _COS_ALIGNED for _, d in away):
            listed = ", ".join(f"'{_body_name(model, c)}' towards {d.round(3).tolist()}" for c, d in away)
            raise DesignError(
                f"{where}: its child joints lie in different directions from its own ({listed}); "
                "the group needs an 'axis' (in the body's frame)"
            )
        return u

    @staticmethod
    def _geom(model: mujoco.MjModel, geom: Any, u: np.ndarray, from_geoms: bool, where: str) -> _Geom:
        gid = geom.id
        kind = int(model.geom_type[gid])
        if kind not in _STRETCH or geom.meshname:
            raise DesignError(
                f"{where}: a {mujoco.mjtGeom(kind).name.removeprefix('mjGEOM_').lower()} geom"
                f"{' fitted to a mesh' if geom.meshname else ''} cannot be stretched "
                "(link_length stretches spheres, capsules, cylinders, boxes and ellipsoids)"
            )
        # The compiled frame: MuJoCo has resolved fromto, euler and the like into pos, quat and size.
        u_local = _rotation(model.geom_quat[gid]).T @ u
        explicit_mass = from_geoms and not math.isnan(geom.mass)
        return _Geom(
            model.geom_pos[gid].copy(),
            model.geom_quat[gid].copy(),
            model.geom_size[gid].copy(),
            _STRETCH[kind](u_local, where),
            _VOLUME[kind],
            float(geom.mass) if explicit_mass else None,
        )

    def edit(self, spec: mujoco.MjSpec, s: float) -> None:
        """Stretch the body in `spec` (a copy of the robot's) by s."""
        stretch = np.eye(3) + (s - 1.0) * np.outer(self.axis, self.axis)

        def moved(point: np.ndarray) -> np.ndarray:
            return self.joint + stretch @ (point - self.joint)

        body = spec.body(self.body)
        for child, pos, joint in zip(body.bodies, self.children, self.child_joints, strict=True):
            child.pos = pos + moved(joint) - joint  # the whole child follows its joint
        for kind, positions in self.points.items():
            for element, pos in zip(getattr(body, kind), positions, strict=True):
                element.pos = moved(pos)
        for geom, plan in zip(body.geoms, self.geoms, strict=True):
            size = plan.size.copy()
            if plan.grows is not None:
                size[plan.grows] *= s
            geom.fromto = np.full(6, np.nan)  # the frame below replaces the segment
            geom.alt.type = mujoco.mjtOrientation.mjORIENTATION_QUAT
            geom.pos = moved(plan.pos)
            geom.quat = plan.quat
            geom.size = size
            if plan.mass is not None:
                geom.mass = plan.mass * plan.volume(size) / plan.volume(plan.size)
        if self.inertial is not None:
            moments = s * stretch @ self.inertial.second_moments @ stretch.T
            inertia = np.trace(moments) * np.eye(3) - moments
            principal, axes = np.linalg.eigh(inertia)
            if np.linalg.det(axes) < 0:  # a rotation, not a reflection
                axes[:, 0] *= -1
            quat = np.zeros(4)
            mujoco.mju_mat2Quat(quat, axes.flatten())
            body.mass = s * self.inertial.mass
            body.ipos = moved(self.inertial.ipos)
            body.inertia = principal
            body.iquat = quat
            body.ialt.type = mujoco.mjtOrientation.mjORIENTATION_QUAT
            body.fullinertia = np.r_[np.nan, np.zeros(5)]


@dataclass(frozen=True)
class LinkLengthOptions(LawOptions):
    axis: tuple[float, float, float] | None = None  # unit, in each body's frame; None: to its child's joint
    lengths: tuple[float, ...] = ()  # each body's joint-to-joint length at factor 1 (m), read from the model


class _LinkLengthEdit(ModelEdit):
    compiles = True

    def __init__(self, stretches: tuple[BodyStretch, ...]) -> None:
        self.stretches = stretches

    def edit_spec(self, spec: mujoco.MjSpec, factor: float) -> None:
        for stretch in self.stretches:
            stretch.edit(spec, factor)


class LinkLengthLaw(ModelLaw):
    name = "link_length"
    targets = Targets.BODIES
    option_keys = frozenset({"axis"})
    options_type = LinkLengthOptions
    reads_model = True
    meaning = (
        "link length d: each body stretched by d from its joint along its axis (geoms, sites, centre of mass "
        "move out, each child so that its joint lands at the stretched end; cross-sections kept), mass·d at "
        "constant linear density, inertia of the stretched mass; length joint to joint in m"
    )

    def parse_options(self, raw: Mapping[str, Any], where: str) -> LinkLengthOptions:
        axis = raw.get("axis")
        if axis is None:
            return LinkLengthOptions()
        valid = (
            isinstance(axis, list | tuple)
            and len(axis) == 3
            and all(isinstance(a, int | float) and math.isfinite(a) for a in axis)
            and np.linalg.norm(axis) > 0
        )
        if not valid:
            raise DesignError(
                f"{where}: axis must be [x, y, z], a non-zero vector in the body's frame, got {axis!r}"
            )
        unit = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
        return LinkLengthOptions(axis=(float(unit[0]), float(unit[1]), float(unit[2])))

    def bind(self, group: DesignGroup, spec: mujoco.MjSpec, model: mujoco.MjModel, where: str) -> LawOptions:
        options = group.options
        assert isinstance(options, LinkLengthOptions)  # DesignGroup checked the type
        lengths = tuple(BodyStretch.plan(spec, model, b, options.axis, where).length for b in group.bodies)
        return dataclasses.replace(options, lengths=lengths)

    def hardware_values(self, group: DesignGroup, factor: float) -> list[HardwareValue]:
        options = group.options
        assert isinstance(options, LinkLengthOptions)
        return [
            HardwareValue(group.name, f"{body} length", "length", factor, length, length * factor, self.name)
            for body, length in zip(group.bodies, bound_figures(group, options.lengths), strict=True)
        ]

    def prepare(
        self, group: DesignGroup, spec: mujoco.MjSpec, model: mujoco.MjModel, where: str
    ) -> ModelEdit:
        options = group.options
        assert isinstance(options, LinkLengthOptions)
        return _LinkLengthEdit(
            tuple(BodyStretch.plan(spec, model, b, options.axis, where) for b in group.bodies)
        )


@dataclass(frozen=True)
class MassOptions(LawOptions):
    masses: tuple[float, ...] = ()  # each body's mass at factor 1 (kg), read from the model


class _MassEdit(ModelEdit):
    set_const = True

    def __init__(self, bodies: np.ndarray) -> None:
        self.bodies = bodies

    def write_model(self, model: mujoco.MjModel, factor: float) -> None:
        model.body_mass[self.bodies] *= factor
        model.body_inertia[self.bodies] *= factor


class MassLaw(ModelLaw):
    name = "mass"
    targets = Targets.BODIES
    options_type = MassOptions
    reads_model = True
    meaning = "mass d: each body's mass·d and inertia·d (the same shape, a denser material); mass in kg"

    def _bodies(self, group: DesignGroup, model: mujoco.MjModel, where: str) -> np.ndarray:
        ids = np.array([body_id(model, b, where) for b in group.bodies], dtype=int)
        massless = [b for b, i in zip(group.bodies, ids, strict=True) if model.body_mass[i] <= 0]
        if massless:
            raise DesignError(f"{where}: bodies {massless} have no mass for the factor to scale")
        return ids

    def bind(self, group: DesignGroup, spec: mujoco.MjSpec, model: mujoco.MjModel, where: str) -> LawOptions:
        masses = model.body_mass[self._bodies(group, model, where)]
        return MassOptions(masses=tuple(float(m) for m in masses))

    def hardware_values(self, group: DesignGroup, factor: float) -> list[HardwareValue]:
        options = group.options
        assert isinstance(options, MassOptions)
        return [
            HardwareValue(group.name, f"{body} mass", "mass", factor, mass, mass * factor, self.name)
            for body, mass in zip(group.bodies, bound_figures(group, options.masses), strict=True)
        ]

    def prepare(
        self, group: DesignGroup, spec: mujoco.MjSpec, model: mujoco.MjModel, where: str
    ) -> ModelEdit:
        return _MassEdit(self._bodies(group, model, where))


LINK_LENGTH = LinkLengthLaw()
MASS = MassLaw()
