"""Faults on the three-node cluster of conftest.py: a worker node lost while it trains a run, and the
driver killed mid-study. Either way the study finishes (the same command again, for the driver), every
run complete, no generation missing or twice, and each interrupted run resumed from its last committed
generation with the rows it had kept. Each starts a driver process and, after the fault, new worker
processes (a new node's, a new driver's) that import eacorl again: over a minute, so `slow`."""

from __future__ import annotations

import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from cluster.ray_nodes import node_rows
from tiny_runs import ONE_GENERATION

from eacorl.cli.main import main
from eacorl.codesign.run_store import RunStore
from eacorl.compare.plan import run_folder
from eacorl.report.runs import read_table

SEEDS = 2
POPULATION = 2  # ONE_GENERATION's evolution.population_size
GENERATIONS = 2
# The smallest run with a generation after its first, which a fault can interrupt.
TWO_GENERATIONS = [
    *ONE_GENERATION,
    f"evolution.generations={GENERATIONS}",
    "codesign.adaptation_iterations=1",
]


def _argv(out: Path, address: str) -> list[str]:
    return [
        *("compare", "--task", "gearlift", "--methods", "fixed", "--seeds", str(SEEDS), "--out", str(out)),
        *("--ray", address, "--sweep-resolution", "0", "--no-filmstrip", *TWO_GENERATIONS),
    ]


def _driver(out: Path, address: str) -> subprocess.Popen:
    """`eacorl compare --ray ADDRESS` in a process of its own, as a user starts it."""
    return subprocess.Popen([sys.executable, "-m", "eacorl.cli.main", *_argv(out, address)])


def _runs(out: Path) -> list[Path]:
    return [run_folder(out, "fixed", seed) for seed in range(SEEDS)]


def _first_generation(out: Path, driver: subprocess.Popen, timeout_s: float = 300.0) -> Path:
    """The first run to commit a generation (its generations.csv is written then), polled."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        for run in _runs(out):
            if (run / "generations.csv").exists():
                return run
        assert driver.poll() is None, "the driver ended before any generation"
        time.sleep(0.1)
    raise AssertionError(f"no generation within {timeout_s} s")


def _assert_complete(out: Path, kept: dict[Path, str]) -> None:
    """Every run has all its generations, each once, and begins with the rows it had when interrupted."""
    for run in _runs(out):
        assert RunStore(run).completed_generations() == GENERATIONS
        generations = read_table(run / "generations.csv")["generation"]
        np.testing.assert_array_equal(generations, np.repeat(np.arange(1, GENERATIONS + 1), POPULATION))
        if run in kept:
            assert (run / "generations.csv").read_text().startswith(kept[run])


@pytest.mark.slow
def test_a_lost_worker_node_costs_no_generation(ray_cluster, tmp_path: Path) -> None:
    out = tmp_path / "cmp"
    driver = _driver(out, ray_cluster.address)
    try:
        run = _first_generation(out, driver)
        kept = {run: (run / "generations.csv").read_text()}
        lost_id = node_rows(run)[0]["ray_node_id"]
        lost = next(node for node in ray_cluster.worker_nodes if node.node_id == lost_id)
        ray_cluster.remove_node(lost, allow_graceful=False)
        ray_cluster.add_node(num_cpus=1)  # the session's cluster keeps two workers
        assert driver.wait(timeout=600) == 0
    finally:
        driver.kill()
    _assert_complete(out, kept)
    # Ray ran the lost run's job again on another node, which resumed it after its first generation.
    first, again = node_rows(run)
    assert first["ray_node_id"] == lost_id != again["ray_node_id"]
    assert (first["generations_done"], again["generations_done"]) == ("0", "1")


@pytest.mark.slow
def test_a_killed_driver_continues_with_the_same_command(ray_cluster, tmp_path: Path) -> None:
    out = tmp_path / "cmp"
    driver = _driver(out, ray_cluster.address)
    try:
        _first_generation(out, driver)
        driver.send_signal(signal.SIGKILL)
        driver.wait(timeout=60)
    finally:
        driver.kill()
    kept = {
        run: (run / "generations.csv").read_text() for run in _runs(out) if (run / "generations.csv").exists()
    }
    assert main(_argv(out, ray_cluster.address)) == 0
    _assert_complete(out, kept)
    for run in _runs(out):
        rows = node_rows(run)
        # A run that the killed driver had begun records its two jobs; its second continued from its
        # last committed generation.
        assert [int(row["generations_done"]) for row in rows] in ([0], [0, 0], [0, 1])
