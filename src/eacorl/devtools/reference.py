"""The generated half of the docs: Markdown reference pages read from the code itself, so that they cannot
go stale. The MkDocs hook docs/hooks/reference.py fills each page's placeholder `<!-- reference: NAME -->`
with `render(NAME)` when the site is built; tests/docs/test_reference.py checks that they hold every
command and config field.

- cli: every subcommand of `eacorl`'s argparse parser, with its usage and each argument's type, default and
  help;
- config: every field of RunCfg's dataclasses and of each shipped task's task_cfg, with its type, default
  and the source comment beside it, then each shipped preset file;
- design-map: the keys a design map and its catalogs take (the key sets the loader checks), with the
  registered laws and their own keys;
- api: mkdocstrings directives for the names `eacorl` exports and its main modules.
"""

from __future__ import annotations

import argparse
import ast
import dataclasses
import inspect
import io
import re
import textwrap
import tokenize
from collections.abc import Callable, Iterator
from importlib import metadata
from typing import Any

import yaml

PLACEHOLDER = re.compile(r"<!--\s*reference:\s*([a-z-]+)\s*-->")


def render(name: str) -> str:
    """The Markdown of reference `name` (one of PAGES)."""
    if name not in PAGES:
        raise KeyError(f"no generated reference '{name}'; known: {', '.join(PAGES)}")
    return PAGES[name]()


def fill(markdown: str) -> str:
    """A page's Markdown with each placeholder `<!-- reference: NAME -->` replaced by render(NAME)."""
    return PLACEHOLDER.sub(lambda found: render(found[1]), markdown)


# ---------------------------------------------------------------------------------------------------- cli


def cli_reference() -> str:
    from eacorl.cli.main import build_parser

    parser = build_parser()
    lines = ["```text", parser.format_usage().strip(), "```", ""]
    lines += _arguments(parser)
    commands = _subcommands(parser)
    lines += ["", "| command | what it does |", "| --- | --- |"]
    lines += [f"| [`{name}`](#eacorl-{name}) | {_text(_cell(help_))} |" for name, help_, _ in commands]
    for name, help_, sub in commands:
        lines += ["", f"## eacorl {name}", "", _text(_sentence(sub.description or help_)), ""]
        lines += ["```text", sub.format_usage().strip(), "```", ""]
        lines += _arguments(sub)
    return "\n".join(lines) + "\n"


def subcommands() -> list[str]:
    """The names of `eacorl`'s subcommands, as its parser has them."""
    from eacorl.cli.main import build_parser

    return [name for name, _, _ in _subcommands(build_parser())]


def _subcommands(parser: argparse.ArgumentParser) -> list[tuple[str, str, argparse.ArgumentParser]]:
    action = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    helps = {choice.dest: choice.help or "" for choice in action._choices_actions}
    return [(name, helps.get(name, ""), sub) for name, sub in action.choices.items()]


def _arguments(parser: argparse.ArgumentParser) -> list[str]:
    formatter = parser._get_formatter()
    lines = []
    for action in parser._actions:
        if isinstance(action, argparse._HelpAction | argparse._SubParsersAction):
            continue
        if action.option_strings:
            shown = ", ".join(f"`{flag}`" for flag in action.option_strings)
            takes = action.nargs != 0
            if takes:
                shown += f" `{formatter._metavar_formatter(action, action.dest.upper())(1)[0]}`"
        else:
            shown = f"`{formatter._metavar_formatter(action, action.dest)(1)[0]}`"
            takes = True
        facts = []
        if action.nargs in ("*", "+", "?"):
            facts.append({"*": "any number", "+": "one or more", "?": "optional"}[action.nargs])
        if takes:
            facts.append(getattr(action.type, "__name__", "str") if action.type else "str")
        if action.choices is not None and not isinstance(action, argparse._SubParsersAction):
            facts.append("one of " + ", ".join(f"`{c}`" for c in action.choices))
        if action.required and action.option_strings:
            facts.append("required")
        elif takes and action.option_strings and action.default not in (None, argparse.SUPPRESS, []):
            facts.append(f"default `{action.default}`")
        elif isinstance(action, argparse._AppendAction):
            facts.append("repeatable")
        help_ = formatter._expand_help(action) if action.help else ""
        lines.append(f"- {shown} ({', '.join(facts) or 'flag'}): {_text(_sentence(help_))}")
    return lines


