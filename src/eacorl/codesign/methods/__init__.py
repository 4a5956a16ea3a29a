"""Co-design methods by name, the values of `codesign.method`: each one object with its rule.

A method says how a generation's policy starts, which policy is kept after it, whether it trains
something before the first generation, and where its designs come from; the loop (eacorl.codesign.loop)
calls it and knows no method by name; the report shows it by its own `label`, `color` and `marker`.
eacorl's own are "module:attribute" references imported when first used. Add one from your package, in code:

    from eacorl.codesign.methods import Method, register_method

    @register_method("my-method")
    class MyMethod(Method): ...

or, to select it from a config alone (`eacorl codesign codesign.method=my-method`), with an entry point in
your package's pyproject.toml:

    [project.entry-points."eacorl.methods"]
    my-method = "mypackage.method:MyMethod"
"""

from typing import Any

from eacorl.codesign.methods.registry import ENTRY_POINT_GROUP, method_named, method_names, register_method

__all__ = ["ENTRY_POINT_GROUP", "Method", "method_named", "method_names", "register_method"]


def __getattr__(name: str) -> Any:
    # Method (base.py) imports the loop's types; the registry alone is what loading a config needs.
    if name != "Method":
        raise AttributeError(f"module 'eacorl.codesign.methods' has no attribute '{name}'")
    from eacorl.codesign.methods.base import Method

    return Method
