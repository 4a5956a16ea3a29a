"""Which physics backend a run gets (sim.backend, eacorl.envs.backends); no Warp needed."""

from __future__ import annotations

import pytest

from eacorl.config.schema import ConfigError
from eacorl.design.design_map import design_map_for
from eacorl.envs import backends
from eacorl.envs.batched_sim import BatchedSim
from eacorl.envs.robot import Robot
from eacorl.tasks import load_config


def _cfg(*overrides: str):
    return load_config("gearlift", "default", overrides=list(overrides))


@pytest.mark.parametrize("cuda", [False, True])
def test_auto_picks_warp_only_for_a_cuda_run_where_warp_sees_cuda(monkeypatch, cuda: bool) -> None:
    monkeypatch.setattr(backends, "warp_cuda_available", lambda: cuda)
    assert _cfg().sim.backend == "auto"
    assert backends.resolve_backend(_cfg()).name == "cpu"  # device cpu: C MuJoCo, whatever the machine
    assert backends.resolve_backend(_cfg("device=cuda")).name == ("warp" if cuda else "cpu")
    assert backends.resolve_backend(_cfg("device=cuda:1", "sim.backend=cpu")).name == "cpu"


def test_warp_without_warp_or_cuda_says_what_is_missing(monkeypatch) -> None:
    robot = Robot(design_map_for("gearlift", (0.5, 4.0), "physical"))
    monkeypatch.setattr(backends, "warp_cuda_available", lambda: False)
    with pytest.raises(ConfigError, match="warp on device 'cuda', but Warp sees no CUDA device"):
        backends.make_simulator(_cfg("device=cuda", "sim.backend=warp"), robot)
    monkeypatch.setattr(backends, "warp_installed", lambda: False)
    with pytest.raises(ConfigError, match=r"pip install -e '\.\[gpu\]'"):
        backends.make_simulator(_cfg("sim.backend=warp"), robot)


def test_make_simulator_builds_the_cpu_backend_with_its_size() -> None:
    robot = Robot(design_map_for("gearlift", (0.5, 4.0), "physical"))
    sim = backends.make_simulator(_cfg("sim.backend=cpu", "env.num_threads=1"), robot, num_envs=16)
    assert isinstance(sim, BatchedSim) and sim.num_envs == 16 and sim.nthread == 1


@pytest.mark.parametrize(("override", "message"), [("sim.backend=gpu", "not one of auto, cpu, warp")])
def test_config_rejects_an_unknown_backend(override: str, message: str) -> None:
    with pytest.raises(ConfigError, match=message):
        _cfg(override)


def test_a_backend_name_is_registered_once() -> None:
    with pytest.raises(ConfigError, match="already registered"):
        backends.register_backend(backends.resolve_backend(_cfg()))
