"""A GPU step that never waits on the host: the host synchronisations of a step, counted on the CPU.

What a GPU would wait for is counted where it is asked for, in two ways:

- torch's profiler records the aten ops as they nest; counted are those that read the device on the
  host: `aten::_local_scalar_dense` (`.item()`, `bool(t)`, `if t.any():`, `float(t)`), `aten::nonzero`
  (a shape that depends on the data: `nonzero`, `torch.where(mask)`, a bool-mask index, which calls it)
  and `aten::masked_select`. An op inside another counted one counts once (`if t.any():` is is_nonzero
  -> item -> _local_scalar_dense).
- a torch function mode sees the calls that copy to or from the host, which on a CPU-only run are no aten
  op, or one that does not say so (`.cpu()` of a CPU tensor is an `aten::to` that records no device):
  to the host `Tensor.cpu` and `.tolist` (`.numpy()` and `np.asarray(t)` of a GPU tensor fail unless a
  counted `.cpu()` came first); from it `torch.tensor`, `torch.as_tensor`, `torch.asarray`,
  `torch.from_numpy` and `Tensor.new_tensor` of host data, an index or a value given as a list or an
  array, and a Python number written through tensor indices or to one element (`t[ids] = 0.0`: torch
  makes the number a CPU tensor for a CUDA one and copies it to the device). A number written through a
  basic index is a fill kernel, and through one bool mask a masked_fill whose scalar is read from host
  memory: neither is counted. Each call is recorded as a profiler range, so it counts in its part.

What the counter cannot see: a `.to(device)` between two devices (a CPU-only run has one), a sync inside
an aten op that calls no counted op, the caching allocator's, a copy made by a torch call inside another
(the function mode is off within the call it handles: torch.nn.functional's Python code), and what C or
NumPy code does outside torch.

The physics backend's own host boundary is left out: C MuJoCo is NumPy and C by nature, so the simulator's
`step` and `reset_where` are replaced by torch-only stubs (time advances, states are written), and what is
measured is the env and the task around them. No GPU figure is measured here.
"""

from __future__ import annotations

import contextlib
from collections import Counter
from collections.abc import Callable

import numpy as np
import pytest
import torch
from rsl_rl.utils import check_nan
from torch.autograd.profiler_util import FunctionEvent
from torch.overrides import TorchFunctionMode
from torch.profiler import ProfilerActivity, profile, record_function

from eacorl.config import load_config
from eacorl.config.schema import EnvCfg, EvolutionCfg, PpoCfg, RunCfg
from eacorl.design.design_map import design_map_for
from eacorl.envs.vec_env import CodesignVecEnv
from eacorl.rl.evaluation import evaluate_designs
from eacorl.rl.ppo_trainer import PpoTrainer
from eacorl.tasks.chinup.config import ChinupCfg
from eacorl.tasks.chinup.env import make_env as make_chinup_env
from eacorl.tasks.gearlift.env import make_env as make_gearlift_env

SYNC_OPS = {"aten::_local_scalar_dense", "aten::nonzero", "aten::masked_select"}
_CROSSING = "host_crossing::"  # the profiler range a call across the host boundary is recorded in
_HOST_ONLY = "host_only::"  # that of a call whose reads are of host memory only
_TO_HOST = {"cpu", "tolist"}
_FROM_HOST = {"tensor", "as_tensor", "asarray", "from_numpy"}

# The syncs each part of a step may make.
# env.step: none (finished envs are a mask, Simulator.reset_where; episode figures summed on the device).
ENV_STEP = Counter()
# The parts of rsl_rl's rollout step (OnPolicyRunner.learn) around it, not the env's code:
RSL_RL_STEP = {
    # GaussianDistribution.sample -> torch.normal(mean, std), which checks std >= 0 on the host
    "act": Counter({"aten::_local_scalar_dense": 2}),
    # check_nan: `if torch.isnan(t).any():` of each observation group (policy, privileged, design), the
    # rewards and the dones
    "check_nan": Counter({"aten::_local_scalar_dense": 5}),
    "alg.process_env_step": Counter(),
    # eacorl's EpisodeReturnLogger (rl/training_log.py) sums the ended returns on the device; rsl_rl's own
    # Logger reads nothing without a log dir
    "logger.process_env_step": Counter(),
}


