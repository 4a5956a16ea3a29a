"""`eacorl compare` on the gear-lift validation task at a tiny budget: resumability and the Ray path."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest
from tiny_runs import TINY_OVERRIDES

from eacorl.codesign.run_store import RunStore
from eacorl.compare import jobs
from eacorl.compare.pipeline import run_compare
from eacorl.compare.plan import plan_runs
from eacorl.config.schema import ConfigError

TINY = TINY_OVERRIDES


def _plan(out: Path, methods: list[str], seeds: int, overrides: list[str] = TINY):
    return plan_runs("gearlift", methods, seeds, "default", out, overrides)


@pytest.fixture
def resume_calls(monkeypatch: pytest.MonkeyPatch) -> list[str]:
    """The folders `eacorl resume`'s code path ran on (every run, started or continued, goes there)."""
    calls: list[str] = []
    real = jobs.resume

    def spy(run):
        calls.append(str(run))
        return real(run)

    monkeypatch.setattr(jobs, "resume", spy)
    return calls


@pytest.mark.slow
def test_compare_continues_only_unfinished_runs(
    tmp_path: Path, resume_calls: list[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    out = tmp_path / "cmp"
    # A first comparison that was stopped after one run ...
    run_compare(_plan(out, ["ea-corl"], 1), out, sweep_resolution=0, filmstrips=False)
    assert len(resume_calls) == 1
    # ... and a second run killed after its first generation (its last checkpoint never committed).
    pt_ft = _plan(out, ["pt-ft"], 1)[0]
    jobs.execute_run(pt_ft)
    latest = sorted((pt_ft.folder / "checkpoints").glob("gen_*"))[-1]
    shutil.rmtree(latest)
    assert RunStore(pt_ft.folder).completed_generations() == 1
    resume_calls.clear()

    specs = _plan(out, ["ea-corl", "pt-ft"], 2)
    result = run_compare(specs, out, sweep_resolution=2, filmstrips=False)
    statuses = {(s.method, s.seed): result.statuses[s.folder] for s in specs}
    assert statuses == {
        ("ea-corl", 0): "done",
        ("ea-corl", 1): "start",
        ("pt-ft", 0): "resume",
        ("pt-ft", 1): "start",
    }
    assert sorted(resume_calls) == sorted(
        str(s.folder) for s in specs if statuses[(s.method, s.seed)] != "done"
    )
    assert all(RunStore(s.folder).completed_generations() == 2 for s in specs)
    # The resumed run's table has each generation once.
    rows = (pt_ft.folder / "generations.csv").read_text().splitlines()
    assert len(rows) == 1 + 2 * 4
    for folder in result.best_runs.values():
        assert (folder / "sweeps" / "left__right.npz").exists()
    assert "two-sided Mann-Whitney U" in result.report.read_text()

    # Everything is there: a third call starts nothing and sweeps nothing.
    resume_calls.clear()
    swept: list[str] = []
    monkeypatch.setattr(jobs, "sweep", lambda run, grid, resolution: swept.append(str(run)))
    again = run_compare(specs, out, sweep_resolution=2, filmstrips=False)
    assert set(again.statuses.values()) == {"done"}
    assert resume_calls == [] and swept == []


def test_compare_refuses_a_folder_of_another_config(tmp_path: Path) -> None:
    out = tmp_path / "cmp"
    run_compare(_plan(out, ["fixed"], 1), out, sweep_resolution=0, filmstrips=False)
    with pytest.raises(ConfigError, match="another config"):
        run_compare(_plan(out, ["fixed"], 1, [*TINY, "ppo.entropy_coef=0.01"]), out, filmstrips=False)


def test_plan_names_bad_methods_and_seeds(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="unknown method"):
        _plan(tmp_path, ["ea-corl", "cma"], 1)
    with pytest.raises(ConfigError, match="at least 1 seed"):
        _plan(tmp_path, ["ea-corl"], 0)


def test_resources_declared_to_ray() -> None:
    threads = ["env.num_threads=3", "ppo.torch_threads=1", "ppo.update_torch_threads=2"]
    spec = _plan(Path("unused"), ["ea-corl"], 1, [*TINY, *threads, "device=cuda"])[0]
    job = jobs.run_job(spec)
    assert (job.threads, job.num_gpus) == (3, 1.0)  # one GPU per run by default
    assert jobs.run_job(spec, gpus_per_run=0.25).num_gpus == 0.25
    assert jobs.ray_num_cpus(job.threads, largest_node_cpus=16.0) == 3.0
    assert jobs.ray_num_cpus(job.threads, largest_node_cpus=2.0) == 2.0
    all_cores_update = ["env.num_threads=1", "ppo.update_torch_threads=0"]
    spec = _plan(Path("unused"), ["ea-corl"], 1, [*TINY, *all_cores_update])[0]
    assert jobs.resources(spec.cfg) == (0, 0.0)  # the update on every core: the run takes a whole node
    assert jobs.ray_num_cpus(0, largest_node_cpus=16.0) == 16.0


@pytest.mark.slow
def test_compare_on_a_local_ray(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    ray = pytest.importorskip("ray")
    # A new instance here ('local'), never one that runs already (a cluster of tests/cluster): on 127.0.0.1
    # only, as tests/conftest.py makes every Ray process of the tests.
    ray.init(address="local", num_cpus=2, include_dashboard=False)
    try:
        out = tmp_path / "cmp"
        specs = _plan(out, ["ea-corl"], 1)
        result = run_compare(specs, out, ray_address="local", sweep_resolution=2, filmstrips=False)
        assert set(result.statuses.values()) == {"start"}
        assert RunStore(specs[0].folder).completed_generations() == 2
        assert (result.best_runs["ea-corl"] / "sweeps" / "left__right.npz").exists()
        # Each finished job's own wall time, measured on its Ray worker.
        assert re.search(r"compare: done ea-corl seed 0 in \d+ s \(1/1, ", capsys.readouterr().out)
        assert ray.is_initialized()  # a Ray the caller started is left running
    finally:
        ray.shutdown()
