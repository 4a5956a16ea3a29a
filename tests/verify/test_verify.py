"""`eacorl verify` on a tiny gear-lift run: specialists rank the oracle's optimum above a far design, a
second call repeats no finished specialist, and bad input is one line."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy import stats

import eacorl
from eacorl.cli.main import main
from eacorl.codesign.methods import method_named
from eacorl.codesign.run_store import RunStore
from eacorl.config import load_config, load_run_config, save_config
from eacorl.config.schema import ConfigError
from eacorl.design import design_map_of
from eacorl.design.design_space import DesignError
from eacorl.report.runs import find_runs, read_table
from eacorl.report.stats import median_quartiles, statistics_section, summarise
from eacorl.report.verify import summary_path, summary_table
from eacorl.report.write import write_report
from eacorl.specialists import VerifyResult
from eacorl.specialists.api import best_design_specialists, verify_best_here

# Gear-lift's default preset, whose 1.5 s episodes let the swing finish (the fitness ranks designs by
# it), with a small population and few iterations: the zero action is already the oracle's push, so a
# few PPO iterations keep the ranking (tests/tasks/gearlift/test_gearlift_oracle.py).
SOURCE = [
    "evolution.generations=2",
    "evolution.population_size=2",
    "evolution.parents=1",
    "env.num_envs=16",
    "env.num_threads=1",
    "codesign.base_iterations=3",
    "codesign.adaptation_iterations=2",
]
ITERATIONS = 5
FAR = "left=3.5,right=1.0"  # left more than twice the optimum's factor (slow), right stalls under its load


@pytest.fixture(scope="module")
def optimum() -> str:
    found = eacorl.oracle(load_config("gearlift", "default", overrides=["env.num_threads=1"]))
    return ",".join(f"{name}={value}" for name, value in found.design.items())


@pytest.fixture(scope="module")
def verified(tmp_path_factory: pytest.TempPathFactory, optimum: str) -> VerifyResult:
    run = tmp_path_factory.mktemp("verify") / "run"
    eacorl.start(load_config("gearlift", "default", overrides=SOURCE), run)
    return eacorl.verify(run, [optimum, FAR], iterations=ITERATIONS, seeds=2)


def _median(table, design: str) -> float:
    return float(np.median(table["fitness"][table["design"] == design]))


def _label(design: str) -> str:
    """The table's name of a design: its factors to 6 significant digits."""
    return ",".join(f"{item.split('=')[0]}={float(item.split('=')[1]):.6g}" for item in design.split(","))


def test_specialists_rank_the_oracle_optimum_above_a_far_design(verified, optimum: str) -> None:
    table = verified.table
    at_optimum, far = table["design"] == _label(optimum), table["design"] == _label(FAR)
    assert at_optimum.sum() == far.sum() == 2  # seeds 0 and 1
    assert np.all(table["fitness"][at_optimum].max() < table["fitness"][far].min())
    assert _median(table, _label(optimum)) < _median(table, _label(FAR))
    assert set(table["role"]) == {"best", "original", "given"}
    assert set(table["iterations"]) == {ITERATIONS}
    assert verified.summary == summary_path(verified.run.folder)
    assert callable(eacorl.verify)  # the API's name, not the package eacorl.specialists
    assert list(table["evaluation_seed"][at_optimum]) == [1, 100_004]
    # The best design's co-design fitness is the run's own J*.
    best = json.loads(RunStore(verified.run.folder).best_path.read_text())
    assert table["codesign_fitness"][table["role"] == "best"][0] == best["fitness"]
    assert np.isnan(table["codesign_fitness"][far]).all()  # the co-design never evaluated it


def test_each_specialist_is_a_fixed_run_of_the_run_s_config(verified) -> None:
    source = load_run_config(verified.run.folder / "config.yaml")
    for folder in verified.statuses:
        cfg = load_run_config(folder / "config.yaml")
        assert (cfg.codesign.method, cfg.evolution.generations) == ("fixed", 1)
        assert cfg.codesign.base_iterations == ITERATIONS
        assert (cfg.env, cfg.ppo, cfg.codesign.fitness) == (source.env, source.ppo, source.codesign.fitness)
        rows = read_table(folder / "generations.csv")
        design = cfg.codesign.fixed_design
        assert all(np.all(rows[name] == value) for name, value in design.items())
        assert folder.name.endswith(f"_s{cfg.seed}")


