"""The fuzzed input kinds of eacorl: how each is generated (Hypothesis strategies), fed to eacorl and judged.

Every generated input must end in one of two outcomes:

- success: the call returns (the CLI's exit code 0);
- one-line error: an eacorl error (ConfigError, DesignError and their subclasses; at the CLI, exit code 2)
  whose message is one line, holds no "Traceback" and names the field or file: for config overrides it
  starts with an override or a config field's dotted path; for design maps and suites it names the file;
  for run folders it names the run folder or one of its files.

Anything else (another exception, a message of several lines or naming nothing) is "other": a defect. For
run folders two more things must hold whatever the outcome: nothing is written outside the run folder, and a
failed command leaves every checkpoint that was intact before it byte for byte as it was.

The tests (tests/fuzz/test_*.py) assert that no input is "other"; benchmarks/fuzz_inputs.py counts them.
"""

from __future__ import annotations

import contextlib
import copy
import dataclasses
import io
import math
import os
import re
import shutil
import tempfile
import typing
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

from eacorl.benchmark.suite import SUITES, load_suite
from eacorl.config import load_config, load_run_config, resolve_task
from eacorl.config.loader import config_to_dict, save_config
from eacorl.config.schema import RunCfg
from eacorl.design.design_map import design_map_for, load_design_map, shipped_robot
from eacorl.design.errors import DesignError
from eacorl.utils.checkpoint import CheckpointError, verify_checkpoint
from eacorl.utils.errors import ConfigError

SUCCESS = "success"
ONE_LINE = "one-line error"
OTHER = "anything else"
EACORL_ERRORS = (ConfigError, DesignError)

# EACORL_FUZZ_PROFILE=long: 20 times the default examples of each test (benchmarks/fuzz_inputs.py runs more).
settings.register_profile(
    "default", deadline=None, database=None, suppress_health_check=[HealthCheck.too_slow], derandomize=True
)
settings.register_profile(
    "long", deadline=None, database=None, suppress_health_check=[HealthCheck.too_slow], derandomize=False
)
PROFILE = os.environ.get("EACORL_FUZZ_PROFILE", "default")
_SCALE = {"default": 1, "long": 20}[PROFILE]


def fuzz_settings(examples: int) -> settings:
    """`examples` under the default profile; the long profile runs 20 times as many."""
    return settings(settings.get_profile(PROFILE), max_examples=examples * _SCALE)


@dataclass(frozen=True)
class Outcome:
    kind: str  # SUCCESS, ONE_LINE or OTHER
    detail: str = ""  # the error message, or what was wrong


def judge_error(err: BaseException, names: Callable[[str], bool]) -> Outcome:
    """An exception raised by eacorl for a generated input: a one-line error, or else."""
    message = str(err)
    if not isinstance(err, EACORL_ERRORS):
        return Outcome(OTHER, f"{type(err).__name__}: {message}")
    if "\n" in message or "Traceback" in message:
        return Outcome(OTHER, f"not one line: {message!r}")
    if not names(message):
        return Outcome(OTHER, f"names neither the field nor the file: {message!r}")
    return Outcome(ONE_LINE, message)


def judge_cli(code: int, stderr: str, names: Callable[[str], bool]) -> Outcome:
    """The CLI's exit code and stderr: 0, or 2 with one error line (warnings before it are allowed)."""
    if code == 0:
        return Outcome(SUCCESS)
    lines = [line for line in stderr.splitlines() if line.strip()]
    errors = [line for line in lines if ": error: " in line]
    if code != 2 or len(errors) != 1 or "Traceback" in stderr or lines[-1] != errors[0]:
        return Outcome(OTHER, f"exit code {code}, stderr {stderr[-2000:]!r}")
    if not names(errors[0]):
        return Outcome(OTHER, f"names neither the field nor the file: {errors[0]!r}")
    return Outcome(ONE_LINE, errors[0])


def call_cli(argv: list[str]) -> tuple[int, str]:
    """`eacorl ARGV` in this process: its exit code and what it wrote to stderr (stdout dropped)."""
    from eacorl.cli.main import main

    err, out = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        code = main(argv)
    return code, err.getvalue()


# --- values a user may write in YAML or on the command line ------------------------------------------------

