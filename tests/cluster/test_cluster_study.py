"""`compare`, `benchmark` and `verify` through `--ray ADDRESS` on the three-node cluster of conftest.py:
every job records the node it ran on (its run folder's nodes.csv, the report's node column), the jobs
land on both worker nodes, and the report reads every run folder."""

from __future__ import annotations

import shutil
from collections.abc import Iterator
from pathlib import Path

import pytest
import yaml
from cluster.ray_nodes import listening_addresses, node_rows, worker_ids
from tiny_runs import ONE_GENERATION

from eacorl.cli.main import main
from eacorl.codesign.run_store import RunStore
from eacorl.config.schema import ConfigError
from eacorl.report.runs import find_runs, load_run

QUIET = ["--sweep-resolution", "0", "--no-filmstrip"]
METHODS = ["fixed", "random-search"]  # two one-CPU runs: one on each worker node

# A study on a three-node cluster takes about a minute: the slow set, which CI runs (.ci/run).
pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def compared(ray_cluster, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A comparison whose command joins the cluster itself, and leaves it at its end."""
    out = tmp_path_factory.mktemp("cluster") / "cmp"
    argv = [
        "compare",
        "--task",
        "gearlift",
        "--methods",
        ",".join(METHODS),
        "--seeds",
        "1",
        "--out",
        str(out),
    ]
    assert main([*argv, "--ray", ray_cluster.address, *QUIET, *ONE_GENERATION]) == 0
    return out


@pytest.fixture(scope="module")
def connected(ray_cluster, compared: Path) -> Iterator[None]:
    """One driver for the commands after the comparison (a command leaves a Ray it did not start
    running): their jobs share the nodes' worker processes, eacorl already imported there."""
    import ray

    ray.init(address=ray_cluster.address)
    yield
    ray.shutdown()


def _ran_on(run: Path, workers: set[str]) -> str:
    """The Ray node id of the one job that ran `run`, a worker node's."""
    rows = node_rows(run)
    assert len(rows) == 1 and rows[0]["generations_done"] == "0" and rows[0]["node_ip"] == "127.0.0.1"
    assert rows[0]["ray_node_id"] in workers
    return rows[0]["ray_node_id"]


def test_compare_spreads_its_runs_over_the_nodes_and_reports_each(ray_cluster, compared: Path) -> None:
    runs = find_runs(compared)
    assert len(runs) == len(METHODS) and all(RunStore(r.folder).completed_generations() == 1 for r in runs)
    nodes = {r.folder: _ran_on(r.folder, worker_ids(ray_cluster)) for r in runs}
    assert len(set(nodes.values())) == 2  # both worker nodes ran one; the head, with no CPUs, none
    report = (compared / "report.md").read_text()
    for run in runs:
        row = next(line for line in report.splitlines() if f"| `{run.folder}` |" in line)
        assert row.endswith(f"| 127.0.0.1 ({nodes[run.folder][:8]}) |")


def test_verify_on_the_cluster_records_each_specialist_s_node(ray_cluster, compared: Path, connected) -> None:
    run = compared / "random-search" / "seed_0"
    argv = ["verify", str(run), "--iterations", "2", "--seeds", "1", "--ray", ray_cluster.address]
    assert main(argv) == 0
    specialists = sorted(p for p in (run / "verify").iterdir() if p.is_dir())
    assert len(specialists) == 2  # the best design's and the original's
    assert len({_ran_on(s, worker_ids(ray_cluster)) for s in specialists}) == 2


def test_benchmark_on_the_cluster(ray_cluster, tmp_path: Path, connected) -> None:
    suite = tmp_path / "suite.yaml"
    task = {"task": "gearlift", "overrides": ONE_GENERATION}
    suite.write_text(yaml.safe_dump({"methods": METHODS, "seeds": 1, "tasks": [task]}))
    out = tmp_path / "bench"
    assert main(["benchmark", str(suite), "--out", str(out), "--ray", ray_cluster.address, *QUIET]) == 0
    runs = find_runs(out / "gearlift")
    assert len(runs) == len(METHODS)
    nodes = {r.folder: _ran_on(r.folder, worker_ids(ray_cluster)) for r in runs}
    assert len(set(nodes.values())) == 2
    report = (out / "gearlift" / "report.md").read_text()
    assert all(f"| 127.0.0.1 ({node[:8]}) |" in report for node in nodes.values())


def test_every_ray_process_listens_on_loopback_only(ray_cluster, connected) -> None:
    addresses = listening_addresses(ray_cluster)
    assert len(addresses) >= 3 * 2  # each node's raylet and more, the head's GCS, the workers
    assert all(a.startswith(("127.0.0.1:", "[::ffff:127.0.0.1]:")) for a in addresses), addresses


@pytest.mark.parametrize("text", ["node,where\nA,B\n", "\xff\xfe\n"], ids=["other columns", "not text"])
def test_a_damaged_table_of_nodes_is_one_error_naming_it(compared: Path, tmp_path: Path, text: str) -> None:
    run = tmp_path / "run"
    shutil.copytree(compared / "fixed" / "seed_0", run)
    (run / "nodes.csv").write_bytes(text.encode("latin-1"))
    with pytest.raises(ConfigError, match=f"report: '{run / 'nodes.csv'}' is no table of nodes"):
        load_run(run).nodes()
