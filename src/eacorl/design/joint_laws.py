"""Design laws on joints: a parallel spring (joint stiffness), written into each design's model copy.

The factor d sets a spring of stiffness k d (k: the group's `stiffness`, N·m/rad on a hinge, N/m on a slide)
in parallel with whatever the joint has: jnt_stiffness = model's own + k d, about the joint's springref.
MuJoCo reads jnt_stiffness in the passive force of every step, so the field alone acts (no compile, no
mj_setConst).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from eacorl.design.errors import DesignError
from eacorl.design.laws import DesignGroup, LawOptions, ModelEdit, ModelLaw, Targets, bound_figures, joint_id
from eacorl.design.quantities import HardwareValue

# The hardware kind of a spring on each joint type that a spring can act on.
_SPRING_KINDS = {
    mujoco.mjtJoint.mjJNT_HINGE: "rotational_stiffness",
    mujoco.mjtJoint.mjJNT_SLIDE: "linear_stiffness",
}


@dataclass(frozen=True)
class StiffnessOptions(LawOptions):
    stiffness: float = math.nan  # k: the spring at factor 1, N·m/rad (hinge) or N/m (slide)
    kinds: tuple[str, ...] = ()  # each joint's spring kind (rotational/linear), read from the model


class _StiffnessEdit(ModelEdit):
    def __init__(self, joints: np.ndarray, own: np.ndarray, stiffness: float) -> None:
        self.joints = joints
        self.own = own  # the model's own stiffness of each joint
        self.stiffness = stiffness

    def write_model(self, model: mujoco.MjModel, factor: float) -> None:
        model.jnt_stiffness[self.joints] = self.own + self.stiffness * factor


class StiffnessLaw(ModelLaw):
    name = "stiffness"
    targets = Targets.JOINTS
    option_keys = frozenset({"stiffness"})
    options_type = StiffnessOptions
    reads_model = True
    meaning = (
        "joint stiffness d: a parallel spring k·d on each joint (k: the group's stiffness; N·m/rad on a "
        "hinge, N/m on a slide), added to the model's own, about the joint's springref"
    )

    def parse_options(self, raw: Mapping[str, Any], where: str) -> StiffnessOptions:
        k = raw.get("stiffness")
        if not (isinstance(k, int | float) and math.isfinite(k) and k > 0):
            raise DesignError(
                f"{where}: law stiffness needs 'stiffness', the spring at factor 1 (N·m/rad or N/m), a "
                f"positive number; got {k!r}"
            )
        return StiffnessOptions(stiffness=float(k))

    def _joints(self, group: DesignGroup, model: mujoco.MjModel, where: str) -> np.ndarray:
        ids = np.array([joint_id(model, j, where) for j in group.joints], dtype=int)
        for joint, i in zip(group.joints, ids, strict=True):
            if mujoco.mjtJoint(model.jnt_type[i]) not in _SPRING_KINDS:
                raise DesignError(
                    f"{where}: joint '{joint}' is not a hinge or slide joint; a spring needs one"
                )
        return ids

    def bind(self, group: DesignGroup, spec: mujoco.MjSpec, model: mujoco.MjModel, where: str) -> LawOptions:
        options = group.options
        assert isinstance(options, StiffnessOptions)  # DesignGroup checked the type
        ids = self._joints(group, model, where)
        kinds = tuple(_SPRING_KINDS[mujoco.mjtJoint(model.jnt_type[i])] for i in ids)
        return StiffnessOptions(stiffness=options.stiffness, kinds=kinds)

    def hardware_values(self, group: DesignGroup, factor: float) -> list[HardwareValue]:
        options = group.options
        assert isinstance(options, StiffnessOptions)
        k = options.stiffness
        return [
            HardwareValue(group.name, f"{joint} spring", kind, factor, k, k * factor, self.name)
            for joint, kind in zip(group.joints, bound_figures(group, options.kinds), strict=True)
        ]

    def prepare(
        self, group: DesignGroup, spec: mujoco.MjSpec, model: mujoco.MjModel, where: str
    ) -> ModelEdit:
        options = group.options
        assert isinstance(options, StiffnessOptions)
        ids = self._joints(group, model, where)
        return _StiffnessEdit(ids, model.jnt_stiffness[ids].copy(), options.stiffness)


STIFFNESS = StiffnessLaw()
