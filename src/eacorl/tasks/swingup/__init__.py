"""The geared pendulum swing-up, whose fastest design is known from trajectory optimisation; registered as
task 'swingup' (entry point group eacorl.tasks)."""

from importlib import resources

from eacorl.config.task_def import TaskDef
from eacorl.tasks.swingup.config import SwingupCfg

TASK = TaskDef(
    name="swingup",
    config=SwingupCfg,
    env="eacorl.tasks.swingup.env:make_env",
    robot="swingup",
    presets=resources.files("eacorl.tasks.swingup") / "presets",
    default_preset="default",
    oracle="eacorl.tasks.swingup.oracle:oracle_optimum",
)
