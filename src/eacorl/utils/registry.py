"""One registry type for every extension point: tasks, co-design methods, optimizers, design laws, physics
backends, fitness definitions.

A registry maps names to entries (an object, or a class the caller instantiates). An entry comes from:

- code: `REGISTRY.register("name", entry)`, or `@REGISTRY.register("name")` on a class, at the import of
  the package that defines it;
- an entry point of the registry's group, `name = "module:attribute"`, in a package's pyproject.toml:
  eacorl declares its own this way, and an installed package adds its own the same way, so that a saved
  config finds them again in a fresh process;
- an import path `module:attribute` written where a name is expected (a config may name
  `my_package.search:MySearch` without registering it).

Names are known without importing what they name (`registered_names`), so that eacorl.config checks the
names in a config without importing the layers above it that define the entries.
"""

from __future__ import annotations

import functools
import importlib
import os
import re
import sys
from collections.abc import Callable
from importlib.metadata import EntryPoint, entry_points
from typing import Any, ClassVar, Generic, TypeVar

from eacorl.utils.errors import ConfigError

T = TypeVar("T")

IMPORT_PATH = re.compile(r"[A-Za-z_]\w*(\.[A-Za-z_]\w*)*:[A-Za-z_]\w*(\.[A-Za-z_]\w*)*")
_OWN_DISTRIBUTION = "eacorl"
# group -> name -> entry or its "module:attribute", for everything registered in code in this process.
_IN_CODE: dict[str, dict[str, Any]] = {}


def is_import_path(value: object) -> bool:
    return isinstance(value, str) and IMPORT_PATH.fullmatch(value) is not None


def import_object(target: str, what: str, error: type[Exception] = ConfigError) -> Any:
    """The object at 'module:attribute'; `error` naming `what` if it cannot be imported."""
    module_name, _, attribute = target.partition(":")
    try:
        module = importlib.import_module(module_name)
    except ImportError as err:
        hint = ""
        if isinstance(err, ModuleNotFoundError) and err.name is not None:
            if module_name == err.name or module_name.startswith(f"{err.name}."):
                hint = "; is its folder on PYTHONPATH, or its package installed?"
            else:
                hint = f"; it needs the package '{err.name}', which is not installed"
        raise error(f"{what}: cannot import module '{module_name}' ({err}){hint}") from None
    try:
        return functools.reduce(getattr, attribute.split("."), module)
    except AttributeError:
        raise error(f"{what}: module '{module_name}' has no attribute '{attribute}'") from None


def describe(value: object) -> str:
    if isinstance(value, type):
        return f"the class {value.__name__}"
    return f"a {type(value).__name__}"


def _entry_points(group: str) -> list[tuple[EntryPoint, bool]]:
    """The group's entry points, one per name, each with whether it is eacorl's own: those first."""
    return list(_scan(group, _installed_state()))


def _installed_state() -> tuple[tuple[str, int | None], ...]:
    """What the installed distributions depend on: each sys.path entry and its folder's modification time,
    which an install or uninstall there changes (it adds or removes a .dist-info folder)."""
    state = []
    for entry in sys.path:
        try:
            state.append((entry, os.stat(entry or ".").st_mtime_ns))
        except OSError:
            state.append((entry, None))
    return tuple(state)


@functools.lru_cache(maxsize=64)
def _scan(group: str, installed: tuple[tuple[str, int | None], ...]) -> tuple[tuple[EntryPoint, bool], ...]:
    # Cached because reading every distribution's metadata takes tens of milliseconds, and a config's
    # check asks for each of its names' groups: loading a benchmark's configs spent most of its time here.
    points = entry_points(group=group)
    own = [p for p in points if p.dist is not None and p.dist.name == _OWN_DISTRIBUTION]
    others = sorted((p for p in points if p not in own), key=lambda p: p.name)
    unique: dict[str, tuple[EntryPoint, bool]] = {}
    for point in [*own, *others]:
        unique.setdefault(point.name, (point, point in own))
    return tuple(unique.values())


