"""The extension protocols are API with a version: an object written to eacorl 0.1's (extension API 1) is
adapted with a warning naming the change, or refused with one line before the run starts; `eacorl
--version` says both versions (eacorl.utils.protocols, docs/reference/extension-points.md)."""

from __future__ import annotations

import importlib.metadata
import json
import re
from pathlib import Path

import numpy as np
import pytest
import torch
from tiny_runs import ONE_GENERATION

import eacorl
from eacorl.cli.main import main
from eacorl.config import load_config
from eacorl.design.design_map import design_map_of
from eacorl.envs import make_env
from eacorl.envs.protocol import checked_env
from eacorl.envs.simulator import checked_simulator
from eacorl.utils.errors import ConfigError
from eacorl.utils.protocols import API_VERSION

ROOT = Path(__file__).parents[2]
OLD_TASK = "api.protocol_01_tasks:GEARLIFT_01"
MIGRATION = (
    r"task 'api\.protocol_01_tasks:GEARLIFT_01' \(api\.protocol_01_tasks\.Gearlift01Task\): "
    r"Task\.reset_state\(generator, n\) is the protocol of eacorl 0\.1\.0 \(extension API 1\); "
    r"eacorl 0\.2\.0 \(API 2\.0\) passes reset_state\(generator, n, designs\) "
    r"\(eacorl\.envs\.task\.ResetDesigns\): add the argument designs "
    r"\(see docs/reference/extension-points\.md#migrating\); adapted for now"
)
SMALL = [
    "evolution.population_size=2",
    "evolution.parents=1",
    "env.num_envs=4",
    "env.num_threads=1",
    "env.episode_length_s=0.2",
]


def _steps(task: str, overrides: list[str], steps: int = 5) -> list[torch.Tensor]:
    cfg = load_config(task, overrides=overrides)
    env = make_env(cfg, design_map_of(cfg))
    env.set_designs(np.array([[1.5, 0.8]]))
    observed = [env.get_observations()["policy"].clone()]
    for _ in range(steps):
        obs, _, _, _ = env.step(torch.full((env.num_envs, env.num_actions), 0.3))
        observed.append(obs["policy"].clone())
    return observed


def test_a_task_of_the_old_reset_state_is_adapted_and_moves_as_the_shipped_one() -> None:
    with pytest.warns(FutureWarning, match=MIGRATION):
        old = _steps(OLD_TASK, SMALL)
    new = _steps("gearlift", SMALL)
    assert len(old) == len(new)
    for a, b in zip(old, new, strict=True):
        torch.testing.assert_close(a, b, rtol=0, atol=0)
    assert not torch.equal(old[0], old[-1])  # it moved: the comparison compares something


def test_a_task_of_the_old_reset_state_finishes_a_co_design(tmp_path: Path, capsys) -> None:
    out = tmp_path / "run"
    with pytest.warns(FutureWarning, match=MIGRATION):
        code = main(["codesign", "--task", OLD_TASK, "--out", str(out), *ONE_GENERATION])
    assert code == 0, capsys.readouterr().err
    best = json.loads((out / "best.json").read_text())
    assert set(best["design"]) == {"left", "right"}
    assert (out / "policy.onnx").is_file()


def test_a_task_that_cannot_be_adapted_is_refused_in_one_line_before_the_run(tmp_path: Path, capsys) -> None:
    out = tmp_path / "run"
    code = main(["codesign", "--task", "api.protocol_01_tasks:NO_FRAME", "--out", str(out), *ONE_GENERATION])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and "Traceback" not in err
    assert err.startswith(
        "eacorl codesign: error: task 'api.protocol_01_tasks:NO_FRAME' (api.protocol_01_tasks.NoFrameTask): "
        "Task.observations cannot be called as observations(frame): give it the arguments (frame)"
    )
    assert "docs/reference/extension-points.md#migrating" in err
    assert not out.exists()  # refused before the run folder was made


def test_a_backend_of_the_old_build_is_adapted() -> None:
    with pytest.warns(
        FutureWarning, match=r"backend 'cpu-build-01': Backend\.build\(cfg, robot, num_envs\) is"
    ):
        steps = _steps("gearlift", [*SMALL, "sim.backend=api.protocol_01_tasks:BUILD_01"], steps=1)
    assert len(steps) == 2


def test_a_backend_without_tensors_is_refused_in_one_line() -> None:
    cfg = load_config("gearlift", overrides=[*SMALL, "sim.backend=api.protocol_01_tasks:NO_TENSORS"])
    with pytest.raises(ConfigError, match=r"^backend 'cpu-no-tensors': its Backend has no tensors") as err:
        make_env(cfg, design_map_of(cfg))
    assert "\n" not in str(err.value)


def test_a_simulator_without_what_api_2_added_is_refused() -> None:
    class Simulator01:
        def set_designs(self, designs): ...
        def set_state(self, env_ids, qpos, qvel): ...
        def step(self, control): ...

    with pytest.raises(ConfigError, match=r"it has no Simulator\.reset_where, which API 2 added"):
        checked_simulator(Simulator01())


def test_version_is_written_once_and_printed(capsys) -> None:
    with pytest.raises(SystemExit) as exit_:
        main(["--version"])
    assert exit_.value.code == 0
    printed = capsys.readouterr().out.strip()
    assert printed == f"eacorl {importlib.metadata.version('eacorl')} (extension API {API_VERSION})"
    assert eacorl.__version__ == importlib.metadata.version("eacorl")
    assert eacorl.API_VERSION == API_VERSION
    assert re.search(r'^version = "', (ROOT / "pyproject.toml").read_text(), re.MULTILINE) is None
    assert f"## [{eacorl.__version__}] - " in (ROOT / "CHANGELOG.md").read_text()


def test_an_env_without_episode_log_is_refused() -> None:
    class Env01:
        def get_observations(self): ...
        def reset(self): ...
        def step(self, actions): ...
        def set_designs(self, designs): ...
        def set_penalty_ramp(self, start_step, ramp_steps): ...
        def seed(self, seed): ...

    with pytest.raises(
        ConfigError, match=r"^task 'mine': its env .*Env01: it has no method CodesignEnv\.episode_log"
    ):
        checked_env(Env01(), "task 'mine'")
