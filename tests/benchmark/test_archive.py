"""`eacorl benchmark --export FILE.tar.gz` and `--import FILE.tar.gz`: a study moved to another folder
(another machine) as one archive continues there without training again what it had finished; the archive
unpacks nowhere but into its tasks' folders; a results folder's best policy plays."""

from __future__ import annotations

import io
import shutil
import tarfile
from pathlib import Path

import pytest
import yaml
from tiny_runs import ONE_GENERATION

from eacorl.benchmark.runner import plan_task, run_benchmark
from eacorl.benchmark.suite import load_suite
from eacorl.cli.main import main
from eacorl.codesign.run_store import RunStore

SUITE = {
    "methods": ["ea-corl", "fixed"],
    "seeds": 1,
    "tasks": [{"task": "gearlift", "overrides": ONE_GENERATION}],
}


def _evil_archive(path: Path, name: str) -> Path:
    with tarfile.open(path, "w:gz") as tar:
        member = tarfile.TarInfo(name)
        member.size = 4
        tar.addfile(member, io.BytesIO(b"evil"))
    return path


@pytest.mark.slow
def test_an_archive_carries_a_study_to_a_fresh_folder_that_continues_it(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    suite = tmp_path / "suite.yaml"
    suite.write_text(yaml.safe_dump(SUITE))
    tasks = load_suite(str(suite)).tasks
    out, archive = tmp_path / "bench", tmp_path / "study.tar.gz"
    run_benchmark(tasks, out, sweep_resolution=0, filmstrips=False)
    finished, lost = plan_task(tasks[0], out)
    shutil.rmtree(lost.folder)  # a run not yet made where the study is exported
    capsys.readouterr()

    assert main(["benchmark", str(suite), "--out", str(out), "--export", str(archive)]) == 0
    assert "export: gearlift: 1 of 2 runs finished; the rest left out" in capsys.readouterr().out
    assert not list(tmp_path.glob(".study.tar.gz*"))  # written under a temporary name, renamed into place
    run = finished.folder.relative_to(out)
    checkpoint = RunStore(finished.folder).newest_intact_checkpoint()
    with tarfile.open(archive) as tar:
        names = set(tar.getnames())
    assert {(run / "checkpoints" / checkpoint.name / "manifest.json").as_posix()} <= names
    assert {(run / name).as_posix() for name in ("config.yaml", "best.json", "policy.onnx")} <= names
    assert "gearlift/report.md" in names
    assert not [
        n for n in names if "tensorboard" in n or n.endswith(".lock") or not n.startswith("gearlift/")
    ]

    # Read back into a fresh folder: the finished run is finished there (with its checkpoint to resume,
    # play or verify from), and only the run the archive did not hold is trained.
    fresh = tmp_path / "elsewhere"
    args = ["benchmark", str(suite), "--out", str(fresh), "--sweep-resolution", "0", "--no-filmstrip"]
    assert main([*args, "--import", str(archive)]) == 0
    printed = capsys.readouterr().out
    assert f"import: gearlift from {archive} into {fresh}" in printed
    assert "benchmark: gearlift: 2 runs: 1 finished, 0 to resume, 1 to start" in printed
    moved = fresh / run
    assert (moved / "best.json").read_bytes() == (finished.folder / "best.json").read_bytes()
    assert RunStore(moved).completed_generations() == 1
    assert RunStore(fresh / lost.folder.relative_to(out)).completed_generations() == 1
    assert not list(fresh.glob(".import*"))

    # Not over a folder that holds the task already, and an export that would lose runs is refused.
    assert main([*args, "--import", str(archive)]) == 2
    assert f"--import: '{fresh}' already holds gearlift" in capsys.readouterr().err
    (tmp_path / "afresh" / "gearlift").mkdir(parents=True)
    before = archive.read_bytes()
    assert main(["benchmark", str(suite), "--out", str(tmp_path / "afresh"), "--export", str(archive)]) == 2
    assert "exporting would lose them" in capsys.readouterr().err
    assert archive.read_bytes() == before

    # The results folder of the continued study: its best runs' policies play.
    kept = tmp_path / "kept"
    assert main(["benchmark", str(suite), "--out", str(fresh), "--export", str(kept)]) == 0
    assert not list(kept.rglob("checkpoints")) and not list(kept.rglob("*.onnx"))
    capsys.readouterr()
    assert main(["play", str(kept / run), "--demand", "--out", str(tmp_path / "demand")]) == 0
    assert list((tmp_path / "demand").glob("*.csv"))


@pytest.mark.parametrize(
    ("member", "error"),
    [
        ("../outside.txt", "not the folders of this suite's tasks"),
        ("/tmp/outside.txt", "not the folders of this suite's tasks"),
        ("gearlift/../../outside.txt", "cannot unpack"),
    ],
)
def test_an_archive_unpacks_only_into_its_tasks_folders(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], member: str, error: str
) -> None:
    suite = tmp_path / "suite.yaml"
    suite.write_text(yaml.safe_dump(SUITE))
    archive = _evil_archive(tmp_path / "evil.tar.gz", member)
    out = tmp_path / "deep" / "bench"
    assert main(["benchmark", str(suite), "--out", str(out), "--import", str(archive)]) == 2
    assert error in capsys.readouterr().err
    assert not (tmp_path / "deep" / "outside.txt").exists() and not (tmp_path / "outside.txt").exists()
    assert not out.exists() or not list(out.iterdir())  # neither the task's folder nor a staging folder
