"""Design evolution: CMA-ES (PyCMA) over the normalised design space."""

from eacorl.evolution.cmaes_driver import CmaesDriver, EvaluatedDesign

__all__ = ["CmaesDriver", "EvaluatedDesign"]
