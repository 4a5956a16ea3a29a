"""The version of eacorl's extension protocols, and the checks that hold a user's object to them.

The extension protocols (Task, Simulator and its Backend, Method, Optimizer, Fitness, Cost, design Law:
docs/reference/extension-points.md) are public API with one version, API_VERSION, semantic: its major
number goes up when a protocol changes so that an object written to the last form no longer works as it
was written, its minor number when one gains something optional. eacorl checks a user's object when a run
builds it, before anything trains: one of the previous major version's form is adapted where eacorl can call
it as it was written (with a FutureWarning naming the change), else refused with a ConfigError of one line
naming the method, what changed and how to migrate.
"""

from __future__ import annotations

import inspect
import warnings
from collections.abc import Callable
from typing import Any

from eacorl.utils.errors import ConfigError

API_VERSION = "2.0"
# Each major API version and the eacorl release that introduced it.
API_RELEASES = {"1": "0.1.0", "2": "0.2.0"}
MIGRATING = "docs/reference/extension-points.md#migrating"


def positional_arity_ok(function: Callable[..., Any], count: int) -> bool | None:
    """Whether `function` (a bound method: self is not counted) takes `count` positional arguments; None
    where Python cannot tell its signature (a builtin), which is then taken as it is."""
    try:
        signature = inspect.signature(function)
    except (TypeError, ValueError):
        return None
    try:
        signature.bind(*range(count))
    except TypeError:
        return False
    return True


def described(target: object) -> str:
    """`module.Class` of an object (a class: its own), as a message names what a user wrote."""
    cls = target if isinstance(target, type) else type(target)
    return f"{cls.__module__}.{cls.__qualname__}"


def warn_adapted(where: str, old: str, new: str, fix: str) -> None:
    """Say once that `where`, written to the previous API's `old`, is adapted to `new`."""
    previous = str(int(API_VERSION.split(".")[0]) - 1)
    warnings.warn(
        f"{where}: {old} is the protocol of eacorl {API_RELEASES[previous]} (extension API {previous}); "
        f"eacorl {API_RELEASES[API_VERSION.split('.')[0]]} (API {API_VERSION}) {new}: {fix} "
        f"(see {MIGRATING}); adapted for now",
        FutureWarning,
        stacklevel=3,
    )


def refused(where: str, problem: str, fix: str) -> ConfigError:
    """The one-line error of an object that does not implement its protocol and cannot be adapted."""
    return ConfigError(f"{where}: {problem}: {fix} (extension API {API_VERSION}; see {MIGRATING})")
