"""A Ray cluster of three nodes on this machine, every process bound to 127.0.0.1 (tests/conftest.py): a
head with no CPUs, so that no job runs on it, and two worker nodes of one CPU each. Started once for
the session (some 10-20 s); a test that removes a worker adds one back."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

WORKER_CPUS = 1
WORKERS = 2


@pytest.fixture(scope="session")
def ray_cluster() -> Iterator[object]:
    pytest.importorskip("ray")
    from ray.cluster_utils import Cluster

    cluster = Cluster(initialize_head=True, head_node_args={"num_cpus": 0, "include_dashboard": False})
    try:
        for _ in range(WORKERS):
            cluster.add_node(num_cpus=WORKER_CPUS)
        cluster.wait_for_nodes()
        yield cluster
    finally:
        cluster.shutdown()
