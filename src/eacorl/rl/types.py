"""What the co-design loops need from reinforcement learning: train a policy on designs, evaluate it.

The loops (eacorl.codesign) are written once against this interface; `eacorl.rl.PpoTrainer` implements it
with rsl_rl's PPO on the batched MuJoCo environments. It lives here, below the loops, so that the trainer
does not import the layer that calls it; it imports no torch.

Fitness (SPEC.md section 1) is defined by `evaluate`: after a generation's training, every environment
runs one full episode with the policy's deterministic (mean) action from a fresh randomised start; a
design's reward is the mean return of its N_exp environments, and J_pop(d) = -reward. EA-CoRL, PT-FT and
the fixed reference all use this same evaluation.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

import numpy as np


@dataclass
class Policy:
    """An opaque, copyable snapshot of everything needed to continue training (networks, optimiser, ...)."""

    state: dict[str, Any]


@dataclass
class TrainResult:
    policy: Policy
    iteration_rewards: np.ndarray  # mean episode reward per PPO iteration (learning curves)
    env_steps: int  # environment steps consumed


@dataclass
class Evaluation:
    reward: np.ndarray  # [n_designs] mean episode return over the environments that ran each design
    success: np.ndarray  # [n_designs] the task's success measure per design (NaN when the task has none)
    env_steps: int
    # [n_designs] per named episode metric of the task (e.g. the head's highest point above the bar)
    metrics: dict[str, np.ndarray] = field(default_factory=dict)


class PolicyTrainer(Protocol):
    def train(
        self,
        policy: Policy | None,
        designs: np.ndarray,
        iterations: int,
        learning_rate: float,
        seed: int,
        *,
        continue_schedule: bool = False,
    ) -> TrainResult:
        """Train from `policy` (None: fresh networks) on designs [n, G]; return a new snapshot.

        Fresh networks follow the cfg's learning-rate schedule; a snapshot is fine-tuned at the fixed
        `learning_rate`, unless `continue_schedule` (one training run in chunks, e.g. PT-FT's pre-training).
        """
        ...

    def learning_rate(self, policy: Policy) -> float:
        """The learning rate the snapshot's training ended at (where a schedule had taken it)."""
        ...

    def evaluate(self, policy: Policy, designs: np.ndarray, seed: int) -> Evaluation: ...

    def save(self, policy: Policy, path: str | Path) -> None: ...

    def load(self, path: str | Path) -> Policy: ...

    def export(self, policy: Policy, path: str | Path) -> None:
        """Write the policy for deployment (ONNX)."""
        ...
