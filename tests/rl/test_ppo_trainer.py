"""PpoTrainer on a tiny real vectorised env whose optimal action depends on the design."""

from __future__ import annotations

import copy
import glob

import numpy as np
import onnx
import pytest
import torch
from onnx.reference import ReferenceEvaluator
from rsl_rl.env import VecEnv
from tensordict import TensorDict

from eacorl.config.schema import PpoCfg
from eacorl.rl.ppo_trainer import PpoTrainer
from eacorl.rl.runner_config import runner_cfg
from eacorl.rl.types import Policy


class GearedReachEnv(VecEnv):
    """Batched 1-D reach: x' = x + d * clip(a, -1, 1), reward -(x' - goal)^2.

    The design factor d is the gear: the best action is -(x - goal) / d, so no design-blind policy is
    optimal for two designs at once. Follows the env contract: obs groups "policy" ([x - goal, x]),
    "design" ([d]) and "privileged" ([d * (x - goal)]); extras "time_outs", "log" and, on done steps,
    "episode_success" (|x - goal| < 0.1 at the end).
    """

    def __init__(self, num_envs: int = 64, max_episode_length: int = 10) -> None:
        self.num_envs = num_envs
        self.num_actions = 1
        self.max_episode_length = max_episode_length
        self.device = "cpu"
        self.cfg = {"name": "geared_reach"}
        self.episode_length_buf = torch.zeros(num_envs, dtype=torch.long)
        self.x = torch.zeros(num_envs)
        self.goal = torch.zeros(num_envs)
        self.design = torch.ones(num_envs, 1)
        self.design_index = np.zeros(num_envs, dtype=int)
        self.generator = torch.Generator().manual_seed(0)

    def seed(self, seed: int) -> None:
        self.generator.manual_seed(seed)

    def episode_log(self) -> dict[str, float]:
        return {}

    def set_designs(self, designs: np.ndarray) -> None:
        designs = np.asarray(designs, dtype=np.float32)
        self.design_index = np.arange(self.num_envs) // (self.num_envs // len(designs))
        self.design = torch.as_tensor(designs[self.design_index])
        self.reset()

    def reset(self) -> TensorDict:
        self._reset(torch.ones(self.num_envs, dtype=torch.bool))
        return self.get_observations()

    def _reset(self, ids: torch.Tensor) -> None:
        n = int(ids.sum())
        self.x[ids] = torch.rand(n, generator=self.generator) * 4.0 - 2.0
        self.goal[ids] = torch.rand(n, generator=self.generator) * 2.0 - 1.0
        self.episode_length_buf[ids] = 0

    def get_observations(self) -> TensorDict:
        error = (self.x - self.goal).unsqueeze(1)
        return TensorDict(
            {"policy": torch.cat([error, self.x.unsqueeze(1)], 1), "design": self.design.clone(),
             "privileged": self.design * error},
            batch_size=[self.num_envs],
        )  # fmt: skip

    def step(self, actions: torch.Tensor) -> tuple[TensorDict, torch.Tensor, torch.Tensor, dict]:
        # In place: rsl_rl steps under torch.inference_mode(), and a buffer re-created there could not be
        # updated in place by a later reset() outside it.
        self.x += self.design[:, 0] * actions[:, 0].clamp(-1.0, 1.0)
        error = self.x - self.goal
        rewards = -error.square()
        self.episode_length_buf += 1
        dones = self.episode_length_buf >= self.max_episode_length
        extras = {"time_outs": dones.clone(), "log": {"/reach/abs_error": error.abs().mean()}}
        if dones.any():
            extras["episode_success"] = dones & (error.abs() < 0.1)
            self._reset(dones)
        return self.get_observations(), rewards, dones, extras


def toy_ppo_cfg() -> PpoCfg:
    """The real PpoCfg, sized for the toy env."""
    return PpoCfg(
        num_steps_per_env=20,
        learning_rate=3e-3,
        num_learning_epochs=4,
        gamma=0.9,
        entropy_coef=0.0,
        init_noise_std=0.5,
        actor_hidden_dims=(32, 32),
        critic_hidden_dims=(32, 32),
        design_encoder_dims=(16,),
        design_latent_dim=4,
    )


DESIGNS = np.array([[0.5], [2.0]])


