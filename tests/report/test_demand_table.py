"""The actuator-demand table and figures on a constructed record whose figures are known by hand."""

from __future__ import annotations

import csv
import dataclasses
from pathlib import Path

import numpy as np
import pytest
from matplotlib import image

from eacorl.design.design_space import DesignSpace
from eacorl.play.demand import DemandRecord
from eacorl.report.demand import (
    demand_table,
    joint_demand,
    peak_speed_table,
    timeline_figure,
    torque_speed_figure,
    write_table_csv,
)

TAU_MAX = np.array([10.0, 20.0, 5.0])  # joints a1, a2 (group arm), l1 (group leg)
QD_MAX = np.array([2.0, 4.0, 1.0])
Q_RANGE = np.array([[-1.0, 1.0], [0.0, 2.0], [-np.inf, np.inf]])  # l1 has no range


def _record(
    space: DesignSpace,
    torque: np.ndarray,
    qd: np.ndarray,
    valid: np.ndarray,
    q: np.ndarray | None = None,
    stop_torque: np.ndarray | None = None,
) -> DemandRecord:
    steps, episodes = valid.shape
    return DemandRecord(
        label="best",
        space=space,
        design=np.array([2.0, 1.0]),
        torque=torque,
        qd=qd,
        q=np.full_like(qd, 0.5) if q is None else q,
        q_range=Q_RANGE,
        qd_substeps=np.stack([qd / 2, qd], axis=2),  # two substeps a step, the last the step's own
        valid=valid,
        tau_max=TAU_MAX,
        qd_max=QD_MAX,
        back_emf=TAU_MAX / QD_MAX,  # the physical model's
        tau_original=TAU_MAX / np.array([2.0, 2.0, 1.0]),
        qd_original=QD_MAX * np.array([2.0, 2.0, 1.0]),
        stop_torque=np.zeros_like(qd) if stop_torque is None else stop_torque,
        contact_names=("bar",),
        contact_force=np.ones((steps, episodes, 1)),
        body_bar_load=np.zeros((steps, episodes)),
        dt=0.02,
    )


@pytest.fixture
def record(two_group_space: DesignSpace) -> DemandRecord:
    """Two episodes of 4 steps; episode 2 ends after its 2nd step, so its last two steps must not count."""
    valid = np.array([[True, True], [True, True], [True, False], [True, False]])
    torque = np.zeros((4, 2, 3))
    qd = np.zeros((4, 2, 3))
    # a1 (tau_max 10): at the limit in 3 of the 6 valid steps (9.9 is within 2 %; 9.7 is not).
    torque[:, 0, 0] = [10.0, -10.0, 9.7, 0.0]
    torque[:, 1, 0] = [9.9, 2.0, 100.0, -100.0]  # the last two: after the episode's end
    # a2 (qd_max 4): at the speed limit once, and once over it.
    qd[:, 0, 1] = [4.0, -1.0, 0.0, 0.0]
    qd[:, 1, 1] = [-5.0, 2.0, 50.0, 50.0]
    # l1: constant half torque, so its RMS is exactly 0.5.
    torque[..., 2] = -2.5
    # a1 (range [-1, 1]) comes within 0.02 of its upper end once, a2 (range [0, 2]) to 0.5 of its lower;
    # a1's 1.0 after episode 2's end does not count.
    q = np.full((4, 2, 3), 0.5)
    q[:, 0, 0] = [0.0, 0.98, 0.5, -0.5]
    q[:, 1, 0] = [0.2, 0.3, 1.0, 1.0]
    q[:, 0, 1] = [0.5, 1.0, 1.5, 1.0]
    q[:, 1, 1] = [1.0, 1.0, 2.0, 2.0]
    # a2's stop (tau_max 20) carries 0.1 and 0.5 of tau_max at two of its valid steps, 0.05 at another;
    # its 100 N m after episode 2's end does not count.
    stop = np.zeros((4, 2, 3))
    stop[:, 0, 1] = [0.0, 2.0, 10.0, 0.0]
    stop[:, 1, 1] = [1.0, 0.0, 100.0, 100.0]
    return _record(two_group_space, torque, qd, valid, q, stop)


def test_fractions_of_a_constructed_case(record: DemandRecord) -> None:
    demand = joint_demand(record)
    assert demand.peak_torque == pytest.approx([1.0, 0.0, 0.5])
    assert demand.at_torque_limit == pytest.approx([3 / 6, 0.0, 0.0])
    rms_a1 = np.sqrt((1 + 1 + 0.97**2 + 0 + 0.99**2 + 0.2**2) / 6)
    assert demand.rms_torque == pytest.approx([rms_a1, 0.0, 0.5])
    assert demand.peak_speed == pytest.approx([0.0, 1.25, 0.0])
    assert demand.at_speed_limit == pytest.approx([0.0, 2 / 6, 0.0])
    assert demand.range_margin[:2] == pytest.approx([0.01, 0.25]) and np.isnan(demand.range_margin[2])
    assert demand.at_range_end == pytest.approx([1 / 6, 0.0, 0.0])
    rms_stop_a2 = np.sqrt((0.1**2 + 0.5**2 + 0.05**2) / 6)
    assert demand.rms_stop_torque[:2] == pytest.approx([0.0, rms_stop_a2]) and np.isnan(
        demand.rms_stop_torque[2]
    )
    assert demand.on_stop[:2] == pytest.approx([0.0, 2 / 6]) and np.isnan(demand.on_stop[2])  # no stop on l1


