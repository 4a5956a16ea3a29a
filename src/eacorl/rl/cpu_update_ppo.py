"""rsl_rl's PPO with its update tuned for CPUs: more threads than the rollout, and torch's fused Adam.

While collecting, the networks run one small batch per step between MuJoCo's threaded rollouts: one torch
thread is fastest there, as more spin against MuJoCo's threads for the same cores. The update runs alone,
on batches of thousands of samples, and is faster on every core of a machine that runs nothing else
(0.19 s -> 0.12-0.15 s per quick-preset update measured on 2 cores; beside one other busy process it is
7-10x slower instead, as torch's threads wait on the one that lost its core).

rsl_rl builds a plain Adam, which on CPU runs ~10 small ops per parameter tensor and step; torch's fused
CPU Adam does the same update in one kernel (557 -> 133 us per step for the quick network's 21 tensors,
~10 % of its update; results equal to float rounding). Select the class with
``{"class_name": "eacorl.rl.cpu_update_ppo:CpuUpdatePPO"}`` as rsl_rl's algorithm.
"""

from __future__ import annotations

import os
from typing import Any

import torch
from rsl_rl.algorithms import PPO


class CpuUpdatePPO(PPO):
    """PPO whose `update` runs on `update_threads` torch threads (0: every core) with a fused Adam; on
    other devices it is rsl_rl's PPO unchanged."""

    def __init__(self, *args: Any, update_threads: int = 0, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.update_threads = update_threads or os.cpu_count() or 1
        self._on_cpu = torch.device(self.device).type == "cpu"
        self._fused_adam = self._on_cpu and type(self.optimizer) in (torch.optim.Adam, torch.optim.AdamW)
        if self._fused_adam:
            params = [p for group in self.optimizer.param_groups for p in group["params"]]
            self.optimizer = type(self.optimizer)(params, lr=self.learning_rate, fused=True)

    def update(self) -> dict[str, float]:
        if not self._on_cpu:
            return super().update()
        collection_threads = torch.get_num_threads()
        torch.set_num_threads(self.update_threads)
        try:
            return super().update()
        finally:
            torch.set_num_threads(collection_threads)

    def load(self, *args: Any, **kwargs: Any) -> Any:
        # Optimizer.load_state_dict takes the saved groups' options, `fused` among them: keep the fused
        # kernel for checkpoints written by a plain Adam (older runs, another device).
        result = super().load(*args, **kwargs)
        if self._fused_adam:
            for group in self.optimizer.param_groups:
                group["fused"], group["foreach"] = True, None
        return result
