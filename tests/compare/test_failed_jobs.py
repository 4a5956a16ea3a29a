"""A batch whose jobs partly fail: the others finish, and the failures come back as one line that names
each failed job and its error (the CLI prints it as `error:`, never a traceback)."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from eacorl.compare.jobs import Job, JobsFailed, run_jobs_packed


def _job(label: str, value: float, folder: Path) -> Job:
    return Job(label=label, fn=math.sqrt, args=(value,), threads=1, num_gpus=0, folder=folder)


@pytest.mark.parametrize("cores", [1, 2], ids=["in this process", "worker pool"])
def test_failed_jobs_are_one_line_and_the_others_finish(tmp_path: Path, cores: int) -> None:
    jobs = [
        _job("good seed 0", 4.0, tmp_path),
        _job("bad seed 1", -1.0, tmp_path),
        _job("good seed 2", 9.0, tmp_path),
    ]
    finished: list[int] = []
    with pytest.raises(JobsFailed) as caught:
        run_jobs_packed(jobs, None, prefix="test", cores=cores, on_done=finished.append)
    message = str(caught.value)
    assert message == (
        "1 jobs failed (bad seed 1: ValueError: math domain error); the rest finished, and the same command "
        "retries the failed ones"
    )
    assert sorted(finished) == [0, 2]
    assert [label for label, _ in caught.value.failures] == ["bad seed 1"]


def test_a_ray_task_error_is_read_by_its_cause() -> None:
    ray_exceptions = pytest.importorskip("ray.exceptions")
    try:
        math.sqrt(-1.0)
    except ValueError as cause:
        remote = ray_exceptions.RayTaskError(
            "execute_run", "Traceback (most recent call last):\n  ...", cause
        )
    message = str(JobsFailed("Ray jobs", [("ea-corl seed 3", remote)]))
    assert "\n" not in message and "Traceback" not in message
    assert "ea-corl seed 3: ValueError: math domain error" in message
