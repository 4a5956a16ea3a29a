"""Design-aware PPO (rsl_rl): the actor/critic model, and the trainer the co-design loops call.

The trainer's interface (eacorl.rl.types) imports no torch; the model and the trainer are imported when
first named, so that the loops and the config checks that need only the interface stay light.
"""

from importlib import import_module
from typing import Any

from eacorl.rl.types import Evaluation, Policy, PolicyTrainer, TrainResult

_LAZY = {
    "DesignAwareMLPModel": "eacorl.rl.design_aware_model",
    "PpoTrainer": "eacorl.rl.ppo_trainer",
    "runner_cfg": "eacorl.rl.ppo_trainer",
}

__all__ = [
    "DesignAwareMLPModel",
    "Evaluation",
    "Policy",
    "PolicyTrainer",
    "PpoTrainer",
    "TrainResult",
    "runner_cfg",
]


def __getattr__(name: str) -> Any:
    if name not in _LAZY:
        raise AttributeError(f"module 'eacorl.rl' has no attribute '{name}'")
    return getattr(import_module(_LAZY[name]), name)