_WORDS = ["", "x", "unknown", "gear_ratio", "left", "right", "rotational", "linear", "auto", "cpu", "cuda:0"]
scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(),  # unbounded: some beyond a float's range
    st.integers(-3, 5),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, 0.5, 1.0, 2.0, 1e-9, -1.0, 1e308]),
    st.sampled_from(_WORDS),
    st.text(max_size=12),
)
values = st.recursive(
    scalars,
    lambda inner: st.one_of(
        st.lists(inner, max_size=4),
        st.dictionaries(st.one_of(st.text(max_size=8), st.integers(-2, 2), st.booleans()), inner, max_size=3),
    ),
    max_leaves=8,
)
# Text that YAML reads in odd ways, or not at all.
yaml_texts = st.sampled_from(
    [
        "1e999", "-1e999", ".nan", ".inf", "1e-5", "0x10", "0o17", "1_000", "~", "null", "yes", "off",
        "2020-01-01", "12:30:00", "[16]", "[]", "{}", "[a, b]", "{a: [1, {b: 2}]}", "'unterminated",
        "\"unterminated", "[1, 2", "{a: 1", "&a [*a]", "*undefined", "!!python/object:os.system 'ls'",
        "!!binary AAAA", "a: b: c", "- 1\n- 2", "? complex key", "%TAG ! x", "\x00", "\ud7ff\x07", "1" * 400,
        "'" + "9" * 400 + "'",
    ]
)  # fmt: skip
override_values = st.one_of(
    values.map(lambda v: yaml.safe_dump(v, default_flow_style=True).removesuffix("\n...\n").strip()),
    yaml_texts,
    st.text(max_size=20),
)


# --- config overrides --------------------------------------------------------------------------------------


def _field_paths(cls: type, prefix: str = "") -> list[str]:
    hints = typing.get_type_hints(cls)
    paths = []
    for field in dataclasses.fields(cls):
        path = f"{prefix}{field.name}"
        paths.append(path)
        if dataclasses.is_dataclass(hints[field.name]):
            paths += _field_paths(hints[field.name], f"{path}.")
    return paths


OVERRIDE_TASKS = ("gearlift", "chinup")
FIELDS = sorted(
    set(_field_paths(RunCfg))
    | {f"task_cfg.{p}" for t in OVERRIDE_TASKS for p in _field_paths(resolve_task(t).config)}
)
_SECTIONS = sorted({p.split(".")[0] for p in FIELDS} | {"cmaes"})
override_keys = st.one_of(
    st.sampled_from(FIELDS),
    st.sampled_from(FIELDS).map(lambda p: p.replace("evolution.", "cmaes.")),
    st.tuples(st.sampled_from(FIELDS), st.text(max_size=6)).map(lambda t: f"{t[0]}.{t[1]}"),
    st.tuples(st.sampled_from(_SECTIONS), st.text(max_size=8)).map(lambda t: f"{t[0]}.{t[1]}"),
    st.text(max_size=12),
)
# Values a field may well take, so that many overrides load and their config is checked to load back.
plausible_values = st.sampled_from(
    ["1", "2", "4", "8", "0", "0.5", "1e-4", "true", "false", "[16]", "null", "cpu"]
)
overrides = st.lists(
    st.one_of(
        st.tuples(st.sampled_from(FIELDS), plausible_values).map(lambda t: f"{t[0]}={t[1]}"),
        st.tuples(override_keys, override_values).map(lambda t: f"{t[0]}={t[1]}"),
        st.text(max_size=16),  # garbage, with or without '='
    ),
    min_size=1,
    max_size=3,
)
_PATH = re.compile(r"([\w-]+)[.:\[ ]")


def names_config_field(message: str) -> bool:
    """Whether an error message starts with an override, with a config field's dotted path, or with the
    unknown field an override gave (quoted where it is no identifier)."""
    found = _PATH.match(message)
    unknown = message.partition(": unknown field; allowed fields: ")
    return (
        message.startswith("override ")
        or (found is not None and found[1] in {*_SECTIONS, "config"})
        or bool(unknown[0] and unknown[1])
    )


def try_overrides(task: str, items: list[str]) -> Outcome:
    """Load `task`'s config with `items`; a config that loads must save and load back the same."""
    try:
        cfg = load_config(task, overrides=items)
    except Exception as err:
        return judge_error(err, names_config_field)
    with tempfile.TemporaryDirectory(prefix="eacorl-fuzz-") as folder:
        path = Path(folder) / "config.yaml"
        save_config(cfg, path)
        try:
            again = load_run_config(path)
        except Exception as err:
            return Outcome(OTHER, f"a loaded config does not load back from config.yaml: {err!r}")
    if not _same(config_to_dict(cfg), config_to_dict(again)):
        return Outcome(OTHER, "a loaded config loads back from config.yaml as another config")
    return Outcome(SUCCESS)


