"""A disk that fills up under eacorl: the command stops with one line naming the folder, every committed
generation stays readable, and the same command goes on once there is space again (a tmpfs filled up where
this process may mount one, else a file-size limit: tests/faults/faults.py)."""

from __future__ import annotations

import shutil

import pytest
import yaml
from faults import codesign, eacorl, full_disk, one_line_error, views, wait_for
from tiny_runs import ONE_GENERATION

from eacorl.cli.main import main
from eacorl.codesign import RunStore
from eacorl.evolution.optimizer import STATE_FILE
from eacorl.utils.checkpoint import verify_checkpoint


def _committed(run) -> dict[str, dict[str, bytes]]:
    """Every committed generation's files, each checkpoint checked against its manifest."""
    kept = {}
    for checkpoint in RunStore(run).committed():
        verify_checkpoint(checkpoint, STATE_FILE)
        kept[checkpoint.name] = {p.name: p.read_bytes() for p in checkpoint.iterdir()}
    return kept


def test_a_run_whose_disk_fills_stops_in_one_line_keeps_its_generations_and_resumes(reference):
    with full_disk() as disk:
        run = disk.folder / "run"
        proc = disk.popen(codesign(run))
        wait_for(run / "checkpoints" / "gen_0001", proc)
        disk.fill(proc)
        _, stderr = proc.communicate(timeout=600)
        assert proc.returncode == 2, (disk.how, stderr)
        line = one_line_error(stderr)
        assert f"folder '{run}'" in line and f"eacorl resume {run}" in line, line
        kept = _committed(run)
        assert kept, "the generation committed before the disk filled up is lost"

        # Resumed while the disk is still full: the same line, and nothing committed changes.
        again = disk.run_full(eacorl("resume", str(run)))
        assert again.returncode == 2, again.stderr
        assert f"folder '{run}'" in one_line_error(again.stderr)
        assert _committed(run) == kept

        disk.free()
        assert main(["resume", str(run)]) == 0
        assert views(run) == views(reference)
        assert not list(run.rglob("*.tmp*"))


@pytest.mark.slow
def test_a_report_on_a_full_disk_stops_in_one_line_and_writes_once_there_is_space(reference):
    with full_disk() as disk:
        run = disk.folder / "run"
        shutil.copytree(reference, run)
        before = views(run)
        failed = disk.run_full(eacorl("report", str(run)))
        assert failed.returncode == 2, failed.stderr
        assert f"folder '{run}'" in one_line_error(failed.stderr)
        assert views(run) == before
        disk.free()
        assert main(["report", str(run)]) == 0
        assert (run / "report.md").stat().st_size > 0


@pytest.mark.slow
def test_a_benchmark_whose_disk_fills_stops_in_one_line_and_goes_on_with_the_same_command(tmp_path):
    suite = tmp_path / "suite.yaml"
    overrides = [*ONE_GENERATION, "evolution.generations=3"]
    suite.write_text(
        yaml.safe_dump(
            {"methods": ["ea-corl"], "seeds": 1, "tasks": [{"task": "gearlift", "overrides": overrides}]}
        )
    )
    with full_disk() as disk:
        out = disk.folder / "bench"
        command = eacorl("benchmark", str(suite), "--out", str(out), "--cores", "1", "--no-filmstrip")
        proc = disk.popen(command)
        run = out / "gearlift" / "ea-corl" / "seed_0"
        wait_for(run / "checkpoints" / "gen_0001", proc)
        disk.fill(proc)
        _, stderr = proc.communicate(timeout=600)
        assert proc.returncode == 2, (disk.how, stderr)
        assert "folder '" in one_line_error(stderr)
        rows = (run / "generations.csv").read_text().splitlines()
        assert _committed(run)
        disk.free()
        assert main(["benchmark", str(suite), "--out", str(out), "--cores", "1", "--no-filmstrip"]) == 0
        resumed = (run / "generations.csv").read_text().splitlines()
        assert resumed[: len(rows)] == rows and len(resumed) == 1 + 3 * 2
        assert (out / "summary.md").is_file()