# ------------------------------------------------------------------------------------------------- config


def config_reference() -> str:
    from eacorl.config.schema import RunCfg

    lines = [
        "A run's config is one YAML mapping; every field below is also a command-line override "
        "`section.field=value` (e.g. `evolution.generations=4`).",
        "",
        "## Run config (RunCfg)",
        "",
    ]
    lines += _dataclass_fields(RunCfg, "")
    for field, cls in _nested(RunCfg):
        lines += ["", f"## {field}", "", f"`{_qualname(cls)}`: {_text(_docstring(cls))}", ""]
        lines += _dataclass_fields(cls, field)
    for task, definition in shipped_tasks():
        lines += ["", f"## task_cfg of {task}", "", f"`--task {task}`: `{_qualname(definition.config)}`."]
        lines += ["", _text(definition.note)] if definition.note else []
        lines += ["", _text(_docstring(definition.config)), ""]
        lines += _task_config(definition.config, "task_cfg")
    lines += ["", "## Presets", ""]
    lines += [
        "A preset (`--preset NAME`) is a YAML file of fields over the defaults above; each task's own, as "
        "shipped:"
    ]
    for task, definition in shipped_tasks():
        for preset in definition.preset_names():
            text = definition.preset_file(preset).read_text().rstrip()
            default = " (its default)" if preset == definition.default_preset else ""
            lines += ["", f"### {task}: {preset}{default}", "", "```yaml", text, "```"]
    return "\n".join(lines) + "\n"


def config_classes() -> list[tuple[str, str, type]]:
    """Every config dataclass the reference documents as (task, dotted prefix, class): RunCfg's sections
    (task ''), then each shipped task's task_cfg with its nested dataclasses."""
    from eacorl.config.schema import RunCfg

    found = [("", "", RunCfg), *(("", prefix, cls) for prefix, cls in _nested(RunCfg))]
    for task, definition in shipped_tasks():
        found += [(task, prefix, cls) for prefix, cls in _nested_all(definition.config, "task_cfg")]
    return found


def field_default(field: dataclasses.Field) -> Any:
    """A field's default value (its factory's product), or dataclasses.MISSING."""
    if field.default_factory is not dataclasses.MISSING:
        return field.default_factory()
    return field.default


def format_value(value: Any) -> str:
    """A value as a config file writes it (YAML flow style: null, true, [1, 2])."""
    plain = _plain(value)
    return yaml.safe_dump(plain, default_flow_style=True, width=10_000).strip().removesuffix("...").strip()


def shipped_tasks() -> list[tuple[str, Any]]:
    """The tasks eacorl itself registers (its own entry points), by name, with their TaskDefs."""
    from eacorl.config.task_def import resolve_task

    points = [p for p in metadata.distribution("eacorl").entry_points if p.group == "eacorl.tasks"]
    return [(p.name, resolve_task(p.name)) for p in sorted(points, key=lambda p: p.name)]


def field_comments(cls: type) -> dict[str, str]:
    """The source comment of each field of dataclass `cls`: the block of comment lines right above it, then
    its own (at the end of its lines). A block also belongs to the fields right after the one it heads that
    it names (`optimizer` under the comment of `method`) or that extend that one's name
    (`fitness_metric_better` after `fitness_metric`), up to a blank line or a comment."""
    source = textwrap.dedent(inspect.getsource(cls))
    comments: dict[int, tuple[str, bool]] = {}  # line -> (text, on a line of its own)
    for token in tokenize.generate_tokens(io.StringIO(source).readline):
        if token.type == tokenize.COMMENT:
            comments[token.start[0]] = (token.string.lstrip("#").strip(), token.line.strip().startswith("#"))
    names = {f.name for f in dataclasses.fields(cls)}
    body = ast.parse(source).body[0]
    assert isinstance(body, ast.ClassDef)
    result: dict[str, str] = {}
    block, head, previous_end = "", "", -1
    for node in body.body:
        if not (isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name)):
            block, previous_end = "", -1
            continue
        name = node.target.id
        above = []
        line = node.lineno - 1
        while line in comments and comments[line][1]:
            above.insert(0, comments[line][0])
            line -= 1
        own = " ".join(
            comments[n][0]
            for n in range(node.lineno, (node.end_lineno or node.lineno) + 1)
            if n in comments and not comments[n][1]
        )
        named = re.search(rf"\b{re.escape(name)}\b", block) or name.startswith(f"{head}_")
        if above:
            block, head = " ".join(above), name
        elif own or node.lineno != previous_end + 1 or not named:
            block = ""
        if name in names:
            result[name] = " ".join(part for part in (block, own) if part)
        previous_end = node.end_lineno or node.lineno
    return result


