"""Config overrides, fuzzed: `section.field=value` strings with unknown fields, wrong types, out-of-range
values and garbage end in a config (which saves and loads back the same) or a one-line ConfigError that
starts with the field (tests/fuzz/kinds.py)."""

from __future__ import annotations

from hypothesis import example, given
from hypothesis import strategies as st
from kinds import OTHER, OVERRIDE_TASKS, fuzz_settings, overrides, try_overrides


@fuzz_settings(150)
@given(task=st.sampled_from(OVERRIDE_TASKS), items=overrides)
@example(task="gearlift", items=["evolution.initial_sigma=" + "9" * 400])
@example(task="gearlift", items=["codesign.fixed_design={left: " + "9" * 400 + "}"])
@example(task="chinup", items=["env.episode_length_s=1e999"])
@example(task="gearlift", items=["cmaes.generations=3", "evolution.generations=4"])
def test_an_override_gives_a_config_or_a_one_line_error_naming_its_field(task, items):
    outcome = try_overrides(task, items)
    assert outcome.kind != OTHER, outcome.detail
