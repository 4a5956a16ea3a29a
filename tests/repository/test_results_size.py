"""docs/results stays a folder every clone can afford: at most RESULTS_BUDGET bytes in all and no file over
FILE_LIMIT. A study's checkpoints, optimizer state, ONNX files and TensorBoard logs belong in its archive
(`eacorl benchmark SUITE --out DIR --export FILE.tar.gz`), its results folder in git (`--export DEST`)."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

ROOT = Path(__file__).parents[2]
RESULTS = ROOT / "docs" / "results"
RESULTS_BUDGET = 40_000_000  # bytes, the sum of the files' sizes (38.3 MB when it was set)
FILE_LIMIT = 1_000_000  # bytes
LARGE_FILES_ALLOWED: frozenset[str] = frozenset()  # paths below docs/results, each with its reason


def results_files() -> list[Path]:
    """The files of docs/results that a commit holds: tracked or addable (not ignored) in a git checkout,
    every file in a copy without git (an sdist)."""
    if shutil.which("git") and (ROOT / ".git").exists():
        listed = subprocess.run(
            ["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard", "--", str(RESULTS)],
            cwd=ROOT,
            capture_output=True,
            check=True,
        ).stdout.split(b"\0")
        files = {ROOT / name.decode() for name in listed if name}
        return sorted(path for path in files if path.is_file())  # not one deleted since the last commit
    return sorted(path for path in RESULTS.rglob("*") if path.is_file())


def test_results_fit_their_budget() -> None:
    files = results_files()
    assert files, f"no files found under {RESULTS}"
    total = sum(path.stat().st_size for path in files)
    largest = sorted(files, key=lambda path: path.stat().st_size, reverse=True)[:5]
    assert total <= RESULTS_BUDGET, (
        f"docs/results holds {total / 1e6:.1f} MB in {len(files)} files, over its budget of "
        f"{RESULTS_BUDGET / 1e6:.0f} MB (the largest: "
        + ", ".join(f"{p.relative_to(RESULTS)} {p.stat().st_size / 1e6:.2f} MB" for p in largest)
        + "): export results with `eacorl benchmark --export DEST`, which leaves checkpoints out"
    )


def test_no_results_file_is_over_the_limit() -> None:
    large = [
        f"{path.relative_to(RESULTS)} ({path.stat().st_size / 1e6:.2f} MB)"
        for path in results_files()
        if path.stat().st_size > FILE_LIMIT
        and path.relative_to(RESULTS).as_posix() not in LARGE_FILES_ALLOWED
    ]
    assert not large, f"docs/results files over {FILE_LIMIT / 1e6:.0f} MB: " + ", ".join(large)
