"""Tasks: each a typed config plus pure functions of batched state (reset, observations, rewards, ends).

The registry names a task's config class and its environment factory as import strings, so that loading a
config does not import MuJoCo or torch.
"""

from __future__ import annotations

import importlib
from typing import Any

TASKS: dict[str, dict[str, str]] = {
    "chinup": {"config": "eacorl.tasks.chinup.config:ChinupCfg", "env": "eacorl.tasks.chinup.env:make_env"},
    "gearlift": {
        "config": "eacorl.tasks.gearlift.config:GearliftCfg",
        "env": "eacorl.tasks.gearlift.env:make_env",
    },
}


def _resolve(target: str) -> Any:
    module, _, name = target.partition(":")
    return getattr(importlib.import_module(module), name)


def task_config_class(task: str) -> type:
    if task not in TASKS:
        raise KeyError(task)
    return _resolve(TASKS[task]["config"])


def env_factory(task: str) -> Any:
    return _resolve(TASKS[task]["env"])
