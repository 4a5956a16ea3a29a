"""Damaged run folders, fuzzed: a finished tiny gear-lift run, copied and damaged (files truncated, garbled,
emptied, replaced or deleted, folders deleted, files added: config.yaml, generations.csv, best.json, the
checkpoints and the optimizer's state), fed to `eacorl resume`, `eacorl report` and the loading of its
config.yaml. Each ends in a success (a resumed run with the finished run's generations.csv) or a one-line
error naming the folder or its file; nothing is written beside the folder, and a failed command leaves
every intact checkpoint as it was (tests/fuzz/kinds.py)."""

from __future__ import annotations

import tempfile
from pathlib import Path

import pytest
from hypothesis import example, given
from kinds import OTHER, commands, damages, fuzz_settings, make_finished_run, try_damaged_run


@pytest.fixture(scope="module")
def finished(tmp_path_factory) -> Path:
    return make_finished_run(tmp_path_factory.mktemp("fuzz"))


@fuzz_settings(30)
@given(harms=damages, command=commands)
@example(harms=[("garbage", 0, 0.0, b"\x80")], command="config").via("garbled bytes in config.yaml")
@example(harms=[("delete folder", 0, 0.0, b"x")], command="resume").via("checkpoints/ lost")
def test_a_damaged_run_folder_resumes_or_fails_in_one_line_and_loses_nothing(finished, harms, command):
    with tempfile.TemporaryDirectory(prefix="eacorl-fuzz-") as sandbox:
        outcome = try_damaged_run(finished, Path(sandbox), harms, command)
    assert outcome.kind != OTHER, outcome.detail


@fuzz_settings(3)
@given(harms=damages)
def test_a_damaged_run_folder_reports_or_fails_in_one_line(finished, harms):
    with tempfile.TemporaryDirectory(prefix="eacorl-fuzz-") as sandbox:
        outcome = try_damaged_run(finished, Path(sandbox), harms, "report")
    assert outcome.kind != OTHER, outcome.detail
