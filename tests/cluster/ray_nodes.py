"""What the cluster tests read: the cluster's worker nodes, and the nodes a run folder records."""

from __future__ import annotations

import csv
import os
import re
import subprocess
from pathlib import Path


def worker_ids(cluster) -> set[str]:
    """Ray's ids of the cluster's alive worker nodes (not the head's)."""
    return {node.node_id for node in cluster.worker_nodes}


def node_rows(run: Path) -> list[dict[str, str]]:
    """A run folder's nodes.csv: one row per Ray job that worked on it."""
    with (run / "nodes.csv").open(newline="") as f:
        return list(csv.DictReader(f))


def listening_addresses(cluster) -> list[str]:
    """The local addresses of the TCP sockets that the cluster's processes (every node's, their
    workers, this driver) listen on, as `ss` prints them."""
    roots = {process.pid for node in cluster.list_all_nodes() for _, process in node.live_processes()}
    parents = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                parents[int(entry.name)] = int((entry / "stat").read_text().rsplit(")", 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                continue  # a process that ended meanwhile
    ours = {os.getpid(), *roots}
    grew = True
    while grew:
        children = {pid for pid, parent in parents.items() if parent in ours} - ours
        ours |= children
        grew = bool(children)
    listening = subprocess.run(["ss", "-tlnpH"], capture_output=True, text=True, check=True).stdout
    return [
        line.split()[3]
        for line in listening.splitlines()
        if {int(pid) for pid in re.findall(r"pid=(\d+)", line)} & ours
    ]