@pytest.fixture(scope="module")
def trainer() -> PpoTrainer:
    return PpoTrainer(GearedReachEnv(), toy_ppo_cfg(), log_dir=None, seed=1)


@pytest.fixture(scope="module")
def base(trainer: PpoTrainer):
    return trainer.train(None, DESIGNS, iterations=40, learning_rate=3e-3, seed=0)


def _same_state(a: Policy, b: Policy) -> bool:
    sa, sb = a.state["actor_state_dict"], b.state["actor_state_dict"]
    return a.state["iter"] == b.state["iter"] and all(torch.equal(sa[k], sb[k]) for k in sa)


def test_runner_cfg_maps_fields():
    cfg = runner_cfg(toy_ppo_cfg())
    assert cfg["algorithm"]["schedule"] == "adaptive" and cfg["num_steps_per_env"] == 20
    assert cfg["actor"]["distribution_cfg"]["init_std"] == 0.5
    assert cfg["critic"]["hidden_dims"] == [32, 32] and cfg["actor"]["obs_normalization"] is True
    assert runner_cfg(vars(toy_ppo_cfg())) == cfg  # a plain mapping with the same fields works too
    assert cfg["obs_groups"]["critic"] == ["policy", "design"]
    privileged = runner_cfg(toy_ppo_cfg(), privileged_critic=True)["obs_groups"]
    assert privileged == {"actor": ["policy", "design"], "critic": ["policy", "design", "privileged"]}


def test_training_improves_reward(trainer: PpoTrainer, base):
    curve = base.iteration_rewards
    assert curve.shape == (40,) and not np.isnan(curve).any()  # episodes (10 steps) end every iteration
    assert curve[-5:].mean() > curve[:5].mean() + 0.5
    assert base.env_steps == 64 * 20 * 40
    assert base.policy.state["iter"] == 40
    # Base training follows the cfg's adaptive schedule, which moves the learning rate.
    assert base.policy.state["optimizer_state_dict"]["param_groups"][0]["lr"] != 3e-3
    assert trainer.runner.alg.critic.obs_groups == ["policy", "privileged"]


def test_evaluate_per_design(trainer: PpoTrainer, base):
    fresh = trainer.train(None, DESIGNS, iterations=0, learning_rate=3e-3, seed=0).policy
    before, after = trainer.evaluate(fresh, DESIGNS, seed=0), trainer.evaluate(base.policy, DESIGNS, seed=0)
    assert after.reward.shape == after.success.shape == (2,)
    assert after.env_steps == 64 * 10
    assert (after.reward > before.reward).all()
    assert (
        (after.success >= 0) & (after.success <= 1)
    ).all() and after.success.mean() > before.success.mean()
    # Deterministic: same policy, same designs, same numbers.
    np.testing.assert_array_equal(trainer.evaluate(base.policy, DESIGNS, seed=0).reward, after.reward)
    # Per-design averaging follows design_index: the stronger gear (2.0) reaches better, in either order.
    swapped = trainer.evaluate(base.policy, DESIGNS[::-1], seed=0)
    assert after.reward[1] > after.reward[0] and swapped.reward[0] > swapped.reward[1]


def test_snapshot_is_independent_and_training_reproducible(trainer: PpoTrainer, base):
    kept = copy.deepcopy(base.policy)
    first = trainer.train(base.policy, DESIGNS, iterations=3, learning_rate=1e-3, seed=0)
    second = trainer.train(base.policy, DESIGNS, iterations=3, learning_rate=1e-3, seed=0)
    assert _same_state(base.policy, kept)
    assert _same_state(first.policy, second.policy)
    np.testing.assert_array_equal(first.iteration_rewards, second.iteration_rewards)
    assert not _same_state(first.policy, base.policy) and first.policy.state["iter"] == 43


def test_fixed_learning_rate_is_honoured(trainer: PpoTrainer, base):
    # The cfg's schedule is adaptive, and a large KL-unaware step would move it: adaptation must not.
    result = trainer.train(base.policy, DESIGNS, iterations=3, learning_rate=0.05, seed=0)
    assert result.policy.state["optimizer_state_dict"]["param_groups"][0]["lr"] == 0.05
    assert trainer.runner.alg.learning_rate == 0.05


