"""A task written outside the package (the guide's example, docs/howto/your-own-task.md) co-designs,
resumes in a new process, and every command that reads its run folder finds the task again from
config.yaml alone."""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest
from example_packages import forget_package

from eacorl.cli.main import main
from eacorl.config import load_config, resolve_task
from eacorl.design.design_map import design_map_for

FIXTURE = Path(__file__).parents[3] / "examples" / "reach" / "src" / "reach"
GUIDE = Path(__file__).parents[3] / "docs" / "howto" / "your-own-task.md"

TINY = [
    "--seed", "5", "evolution.population_size=4", "evolution.parents=2",
    "evolution.generations=2", "env.num_envs=8",
    "env.num_threads=1", "env.episode_length_s=0.4", "codesign.base_iterations=3",
    "codesign.adaptation_iterations=2", "ppo.num_steps_per_env=8", "ppo.actor_hidden_dims=[16]",
    "ppo.critic_hidden_dims=[16]",
]  # fmt: skip

# `eacorl` in a process that dies as `kill -9` would, right after generation 1 is on disk: deterministic,
# unlike a kill timed from outside.
CRASH_AFTER_GENERATION_1 = """
import os, sys
from eacorl.cli.main import main
from eacorl.codesign.run_store import RunStore

commit = RunStore.commit

def commit_then_die(self, *args, **kwargs):
    path = commit(self, *args, **kwargs)
    if path.name == "gen_0001":
        os._exit(137)
    return path

RunStore.commit = commit_then_die
sys.exit(main(sys.argv[1:]))
"""

# `eacorl resume`, then every other reader of a run folder, in one new process that knows the task only from
# the run's config.yaml (and compare from --task).
RESUME_AND_READ = """
import sys
from pathlib import Path
from eacorl.cli.main import main
from eacorl.play.session import PlaySession

run, cmp = Path(sys.argv[1]), Path(sys.argv[2])
assert main(["resume", str(run)]) == 0
assert main(["sweep", str(run), "--grid", "shoulder,elbow", "--resolution", "2"]) == 0
assert main(["report", str(run)]) == 0
session = PlaySession(run)
for _ in range(3):
    session.step()
compare = ["compare", "--task", "reach:TASK", "--methods", "fixed", "--seeds", "1", "--out", str(cmp)]
assert main([*compare, "--sweep-resolution", "0", "--no-filmstrip", *sys.argv[3:]]) == 0
"""


@pytest.fixture(scope="module")
def task_root(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A folder outside the package holding the guide's task as the package `reach`."""
    root = tmp_path_factory.mktemp("user_code")
    shutil.copytree(FIXTURE, root / "reach", ignore=shutil.ignore_patterns("__pycache__"))
    return root


@pytest.fixture
def on_path(task_root: Path, monkeypatch: pytest.MonkeyPatch) -> Iterator[Path]:
    forget_package(monkeypatch, "reach")
    monkeypatch.syspath_prepend(str(task_root))
    yield task_root
    for name in [n for n in sys.modules if n == "reach" or n.startswith("reach.")]:
        del sys.modules[name]


def _env(task_root: Path) -> dict[str, str]:
    paths = [str(task_root), *filter(None, [os.environ.get("PYTHONPATH")])]
    return {**os.environ, "PYTHONPATH": os.pathsep.join(paths)}


def _python(args: list[str], task_root: Path, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, *args], env=_env(task_root), cwd=cwd, capture_output=True, text=True, timeout=300
    )


def _views(run: Path) -> dict[str, str]:
    return {name: (run / name).read_text() for name in ("config.yaml", "generations.csv", "best.json")}


def test_the_guide_shows_the_fixture_files_exactly():
    # a file's block, after its marker and the line that tells the docs' snippet test not to run it
    block = r"<!-- file: (\S+) -->\n(?:<!-- skip-test:[^\n]*-->\n)?```[a-z]*\n(.*?)```\n"
    blocks = dict(re.findall(block, GUIDE.read_text(), re.DOTALL))
    files = {
        f"reach/{p.relative_to(FIXTURE)}": p.read_text()
        for p in sorted(FIXTURE.rglob("*"))
        if p.is_file() and "__pycache__" not in p.parts
    }
    assert sorted(blocks) == sorted(files)
    for name, text in files.items():
        assert blocks[name] == text, f"docs/howto/your-own-task.md shows another {name} than {FIXTURE}"


