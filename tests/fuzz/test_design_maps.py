"""Design maps, fuzzed: mutations of the shipped maps and of the tests' catalog maps (groups, joints, bounds,
laws, limits, catalogs and their parts), and garbage files, end in a map (whose original design `eacorl
gears` turns into hardware values) or a one-line error naming the map's file (tests/fuzz/kinds.py)."""

from __future__ import annotations

import tempfile
from pathlib import Path

from hypothesis import given
from hypothesis import strategies as st
from kinds import ACTUATOR_MODELS, COSTS, OTHER, design_map_inputs, fuzz_settings, try_design_map


@fuzz_settings(100)
@given(
    map_input=design_map_inputs, actuator_model=st.sampled_from(ACTUATOR_MODELS), costs=st.sampled_from(COSTS)
)
def test_a_design_map_loads_or_fails_in_one_line_naming_its_file(map_input, actuator_model, costs):
    with tempfile.TemporaryDirectory(prefix="eacorl-fuzz-") as folder:
        outcome = try_design_map(Path(folder), *map_input, actuator_model, costs)
    assert outcome.kind != OTHER, outcome.detail
