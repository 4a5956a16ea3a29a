"""Catalog parts' masses on the motion: a drive built with a heavier or lighter part than the original's
changes the mass of the body its joint moves by the difference.

The model holds the original drive's mass, so a part adds (part's mass - original part's mass) to the body of
each joint it drives, spread as that body's own mass is (the mass law's way: the body's mass and inertia
scale together, its centre of mass stays; MuJoCo's mj_setConst re-derives what depends on them). A factor
between parts (a sweep's grid point, not a design the search asks) keeps the original's mass.

The law `part_mass` acts on the model groups DesignSpace.model_groups derives from catalog groups whose parts
give masses; a design map does not name it.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from eacorl.design.catalog import same_factor
from eacorl.design.errors import DesignError
from eacorl.design.laws import DesignGroup, LawOptions, ModelEdit, ModelLaw, Targets, body_id, register_law
from eacorl.design.quantities import HardwareValue


@dataclass(frozen=True)
class PartMassOptions(LawOptions):
    factors: tuple[float, ...] = ()  # the catalog group's part factors
    added: tuple[tuple[float, ...], ...] = ()  # [part][body]: kg each part adds to each of the group's bodies


class _PartMassEdit(ModelEdit):
    set_const = True

    def __init__(self, bodies: np.ndarray, options: PartMassOptions) -> None:
        self.bodies = bodies
        self.factors = options.factors
        self.added = np.array(options.added)

    def write_model(self, model: mujoco.MjModel, factor: float) -> None:
        k = next((k for k, f in enumerate(self.factors) if same_factor(f, factor)), None)
        if k is None:
            return
        mass = model.body_mass[self.bodies]
        model.body_inertia[self.bodies] *= ((mass + self.added[k]) / mass)[:, None]
        model.body_mass[self.bodies] = mass + self.added[k]


class PartMassLaw(ModelLaw):
    name = "part_mass"
    targets = Targets.BODIES
    options_type = PartMassOptions
    meaning = (
        "part mass: the catalog part of factor d adds its mass less the original part's to the body of each "
        "joint it drives (mass and inertia scaled together, centre of mass kept); kg"
    )

    def parse_options(self, raw: Mapping[str, Any], where: str) -> PartMassOptions:
        raise DesignError(
            f"{where}: law part_mass comes from an actuator's catalog, whose parts give their masses; "
            "a design map does not name it"
        )

    def hardware_values(self, group: DesignGroup, factor: float) -> list[HardwareValue]:
        return []  # the catalog group's own values name the parts

    def prepare(
        self, group: DesignGroup, spec: mujoco.MjSpec, model: mujoco.MjModel, where: str
    ) -> ModelEdit:
        options = group.options
        assert isinstance(options, PartMassOptions)  # DesignGroup checked the type
        bodies = np.array([body_id(model, b, where) for b in group.bodies], dtype=int)
        light = [b for b, i in zip(group.bodies, bodies, strict=True) if model.body_mass[i] <= 0]
        if light:
            raise DesignError(f"{where}: bodies {light} have no mass for a part's mass to join")
        return _PartMassEdit(bodies, options)


PART_MASS = register_law(PartMassLaw())