def test_verify_repeats_no_finished_specialist_and_resumes_a_killed_one(
    verified, optimum: str, tmp_path: Path, resume_calls: list[str]
) -> None:
    run = tmp_path / "run"
    shutil.copytree(verified.run.folder, run)
    # The optimum as its label prints it (left=1.525 for the oracle's 1.5250000000000001) is the same design.
    again = eacorl.verify(run, [FAR, _label(optimum)], iterations=ITERATIONS, seeds=2)
    assert set(again.statuses.values()) == {"done"} and resume_calls == []

    # A specialist killed before its generation was committed (so before the views derived from it were
    # written): the only one that trains again.
    killed = run / "verify" / "left3.5_right1_s0"
    shutil.rmtree(killed / "checkpoints")
    for view in ("generations.csv", "learning_curve.csv", "best.json", "policy.onnx"):
        (killed / view).unlink()
    resumed = eacorl.verify(run, [FAR, optimum], iterations=ITERATIONS, seeds=2)
    assert resumed.statuses[killed] == "resume" and resume_calls == [killed.name]
    # It scores as before (a run repeats bit for bit), and the summary holds every specialist once.
    np.testing.assert_array_equal(resumed.table["fitness"], verified.table["fitness"])
    assert list(resumed.table["folder"]) == list(verified.table["folder"])


@pytest.mark.slow
def test_verify_on_a_local_ray(verified, tmp_path: Path) -> None:
    ray = pytest.importorskip("ray")
    run = tmp_path / "run"
    shutil.copytree(verified.run.folder, run)
    # A new instance here ('local'), never one that runs already (a cluster of tests/cluster): on 127.0.0.1
    # only, as tests/conftest.py makes every Ray process of the tests.
    ray.init(address="local", num_cpus=2, include_dashboard=False)
    try:
        designs = ["left=2,right=3", "left=3,right=2"]
        result = eacorl.verify(run, designs, iterations=ITERATIONS, seeds=1, ray_address="local")
    finally:
        ray.shutdown()
    trained = {folder.name for folder, status in result.statuses.items() if status == "start"}
    assert trained == {"left2_right3_s0", "left3_right2_s0"}
    assert {"left=2,right=3", "left=3,right=2"} <= set(result.table["design"])


def test_the_report_shows_the_specialists(verified, tmp_path: Path) -> None:
    study = tmp_path / "study"
    shutil.copytree(verified.run.folder, study / "fixed" / "seed_0")
    # The specialists are the run's own, not runs of the study.
    assert [r.folder for r in find_runs(study)] == [study / "fixed" / "seed_0"]
    text = write_report(study).read_text()
    section = text[text.index("## Specialist re-evaluation") :]
    assert "| design | role | co-design fitness | co-design success | specialist seed 0 |" in section
    assert f"| {_label(FAR)} | given | — | n/a |" in section
    assert "5 PPO iterations" in section and "each evaluates with seed seed·100003 + 1" in section


def test_bad_input_is_refused_in_one_line(verified, tmp_path: Path, capsys) -> None:
    run = str(verified.run.folder)
    refused = {
        "a budget of 0": ["verify", run, "--iterations", "0"],
        "no seed": ["verify", run, "--seeds", "0", "--iterations", str(ITERATIONS)],
        "an unknown group": ["verify", run, "--design", "left=2,wrist=3", "--iterations", str(ITERATIONS)],
        "another task's design": ["verify", run, "--design", "leg=2,shoulder=1,elbow=1,wrist=1"],
        "another budget": ["verify", run, "--iterations", str(ITERATIONS + 1)],
        "no run folder": ["verify", str(tmp_path)],
    }
    errors = {}
    for case, argv in refused.items():
        assert main(argv) == 2, case
        err = capsys.readouterr().err
        assert len(err.strip().splitlines()) == 1, (case, err)
        errors[case] = err
    assert "at least 1 PPO iteration, got 0" in errors["a budget of 0"]
    assert "at least 1 seed" in errors["no seed"]
    assert "unknown design group 'wrist'; groups are: left, right" in errors["an unknown group"]
    assert "unknown design group 'leg'" in errors["another task's design"]
    assert f"holds specialists of {ITERATIONS} PPO iterations" in errors["another budget"]
    assert "is not a run folder" in errors["no run folder"]