def test_a_continued_schedule_goes_on_adapting_the_rate(trainer: PpoTrainer, base):
    # PT-FT's pre-training in chunks: the adaptive schedule acts from the rate handed over.
    result = trainer.train(
        base.policy, DESIGNS, iterations=3, learning_rate=0.05, seed=0, continue_schedule=True
    )
    assert trainer.learning_rate(result.policy) != 0.05
    assert (
        trainer.learning_rate(base.policy)
        == base.policy.state["optimizer_state_dict"]["param_groups"][0]["lr"]
    )


def test_save_load_round_trip(trainer: PpoTrainer, base, tmp_path):
    path = tmp_path / "pi.pt"
    trainer.save(base.policy, str(path))
    assert not (tmp_path / "pi.pt.tmp").exists()
    loaded = trainer.load(str(path))
    assert _same_state(loaded, base.policy)
    np.testing.assert_array_equal(
        trainer.evaluate(loaded, DESIGNS, seed=0).reward,
        trainer.evaluate(base.policy, DESIGNS, seed=0).reward,
    )


def test_onnx_export_matches_torch(trainer: PpoTrainer, base, tmp_path):
    path = tmp_path / "policy.onnx"
    trainer.export(base.policy, str(path))
    model = onnx.load(str(path))
    onnx.checker.check_model(model)
    assert [i.name for i in model.graph.input] == ["obs", "design"]
    assert [o.name for o in model.graph.output] == ["actions"]
    actor = trainer.runner.get_inference_policy()
    evaluator = ReferenceEvaluator(model)
    outputs = []
    for design in (0.5, 2.0):
        obs = TensorDict(
            {"policy": torch.tensor([[0.7, 0.3]]), "design": torch.tensor([[design]])}, batch_size=[1]
        )
        with torch.inference_mode():
            expected = actor(obs).numpy()
        (actions,) = evaluator.run(None, {"obs": obs["policy"].numpy(), "design": obs["design"].numpy()})
        np.testing.assert_allclose(actions, expected, rtol=1e-5, atol=1e-6)
        outputs.append(actions)
    assert not np.allclose(*outputs)  # the design encoder is inside the exported graph


def test_tensorboard_log_continues_across_calls(tmp_path):
    logged = PpoTrainer(GearedReachEnv(num_envs=16), toy_ppo_cfg(), log_dir=str(tmp_path), seed=0)
    first = logged.train(None, DESIGNS, iterations=2, learning_rate=1e-3, seed=0)
    logged.train(first.policy, DESIGNS, iterations=2, learning_rate=1e-3, seed=0)
    assert glob.glob(str(tmp_path / "events.out.tfevents.*"))
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    events = EventAccumulator(str(tmp_path))
    events.Reload()
    # In the order written: TensorBoard reads a folder's event files in name order, and a name's writer count
    # sorts "10" before "9".
    scalars = sorted(events.Scalars("Loss/learning_rate"), key=lambda e: e.wall_time)
    assert [e.step for e in scalars] == [0, 1, 2, 3]


class RampRecordingEnv(GearedReachEnv):
    """GearedReachEnv that records each penalty ramp (start step, ramp steps) the trainer sets."""

    def __init__(self) -> None:
        super().__init__(num_envs=16)
        self.ramps: list[tuple[int, int]] = []

    def set_penalty_ramp(self, start_step: int, ramp_steps: int) -> None:
        self.ramps.append((start_step, ramp_steps))


def test_penalty_curriculum_follows_the_policy_iterations_and_ends_at_full_weights() -> None:
    env = RampRecordingEnv()
    cfg = toy_ppo_cfg()  # 20 steps per env and iteration
    trainer = PpoTrainer(env, cfg, log_dir=None, seed=0, penalty_curriculum_iterations=3)
    first = trainer.train(None, DESIGNS, 2, 1e-3, seed=0).policy
    second = trainer.train(first, DESIGNS, 2, 1e-3, seed=1).policy  # continues the ramp at iteration 2
    trainer.train(second, DESIGNS, 1, 1e-4, seed=2)  # past the ramp: full weights from the start
    assert env.ramps == [(0, 60), (0, 0), (40, 60), (0, 0), (80, 60), (0, 0)]
    assert second.state["iter"] == 4