def _nested(cls: type) -> list[tuple[str, type]]:
    """The fields of `cls` whose defaults are dataclasses (RunCfg's sections), by name."""
    found = []
    for field in dataclasses.fields(cls):
        value = field_default(field)
        if dataclasses.is_dataclass(value) and not isinstance(value, type):
            found.append((field.name, type(value)))
    return found


def _nested_all(cls: type, prefix: str) -> list[tuple[str, type]]:
    found = [(prefix, cls)]
    for name, sub in _nested(cls):
        found += _nested_all(sub, f"{prefix}.{name}")
    return found


def _task_config(cls: type, prefix: str) -> list[str]:
    lines = _dataclass_fields(cls, prefix)
    for name, sub in _nested(cls):
        lines += ["", f"### {prefix}.{name}", "", f"`{_qualname(sub)}`: {_text(_docstring(sub))}", ""]
        lines += _task_config(sub, f"{prefix}.{name}")
    return lines


def _dataclass_fields(cls: type, prefix: str) -> list[str]:
    comments = field_comments(cls)
    nested = dict(_nested(cls))
    lines = ["| field | type | default | meaning |", "| --- | --- | --- | --- |"]
    for field in dataclasses.fields(cls):
        if not field.init:
            continue
        dotted = f"{prefix}.{field.name}" if prefix else field.name
        meaning = comments.get(field.name, "")
        if field.name in nested:
            default = f"[section](#{field.name})" if not prefix else "its fields below"
            meaning = meaning or _docstring(nested[field.name])
        else:
            default = f"`{_cell(format_value(field_default(field)))}`"
        kind = field.type if isinstance(field.type, str) else getattr(field.type, "__name__", str(field.type))
        lines.append(f"| `{dotted}` | `{_cell(kind)}` | {default} | {_text(_cell(meaning))} |")
    return lines


def _plain(value: Any) -> Any:
    if isinstance(value, tuple | list):
        return [_plain(v) for v in value]
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return _plain(dataclasses.asdict(value))
    if hasattr(value, "item") and callable(value.item):  # a numpy scalar
        return value.item()
    return value


# --------------------------------------------------------------------------------------------- design map

# What each key means; the key sets themselves are the loader's (eacorl.design.design_map, .catalog), and a
# key of the code without a line here fails the docs build (see _described).
_TOP_MEANINGS = {
    "model": "the robot's model file: MJCF, or URDF that MuJoCo loads; relative to the map's folder, or "
    "`package:path/in/it`, a file of an installed Python package",
    "model_actuators": "what becomes of the model's own actuators on the design joints: "
    "{modes} (default `replace`)",
    "groups": "the design groups, a list: one design factor each (keys below)",
    "limits": "every design joint -> `{torque, velocity}`: its default torque (N·m) and velocity (rad/s) "
    "limits; a joint here in no gear-ratio group is a fixed joint, driven at factor 1",
    "pd_gains": "every design joint -> `{kp, kd}`: the gains of its position/velocity-target controller "
    "(N·m/rad, N·m·s/rad); may be left out with `model_actuators: use`",
}
_GROUP_MEANINGS = {
    "name": "the group's name: a design's factor is given by it (`--design knee=2`)",
    "law": "what the factor means: a registered law (below; default `gear_ratio`) or an import path "
    "`module:attribute` of a law object",
    "bounds": "`[lower, upper]` of the factor, 0 < lower < upper (`design.bounds` of a run may override "
    "every group's)",
    "joints": "the joints the group acts on (laws that act on joints)",
    "bodies": "the bodies the group acts on (laws that act on bodies)",
    "actuators": "the group's drives in hardware units (gear-ratio laws), a list (keys below): what "
    "`eacorl gears` prints and a catalog lists",
}
_ACTUATOR_MEANINGS = {
    "name": "the drive's name, as printed",
    "kind": "{kinds}: a gearbox ratio 1:N or a screw's lead in mm",
    "original": "the original drive's value: its ratio N (rotational) or lead in mm (linear)",
    "joints": "the joints it drives, all of the group's",
    "catalog": "the parts that exist (keys below): the group is then searched over them",
}
_CATALOG_MEANINGS = {
    "series": "names a part without a part number, with its value: `SG-20 1:100`",
    "source": "where the figures come from (printed by `eacorl gears`)",
    "parts": "the parts, a non-empty list (keys below)",
}
_PART_MEANINGS = {
    "ratio": "a rotational part's ratio N (factor: ratio / original)",
    "lead": "a linear part's lead in mm (factor: original / lead)",
    "part": "the manufacturer's part number",
    "mass": "kg, each drive's",
    "reflected_inertia": "kg·m² on a hinge (kg on a slide): the joint's armature with the part fitted, rotor "
    "included",
    "efficiency": "in (0, 1]",
    "price": "one currency across the map",
}


