"""The gear-lift validation task, whose optimum is known; registered as task 'gearlift' (entry point group
eacorl.tasks)."""

from importlib import resources

from eacorl.tasks.gearlift.config import GearliftCfg
from eacorl.tasks.registry import TaskDef

TASK = TaskDef(
    name="gearlift",
    config=GearliftCfg,
    env="eacorl.tasks.gearlift.env:make_env",
    robot="gearlift",
    presets=resources.files("eacorl.config") / "presets" / "gearlift",
    default_preset="default",
    oracle="eacorl.tasks.gearlift.oracle:oracle_optimum",
)