def test_a_folder_of_another_run_is_not_continued(verified, tmp_path: Path) -> None:
    run = tmp_path / "run"
    shutil.copytree(verified.run.folder, run)
    stranger = run / "verify" / "left1_right1_s0"
    shutil.rmtree(stranger)
    stranger.mkdir()
    save_config(load_config("chinup", "quick", overrides=["codesign.method=fixed"]), stranger / "config.yaml")
    with pytest.raises(ConfigError, match="is no specialist of run"):
        eacorl.verify(run, iterations=ITERATIONS, seeds=2)


def test_the_fixed_design_is_checked() -> None:
    with pytest.raises(ConfigError, match="fixed_design: must map each design group to its factor"):
        load_config("gearlift", overrides=["codesign.fixed_design=2"])
    cfg = load_config("gearlift", overrides=["codesign.fixed_design={left: 2, right: 1.5}"])
    assert cfg.codesign.fixed_design == {"left": 2.0, "right": 1.5}
    bad = load_config("gearlift", overrides=["codesign.fixed_design={left: 2, wrist: 1.5}"])
    with pytest.raises(DesignError, match="unknown design group 'wrist'"):
        method_named("fixed").prepare(bad, design_map_of(bad).space, None, None, {})


def test_the_statistics_count_a_design_that_seeds_share_once(verified, tmp_path: Path) -> None:
    """Two seeds of one method with the same best design (copies of one verified run): one design, its 2
    specialists counted once, with their Wilson interval; each verify table gives every design's."""
    study = tmp_path / "study"
    for seed in (0, 1):
        copy = study / "ea-corl" / f"seed_{seed}"
        shutil.copytree(verified.run.folder, copy)
        config = yaml.safe_load((copy / "config.yaml").read_text())
        (copy / "config.yaml").write_text(yaml.safe_dump({**config, "seed": seed}, sort_keys=False))
    runs = find_runs(study)
    assert [r.seed for r in runs] == [0, 1] and {r.method for r in runs} == {"ea-corl"}
    summary = summarise("ea-corl", runs)
    (design,) = summary.specialists
    table = verified.table
    best = np.array(["best" in role for role in table["role"]])
    succeeding = int(np.sum(table["success"][best] >= 0.5))
    assert design.seeds == (0, 1) and design.specialists == 2 and design.design == table["design"][best][0]
    assert summary.specialist_success() == (succeeding, 2)
    low, high = stats.binomtest(succeeding, 2).proportion_ci(0.95, method="wilson")
    text = "\n".join(statistics_section([summary], runs[0].space, None))
    assert f"| EA-CoRL | 2 | {median_quartiles(summary.best_fitness)} | 1 | " in text
    assert f"| EA-CoRL | {design.design} | 0, 1 | {succeeding}/2 [{low:.2f}, {high:.2f}] |" in text
    assert "With 2, all of them succeeding reads [0.34, 1.00] and none [0.00, 0.66]" in text
    assert "so one design against another never decides" in text  # Fisher's p of 2/2 vs 0/2 is 1/3
    # The run's own verify table: every design's specialists succeeding, with their interval.
    lines = summary_table(table, verified.run)
    assert lines[0].endswith("| specialist median | specialists succeeding [Wilson 95 % CI] |")
    far = next(line for line in lines if line.startswith(f"| {_label(FAR)} |"))
    far_succeeding = int(np.sum(table["success"][table["design"] == _label(FAR)] >= 0.5))
    low, high = stats.binomtest(far_succeeding, 2).proportion_ci(0.95, method="wilson")
    assert far.endswith(f"| {far_succeeding}/2 [{low:.2f}, {high:.2f}] |")


def test_no_specialist_is_refused_before_anything_is_planned(verified) -> None:
    for call in (
        lambda: eacorl.verify(verified.run.folder, iterations=ITERATIONS, seeds=0),
        lambda: best_design_specialists(verified.run.folder, ITERATIONS, 0),
        lambda: verify_best_here(verified.run.folder, ITERATIONS, -1),
    ):
        with pytest.raises(ConfigError, match=r"verify --seeds: need at least 1 seed \(one specialist"):
            call()