def _same(a: Any, b: Any) -> bool:
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a):
        return math.isnan(b)
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    return a == b and type(a) is type(b)


# --- mutations of YAML documents (design maps, suites) -----------------------------------------------------

MUTATIONS = ("delete", "replace", "add", "empty", "duplicate", "retype", "swap")


def _nodes(node: Any, at: tuple = ()) -> Iterator[tuple]:
    yield at
    if isinstance(node, dict):
        for key, value in node.items():
            yield from _nodes(value, (*at, key))
    elif isinstance(node, list):
        for k, value in enumerate(node):
            yield from _nodes(value, (*at, k))


def _get(node: Any, at: tuple) -> Any:
    for step in at:
        node = node[step]
    return node


def mutate(document: Any, edits: list[tuple[int, str, Any]]) -> Any:
    """`document` with each edit (which node, counted depth first; what to do; a value) applied in turn."""
    document = copy.deepcopy(document)
    for index, action, value in edits:
        nodes = list(_nodes(document))
        at = nodes[index % len(nodes)]
        if not at:  # the document itself
            document = _changed(document, action, value)
            continue
        parent, step = _get(document, at[:-1]), at[-1]
        if action == "delete":
            del parent[step]
        elif action == "add" and isinstance(parent, dict):
            parent[str(value) if not isinstance(value, int | str | bool) else value] = copy.deepcopy(
                parent[step]
            )
        else:
            parent[step] = _changed(parent[step], action, value)
    return document


def _changed(node: Any, action: str, value: Any) -> Any:
    if action == "empty":
        return type(node)() if isinstance(node, dict | list | str) else None
    if action == "duplicate" and isinstance(node, list) and node:
        return [*node, copy.deepcopy(node[0])]
    if action == "retype":
        return [node] if not isinstance(node, list) else {"wrapped": node}
    if action == "swap" and isinstance(node, list) and len(node) > 1:
        return node[::-1]
    if action == "swap" and isinstance(node, str):
        return node.upper() + "_"
    return value


def edits(indices: int = 400) -> st.SearchStrategy:
    return st.lists(
        st.tuples(st.integers(0, indices), st.sampled_from(MUTATIONS), values), min_size=1, max_size=3
    )


garbage_files = st.one_of(
    st.binary(max_size=64),
    st.text(max_size=64).map(str.encode),
    yaml_texts.map(lambda t: t.encode("utf-8", "surrogatepass")),
)


def _write_document(path: Path, document: Any) -> None:
    if isinstance(document, bytes):
        path.write_bytes(document)
    else:
        path.write_text(yaml.safe_dump(document, sort_keys=False, allow_unicode=True))


# --- design maps -------------------------------------------------------------------------------------------


def _design_maps() -> dict[str, dict[str, Any]]:
    """The shipped maps and the tests' catalog map, each with its model file as an absolute path."""
    from catalog_maps import gearlift_catalog

    maps = {}
    with tempfile.TemporaryDirectory(prefix="eacorl-fuzz-") as folder:
        files = {
            "gearlift": shipped_robot("gearlift"),
            "rh5": shipped_robot("rh5"),
            "rh5/catalog": shipped_robot("rh5/catalog"),
            "cheetah": shipped_robot("cheetah"),
            "gearlift catalog": gearlift_catalog(Path(folder)),
            "gearlift priced": gearlift_catalog(
                Path(folder),
                figures={
                    r: {"mass": 0.1 * k, "price": 10 * k} for k, r in enumerate((50, 80, 100, 140, 200))
                },
                name="priced.yaml",
            ),
        }
        for name, path in files.items():
            document = yaml.safe_load(path.read_text())
            model = str(document["model"])
            if ":" not in model and not Path(model).is_absolute():
                document["model"] = str(path.parent / model)
            maps[name] = document
    return maps


DESIGN_MAPS = _design_maps()
design_map_inputs = st.one_of(
    st.tuples(st.sampled_from(sorted(DESIGN_MAPS)), edits()),
    st.tuples(st.just("garbage"), garbage_files),
)
ACTUATOR_MODELS = ("motor", "limits", "physical")
COSTS = ((), ("price",), ("parts-changed", "added-mass"), ("factor-distance",))


