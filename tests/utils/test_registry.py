"""The one registry type behind every extension point (eacorl.utils.registry)."""

from __future__ import annotations

import textwrap
from importlib.metadata import distribution

import pytest

from eacorl.config.task_def import TASKS
from eacorl.utils.errors import ConfigError
from eacorl.utils.registry import Registry, registered_names


class Shape:
    pass


class Square(Shape):
    pass


def _shapes(group: str = "eacorl.test_shapes", **kwargs) -> Registry:
    return Registry(group, field="test.shape", expected="a Shape subclass", accepts=_is_shape, **kwargs)


def _is_shape(target: object) -> bool:
    return isinstance(target, type) and issubclass(target, Shape)


def test_an_entry_registered_in_code_by_call_or_decorator(own_registries) -> None:
    shapes = _shapes()
    assert shapes.register("square", Square) is Square
    assert shapes.register("square", Square) is Square  # the same entry again is no clash

    @shapes.register("circle")
    class Circle(Shape):
        pass

    assert shapes.get("square") is Square and shapes.get("circle") is Circle
    assert shapes.names() == ["square", "circle"] == registered_names("eacorl.test_shapes")
    assert "circle" in shapes
    with pytest.raises(ConfigError, match=r"test\.shape: a shape named 'square' is already registered"):
        shapes.register("square", Circle)


def test_an_entry_by_import_path_is_imported_when_first_used_and_checked(own_registries) -> None:
    shapes = _shapes()
    shapes.register("lazy", "tests_registry_shapes:Triangle")  # not importable yet: nothing is imported
    with pytest.raises(
        ConfigError, match=r"test\.shape: 'lazy': cannot import module 'tests_registry_shapes'"
    ):
        shapes.get("lazy")
    shapes.register("not-one", "json:dumps")
    with pytest.raises(ConfigError, match=r"test\.shape: 'not-one' is a function, not a Shape subclass"):
        shapes.get("not-one")
    assert shapes.get(f"{__name__}:Square") is Square  # a path where a name is expected, unregistered
    with pytest.raises(ConfigError, match=r"test\.shape: 'x' must name 'module:attribute'"):
        shapes.register("x", "no colon")


def test_an_unknown_name_lists_the_registered_ones_and_the_group(own_registries) -> None:
    shapes = _shapes(order=("square",))
    shapes.register("b-shape", Square)
    shapes.register("square", Square)
    assert shapes.names() == ["square", "b-shape"]  # `order` first
    with pytest.raises(
        ConfigError,
        match=r"test\.shape: unknown shape 'hexagon'; registered: square, b-shape "
        r"\(entry point group 'eacorl.test_shapes'\), or an import path module:attribute",
    ):
        shapes.get("hexagon")


def test_another_packages_entry_point_is_found_without_importing_it(tmp_path, monkeypatch) -> None:
    """What `[project.entry-points."eacorl.test_shapes"]` in a package's pyproject.toml installs."""
    (tmp_path / "their_shapes.py").write_text(
        textwrap.dedent(
            f"""
            from {__name__} import Shape
            IMPORTED = True

            class Star(Shape):
                pass
            """
        )
    )
    info = tmp_path / "their_shapes-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: their-shapes\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text("[eacorl.test_shapes_ep]\nstar = their_shapes:Star\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    assert registered_names("eacorl.test_shapes_ep") == ["star"]
    assert "their_shapes" not in __import__("sys").modules
    assert _shapes("eacorl.test_shapes_ep").get("star").__name__ == "Star"


def test_eacorls_own_extension_points_are_entry_points_known_without_imports() -> None:
    own_tasks = {ep.name for ep in distribution("eacorl").entry_points if ep.group == "eacorl.tasks"}
    assert {
        "chinup",
        "chinup-weak",
        "gearlift",
        "gearlift-heavy",
        "cheetah",
        "swingup",
        "circle",
    } <= own_tasks
    assert set(registered_names("eacorl.tasks")[: len(own_tasks)]) == own_tasks  # before other packages'
    assert TASKS.names()[:4] == ["chinup", "gearlift", "gearlift-heavy", "cheetah"]  # the registry's order
    assert set(TASKS.names()[: len(own_tasks)]) == own_tasks
    assert {"ea-corl", "pt-ft", "fixed"} <= set(registered_names("eacorl.methods"))
    assert {"cmaes", "optuna-tpe"} <= set(registered_names("eacorl.optimizers"))
    assert {"gear_ratio", "link_length", "mass", "stiffness"} <= set(registered_names("eacorl.design_laws"))
    assert {"cpu", "warp"} <= set(registered_names("eacorl.backends"))
