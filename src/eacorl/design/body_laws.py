"""Design laws on bodies: link length (a model compiled per design) and mass (fields and mj_setConst).

Link length stretches each named body by the factor s along its axis u (in the body's frame; by default the
direction of its only child body). Every point p of the body maps to A p with A = I + (s - 1) u u^T: child
body frames, geom centres, sites, joints, cameras and lights move out along u, perpendicular offsets stay.
Geoms keep their cross-section: the size along u grows by s (a capsule's or cylinder's half-length when
its axis is u, a box's or ellipsoid's half-size on the axis along u), sizes across u stay, spheres keep their
radius. A geom axis within 1 degree of along or across u counts as exactly so (stock models round their
angles). A body's own position (its parent's length) does not change.

Mass follows a link of constant linear density. An explicit <inertial> gets mass s m, its centre A c and
the inertia of the stretched mass: with the second moments C = tr(I)/2 - I about the centre of mass,
C' = s A C A^T and I' = tr(C') - C' (a thin rod along u: m L^2 / 12 -> (s m) (s L)^2 / 12; about u: s I).
A body whose inertia MuJoCo derives from its geoms gets what the compiler derives from the stretched geoms
(a geom given by its mass keeps its density).

The mass law multiplies a body's mass and inertia by the factor (a denser material, the same shape) in the
compiled model and lets mj_setConst re-derive what depends on them (subtree masses, dof_M0, the solver's
inverse weights), as a compile would.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import mujoco
import numpy as np

from eacorl.design.errors import DesignError
from eacorl.design.hardware import HardwareValue
from eacorl.design.laws import LawOptions, ModelEdit, ModelLaw, Targets, body_id, bound_figures

if TYPE_CHECKING:
    from eacorl.design.design_space import DesignGroup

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


@dataclass(frozen=True)
class BodyStretch:
    """What stretching one body changes, read once from the robot's spec and compiled model."""

    body: str
    axis: np.ndarray  # unit, body frame
    length: float  # how far the body reaches along its axis at factor 1 (m)
    children: tuple[np.ndarray, ...]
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
        children = tuple(np.array(c.pos, dtype=float) for c in body.bodies)
        if axis is None:
            if len(children) != 1 or np.linalg.norm(children[0]) < _TOL:
                raise DesignError(
                    f"{where}: has {len(children)} child bodies; with other than one child (away from its "
                    "origin) the group needs an 'axis' (in the body's frame)"
                )
            u = children[0] / np.linalg.norm(children[0])
        else:
            u = np.asarray(axis, dtype=float)
        from_geoms = (
            not body.explicitinertial
            or spec.compiler.inertiafromgeom == mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_TRUE
        )
        geoms = tuple(
            cls._geom(model, g, u, from_geoms, f"{where}, geom '{g.name or f'#{i}'}'")
            for i, g in enumerate(body.geoms)
        )
        reach = [float(u @ c) for c in children]
        reach += [float(u @ g.pos) + (g.size[g.grows] if g.grows is not None else 0.0) for g in geoms]
        length = max(reach, default=0.0)
        if length <= _TOL:
            raise DesignError(f"{where}: nothing of it reaches out along its axis {u.round(4).tolist()}")
        inertial = None
        if not from_geoms:
            rot = np.zeros(9)
            mujoco.mju_quat2Mat(rot, model.body_iquat[bid])
            rot = rot.reshape(3, 3)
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
        return cls(name, u, length, children, geoms, points, inertial)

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
        rot = np.zeros(9)
        mujoco.mju_quat2Mat(rot, model.geom_quat[gid])
        u_local = rot.reshape(3, 3).T @ u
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
        body = spec.body(self.body)
        for child, pos in zip(body.bodies, self.children, strict=True):
            child.pos = stretch @ pos
        for kind, positions in self.points.items():
            for element, pos in zip(getattr(body, kind), positions, strict=True):
                element.pos = stretch @ pos
        for geom, plan in zip(body.geoms, self.geoms, strict=True):
            size = plan.size.copy()
            if plan.grows is not None:
                size[plan.grows] *= s
            geom.fromto = np.full(6, np.nan)  # the frame below replaces the segment
            geom.alt.type = mujoco.mjtOrientation.mjORIENTATION_QUAT
            geom.pos = stretch @ plan.pos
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
            body.ipos = stretch @ self.inertial.ipos
            body.inertia = principal
            body.iquat = quat
            body.ialt.type = mujoco.mjtOrientation.mjORIENTATION_QUAT
            body.fullinertia = np.r_[np.nan, np.zeros(5)]


@dataclass(frozen=True)
class LinkLengthOptions(LawOptions):
    axis: tuple[float, float, float] | None = None  # unit, in each body's frame; None: towards its only child
    lengths: tuple[float, ...] = ()  # each body's length at factor 1 (m), read from the model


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
        "link length d: each body stretched by d along its axis (child bodies, geoms, sites, centre of mass "
        "move out; cross-sections kept), mass·d at constant linear density, inertia of the stretched mass; "
        "length in m"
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