def design_map_reference() -> str:
    from eacorl.design import catalog, design_map
    from eacorl.design.actuators import ACTUATOR_MODES

    modes = ", ".join(f"`{m}`" for m in ACTUATOR_MODES)
    kinds = " or ".join(f"`{k}`" for k in catalog.VALUE_KEYS)  # every actuator kind has its value key
    laws = shipped_laws()
    group_keys = set(design_map._GROUP_KEYS) | {law.targets.value for law in laws} | {"actuators"}
    part_keys = {*catalog.VALUE_KEYS.values(), "part", *catalog.FIGURES}
    sections = [
        ("Top level", "", design_map._TOP_KEYS, _TOP_MEANINGS, {"groups", "limits", "pd_gains"}),
        ("A group (`groups[]`)", "", group_keys, _GROUP_MEANINGS, {"name", "bounds"}),
        (
            "An actuator (`groups[].actuators[]`)",
            "",
            design_map._ACTUATOR_KEYS | {design_map._CATALOG},
            _ACTUATOR_MEANINGS,
            design_map._ACTUATOR_KEYS,
        ),
        (
            "A catalog (`groups[].actuators[].catalog`)",
            "",
            catalog._CATALOG_KEYS,
            _CATALOG_MEANINGS,
            {"parts"},
        ),
        (
            "A part (`catalog.parts[]`)",
            "Its value key by the actuator's kind: "
            + ", ".join(f"`{kind}` → `{key}`" for kind, key in catalog.VALUE_KEYS.items())
            + f"; a figure not known may be given as `{catalog._UNKNOWN}`.",
            part_keys,
            _PART_MEANINGS,
            set(),
        ),
    ]
    lines = [_docstring_markdown(design_map.__doc__ or ""), ""]
    for title, note, keys, meanings, required in sections:
        lines += ["", f"## {title}", ""]
        if note:
            lines += [note, ""]
        lines += ["| key | required | meaning |", "| --- | --- | --- |"]
        described = _described(keys, meanings, title)
        for key in sorted(keys, key=lambda k: (k not in required, list(described).index(k))):
            meaning = described[key].replace("{modes}", modes).replace("{kinds}", kinds)
            lines.append(f"| `{key}` | {'yes' if key in required else 'no'} | {_text(_cell(meaning))} |")
    lines += ["", "## Laws", "", "The laws shipped with eacorl (`law:` of a group), each with its own keys:"]
    lines += ["", "| law | acts on | own keys | meaning |", "| --- | --- | --- | --- |"]
    for law in laws:
        options = field_comments(law.options_type) if law.option_keys else {}
        own = "; ".join(f"`{key}`: {options.get(key, '')}".rstrip(": ") for key in sorted(law.option_keys))
        own_keys, meaning = _text(_cell(own)) or "—", _text(_cell(law.meaning))
        lines.append(f"| `{law.name}` | `{law.targets.value}` | {own_keys} | {meaning} |")
    lines += ["", "## Catalogs", "", _docstring_markdown(catalog.__doc__ or "")]
    return "\n".join(lines) + "\n"