def _host_data(value: object) -> bool:
    """A list or an array, or a tuple holding one: data that a tensor is made of on the host."""
    if isinstance(value, tuple):
        return any(_host_data(item) for item in value)
    return isinstance(value, list | np.ndarray)


def _number_write(tensor: torch.Tensor, index: object) -> str:
    """How `tensor[index] = <a Python number>` runs on a GPU, where torch makes the number a CPU scalar:
    "fill" (a basic index: a fill kernel), "masked_fill" (one bool mask: the scalar is read on the host, no
    sync) or "copy" (tensor indices, or one element: the scalar is copied to the device, a sync)."""
    indices = index if isinstance(index, tuple) else (index,)
    tensors = [i for i in indices if isinstance(i, torch.Tensor)]
    if tensors:
        return "masked_fill" if len(tensors) == 1 and tensors[0].dtype == torch.bool else "copy"
    integers = sum(isinstance(i, int) and not isinstance(i, bool) for i in indices)
    return "copy" if integers == tensor.dim() else "fill"


def _host_crossing(func: Callable, args: tuple, kwargs: dict) -> str | None:
    """The range a torch call is recorded in: the copy across the host boundary it makes on a GPU
    (_CROSSING), or that it reads only host memory (_HOST_ONLY); None for neither."""
    name = getattr(func, "__name__", "")
    if name in _TO_HOST:
        return f"{_CROSSING}Tensor.{name} to host"
    if name in _FROM_HOST and not isinstance(args[0] if args else kwargs.get("data"), torch.Tensor):
        return f"{_CROSSING}torch.{name} from host"
    if name == "new_tensor" or (name in ("__getitem__", "__setitem__") and _host_data(args[1:])):
        return f"{_CROSSING}Tensor.{name} from host"
    if name == "__setitem__" and isinstance(args[2], int | float):
        write = _number_write(args[0], args[1])
        if write == "copy":
            return f"{_CROSSING}Tensor.__setitem__ of a number from host"
        return f"{_HOST_ONLY}{write}" if write == "masked_fill" else None
    return None


class _HostCrossings(TorchFunctionMode):
    """Records each torch call that crosses the host boundary, or reads only the host, as a profiler range."""

    def __torch_function__(
        self, func: Callable, types: tuple, args: tuple = (), kwargs: dict | None = None
    ) -> object:
        kwargs = kwargs or {}
        crossing = _host_crossing(func, args, kwargs)
        with record_function(crossing) if crossing else contextlib.nullcontext():
            return func(*args, **kwargs)


def _counted(event: FunctionEvent) -> str | None:
    if event.name in SYNC_OPS:
        return event.name
    return event.name.removeprefix(_CROSSING) if event.name.startswith(_CROSSING) else None


def host_syncs(run: Callable[[], object], parts: tuple[str, ...] = ()) -> dict[str, Counter]:
    """The host syncs of `run()` by op, in each profiler range of `parts` that it opens ("": elsewhere)."""
    with profile(activities=[ProfilerActivity.CPU]) as prof, _HostCrossings():
        run()
    counts = {part: Counter() for part in ("", *parts)}
    for event in prof.events():
        name = _counted(event)
        if name is None:
            continue
        part, parent, nested = "", event.cpu_parent, False
        while parent is not None:
            nested |= _counted(parent) is not None or parent.name.startswith(_HOST_ONLY)
            part = part or (parent.name if parent.name in parts else "")
            parent = parent.cpu_parent
        if not nested:
            counts[part][name] += 1
    return counts


def _torch_only_physics(env: CodesignVecEnv) -> CodesignVecEnv:
    """The env with its simulator's step and set_state replaced by torch stubs."""
    sim = env.sim
    substeps = sim.decimation * env.robot.timestep

    def step(control: torch.Tensor) -> None:
        sim.time += substeps

    def reset_where(mask: torch.Tensor, qpos: torch.Tensor, qvel: torch.Tensor) -> None:
        sim.qpos.copy_(torch.where(mask[:, None], qpos, sim.qpos))
        sim.qvel.copy_(torch.where(mask[:, None], qvel, sim.qvel))
        sim.time.masked_fill_(mask, 0.0)

    sim.step, sim.reset_where = step, reset_where
    return env


