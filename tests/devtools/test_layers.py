"""No lower layer of eacorl imports a higher one (eacorl.devtools.layers; read with ast, imports nothing)."""

from pathlib import Path

from eacorl.devtools.layers import LAYERS, SRC, import_graph, main, violations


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
