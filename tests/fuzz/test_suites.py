"""Suite files, fuzzed: mutations of the shipped suites and of one with every key, and garbage files, end in
a suite or a one-line ConfigError naming the suite's file (tests/fuzz/kinds.py)."""

from __future__ import annotations

import tempfile
from pathlib import Path

from hypothesis import given
from kinds import OTHER, fuzz_settings, suite_inputs, try_suite


@fuzz_settings(100)
@given(suite_input=suite_inputs)
def test_a_suite_loads_or_fails_in_one_line_naming_its_file(suite_input):
    with tempfile.TemporaryDirectory(prefix="eacorl-fuzz-") as folder:
        outcome = try_suite(Path(folder), *suite_input)
    assert outcome.kind != OTHER, outcome.detail