def test_update_runs_on_its_own_thread_count_and_collection_on_one(monkeypatch) -> None:
    from rsl_rl.algorithms import PPO

    update_threads: list[int] = []
    parent_update = PPO.update

    def recording_update(self):
        update_threads.append(torch.get_num_threads())
        return parent_update(self)

    monkeypatch.setattr(PPO, "update", recording_update)
    cfg = toy_ppo_cfg()
    cfg.update_torch_threads = 2
    trainer = PpoTrainer(GearedReachEnv(num_envs=16), cfg, log_dir=None, seed=0)
    trainer.train(None, DESIGNS, iterations=2, learning_rate=1e-3, seed=0)
    assert update_threads == [2, 2]
    assert torch.get_num_threads() == cfg.torch_threads == 1  # restored for the next collection
    assert runner_cfg(cfg)["algorithm"]["update_threads"] == 2


def test_cpu_update_runs_a_fused_adam_that_matches_rsl_rls_plain_one() -> None:
    fused = PpoTrainer(GearedReachEnv(num_envs=16), toy_ppo_cfg(), log_dir=None, seed=0)
    assert all(group["fused"] for group in fused.runner.alg.optimizer.param_groups)
    plain = PpoTrainer(GearedReachEnv(num_envs=16), toy_ppo_cfg(), log_dir=None, seed=0)
    alg = plain.runner.alg
    alg.optimizer = torch.optim.Adam(alg.optimizer.param_groups[0]["params"], lr=alg.learning_rate)
    alg._fused_adam = False
    after_fused = fused.train(None, DESIGNS, 2, 1e-3, seed=0).policy.state["actor_state_dict"]
    after_plain = plain.train(None, DESIGNS, 2, 1e-3, seed=0).policy.state["actor_state_dict"]
    start = plain._fresh.state["actor_state_dict"]
    assert any(not torch.equal(value, start[name]) for name, value in after_plain.items())  # it learnt
    for name, value in after_plain.items():
        torch.testing.assert_close(after_fused[name], value, rtol=1e-4, atol=1e-5)


def test_a_plain_adam_checkpoint_is_restored_into_the_fused_adam() -> None:
    trainer = PpoTrainer(GearedReachEnv(num_envs=16), toy_ppo_cfg(), log_dir=None, seed=0)
    policy = trainer.train(None, DESIGNS, 1, 1e-3, seed=0).policy
    written_by_plain_adam = copy.deepcopy(policy.state)
    for group in written_by_plain_adam["optimizer_state_dict"]["param_groups"]:
        group["fused"] = None
    trainer.train(Policy(written_by_plain_adam), DESIGNS, 1, 1e-3, seed=1)
    optimizer = trainer.runner.alg.optimizer
    assert all(group["fused"] for group in optimizer.param_groups)
    # Adam's state went on from the checkpoint's: its step count grew by one update's gradient steps.
    alg = trainer.runner.alg
    restored_step = written_by_plain_adam["optimizer_state_dict"]["state"][0]["step"]
    steps_per_update = alg.num_learning_epochs * alg.num_mini_batches
    assert optimizer.state_dict()["state"][0]["step"] == restored_step + steps_per_update


class StepCountEnv(GearedReachEnv):
    """Reward 1 per step: an episode's return is its length, so a cut-short episode shows in the curve."""

    def step(self, actions: torch.Tensor) -> tuple[TensorDict, torch.Tensor, torch.Tensor, dict]:
        obs, _, dones, extras = super().step(actions)
        return obs, torch.ones(self.num_envs), dones, extras


def test_learning_curve_counts_only_episodes_that_ran_from_a_reset() -> None:
    """Training starts with random episode lengths (every env's first episode is cut short): the curve
    counts only the episodes that started from a reset, so every counted return is the full 10 steps."""
    env = StepCountEnv(max_episode_length=10)
    cfg = toy_ppo_cfg()
    cfg.num_steps_per_env = 4
    trainer = PpoTrainer(env, cfg, log_dir=None, seed=1)
    for policy in (None, trainer.train(None, DESIGNS, 3, 3e-3, seed=0).policy):  # fresh, and continued
        curve = trainer.train(policy, DESIGNS, iterations=8, learning_rate=3e-3, seed=1).iteration_rewards
        assert np.isnan(curve[:2]).all()  # 8 steps: no episode from a reset has ended yet
        np.testing.assert_array_equal(curve[2:], 10.0)