@pytest.mark.slow
def test_codesign_then_resume_and_read_in_a_new_process(task_root, on_path, tmp_path):
    reference = tmp_path / "reference"
    assert main(["codesign", "--task", "reach:TASK", "--out", str(reference), *TINY]) == 0

    run = tmp_path / "crashed"
    codesign = ["codesign", "--task", "reach:TASK", "--out", str(run), *TINY]
    crashed = _python(["-c", CRASH_AFTER_GENERATION_1, *codesign], task_root, cwd=tmp_path)
    assert crashed.returncode == 137, crashed.stderr
    assert sorted(p.name for p in (run / "checkpoints").iterdir()) == ["gen_0001"]
    assert "task: reach:TASK" in (run / "config.yaml").read_text()

    # Elsewhere, as a later session would: only PYTHONPATH says where the task's module is.
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    comparison = tmp_path / "comparison"
    done = _python(["-c", RESUME_AND_READ, str(run), str(comparison), *TINY[2:]], task_root, cwd=elsewhere)
    assert done.returncode == 0, done.stderr
    assert _views(run) == _views(reference)
    assert (run / "learning_curve.csv").read_text() == (reference / "learning_curve.csv").read_text()
    assert sorted(p.name for p in (run / "checkpoints").iterdir()) == ["gen_0001", "gen_0002"]
    assert (run / "policy.onnx").stat().st_size > 0
    assert not list(run.rglob("*.tmp*"))
    best = json.loads((run / "best.json").read_text())
    assert set(best["design"]) == {"shoulder", "elbow"}
    assert (run / "sweeps" / "shoulder__elbow.npz").exists()
    assert "reach:TASK" in (run / "report.md").read_text()
    assert (comparison / "fixed" / "seed_0" / "policy.onnx").exists()
    assert (comparison / "report.md").exists()


def test_a_task_registered_by_an_installed_package(task_root, on_path, tmp_path, monkeypatch):
    # What `pip install` of a package with `[project.entry-points."eacorl.tasks"] reach = "reach:TASK"`
    # leaves on sys.path.
    dist = tmp_path / "reach_task-1.0.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: reach-task\nVersion: 1.0\n")
    (dist / "entry_points.txt").write_text("[eacorl.tasks]\nreach = reach:TASK\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    cfg = load_config("reach", "default")
    assert cfg.task == "reach"
    # The package's file by reference, found where this copy of the package is: no path in the config.
    assert cfg.design.robot == "reach:design_map.yaml"
    assert design_map_for(cfg.design.robot, None, "motor").path == on_path / "reach" / "design_map.yaml"
    assert resolve_task("reach") is resolve_task("reach:TASK")


def test_presets_by_name_or_file_and_the_default(on_path, tmp_path):
    preset = tmp_path / "mine.yaml"
    preset.write_text("evolution:\n  generations: 3\ntask_cfg:\n  goal: [0.3, 0.0, 1.5]\n")
    cfg = load_config("reach:TASK", str(preset))
    assert (cfg.evolution.generations, cfg.task_cfg.goal) == (3, (0.3, 0.0, 1.5))
    assert cfg.evolution.population_size == 50  # a preset file is the whole preset: 'default' is not under it
    assert load_config("reach:TASK", "default").evolution.population_size == 4
    assert resolve_task("reach:TASK").default_preset == "default"


def test_loading_a_config_imports_no_mujoco_or_torch(task_root, tmp_path):
    saved = tmp_path / "config.yaml"
    check = f"""
import sys
from eacorl.config import save_config
from eacorl.config import load_config, load_run_config
for task, preset in (("reach:TASK", "default"), ("chinup", "quick"), ("gearlift", "default")):
    save_config(load_config(task, preset), {str(saved)!r})
    load_run_config({str(saved)!r})
heavy = [m for m in ("mujoco", "torch") if m in sys.modules]
assert not heavy, heavy
"""
    done = _python(["-c", check], task_root, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