def try_design_map(folder: Path, base: str, change: Any, actuator_model: str, costs: tuple) -> Outcome:
    """Load a mutated design map, build a run's map of it, and turn its original design into hardware
    values (`eacorl gears`)."""
    path = folder / "design_map.yaml"
    document = change if base == "garbage" else mutate(DESIGN_MAPS[base], change)
    _write_document(path, document)

    def names(message: str) -> bool:
        """The map's file, its model file, or the design joint whose entry the map lacks."""
        model = str(document.get("model", "")) if isinstance(document, dict) else ""
        return str(path) in message or (bool(model) and model in message) or "design joint '" in message

    try:
        design_map = load_design_map(str(path), actuator_model=actuator_model)
        design_map_for(str(path), (0.5, 4.0), actuator_model, costs)
    except Exception as err:
        return judge_error(err, names)
    design = ",".join("1" for _ in design_map.space.groups)
    code, stderr = call_cli(["gears", "--robot", str(path), "--design", design])
    return judge_cli(code, stderr, names)


# --- suites ------------------------------------------------------------------------------------------------

SUITE_DOCUMENTS = {
    name: yaml.safe_load((SUITES / f"{name}.yaml").read_text()) for name in ("cpu", "small")
} | {
    "verified": {
        "methods": ["ea-corl", "fixed"],
        "seeds": 2,
        "verify": {"iterations": 10, "seeds": 2},
        "tasks": [
            {"task": "gearlift", "name": "g", "preset": "default", "overrides": ["env.num_threads=1"]},
            {"task": "eacorl.tasks.gearlift_heavy:TASK", "seeds": 1, "methods": ["pt-ft"]},
        ],
    }
}
_TASK_REFERENCES = st.sampled_from(
    ["gearlift", "chinup", "cheetah", "gearlift-heavy", "eacorl.tasks.gearlift:TASK", "os:getcwd",
     "no_such_module:TASK", "eacorl:nothing", ":", "a:b:c", "eacorl.tasks.gearlift:", "../x", "gearlift "]
)  # fmt: skip
suite_values = st.one_of(values, _TASK_REFERENCES, st.lists(_TASK_REFERENCES, max_size=2))
suite_inputs = st.one_of(
    st.tuples(
        st.sampled_from(sorted(SUITE_DOCUMENTS)),
        st.lists(
            st.tuples(st.integers(0, 60), st.sampled_from(MUTATIONS), suite_values), min_size=1, max_size=3
        ),
    ),
    st.tuples(st.just("garbage"), garbage_files),
)


def try_suite(folder: Path, base: str, change: Any) -> Outcome:
    path = folder / "suite.yaml"
    _write_document(path, change if base == "garbage" else mutate(SUITE_DOCUMENTS[base], change))
    try:
        load_suite(str(path))
    except Exception as err:
        return judge_error(err, lambda message: str(path) in message)
    return Outcome(SUCCESS)


# --- damaged run folders -----------------------------------------------------------------------------------

# A run folder small enough to make once per session: 2 generations of 2 designs of the gear lift.
TINY_RUN = [
    "codesign", "--task", "gearlift", "--preset", "default", "--seed", "3",
    "evolution.generations=2", "evolution.population_size=2", "evolution.parents=1", "env.num_envs=2",
    "env.num_threads=1", "env.episode_length_s=0.4", "codesign.base_iterations=2",
    "codesign.adaptation_iterations=1", "ppo.num_steps_per_env=8", "ppo.actor_hidden_dims=[16]",
    "ppo.critic_hidden_dims=[16]",
]  # fmt: skip


def make_finished_run(folder: Path) -> Path:
    run = folder / "finished"
    code, stderr = call_cli([*TINY_RUN, "--out", str(run)])
    assert code == 0, stderr
    return run


DAMAGES = ("truncate", "garble", "delete", "garbage", "empty", "extra file", "delete folder")
damages = st.lists(
    st.tuples(
        st.sampled_from(DAMAGES), st.integers(0, 10_000), st.floats(0, 1), st.binary(min_size=1, max_size=16)
    ),
    min_size=1,
    max_size=3,
)
COMMANDS = ("resume", "config", "report")
commands = st.sampled_from(COMMANDS[:2])  # report is seconds an input: tests give it its own few examples


