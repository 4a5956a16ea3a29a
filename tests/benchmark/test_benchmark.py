"""`eacorl benchmark` on a tiny gear-lift suite: it runs, resumes without repeating a finished run, writes a
report per task; bad suites are one-line errors; the shipped suites plan."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml
from matplotlib import image
from tiny_runs import ONE_GENERATION

from eacorl.benchmark.runner import plan_task, run_benchmark
from eacorl.benchmark.suite import load_suite, shipped_suites
from eacorl.cli.main import main
from eacorl.codesign.run_store import RunStore
from eacorl.compare.jobs import run_job
from eacorl.compare.pipeline import best_runs
from eacorl.config import load_config, resolve_task
from eacorl.config.schema import ConfigError
from eacorl.report.runs import find_runs, read_table
from eacorl.utils.checkpoint import RunFolderError
from eacorl.utils.failures import JobsFailed

TINY_SUITE = {
    "methods": ["ea-corl", "fixed"],
    "seeds": 2,
    "tasks": [{"task": "gearlift", "overrides": ONE_GENERATION}],
}


def _suite_file(tmp_path: Path, suite: object, text: str | None = None) -> str:
    path = tmp_path / "suite.yaml"
    path.write_text(text if text is not None else yaml.safe_dump(suite))
    return str(path)


@pytest.mark.slow
def test_suite_runs_resumes_and_reports(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    suite = _suite_file(tmp_path, TINY_SUITE)
    out = tmp_path / "bench"
    args = ["benchmark", suite, "--out", str(out), "--sweep-resolution", "0", "--no-filmstrip"]
    assert main(args) == 0
    printed = capsys.readouterr().out
    assert "benchmark: gearlift: 4 runs: 0 finished, 0 to resume, 4 to start" in printed
    assert "(4/4, " in printed and "min left)" in printed
    assert len(re.findall(r"benchmark: done gearlift \S+ seed \d in \d+ s \(", printed)) == 4
    specs = plan_task(load_suite(suite).tasks[0], out)
    assert all(RunStore(s.folder).completed_generations() == 1 for s in specs)
    assert (out / "gearlift" / "report.md").is_file()

    # A benchmark killed before one of its runs was made: only that one runs again.
    lost, *kept = specs
    shutil.rmtree(lost.folder)
    stamps = {s.folder: RunStore(s.folder).best_path.stat().st_mtime_ns for s in kept}
    result = run_benchmark(load_suite(suite).tasks, out, sweep_resolution=0, filmstrips=False)
    assert result.statuses == {lost.folder: "start", **{s.folder: "done" for s in kept}}
    assert {s.folder: RunStore(s.folder).best_path.stat().st_mtime_ns for s in kept} == stamps
    assert RunStore(lost.folder).completed_generations() == 1
    assert result.reports == {"gearlift": out / "gearlift" / "report.md"}

    # The suite's summary: the figure, and each task's statistics as its own report gives them.
    summary = result.summary.read_text()
    assert result.summary == out / "summary.md" and "](gearlift/report.md)" in summary
    png = image.imread(out / "figures" / "suite.png")
    assert png.shape[0] > 300 and png[..., :3].std() > 0.05
    report = (out / "gearlift" / "report.md").read_text()
    rows = [line for line in summary.splitlines() if line.startswith(("| EA-CoRL |", "| fixed"))]
    assert len(rows) == 2 and all(row in report for row in rows)
    runs = find_runs(out / "gearlift")
    medians = {m: np.median([r.best_fitness for r in runs if r.method == m]) for m in ("ea-corl", "fixed")}
    lowest = min(medians, key=medians.get)
    label = {"ea-corl": "EA-CoRL", "fixed": "fixed (original design)"}[lowest]
    assert f"gearlift: {label}, median {medians[lowest]:.3f}" in summary


@pytest.mark.slow
def test_a_verifying_suite_trains_each_best_designs_specialists(tmp_path: Path) -> None:
    """Each run's job goes on to its best design's specialists; the summary tests the methods on them too;
    a specialist lost is the only thing made again."""
    suite = {**TINY_SUITE, "seeds": 3, "verify": {"iterations": 2, "seeds": 1}}
    out = tmp_path / "bench"
    tasks = load_suite(_suite_file(tmp_path, suite)).tasks
    result = run_benchmark(tasks, out, sweep_resolution=0, filmstrips=False)
    assert result.specialists == {}  # no run was finished when it began
    runs = find_runs(out / "gearlift")
    verified = {}
    for run in runs:
        rows = read_table(run.folder / "verify" / "verify.csv")
        assert len(rows["role"]) == 1  # one specialist seed of the best design alone
        role = "best, original" if run.method == "fixed" else "best"
        assert rows["role"][0] == role and rows["iterations"][0] == 2
        (folder,) = [p for p in (run.folder / "verify").iterdir() if p.is_dir()]
        assert RunStore(folder).completed_generations() == 1
        verified[folder] = RunStore(folder).best_path.stat().st_mtime_ns
    summary = result.summary.read_text()
    assert "specialists' J median [Q1, Q3]" in summary
    assert (
        "Every pair of methods, the specialists' J, one value per verified design (lower is better)"
        in summary
    )
    # fixed's three seeds verify the original design, once: one design of one specialist.
    assert "| EA-CoRL vs fixed (original design) | 3, 1 |" in summary
    assert "| fixed (original design) | left=1,right=1 | 0, 1, 2 | 0/1 [0.00, 0.79] |" in summary

    lost, *kept = verified
    shutil.rmtree(lost)
    again = run_benchmark(tasks, out, sweep_resolution=0, filmstrips=False)
    assert set(again.statuses.values()) == {"done"}
    assert again.specialists == {lost: "start", **dict.fromkeys(kept, "done")}
    assert {f: RunStore(f).best_path.stat().st_mtime_ns for f in kept} == {f: verified[f] for f in kept}
    assert RunStore(lost).completed_generations() == 1


@pytest.mark.slow
def test_an_export_keeps_the_finished_results_and_a_copy_of_it_continues_the_suite(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """What a session leaves in git: finished runs and specialists without logs, checkpoints or ONNX files
    (but each method's best run's best policy); the suite continued from a copy makes only what the export
    left out."""
    suite = _suite_file(tmp_path, {**TINY_SUITE, "verify": {"iterations": 2, "seeds": 1}})
    tasks = load_suite(suite).tasks
    out, dest = tmp_path / "bench", tmp_path / "kept"
    run_benchmark(tasks, out, sweep_resolution=0, filmstrips=False)
    specs = plan_task(tasks[0], out)
    # A run only just started (its config written), and a finished run whose specialist is not.
    started, verified, *finished = specs
    shutil.rmtree(started.folder / "checkpoints")
    for name in ("generations.csv", "best.json"):
        (started.folder / name).unlink()
    (specialist,) = [p for p in (verified.folder / "verify").iterdir() if p.is_dir()]
    shutil.rmtree(specialist / "checkpoints")
    (specialist / "best.json").unlink()

    assert main(["benchmark", suite, "--out", str(out), "--export", str(dest)]) == 0
    assert (
        "export: gearlift: 3 of 4 runs finished, 2 of 3 specialists; the rest left out"
        in capsys.readouterr().out
    )
    kept = dest / "gearlift"
    assert not (kept / started.folder.relative_to(out / "gearlift")).exists()
    assert not (kept / specialist.relative_to(out / "gearlift")).exists()
    # Nor the table of that run's specialists, which names the one left out.
    verified_copy = kept / verified.folder.relative_to(out / "gearlift")
    assert (verified.folder / "verify" / "verify.csv").exists()
    assert not (verified_copy / "verify" / "verify.csv").exists()
    assert not [*kept.rglob("tensorboard"), *kept.rglob(".lock")]
    best = {m: kept / f.relative_to(out / "gearlift") for m, f in best_runs([verified, *finished]).items()}
    assert not [*kept.rglob("checkpoints"), *kept.rglob("*.onnx"), *kept.rglob("*.pkl")]
    assert sorted(p.parent.parent for p in kept.rglob("best_policy/best.pt")) == sorted(best.values())
    assert not (dest / "summary.md").exists()  # no task is complete
    pruned = next(
        kept / s.folder.relative_to(out / "gearlift")
        for s in finished
        if s.folder not in best_runs(specs).values()
    )
    with pytest.raises(RunFolderError, match="no checkpoint to continue from"):
        RunStore(pruned).restore_latest(None, None)
    capsys.readouterr()
    assert main(["resume", str(pruned)]) == 2  # starting it over would lose the results kept
    assert "holds results up to generation 1 but no checkpoint" in capsys.readouterr().err
    assert main(["play", str(pruned), "--demand"]) == 2  # nor is there a policy to play
    assert "has its results (best.json) but no checkpoints" in capsys.readouterr().err

    copy = tmp_path / "continued"
    shutil.copytree(dest, copy)
    stamps = {p: p.stat().st_mtime_ns for p in copy.rglob("best.json")}
    result = run_benchmark(tasks, copy, sweep_resolution=0, filmstrips=False)
    moved = copy / "gearlift"
    assert result.statuses == {
        moved / started.folder.relative_to(out / "gearlift"): "start",
        **{moved / s.folder.relative_to(out / "gearlift"): "done" for s in (verified, *finished)},
    }
    assert [f for f, status in result.specialists.items() if status != "done"] == [
        moved / specialist.relative_to(out / "gearlift")
    ]
    assert {p: p.stat().st_mtime_ns for p in stamps} == stamps  # nothing the export kept was made again
    assert main(["benchmark", suite, "--out", str(copy), "--export", str(dest)]) == 0
    assert "export: gearlift: 4 of 4 runs finished, 4 of 4 specialists (complete)" in capsys.readouterr().out
    assert "](gearlift/report.md)" in (dest / "summary.md").read_text()
    assert (verified_copy / "verify" / "verify.csv").exists()
    assert not list(dest.glob(".gearlift*"))  # the staging copy and the replaced one are gone

    # A benchmark begun afresh, exported over the results it did not continue from: refused, nothing lost.
    (tmp_path / "afresh" / "gearlift").mkdir(parents=True)
    kept_files = sorted(dest.rglob("*"))
    assert main(["benchmark", suite, "--out", str(tmp_path / "afresh"), "--export", str(dest)]) == 2
    assert "exporting would lose them" in capsys.readouterr().err
    assert sorted(dest.rglob("*")) == kept_files


BAD_SUITES = {
    "unknown task": ({"methods": ["fixed"], "seeds": 1, "tasks": [{"task": "no-such-task"}]}, "no-such-task"),
    "unknown method": ({"methods": ["cma"], "seeds": 1, "tasks": [{"task": "gearlift"}]}, "unknown method"),
    "no seeds": ({"methods": ["fixed"], "seeds": 0, "tasks": [{"task": "gearlift"}]}, "at least 1"),
    "no tasks": ({"methods": ["fixed"], "seeds": 1}, "'tasks' must be a non-empty list"),
    "unknown key": ({"tasks": [{"task": "gearlift", "seed": 3}]}, "unknown key(s) ['seed']"),
    "not a mapping": ([1, 2], "expected a mapping"),
    "no specialist budget": (
        {"methods": ["fixed"], "seeds": 1, "verify": {"iterations": 0}, "tasks": [{"task": "gearlift"}]},
        "verify: 'iterations' (each specialist's PPO iterations) must be at least 1, got 0",
    ),
    "no specialist seeds": (
        {"methods": ["fixed"], "seeds": 1, "tasks": [{"task": "gearlift", "verify": {"seeds": 0}}]},
        "verify: 'seeds' (specialists per design) must be at least 1",
    ),
    "two folders": (
        {"methods": ["fixed"], "seeds": 1, "tasks": [{"task": "gearlift"}, {"task": "gearlift"}]},
        "share the folder name",
    ),
    "bad override": (
        {"methods": ["fixed"], "seeds": 1, "tasks": [{"task": "gearlift", "overrides": ["ppo.nope=1"]}]},
        "suite task 'gearlift'",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD_SUITES))
def test_bad_suite_is_a_one_line_error(tmp_path: Path, capsys: pytest.CaptureFixture[str], case: str) -> None:
    suite, message = BAD_SUITES[case]
    out = tmp_path / "bench"
    assert main(["benchmark", _suite_file(tmp_path, suite), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err, err
    assert not out.exists()


@pytest.mark.parametrize(
    ("suite", "message"),
    [("tasks: [task: gearlift", "not valid YAML"), (None, "neither a .yaml file nor a shipped suite")],
)
def test_malformed_or_unknown_suite(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], suite: str | None, message: str
) -> None:
    ref = _suite_file(tmp_path, None, suite) if suite is not None else "gpu-huge"
    assert main(["benchmark", ref, "--out", str(tmp_path / "bench")]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err, err


def test_one_core_runs_the_jobs_one_after_another(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    suite = _suite_file(tmp_path, {**TINY_SUITE, "methods": ["fixed"]})
    args = ["benchmark", suite, "--out", str(tmp_path / "bench"), "--sweep-resolution", "0", "--no-filmstrip"]
    assert main([*args, "--cores", "1"]) == 0
    printed = capsys.readouterr().out
    # In this process, in order (no worker processes): the sequential runner's numbered lines.
    assert (
        "benchmark: [1/2] gearlift fixed seed 0" in printed
        and "benchmark: [2/2] gearlift fixed seed 1" in printed
    )
    assert "benchmark: start" not in printed


def test_the_fixed_seeds_train_their_one_designs_specialists_once(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    suite = {**TINY_SUITE, "methods": ["fixed"], "seeds": 3, "verify": {"iterations": 2, "seeds": 1}}
    out = tmp_path / "bench"
    tasks = load_suite(_suite_file(tmp_path, suite)).tasks
    run_benchmark(tasks, out, sweep_resolution=0, filmstrips=False, cores=1)
    assert capsys.readouterr().out.count("copied from") == 2
    first, *others = (out / "gearlift" / "fixed" / f"seed_{k}" / "verify" for k in range(3))
    (trained,) = [p for p in first.iterdir() if p.is_dir()]
    assert not (trained / "copied_from.txt").exists()
    for verify in others:
        assert (verify / trained.name / "copied_from.txt").is_file()
        assert read_table(verify / "verify.csv")["fitness"] == pytest.approx(
            read_table(first / "verify.csv")["fitness"]
        )


TWO_TASKS = {
    "methods": ["fixed"],
    "seeds": 2,
    "tasks": [
        {"task": "gearlift", "name": "first", "overrides": ONE_GENERATION},
        {"task": "gearlift", "name": "second", "overrides": ONE_GENERATION},
    ],
}


@pytest.mark.slow
def test_each_task_is_reported_once_its_runs_are_done(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A task's report and the summary come as soon as its last job has finished, before the next task's
    jobs (one core: in order); `--only` keeps the other tasks' reports in the summary; a task finished and
    reported before the benchmark began keeps its report."""
    suite = _suite_file(tmp_path, TWO_TASKS)
    out = tmp_path / "bench"
    args = ["benchmark", suite, "--out", str(out), "--sweep-resolution", "0", "--no-filmstrip"]
    assert main([*args, "--cores", "1"]) == 0
    printed = capsys.readouterr().out
    order = [
        printed.index("benchmark: [2/4] first fixed seed 1"),
        printed.index("benchmark: first: sweeps and report"),
        printed.index("benchmark: [3/4] second fixed seed 0"),
        printed.index("benchmark: second: sweeps and report"),
    ]
    assert order == sorted(order)
    second = plan_task(load_suite(suite).tasks[1], out)
    second_started = min((s.folder / "config.yaml").stat().st_mtime_ns for s in second)
    assert (out / "first" / "report.md").stat().st_mtime_ns < second_started
    summary = (out / "summary.md").read_text()
    assert "](first/report.md)" in summary and "](second/report.md)" in summary

    # Continuing one task alone rewrites the summary over both, since both have their report; the task,
    # finished and reported, keeps its report (an export may have taken the checkpoints it was made from).
    (out / "summary.md").unlink()
    written = (out / "second" / "report.md").stat().st_mtime_ns
    capsys.readouterr()
    assert main([*args, "--only", "second"]) == 0
    assert "benchmark: second: every run was finished and reported" in capsys.readouterr().out
    assert (out / "second" / "report.md").stat().st_mtime_ns == written
    summary = (out / "summary.md").read_text()
    assert summary.startswith("# Benchmark: first, second")
    assert "](first/report.md)" in summary and "](second/report.md)" in summary


