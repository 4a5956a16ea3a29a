"""Design evolution: the outer loop's optimizers (CMA-ES on PyCMA by default) over the normalised design
space, behind one ask/tell seam, and their registry by name (`codesign.optimizer`)."""

from eacorl.evolution.optimizer import DesignSearch, EvaluatedDesign, Optimizer, OptimizerState
from eacorl.evolution.registry import optimizer_class, optimizer_names, register_optimizer

__all__ = [
    "DesignSearch",
    "EvaluatedDesign",
    "Optimizer",
    "OptimizerState",
    "optimizer_class",
    "optimizer_names",
    "register_optimizer",
]
