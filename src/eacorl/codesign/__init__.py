"""The co-design loops of SPEC.md section 1 (EA-CoRL, PT-FT and the fixed-design reference)."""

from eacorl.codesign.loop import CodesignResult, run_codesign
from eacorl.codesign.run_store import RunStore
from eacorl.codesign.trainer import Evaluation, Policy, PolicyTrainer, TrainResult

__all__ = [
    "CodesignResult",
    "Evaluation",
    "Policy",
    "PolicyTrainer",
    "RunStore",
    "TrainResult",
    "run_codesign",
]
