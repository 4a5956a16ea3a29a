"""The generated reference (eacorl.devtools.reference, filled into docs/reference/ by the MkDocs hook) holds
every command of the real parser and every field of every config dataclass with its default, so that a new
command, argument or field cannot be left out of the docs."""

from __future__ import annotations

import argparse
import dataclasses
import importlib
import re
from pathlib import Path

import eacorl
from eacorl.cli.main import build_parser
from eacorl.devtools import reference

DOCS = Path(__file__).resolve().parents[2] / "docs"


def _commands() -> dict[str, argparse.ArgumentParser]:
    parser = build_parser()
    action = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return dict(action.choices)


def test_every_command_and_argument_of_the_parser_is_in_the_cli_reference() -> None:
    page = reference.render("cli")
    commands = _commands()
    assert commands, "the parser has no subcommands"
    assert reference.subcommands() == list(commands)
    sections = re.split(r"^## eacorl ", page, flags=re.M)[1:]
    documented = {section.split("\n", 1)[0]: section for section in sections}
    assert list(documented) == list(commands)
    for name, sub in commands.items():
        for action in sub._actions:
            if isinstance(action, argparse._HelpAction):
                continue
            shown = action.option_strings or [action.metavar or action.dest]
            for flag in shown:
                assert f"`{flag}" in documented[name], f"eacorl {name}: {flag} is not in the reference"
            if action.option_strings and action.default not in (None, argparse.SUPPRESS, [], False):
                assert f"default `{action.default}`" in documented[name], f"eacorl {name} {shown[0]}"


def test_every_config_field_is_in_the_config_reference_with_its_default() -> None:
    page = reference.render("config")
    from eacorl.config.schema import CodesignCfg, DesignCfg, EnvCfg, EvolutionCfg, PpoCfg, RunCfg, SimCfg

    classes = reference.config_classes()
    assert {RunCfg, DesignCfg, EvolutionCfg, CodesignCfg, PpoCfg, EnvCfg, SimCfg} <= {
        c for _, _, c in classes
    }
    tasks = {task for task, _, _ in classes if task}
    assert {"chinup", "gearlift"} <= tasks
    # The page's sections: the run config's, then one per task (its task_cfg fields repeat the prefix).
    parts = re.split(r"^## task_cfg of (\S+)$", page, flags=re.M)
    sections = {"": parts[0], **dict(zip(parts[1::2], parts[2::2], strict=True))}
    rows = 0
    for task, prefix, cls in classes:
        lines = sections[task].splitlines()
        for field in dataclasses.fields(cls):
            if not field.init:
                continue
            dotted = f"{prefix}.{field.name}" if prefix else field.name
            row = next((line for line in lines if line.startswith(f"| `{dotted}` |")), None)
            assert row is not None, f"config field {dotted} ({task or 'RunCfg'}) is not in the reference"
            default = reference.field_default(field)
            if not (dataclasses.is_dataclass(default) and not isinstance(default, type)):
                shown = reference.format_value(default).replace("|", "\\|")
                assert f"| `{shown}` |" in row, f"{dotted}: default {shown} not in {row}"
            rows += 1
    assert rows > 50


def test_field_comments_are_the_source_comments_beside_each_field() -> None:
    comments = reference.field_comments(_Commented)
    assert comments == {
        "alone": "its own comment",
        "plain": "",
        "first": "A block over a pair: first and second.",
        "second": "A block over a pair: first and second.",
        "first_variant": "A block over a pair: first and second.",
        "unrelated": "",
        "wrapped": "inside the parentheses, where a comment too long for the line of the field has to go "
        "instead",
        "below_a_gap": "",
        "both": "above it, and its own",
    }


@dataclasses.dataclass
class _Commented:
    alone: int = 1  # its own comment
    plain: int = 2
    # A block over a pair: first and second.
    first: int = 3
    second: int = 4
    first_variant: int = 5
    unrelated: int = 6
    wrapped: int = (
        7  # inside the parentheses, where a comment too long for the line of the field has to go instead
    )

    below_a_gap: int = 8
    # above it,
    both: int = 9  # and its own


def test_every_design_map_key_and_law_is_in_the_design_map_reference() -> None:
    page = reference.render("design-map")
    keys = reference.design_map_keys()
    assert {"model", "groups", "limits", "pd_gains"} <= keys["top"]
    assert {"gear_ratio", "link_length", "mass", "stiffness"} <= keys["laws"]
    for section, names in keys.items():
        for name in names:
            assert f"| `{name}` |" in page, f"design map {section} key {name} is not in the reference"


def test_a_design_map_key_without_a_meaning_fails_the_reference(monkeypatch) -> None:
    from eacorl.design import design_map

    monkeypatch.setattr(design_map, "_TOP_KEYS", {*design_map._TOP_KEYS, "new_key"})
    try:
        reference.render("design-map")
    except ValueError as err:
        assert "new_key" in str(err)
    else:
        raise AssertionError("a key the loader takes but the reference does not describe went unnoticed")


def test_the_api_reference_names_every_export_where_it_lives() -> None:
    page = reference.render("api")
    for name, module in eacorl._API.items():
        assert f"::: {module}.{name}" in page
        assert hasattr(importlib.import_module(module), name), f"eacorl.{name}: not in {module}"
    for module in reference.API_MODULES:
        importlib.import_module(module)


def test_each_reference_page_has_its_placeholder_and_the_hook_fills_it() -> None:
    for name, page in (("cli", "cli.md"), ("config", "config.md"), ("design-map", "design-map.md")):
        text = (DOCS / "reference" / page).read_text()
        assert f"<!-- reference: {name} -->" in text
        filled = reference.fill(text)
        assert "<!-- reference:" not in filled and len(filled) > len(text) + 1000
    assert "<!-- reference: api -->" in (DOCS / "reference" / "api.md").read_text()