def _chinup() -> CodesignVecEnv:
    cfg = RunCfg(
        env=EnvCfg(num_envs=4, num_threads=1, episode_length_s=0.2),
        evolution=EvolutionCfg(population_size=2, parents=1),
        task_cfg=ChinupCfg(),
    )
    return make_chinup_env(cfg, design_map_for("rh5", (0.5, 4.0), "limits"))


def _gearlift() -> CodesignVecEnv:
    cfg = load_config("gearlift", "default", overrides=["env.num_envs=8", "env.num_threads=1"])
    return make_gearlift_env(cfg, design_map_for("gearlift", (0.5, 4.0), "physical"))


@pytest.fixture(scope="module", params=[_chinup, _gearlift], ids=["chinup", "gearlift"])
def env(request: pytest.FixtureRequest) -> CodesignVecEnv:
    env = _torch_only_physics(request.param())
    env.step(torch.zeros(env.num_envs, env.num_actions))  # the first step creates the episode maxima
    return env


def _step_with(env: CodesignVecEnv, ending: int) -> tuple[dict[str, Counter], torch.Tensor]:
    """The syncs of one env step in which the first `ending` envs time out, and the step's dones."""
    env.episode_length_buf.zero_()
    env.episode_length_buf[:ending] = env.max_episode_length - 1
    actions = torch.zeros(env.num_envs, env.num_actions)
    dones = []
    counts = host_syncs(lambda: dones.append(env.step(actions)[2]))
    return counts, dones[0]


def test_env_step_without_resets(env: CodesignVecEnv) -> None:
    counts, dones = _step_with(env, ending=0)
    assert not dones.any()
    assert counts[""] <= ENV_STEP, counts[""]


def test_env_step_with_resets(env: CodesignVecEnv) -> None:
    counts, dones = _step_with(env, ending=2)
    np.testing.assert_array_equal(dones.numpy(), np.arange(env.num_envs) < 2)
    assert (env.episode_length_buf[:2] == 0).all()  # they were reset
    assert counts[""] <= ENV_STEP, counts[""]


def test_ppo_collection_step(env: CodesignVecEnv) -> None:
    """One step of rsl_rl's rollout (OnPolicyRunner.learn), part by part, as the runner runs it."""
    ppo = PpoCfg(actor_hidden_dims=(32,), critic_hidden_dims=(32,), design_encoder_dims=(8,))
    runner = PpoTrainer(env, ppo, log_dir=None).runner
    for _ in range(env.max_episode_length):  # the learning curve counts episodes from here on
        runner.logger.process_env_step(torch.zeros(env.num_envs), env.episode_length_buf < 0, {})
    obs = env.get_observations()
    env.episode_length_buf.zero_()
    env.episode_length_buf[:2] = env.max_episode_length - 1

    def collect() -> None:
        with torch.inference_mode():
            with record_function("act"):
                actions = runner.alg.act(obs)
            with record_function("env.step"):
                next_obs, rewards, dones, extras = env.step(actions.to(env.device))
            with record_function("check_nan"):
                check_nan(next_obs, rewards, dones)
            with record_function("alg.process_env_step"):
                runner.alg.process_env_step(next_obs, rewards, dones, extras)
            with record_function("logger.process_env_step"):
                runner.logger.process_env_step(rewards, dones, extras, None)

    counts = host_syncs(collect, ("env.step", *RSL_RL_STEP))
    assert counts["env.step"] <= ENV_STEP, counts["env.step"]
    for part, budget in RSL_RL_STEP.items():
        assert counts[part] <= budget, (part, counts[part])
    assert not counts[""]


def test_evaluation_waits_on_the_host_only_before_and_after_its_steps(env: CodesignVecEnv) -> None:
    """evaluate_designs' own syncs (outside env.step): as many for 9 steps as for 3."""
    step = env.step

    def counted_step(actions: torch.Tensor) -> tuple:
        with record_function("env.step"):
            return step(actions)

    def actor(obs: object) -> torch.Tensor:
        return torch.zeros(env.num_envs, env.num_actions)

    def evaluate() -> None:
        evaluate_designs(env, actor, env.sim.designs, seed=0, device="cpu")

    own, max_episode_length = [], env.max_episode_length
    env.step = counted_step
    try:
        for length in (3, 9):
            env.max_episode_length = length
            own.append(host_syncs(evaluate, ("env.step",))[""])
    finally:
        del env.step
        env.max_episode_length = max_episode_length
    assert own[0] == own[1], own
