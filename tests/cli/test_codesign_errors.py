"""Bad input to `eacorl codesign` / `resume` is a clear error, and leaves no half-made run folder."""

from __future__ import annotations

from eacorl.cli.main import main


def test_bad_design_map_writes_no_run_folder(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["codesign", "--out", str(out), f"design.robot={tmp_path / 'missing.yaml'}"]) == 2
    assert "missing.yaml' does not exist" in capsys.readouterr().err
    assert not out.exists()


def test_broken_model_writes_no_run_folder(tmp_path, capsys):
    model = tmp_path / "robot.xml"
    model.write_text("<mujoco><worldbody><body><joint name='j'/></body></worldbody>")
    design_map = tmp_path / "map.yaml"
    design_map.write_text(
        "model: robot.xml\n"
        "groups: [{name: arm, joints: [j], bounds: [0.5, 4.0]}]\n"
        "limits: {j: {torque: 1, velocity: 1}}\n"
        "pd_gains: {j: {kp: 1, kd: 0.1}}\n"
    )
    out = tmp_path / "run"
    assert main(["codesign", "--task", "gearlift", "--out", str(out), f"design.robot={design_map}"]) == 2
    assert "MuJoCo cannot load model file" in capsys.readouterr().err
    assert not out.exists()


def test_existing_run_is_never_overwritten(tmp_path, capsys):
    out = tmp_path / "run"
    out.mkdir()
    (out / "config.yaml").write_text("seed: 1\n")
    assert main(["codesign", "--out", str(out)]) == 2
    assert "already holds a run; continue it with `eacorl resume" in capsys.readouterr().err
    assert (out / "config.yaml").read_text() == "seed: 1\n"


def test_resume_of_a_folder_without_a_run(tmp_path, capsys):
    assert main(["resume", str(tmp_path)]) == 2
    assert "config.yaml' does not exist" in capsys.readouterr().err
