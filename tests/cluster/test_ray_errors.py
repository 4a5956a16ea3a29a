"""What `--ray` refuses before it submits anything, each in one line: an address where no cluster
answers, a job that no node of the cluster could run, and a study folder that a node cannot write."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest
from tiny_runs import ONE_GENERATION

from eacorl.cli.main import main
from eacorl.compare import jobs
from eacorl.config.schema import ConfigError


def _compare(out: Path, address: str, *overrides: str) -> int:
    argv = ["compare", "--task", "gearlift", "--methods", "fixed", "--seeds", "2", "--out", str(out)]
    return main(
        [*argv, "--ray", address, "--sweep-resolution", "0", "--no-filmstrip", *ONE_GENERATION, *overrides]
    )


def _one_line_error(capsys: pytest.CaptureFixture[str]) -> str:
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    return err


@pytest.mark.parametrize(
    ("address", "environment", "message"),
    [
        ("127.0.0.1:1", {}, "--ray 127.0.0.1:1: no Ray cluster answers at 127.0.0.1:1 (Connection refused)"),
        ("auto", {"RAY_ADDRESS": "127.0.0.1:1"}, "--ray auto: no Ray cluster answers at 127.0.0.1:1"),
        ("head-node", {}, "--ray head-node: not a Ray address; give the head node's host:port"),
    ],
    ids=["refused", "auto, RAY_ADDRESS", "no port"],
)
def test_an_address_where_no_cluster_answers(
    address: str, environment: dict[str, str], message: str, tmp_path: Path, capsys, monkeypatch
) -> None:
    pytest.importorskip("ray")
    for name, value in environment.items():
        monkeypatch.setenv(name, value)
    assert _compare(tmp_path / "cmp", address) == 2
    assert message in _one_line_error(capsys)
    assert not (tmp_path / "cmp").exists()


@pytest.mark.slow  # after the cluster studies, which connect the driver first
def test_a_job_that_no_node_has_the_gpus_for(ray_cluster, tmp_path: Path, capsys) -> None:
    assert _compare(tmp_path / "cmp", ray_cluster.address, "device=cuda") == 2
    assert (
        f"--ray {ray_cluster.address}: no node of the cluster has what 'fixed seed 0' asks for, 1 CPU "
        "thread(s) and 1 GPU(s) on one node; the cluster has 3 node(s): 1 with 0 CPU(s), 2 with 1 CPU(s), "
        "none with a GPU (device=cpu trains on CPUs alone, or add a node with a GPU)"
    ) in _one_line_error(capsys)
    assert not (tmp_path / "cmp").exists()  # nothing was submitted


def test_a_cluster_without_cpus_runs_no_job() -> None:
    job = jobs.Job("fixed seed 0", print, (), threads=1, num_gpus=0.0, folder=Path("unused"))
    head = {"Resources": {"CPU": 0.0, "memory": 1e9}}
    with pytest.raises(
        ConfigError, match=r"1 CPU thread\(s\) on one node; the cluster has 1 node\(s\): 1 with"
    ):
        jobs.ray_request(job, [head], "10.0.0.1:6379")
    # A job of every core takes a whole node, the largest that has its GPUs.
    gpu_node = {"Resources": {"CPU": 8.0, "GPU": 1.0}}
    every_core = jobs.Job("a", print, (), threads=0, num_gpus=0.5, folder=Path("unused"))
    assert jobs.ray_request(every_core, [head, {"Resources": {"CPU": 32.0}}, gpu_node], "auto") == (8.0, 0.5)


@pytest.fixture
def read_only(tmp_path: Path):
    """A folder that nobody writes, root included (chattr +i where this user is root)."""
    folder = tmp_path / "cmp"
    folder.mkdir()
    if os.geteuid() != 0:
        folder.chmod(0o555)
        yield folder
        folder.chmod(0o755)
        return
    if subprocess.run(["chattr", "+i", str(folder)], capture_output=True).returncode != 0:
        pytest.skip("chattr +i is not permitted here")
    try:
        yield folder
    finally:
        subprocess.run(["chattr", "-i", str(folder)], check=True)


@pytest.mark.slow  # after the cluster studies, which connect the driver first
def test_a_study_folder_that_a_node_cannot_write(ray_cluster, read_only: Path, capsys) -> None:
    assert _compare(read_only, ray_cluster.address) == 2
    err = _one_line_error(capsys)
    assert f"cannot write the study folder '{read_only / 'fixed'}' (" in err
    assert "every node must write it: a folder on a file system they share" in err
    assert list(read_only.iterdir()) == []