def test_a_failed_report_does_not_stop_the_other_tasks(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import eacorl.benchmark.runner as runner

    compare = runner.run_compare

    def failing_first(specs, folder, *rest):  # type: ignore[no-untyped-def]
        if folder.name == "first":
            raise ConfigError("sweep of first: broken on purpose")
        return compare(specs, folder, *rest)

    monkeypatch.setattr(runner, "run_compare", failing_first)
    out = tmp_path / "bench"
    tasks = load_suite(_suite_file(tmp_path, TWO_TASKS)).tasks
    with pytest.raises(JobsFailed, match="first: ConfigError: sweep of first: broken on purpose"):
        run_benchmark(tasks, out, sweep_resolution=0, filmstrips=False, cores=1)
    assert all(RunStore(s.folder).completed_generations() == 1 for t in tasks for s in plan_task(t, out))
    assert (out / "second" / "report.md").is_file() and not (out / "first" / "report.md").exists()
    assert "](second/report.md)" in (out / "summary.md").read_text()


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--cores", "0"], "--cores: the runs need at least 1 core, got 0"),
        (["--cores", "1", "--ray", "local"], "--cores packs runs on this machine; with --ray"),
    ],
)
def test_bad_cores_are_a_one_line_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: list[str], message: str
) -> None:
    out = tmp_path / "bench"
    assert main(["benchmark", "small", "--out", str(out), *extra]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err, err
    assert not out.exists()


def test_only_names_a_task_of_the_suite(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    args = ["benchmark", "small", "--out", str(tmp_path / "bench"), "--only", "chinup"]
    assert main(args) == 2
    assert "--only: no task ['chinup'] in suite small" in capsys.readouterr().err


def test_shipped_suites_plan_one_thread_runs(tmp_path: Path) -> None:
    assert shipped_suites() == ["cpu", "oracle", "small"]
    cpu = {t.name: t for t in load_suite("cpu").tasks}
    assert sorted(cpu) == [
        "cheetah",
        "chinup",
        "circle",
        "gearlift",
        "gearlift-heavy",
        "reach",
        "strider",
        "swingup",
    ]
    oracle = {t.name: t for t in load_suite("oracle").tasks}
    assert {name: (t.overrides, t.verify) for name, t in oracle.items()} == {
        name: (cpu[name].overrides, cpu[name].verify) for name in ("swingup", "circle")
    }  # the same runs, so either suite's runs continue the other's
    assert all(set(t.methods) == {"ea-corl", "pt-ft", "fixed", "random-search"} for t in cpu.values())
    assert all(t.seeds >= 10 for name, t in cpu.items() if name != "chinup") and cpu["chinup"].seeds >= 6
    assert all(t.verify is not None and t.verify.iterations >= 1 for t in cpu.values())
    assert cpu["chinup"].verify.seeds >= 5  # enough specialists to tell designs apart (cpu.yaml)
    for name in shipped_suites():
        for entry in load_suite(name).tasks:
            # One thread each, so that the runner packs two on two cores.
            assert {run_job(s).threads for s in plan_task(entry, tmp_path)} == {1}


def test_heavy_gearlift_has_its_own_optimum() -> None:
    """Both optima sit just above the lifts' stall thresholds d_tau = m g L / 2 N m (the model files)."""
    optima = {}
    for task in ("gearlift", "gearlift-heavy"):
        cfg = load_config(task, resolve_task(task).default_preset, None, [])
        optima[task] = resolve_task(task).optimum(cfg, resolution=36).design  # factor steps of 0.1
    for task, (left, right) in {"gearlift": (1.50, 2.61), "gearlift-heavy": (2.97, 3.71)}.items():
        assert left - 0.05 <= optima[task]["left"] <= left + 0.15, optima
        assert right - 0.05 <= optima[task]["right"] <= right + 0.15, optima
