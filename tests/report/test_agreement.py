"""Do the seeds agree, and how many succeed: the report's tables on hand-made samples."""

from __future__ import annotations

import numpy as np
from scipy import stats

from eacorl.design.design_space import DesignGroup, DesignSpace
from eacorl.report.agreement import design_spread_section, success_section
from eacorl.report.stats import MethodSummary

SPACE = DesignSpace([DesignGroup("a", ("a",), 0.5, 4.0), DesignGroup("b", ("b",), 1.0, 3.0)])


def _summary(method: str, success: list[float], designs: list[list[float]]) -> MethodSummary:
    n = len(success)
    return MethodSummary(
        method, n, np.zeros(n), np.zeros(n), np.array(success), np.array(success), np.array(designs)
    )


def test_spread_counts_factors_at_each_bound() -> None:
    summary = _summary("ea-corl", [1.0] * 4, [[0.5, 2.0], [4.0, 2.0], [3.99, 1.03], [1.0, 2.0]])
    header, _, row, *_ = design_spread_section([summary], SPACE)
    assert header == "| method | seeds | a | b |"
    a, b = row.strip("| ").split(" | ")[2:]
    # Quartiles of 0.5, 1, 3.99, 4 by linear interpolation: 0.875, 2.495, 3.9925.
    assert a == "2.495 [0.875, 3.993]; 0.50–4.00; 1 at lower; 2 at upper"
    # 1.03 is within 2 % of the span 2 (0.04) of the lower bound 1.
    assert b == "2.000 [1.758, 2.000]; 1.03–2.00; 1 at lower"


def test_success_counts_and_fisher_test_against_scipy() -> None:
    always = _summary("ea-corl", [1.0] * 8, [[1.0, 1.0]] * 8)
    never = _summary("pt-ft", [0.0] * 7 + [0.6], [[1.0, 1.0]] * 8)
    half = _summary("fixed", [0.49, 0.5, 0.0, 1.0], [[1.0, 1.0]] * 4)  # 0.5 succeeds, 0.49 does not
    lines = success_section([always, never, half])
    assert "| EA-CoRL | 8 | 8 |" in lines
    assert "| PT-FT | 8 | 1 |" in lines
    assert "| fixed (original design) | 4 | 2 |" in lines
    pair = next(line for line in lines if line.startswith("| EA-CoRL vs PT-FT"))
    p = stats.fisher_exact([[8, 0], [1, 7]]).pvalue
    cells = pair.strip("| ").split(" | ")
    assert cells[1] == "8/8 vs 1/8"
    assert float(cells[2]) == float(f"{p:.3g}")
    # Three pairs: the smallest p is multiplied by 3 under Holm's correction, and it is significant.
    assert float(cells[3]) == float(f"{3 * p:.3g}")
    assert cells[4] == "EA-CoRL succeeds more often"
    assert next(line for line in lines if line.startswith("| EA-CoRL vs fixed")).endswith(
        "| no significant difference |"
    )


def test_no_success_table_for_a_task_without_success() -> None:
    assert success_section([_summary("ea-corl", [np.nan] * 3, [[1.0, 1.0]] * 3)]) == []
