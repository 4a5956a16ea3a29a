"""rsl_rl's PPO with its update on more CPU threads than the rollout.

While collecting, the networks run one small batch per step between MuJoCo's threaded rollouts: one torch
thread is fastest there, as more spin against MuJoCo's threads for the same cores. The update runs alone,
on batches of thousands of samples, and is faster on every core of a machine that runs nothing else
(0.19 s -> 0.12-0.15 s per quick-preset update measured on 2 cores; beside one other busy process it is
7-10x slower instead, as torch's threads wait on the one that lost its core). Select it with
``{"class_name": "eacorl.rl.threaded_update_ppo:ThreadedUpdatePPO"}`` as rsl_rl's algorithm.
"""

from __future__ import annotations

import os
from typing import Any

import torch
from rsl_rl.algorithms import PPO


class ThreadedUpdatePPO(PPO):
    """PPO whose `update` runs on `update_threads` torch threads (0: every core); CPU only."""

    def __init__(self, *args: Any, update_threads: int = 0, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.update_threads = update_threads or os.cpu_count() or 1

    def update(self) -> dict[str, float]:
        if torch.device(self.device).type != "cpu":
            return super().update()
        collection_threads = torch.get_num_threads()
        torch.set_num_threads(self.update_threads)
        try:
            return super().update()
        finally:
            torch.set_num_threads(collection_threads)