def unknown_name(field: str, kind: str, name: object, names: list[str], group: str) -> str:
    """The message for a name that no registry entry has."""
    return (
        f"{field}: unknown {kind} {name!r}; registered: {', '.join(names) or 'none'} "
        f"(entry point group '{group}'), or an import path module:attribute"
    )


def registered_names(group: str) -> list[str]:
    """Every name of a group, importing nothing: eacorl's own, then those registered in code (in their
    order), then other packages' entry points, by name."""
    points = _entry_points(group)
    names = [p.name for p, own in points if own]
    names += [n for n in _IN_CODE.get(group, {}) if n not in names]
    return names + [p.name for p, _ in points if p.name not in names]


class Registry(Generic[T]):
    """The entries of one extension point.

    group: the entry point group (e.g. 'eacorl.optimizers'); field: what names an entry, for errors (e.g.
    'codesign.optimizer'); expected: what an entry must be, in words (e.g. 'an Optimizer subclass'); accepts:
    whether an object is such an entry (checked when it is first looked up); error: the exception type;
    kind: what one entry is called (default: the last part of field); order: names listed first, in this
    order (entry point metadata does not keep a pyproject's order).
    """

    instances: ClassVar[list[Registry[Any]]] = []  # every registry made, for tests that undo registrations

    def __init__(
        self,
        group: str,
        *,
        field: str,
        expected: str,
        accepts: Callable[[Any], bool],
        error: type[Exception] = ConfigError,
        kind: str | None = None,
        name_pattern: re.Pattern[str] | None = None,
        order: tuple[str, ...] = (),
    ) -> None:
        self.group = group
        self.field = field
        self.kind = kind or field.rsplit(".", 1)[-1]
        self.expected = expected
        self.accepts = accepts
        self.error = error
        self.name_pattern = name_pattern
        self.order = order
        self._loaded: dict[str, T] = {}  # name -> the checked entry
        Registry.instances.append(self)

    def register(self, name: str, entry: T | str | None = None) -> Any:
        """Make `entry` (or 'module:attribute', imported when first used) known as `name`; returns it.
        Without `entry`, a decorator. The same entry twice is no clash; another under a taken name is."""

        def add(target: Any) -> Any:
            if not isinstance(name, str) or (self.name_pattern and not self.name_pattern.fullmatch(name)):
                raise self.error(f"{self.field}: {name!r} is not a valid name")
            known = _IN_CODE.setdefault(self.group, {})
            taken = name in known or name in registered_names(self.group)
            if taken and known.get(name) is not target and self.get(name) is not target:
                raise self.error(f"{self.field}: a {self.kind} named '{name}' is already registered")
            if isinstance(target, str) and not is_import_path(target):
                raise self.error(f"{self.field}: '{name}' must name 'module:attribute', got {target!r}")
            known[name] = target
            if not isinstance(target, str):
                self._loaded[name] = self._checked(name, target)
            return target

        return add if entry is None else add(entry)

    def names(self) -> list[str]:
        names = registered_names(self.group)
        return [n for n in self.order if n in names] + [n for n in names if n not in self.order]

    def __contains__(self, name: str) -> bool:
        return name in self.names()

    def get(self, name: str) -> T:
        """The entry of a registered name or of an import path 'module:attribute'."""
        if name in self._loaded:
            return self._loaded[name]
        target = _IN_CODE.get(self.group, {}).get(name)
        source = f"'{name}'"
        if target is None:
            point = next((p for p, _ in _entry_points(self.group) if p.name == name), None)
            if point is not None:
                target, source = point.value, f"'{name}' (entry point '{point.value}')"
            elif is_import_path(name):
                target = name
            else:
                raise self.error(self.unknown(name))
        if isinstance(target, str):
            target = import_object(target, f"{self.field}: {source}", self.error)
        entry = self._checked(name, target)
        if not is_import_path(name):  # a path is imported again each time: Python caches the module
            self._loaded[name] = entry
        return entry

    def unknown(self, name: object) -> str:
        return unknown_name(self.field, self.kind, name, self.names(), self.group)

    def _checked(self, name: str, target: Any) -> T:
        if not self.accepts(target):
            raise self.error(f"{self.field}: '{name}' is {describe(target)}, not {self.expected}")
        return target
