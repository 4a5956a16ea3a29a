"""The registry of co-design methods (see eacorl.codesign.methods), in the pattern of eacorl.evolution's."""

from __future__ import annotations

from importlib.metadata import EntryPoint, entry_points
from typing import TYPE_CHECKING

from eacorl.utils.errors import ConfigError

if TYPE_CHECKING:
    from eacorl.codesign.methods.base import Method

ENTRY_POINT_GROUP = "eacorl.methods"

_registry: dict[str, type[Method] | str] = {
    "ea-corl": "eacorl.codesign.methods.ea_corl:EaCorl",
    "pt-ft": "eacorl.codesign.methods.pt_ft:PtFt",
    "fixed": "eacorl.codesign.methods.fixed:Fixed",
}


def register_method(name: str, cls: type[Method] | str | None = None):
    """Make `cls` (a Method subclass, or "module:Class" to import when first used) selectable as
    `codesign.method=name`; without `cls`, a class decorator."""

    def add(target: type[Method] | str) -> type[Method] | str:
        if _registry.get(name, target) != target:
            raise ValueError(f"a method named '{name}' is already registered ({_registry[name]})")
        _registry[name] = target
        return target

    return add if cls is None else add(cls)


def method_names() -> list[str]:
    """eacorl's own first, in the order of the paper's comparison, then the others by name."""
    others = {ep.name for ep in entry_points(group=ENTRY_POINT_GROUP)} - set(_registry)
    return [*_registry, *sorted(others)]


def method_named(name: str) -> Method:
    """The method object of `codesign.method=name`."""
    from eacorl.codesign.methods.base import Method  # here: that module is imported through this package

    target = _registry.get(name)
    if target is None:
        found = entry_points(group=ENTRY_POINT_GROUP, name=name)
        if not found:
            raise ConfigError(
                f"codesign.method: '{name}' is not allowed; allowed values: {', '.join(method_names())}"
            )
        target = next(iter(found)).value
    if isinstance(target, str):
        target = EntryPoint(name, target, ENTRY_POINT_GROUP).load()
    if not (isinstance(target, type) and issubclass(target, Method)):
        raise ConfigError(f"codesign.method: '{name}' names {target!r}, not a Method subclass")
    _registry[name] = target
    return target(name)