def test_table_and_csv(record: DemandRecord, tmp_path: Path) -> None:
    half = _record(record.space, record.torque / 2, record.qd, record.valid)
    original = dataclasses.replace(half, label="original", design=np.ones(2))
    table = demand_table([original, record])
    header, _, a1, a2, l1 = table.splitlines()
    assert "| peak τ (original) | peak τ (best) | RMS τ (original) |" in header
    assert a1.startswith("| a1 | arm | 0.50 | 1.00 | ")
    assert "| 0% | 50% |" in a1  # at the torque limit: original (half the torque) never, best half the time
    # ... range margin, at the range end, RMS stop torque, on the stop (the original's record: no stop torque)
    assert a2.endswith("| 1.25 | 1.25 | 33% | 33% | 0.25 | 0.25 | 0% | 0% | 0.00 | 0.21 | 0% | 33% |")
    assert a1.endswith("| 0.25 | 0.01 | 0% | 17% | 0.00 | 0.00 | 0% | 0% |")
    assert l1.startswith("| l1 | leg | ") and l1.endswith("| — | — | 0% | 0% | — | — | — | — |")  # no range

    rows = list(csv.DictReader(write_table_csv([original, record], tmp_path / "t.csv").open()))
    assert [(r["design"], r["joint"]) for r in rows][:4] == [
        ("original", "a1"),
        ("original", "a2"),
        ("original", "l1"),
        ("best", "a1"),
    ]
    assert float(rows[3]["at_torque_limit"]) == pytest.approx(0.5)
    assert (rows[0]["factor"], rows[3]["factor"], rows[5]["factor"]) == ("1", "2", "1")


def test_the_delivered_torque_lies_on_the_torque_speed_line_when_the_drive_saturates(
    record: DemandRecord,
) -> None:
    # Drive at +tau_max and half the no-load speed: half tau_max is left (the physical model's line).
    assert record.output_torque[0, 0, 0] == pytest.approx(10.0)  # at rest
    saturated = _record(
        record.space, np.full_like(record.torque, 10.0), np.full_like(record.qd, 1.0), record.valid
    )
    assert saturated.output_torque[0, 0, 0] == pytest.approx(10.0 - 10.0 / 2.0 * 1.0)


def test_figures_are_drawn(record: DemandRecord, tmp_path: Path) -> None:
    for path in (
        torque_speed_figure([record], tmp_path / "ts.png", "torque–speed"),
        timeline_figure([record], tmp_path / "tl.png", "timeline"),
    ):
        pixels = image.imread(path)
        assert pixels.shape[0] > 200 and pixels[..., :3].std() > 0.05


def test_peak_speed_table_tells_braking_from_motoring(record: DemandRecord) -> None:
    # a2's steps over its limit: -5 in episode 2 (its steps after the end, at 50, do not count).
    braking = dataclasses.replace(record, torque=np.zeros_like(record.torque))
    braking.torque[0, 1, 1] = 30.0  # delivered 30 - 5 * (-5) = 55 > 0 against qd = -5 < 0: braking
    motoring = dataclasses.replace(record, torque=np.zeros_like(record.torque))
    motoring.torque[0, 1, 1] = -30.0  # delivered -30 + 25 = -5 along qd = -5: driving it on
    table = peak_speed_table({"brakes": braking, "drives": motoring})
    header, _, brakes, drives = table.splitlines()
    groups = "arm: peak q̇; above q̇_max (braking) | leg: peak q̇; above q̇_max (braking)"
    assert header == f"| run | {groups} | every peak ≤ 1.1 |"
    # The arm group has a1 and a2: 12 valid steps, one over the limit, a2's peak 5 / 4.
    assert brakes == "| brakes | 1.25; 8.3% (100%) | 0.00; 0.0% (–) | **no** |"
    assert drives == "| drives | 1.25; 8.3% (0%) | 0.00; 0.0% (–) | **no** |"
    within = dataclasses.replace(record, qd=record.qd / 2, qd_substeps=record.qd_substeps / 2)
    assert peak_speed_table({"slow": within}).splitlines()[-1].endswith("| yes |")


def test_a_speed_peak_between_policy_steps_counts(record: DemandRecord) -> None:
    substeps = record.qd_substeps.copy()
    substeps[1, 0, 0, 0] = -3.0  # a1 (qd_max 2) at 1.5 x its limit mid-step; the step itself ends at 0
    substeps[2, 1, 0, 2] = 9.0  # l1, after episode 2's end: not counted
    spiky = dataclasses.replace(record, qd_substeps=substeps)
    assert joint_demand(spiky).peak_speed == pytest.approx([1.5, 1.25, 0.0])
    assert joint_demand(spiky).at_speed_limit == pytest.approx(joint_demand(record).at_speed_limit)
    (row,) = peak_speed_table({"spiky": spiky}).splitlines()[2:]
    assert row.startswith("| spiky | 1.50; 8.3% (")
