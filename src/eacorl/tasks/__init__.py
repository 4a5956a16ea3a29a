"""Tasks: each a typed config plus pure functions of batched state (reset, observations, rewards, ends).

A task is a TaskDef object (eacorl.tasks.registry), found by a registered name (entry point group
eacorl.tasks) or an import path module:attribute. This is the layer above eacorl.config that knows tasks:
it loads run configs, typing each one's task_cfg by its task's config class.
"""

from eacorl.tasks.registry import (
    ENTRY_POINT_GROUP,
    TaskDef,
    check_names,
    design_map_of,
    load_config,
    load_run_config,
    make_env,
    resolve_task,
)

__all__ = [
    "ENTRY_POINT_GROUP",
    "TaskDef",
    "check_names",
    "design_map_of",
    "load_config",
    "load_run_config",
    "make_env",
    "resolve_task",
]
