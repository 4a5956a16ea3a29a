"""A tiny co-design killed with SIGKILL at random moments (seeded: during a generation's training, its
evaluation, its checkpoint write) and resumed after each kill ends with the rows of a run never killed, and
no process shows a traceback (benchmarks/random_kills.py kills many more)."""

from __future__ import annotations

import random

from faults import Moment, codesign, run_killed, run_to_end, views

SEED = 35
KILLS = 3


def test_a_run_killed_at_random_moments_resumes_to_the_rows_of_a_run_never_killed(reference, tmp_path):
    rng = random.Random(SEED)
    # In the order of the run, so that each kill finds its moment still ahead of the resumed run.
    moments = sorted((Moment.draw(rng, generations=3) for _ in range(KILLS)), key=lambda m: m.generation)
    run = tmp_path / "killed"
    kills = [run_killed(codesign(run), run, moment) for moment in moments]
    assert not [k for k in kills if k.traceback], kills
    assert any(k.killed for k in kills), kills
    finished = run_to_end(codesign(run), run)
    assert finished.returncode == 0, finished.stderr
    assert "Traceback" not in finished.stderr
    assert views(run) == views(reference), kills
    assert (run / "policy.onnx").read_bytes() == (reference / "policy.onnx").read_bytes(), kills
    assert not list(run.rglob("*.tmp*"))
