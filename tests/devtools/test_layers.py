"""No lower layer of eacorl imports a higher one, and no module of a package imports one that imports it
(eacorl.devtools.layers; read with ast, imports nothing)."""

from pathlib import Path

from eacorl.devtools.layers import LAYERS, SRC, import_graph, main, module_cycles, violations


def test_no_layer_imports_a_higher_one() -> None:
    assert violations(import_graph()) == []


def test_every_package_has_its_place_in_the_order() -> None:
    packages = {p.name for p in (SRC / "eacorl").iterdir() if (p / "__init__.py").exists()}
    assert packages - {"devtools"} <= set(LAYERS)


def test_an_import_up_the_order_is_found(tmp_path: Path, capsys) -> None:
    for package, source in {
        "": "",
        "utils": "",
        "config": "",
        "rl": "from eacorl.codesign.loop import run_codesign\n",
        "codesign": "from ..rl import types\n",
    }.items():
        folder = tmp_path / "eacorl" / package
        folder.mkdir(parents=True, exist_ok=True)
        (folder / "__init__.py").write_text(source)
    edges = import_graph(tmp_path)
    assert set(edges) == {("rl", "codesign"), ("codesign", "rl")}
    assert [line.split(":")[0] for line in violations(edges)] == ["rl -> codesign"]
    assert main([str(tmp_path)]) == 1
    assert "rl -> codesign" in capsys.readouterr().out


def test_no_module_of_a_package_imports_one_that_imports_it() -> None:
    assert module_cycles() == []


def _write_tree(root: Path, files: dict[str, str]) -> None:
    for name, source in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(source)


def test_an_import_circle_inside_a_package_is_found(tmp_path: Path, capsys) -> None:
    _write_tree(
        tmp_path,
        {
            "eacorl/__init__.py": "",
            "eacorl/design/__init__.py": "from eacorl.design.space import Space\n",  # parents are no edge
            "eacorl/design/errors.py": "",
            "eacorl/design/space.py": "from eacorl.design.laws import Law\nfrom . import errors\n",
            # a lazy import closes the circle as surely as one at the top
            "eacorl/design/laws.py": "def check():\n    from eacorl.design.space import Space\n",
            "eacorl/evolution/__init__.py": "",
            "eacorl/evolution/search.py": "from eacorl.design.laws import Law\n",
        },
    )
    [cycle] = module_cycles(tmp_path)
    assert cycle[0] == cycle[-1] and sorted(cycle[:-1]) == ["eacorl.design.laws", "eacorl.design.space"]
    assert main([str(tmp_path)]) == 1
    assert f"  {' -> '.join(cycle)}" in capsys.readouterr().out.splitlines()


def test_imports_down_a_package_are_no_circle(tmp_path: Path) -> None:
    _write_tree(
        tmp_path,
        {
            "eacorl/__init__.py": "",
            "eacorl/design/__init__.py": "from eacorl.design.space import Space\n",
            "eacorl/design/laws.py": "from eacorl.design import errors\n",  # a module of it: no import of it
            "eacorl/design/errors.py": "",
            "eacorl/design/space.py": "from eacorl.design.laws import Law\n",
        },
    )
    assert module_cycles(tmp_path) == []
