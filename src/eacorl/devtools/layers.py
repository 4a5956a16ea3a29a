"""The import graph between eacorl's top-level packages, checked against the layer order, and the one
between the modules of each package, checked for cycles.

    python -m eacorl.devtools.layers [SRC]      # edges `a -> b`, then violations and cycles; exit 1 on any

Every `import` counts, inside functions and TYPE_CHECKING blocks too: a lazy or type-only import of a
higher layer still ties the lower one to it, and a lazy import of a module that imports this one is still a
circle (each module of a package imports only modules below it). Read with `ast`, so nothing is imported.

The order follows the data flow of one generation (docs/concepts/method.md), where the code
does not say otherwise: `config` is at the bottom, though it loads a task's config and checks the names of
every registry (tasks, methods, optimizers, backends), because those names are entry points it reads
without importing the layers that define them (eacorl.utils.registry); `tasks` sits on `envs`, and `rl`
and `codesign` never name a task (the trainer takes any CodesignEnv, the loop a design space and a
trainer); `runs` (one run built from its config: start, resume, sweep) is above them; `play` sits
below `report` because the report's actuator-demand figures replay policies through it, and `compare`
above both because a comparison ends with filmstrips and the report. `specialists` (`eacorl verify`: a
run's designs re-trained alone, as `fixed` runs) is above `compare`, whose job runner it runs them on; the
report reads its summary file by a path the report names (eacorl.report.verify), so it stays below.
`benchmark` (a suite of tasks) is above both, because each of its tasks is a comparison, planned and run by
compare's code, whose runs' best designs it verifies. The package itself (`eacorl`, the Python API) is above
everything but the command line; `devtools` stands apart.
"""

from __future__ import annotations

import ast
import graphlib
import sys
from collections.abc import Collection
from pathlib import Path

LAYERS = (
    "utils",
    "config",
    "robots",
    "design",
    "evolution",
    "envs",
    "tasks",
    "rl",
    "codesign",
    "runs",
    "play",
    "report",
    "compare",
    "specialists",
    "benchmark",
    "eacorl",
    "cli",
)
ROOT = "eacorl"
SRC = Path(__file__).resolve().parents[2]  # the folder that holds the eacorl package


def _package_of(module: str) -> str | None:
    """The top-level package of a dotted module name (ROOT for the package itself), None outside eacorl."""
    parts = module.split(".")
    if parts[0] != ROOT:
        return None
    return parts[1] if len(parts) > 1 else ROOT


def _imported(
    tree: ast.AST, module: str, is_package: bool, modules: Collection[str] | None = None
) -> set[str]:
    """Dotted names of the eacorl modules a module imports (for `from a import b`, also a.b: b may be one).

    Given every module's name, `from a import b` where b is a module names a.b alone: it reads nothing that
    the package a defines, so it is no import of a (Python has made a, the parent of a.b, already).
    """
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:  # relative: resolve against this module's package
                anchor = module.split(".")
                anchor = anchor[: len(anchor) - node.level + (1 if is_package else 0)]
                base = ".".join([*anchor, base] if base else anchor)
            named = {f"{base}.{alias.name}" for alias in node.names}
            if modules is None or not named <= set(modules):
                names.add(base)
            names.update(named)
    return names


def _modules(src: Path) -> dict[str, tuple[Path, bool]]:
    """Every module of eacorl by dotted name (a package by its own), with its file and whether it is one."""
    found = {}
    for path in sorted((src / ROOT).rglob("*.py")):
        relative = path.relative_to(src).with_suffix("")
        is_package = relative.name == "__init__"
        found[".".join(relative.parts[:-1] if is_package else relative.parts)] = (path, is_package)
    return found


def _imports_of(src: Path) -> dict[str, set[str]]:
    """Each eacorl module -> the dotted names it imports."""
    modules = _modules(src)
    return {
        module: _imported(ast.parse(path.read_text(encoding="utf-8"), str(path)), module, is_package, modules)
        for module, (path, is_package) in modules.items()
    }


def import_graph(src: Path = SRC) -> dict[tuple[str, str], list[str]]:
    """(importer, imported) top-level packages -> the importing files, for every edge between two."""
    edges: dict[tuple[str, str], list[str]] = {}
    packages = {p.name for p in (src / ROOT).iterdir() if (p / "__init__.py").exists()}
    modules = _modules(src)
    for module, imported in _imports_of(src).items():
        path = modules[module][0]
        here = _package_of(module)
        for name in imported:
            there = _package_of(name)
            if there is None or there == here:
                continue
            if there != ROOT and there not in packages:  # `from eacorl import x` where x is not a package
                there = ROOT
            if there != here:
                edges.setdefault((here, there), []).append(str(path.relative_to(src)))
    return edges


def violations(edges: dict[tuple[str, str], list[str]]) -> list[str]:
    """Edges that go up the layer order, or touch a package the order does not place."""
    found = []
    for (a, b), files in sorted(edges.items()):
        if a == "devtools":
            continue
        if a not in LAYERS or b not in LAYERS:
            found.append(f"{a} -> {b}: '{a if a not in LAYERS else b}' has no place in LAYERS ({files[0]})")
        elif LAYERS.index(a) < LAYERS.index(b):
            found.append(f"{a} -> {b}: {a} is below {b} ({', '.join(sorted(set(files)))})")
    return found


def module_cycles(src: Path = SRC) -> list[list[str]]:
    """An import circle between modules of one top-level package, for each package that has one: the
    modules in import order, the first repeated at the end. Python's parent packages, which importing a
    module runs first, are no edge: only the names a module writes are."""
    modules = _modules(src)
    graphs: dict[str, dict[str, set[str]]] = {}
    for module, imported in _imports_of(src).items():
        package = _package_of(module)
        graphs.setdefault(package or ROOT, {})[module] = {
            name
            for name in imported
            if name in modules and name != module and (_package_of(name) or ROOT) == package
        }
    found = []
    for _, graph in sorted(graphs.items()):
        try:
            graphlib.TopologicalSorter(graph).prepare()
        except graphlib.CycleError as err:
            found.append(list(reversed(err.args[1])))
    return found


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    src = Path(args[0]) if args else SRC
    edges = import_graph(src)
    print("layers, bottom to top: " + ", ".join(LAYERS))
    for a, b in sorted(edges, key=lambda e: (LAYERS.index(e[0]) if e[0] in LAYERS else -1, e)):
        print(f"{a} -> {b}")
    found = violations(edges)
    print(f"{len(found)} violation(s)")
    for line in found:
        print(f"  {line}")
    cycles = module_cycles(src)
    print(f"{len(cycles)} import circle(s) between the modules of one package")
    for cycle in cycles:
        print(f"  {' -> '.join(cycle)}")
    return 1 if found or cycles else 0


if __name__ == "__main__":
    sys.exit(main())
