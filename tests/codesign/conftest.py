"""The stand-in trainer of the loop tests: its reward is a known function of the design.

It lives here, not in the product: its "policy" is a skill level that grows with training, and the reward
of a design is skill - ||d - d_opt||^2 plus seeded noise, so CMA-ES has a known optimum and the policy
bookkeeping of each method can be read back from the calls.
"""

from __future__ import annotations

import pickle
from pathlib import Path

import numpy as np
import pytest

from eacorl.codesign import Evaluation, Policy, TrainResult

OPTIMUM = np.array([2.6, 1.1, 3.3])


class Crash(Exception):
    pass


class QuadraticTrainer:
    optimum = OPTIMUM

    def __init__(self, noise: float = 0.02, crash_at_call: int | None = None) -> None:
        self.noise = noise
        self.crash_at_call = crash_at_call  # die in that train() call, like a `kill -9` mid-generation
        self.trained_from: list[int | None] = []  # id of the start policy of each train() call
        self.train_iterations: list[int] = []
        self.train_rates: list[float] = []
        self.continued_schedule: list[bool] = []
        self.evaluated: list[tuple[int, np.ndarray, np.ndarray]] = []  # (policy id, designs, reward)
        self.next_id = 0

    def train(
        self, policy, designs, iterations, learning_rate, seed, *, continue_schedule=False
    ) -> TrainResult:
        if len(self.trained_from) == self.crash_at_call:
            raise Crash
        self.trained_from.append(None if policy is None else policy.state["id"])
        self.train_iterations.append(iterations)
        self.train_rates.append(learning_rate)
        self.continued_schedule.append(continue_schedule)
        skill = (0.0 if policy is None else policy.state["skill"]) + 1e-3 * iterations
        # A schedule that halves the rate in every run it follows (fresh or continued); fine-tuning keeps it.
        scheduled = policy is None or continue_schedule
        new = Policy(
            {"id": self.next_id, "skill": skill, "lr": learning_rate / 2 if scheduled else learning_rate}
        )
        self.next_id += 1
        curve = np.full(iterations, skill)
        return TrainResult(new, curve, env_steps=iterations * 100)

    def learning_rate(self, policy) -> float:
        return policy.state["lr"]

    def evaluate(self, policy, designs, seed) -> Evaluation:
        rng = np.random.default_rng(seed)
        reward = policy.state["skill"] - np.sum((designs - OPTIMUM) ** 2, axis=1)
        reward = reward + self.noise * rng.standard_normal(len(designs))
        self.evaluated.append((policy.state["id"], designs.copy(), reward))
        return Evaluation(reward, np.zeros(len(designs)), env_steps=len(designs) * 10)

    def save(self, policy, path) -> None:
        Path(path).write_bytes(pickle.dumps(policy.state))

    def load(self, path) -> Policy:
        return Policy(pickle.loads(Path(path).read_bytes()))

    def export(self, policy, path) -> None:
        Path(path).write_text(f"policy {policy.state['id']}\n")


@pytest.fixture
def quadratic_trainer() -> type[QuadraticTrainer]:
    return QuadraticTrainer


@pytest.fixture
def crash() -> type[Crash]:
    return Crash
