"""Circle tracking with a two-link arm, whose least-loss gearing is known in closed form; registered as task
'circle' (entry point group eacorl.tasks)."""

from importlib import resources

from eacorl.config.task_def import TaskDef
from eacorl.tasks.circle.config import CircleCfg

TASK = TaskDef(
    name="circle",
    config=CircleCfg,
    env="eacorl.tasks.circle.env:make_env",
    robot="circle",
    presets=resources.files("eacorl.tasks.circle") / "presets",
    default_preset="default",
    oracle="eacorl.tasks.circle.oracle:oracle_optimum",
)
