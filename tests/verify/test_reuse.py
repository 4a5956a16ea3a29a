"""A specialist that another run has already trained is copied, not trained again: only a finished one of
the same config, that no process is writing, and whole (eacorl.specialists.reuse)."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from tiny_runs import ONE_GENERATION

import eacorl
from eacorl.codesign.run_store import RunStore
from eacorl.config import load_config
from eacorl.report.runs import read_table
from eacorl.report.verify import summary_path, verify_dir
from eacorl.specialists.api import verify_best_here
from eacorl.specialists.reuse import COPIED_FROM, STAGING_PREFIX
from eacorl.specialists.summary import specialists
from eacorl.utils.folder_lock import FolderLock

ITERATIONS = 2


@pytest.fixture(scope="module")
def fixed_runs(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """Two seeds of the `fixed` method: one design, so one set of specialists; seed 0's trained."""
    root = tmp_path_factory.mktemp("reuse")
    runs = []
    for seed in (0, 1):
        cfg = load_config("gearlift", overrides=[*ONE_GENERATION, "codesign.method=fixed", f"seed={seed}"])
        eacorl.start(cfg, root / f"seed_{seed}")
        runs.append(root / f"seed_{seed}")
    verify_best_here(runs[0], ITERATIONS, 2)
    return runs[0], runs[1]


def _fresh(run: Path) -> Path:
    shutil.rmtree(verify_dir(run), ignore_errors=True)
    return run


def test_a_finished_twin_is_copied_and_equals_training_it(fixed_runs, resume_calls, capsys) -> None:
    first, second = fixed_runs
    verify_best_here(_fresh(second), ITERATIONS, 2, [first, second])
    assert resume_calls == []
    assert "copied from" in capsys.readouterr().out
    copies = specialists(second)
    assert [c.name for c in copies] == [s.name for s in specialists(first)]
    for copy in copies:
        assert (copy / COPIED_FROM).read_text().strip() == f"../../../{first.name}/verify/{copy.name}"
        assert not (copy / ".lock").exists()
        assert RunStore(copy).completed_generations() == 1
    copied = read_table(summary_path(second))

    # What the copy stands for: the same specialists trained here give the same bits and the same fitness.
    verify_best_here(_fresh(second), ITERATIONS, 2)
    assert sorted(resume_calls) == [c.name for c in copies]
    retrained = read_table(summary_path(second))
    assert list(retrained["fitness"]) == list(copied["fitness"])
    for folder in specialists(second):
        twin = verify_dir(first) / folder.name
        assert (folder / "policy.onnx").read_bytes() == (twin / "policy.onnx").read_bytes()


def test_a_twin_of_another_budget_is_trained_not_copied(fixed_runs, resume_calls) -> None:
    first, second = fixed_runs
    verify_best_here(_fresh(second), ITERATIONS + 1, 1, [first])
    (folder,) = specialists(second)
    assert resume_calls == [folder.name] and not (folder / COPIED_FROM).exists()
    assert read_table(summary_path(second))["iterations"][0] == ITERATIONS + 1


def test_a_twin_being_written_is_trained_not_copied(fixed_runs, resume_calls) -> None:
    first, second = fixed_runs
    twin = specialists(first)[0]
    writer = FolderLock(twin)
    writer.acquire()
    try:
        verify_best_here(_fresh(second), ITERATIONS, 2, [first])
    finally:
        writer.release()
    assert resume_calls == [twin.name]
    assert [(f / COPIED_FROM).exists() for f in specialists(second)] == [False, True]


def test_a_killed_copy_is_no_specialist_and_is_cleared(fixed_runs, resume_calls) -> None:
    first, second = fixed_runs
    name = specialists(first)[0].name
    staging = verify_dir(_fresh(second)) / f"{STAGING_PREFIX}{name}.99999"
    shutil.copytree(verify_dir(first) / name, staging)  # as a copy killed before its rename leaves it
    assert specialists(second) == []
    verify_best_here(second, ITERATIONS, 2, [first])
    assert resume_calls == [] and not staging.exists()
    assert len(read_table(summary_path(second))["fitness"]) == 2