def design_map_keys() -> dict[str, set[str]]:
    """Every key set of the design map's loader, by section (what the reference must describe)."""
    from eacorl.design import catalog, design_map

    return {
        "top": set(design_map._TOP_KEYS),
        "group": set(design_map._GROUP_KEYS) | {law.targets.value for law in shipped_laws()} | {"actuators"},
        "actuator": design_map._ACTUATOR_KEYS | {design_map._CATALOG},
        "catalog": set(catalog._CATALOG_KEYS),
        "part": {*catalog.VALUE_KEYS.values(), "part", *catalog.FIGURES},
        "laws": {law.name for law in shipped_laws()},
    }


def shipped_laws() -> list[Any]:
    """The design laws eacorl registers itself (its own entry points), in its registry's order."""
    from eacorl.design.laws import get_law, known_laws

    own = {p.name for p in metadata.distribution("eacorl").entry_points if p.group == "eacorl.design_laws"}
    return [get_law(name) for name in known_laws() if name in own]


def _described(keys: set[str], meanings: dict[str, str], where: str) -> dict[str, str]:
    missing, stale = sorted(keys - set(meanings)), sorted(set(meanings) - keys)
    if missing or stale:
        raise ValueError(
            f"design-map reference, {where}: keys without a meaning in eacorl.devtools.reference {missing}, "
            f"meanings of keys the loader no longer takes {stale}"
        )
    return {key: meanings[key] for key in meanings}


# ---------------------------------------------------------------------------------------------------- api

# The main modules, after the names `eacorl` exports (each a module's attribute, documented where it lives).
API_MODULES = (
    "eacorl.config",
    "eacorl.runs",
    "eacorl.compare",
    "eacorl.specialists",
    "eacorl.report",
    "eacorl.design",
    "eacorl.utils.registry",
)


def api_reference() -> str:
    import eacorl

    lines = ["::: eacorl", "    options:", "      members: false", "", "## What `eacorl` exports", ""]
    for name, module in eacorl._API.items():
        lines += [f"::: {module}.{name}", "    options:", "      heading_level: 3", ""]
    lines += ["## Main modules", ""]
    for module in API_MODULES:
        lines += [f"::: {module}", "    options:", "      heading_level: 3", "      members: false", ""]
    return "\n".join(lines) + "\n"


PAGES: dict[str, Callable[[], str]] = {
    "cli": cli_reference,
    "config": config_reference,
    "design-map": design_map_reference,
    "api": api_reference,
}


# ------------------------------------------------------------------------------------------------ helpers


def _cell(text: str) -> str:
    """Text that fits in one Markdown table cell."""
    return " ".join(str(text).split()).replace("|", "\\|")


def _text(text: str) -> str:
    """Prose for Markdown: a `<` outside code spans is a character, not HTML (`runs/<task>_...`)."""
    parts = re.split(r"(`[^`]*`)", text)
    return "".join(part if part.startswith("`") else part.replace("<", "&lt;") for part in parts)


def _sentence(text: str) -> str:
    text = " ".join(text.split())
    return text if not text or text.endswith((".", ")", ":")) else text + "."


def _qualname(cls: type) -> str:
    return f"{cls.__module__}.{cls.__qualname__}"


def _docstring(obj: Any) -> str:
    """The first paragraph of an object's own docstring ('' for a dataclass's generated signature)."""
    doc = inspect.getdoc(obj) or ""
    if isinstance(obj, type) and doc.startswith(f"{obj.__name__}("):
        return ""
    return " ".join(doc.split("\n\n")[0].split())


def _docstring_markdown(doc: str) -> str:
    """A module docstring as Markdown: its indented blocks (YAML examples) fenced."""
    out: list[str] = []
    block: list[str] = []

    def flush() -> Iterator[str]:
        while block and not block[-1].strip():
            block.pop()
        if block:
            yield from ["```yaml", *textwrap.dedent("\n".join(block)).splitlines(), "```", ""]
        block.clear()

    for line in inspect.cleandoc(doc).splitlines():
        if line.startswith("    ") or (block and not line.strip()):
            block.append(line)
            continue
        out += flush()
        out.append(line)
    out += flush()
    return "\n".join(out).strip()