def damage(run: Path, harms: list[tuple[str, int, float, bytes]]) -> list[str]:
    """Apply each harm to a file or folder of `run` (which one: the integer, over the sorted listing);
    returns what was done, for the failure message."""
    done = []
    for harm, which, fraction, data in harms:
        # Not the lock, nor TensorBoard's logs (nothing of eacorl reads them back).
        files = sorted(
            p for p in run.rglob("*") if p.is_file() and p.name != ".lock" and "tensorboard" not in p.parts
        )
        folders = sorted(p for p in run.rglob("*") if p.is_dir())
        if harm == "extra file":
            where = [run, *folders][which % (len(folders) + 1)]
            target = where / f"extra_{which % 7}{'.pt' if which % 2 else ''}"
            target.write_bytes(data)
        elif harm == "delete folder":
            if not folders:
                continue
            target = folders[which % len(folders)]
            shutil.rmtree(target)
        else:
            if not files:
                continue
            target = files[which % len(files)]
            content = target.read_bytes()
            if harm == "truncate":
                target.write_bytes(content[: int(len(content) * fraction)])
            elif harm == "garble" and content:
                at = int(fraction * (len(content) - 1))
                target.write_bytes(content[:at] + data + content[at + len(data) :])
            elif harm == "delete":
                target.unlink()
            elif harm == "garbage":
                target.write_bytes(data)
            elif harm == "empty":
                target.write_bytes(b"")
        done.append(f"{harm} {target.relative_to(run)}")
    return done


def _intact_checkpoints(run: Path) -> dict[str, dict[str, bytes]]:
    intact = {}
    for checkpoint in sorted((run / "checkpoints").glob("gen_*")):
        try:
            verify_checkpoint(checkpoint, "optimizer.json")
        except (CheckpointError, OSError):
            continue
        intact[checkpoint.name] = {p.name: p.read_bytes() for p in checkpoint.iterdir() if p.is_file()}
    return intact


def _changed_config(run: Path, finished: Path) -> bool:
    try:
        damaged = load_run_config(run / "config.yaml")
    except Exception:  # the command itself meets it, and is judged by it
        return False
    return config_to_dict(damaged) != config_to_dict(load_run_config(finished / "config.yaml"))


def _listing(folder: Path) -> set[str]:
    return {str(p.relative_to(folder)) for p in folder.rglob("*")}


def try_damaged_run(
    finished: Path, sandbox: Path, harms: list[tuple[str, int, float, bytes]], command: str
) -> Outcome:
    """A copy of the finished run, damaged, fed to `command`: resume (it must end with the finished run's
    generations.csv), config (load config.yaml) or report."""
    run = sandbox / "run"
    shutil.copytree(finished, run)
    done = damage(run, harms)
    intact = _intact_checkpoints(run)
    table = (run / "generations.csv").read_bytes() if (run / "generations.csv").is_file() else None
    beside = _listing(sandbox) - _listing(run) - {"run"}

    def names(message: str) -> bool:
        return str(run) in message

    if command == "resume" and _changed_config(run, finished):
        # A config.yaml damaged into another valid config is another run's: resuming it trains that run.
        return Outcome(SUCCESS, "config.yaml damaged into another valid config; not resumed")
    cwd = os.getcwd()
    os.chdir(sandbox)  # a command that wrote where it stands would write beside the run folder
    try:
        if command == "config":
            try:
                load_run_config(run / "config.yaml")
                outcome = Outcome(SUCCESS)
            except Exception as err:
                outcome = judge_error(err, names)
        else:
            outcome = judge_cli(*call_cli([command, str(run)]), names)
    except Exception as err:
        outcome = Outcome(OTHER, f"{type(err).__name__}: {err}")
    finally:
        os.chdir(cwd)
    outside = _listing(sandbox) - {"run"} - {f"run/{p}" for p in _listing(run)} - beside
    if outside:
        return Outcome(OTHER, f"{done}: {command} wrote outside the run folder: {sorted(outside)}")
    if outcome.kind == ONE_LINE:
        left = _intact_checkpoints(run)
        for name, files in intact.items():
            if left.get(name) != files:
                return Outcome(OTHER, f"{done}: a failed {command} changed the intact checkpoint {name}")
        if table is not None and (run / "generations.csv").read_bytes() != table:
            return Outcome(OTHER, f"{done}: a failed {command} changed generations.csv")
    if outcome.kind == SUCCESS and command == "resume":
        resumed = (run / "generations.csv").read_text()
        if resumed != (finished / "generations.csv").read_text():
            return Outcome(OTHER, f"{done}: the resumed run's generations.csv differs from the run's")
    if outcome.kind == OTHER:
        return Outcome(OTHER, f"{done}: {outcome.detail}")
    return outcome
