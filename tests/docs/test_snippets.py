"""Every fenced `bash` and `python` block of README.md and of the docs pages runs, so that no page rots.

What runs: README.md and docs/**/*.md, but not docs/results/ (each study's README there records the
command that made it, at its full budget of hours, on placeholders such as DIR). Blocks tagged `console`,
`text`, `yaml`, `toml` (anything but bash and python) are shown, not run. A block whose previous non-blank
line is `<!-- skip-test: why -->` is skipped with that reason; the marker without a reason fails.

How a page runs (one test per block, `page.md#N`, N counting the page's bash and python blocks from 1):
its blocks in order, in one temporary folder that is their working directory (a run folder one block makes
is there for the next); bash blocks each through `bash -euo pipefail -c`, python blocks in one Python
process per page (tests/docs/snippet_worker.py: one namespace, as a reader's interpreter). Selecting one
block (`pytest "tests/docs/test_snippets.py::test_snippet[page.md#3]"`) runs the page's blocks before it
first. A block that needs an optional package (Ray, Optuna, MuJoCo Warp, ffmpeg, Gymnasium, the example
tasks) or offscreen rendering (OSMesa or EGL) is skipped only where that is not installed; the blocks after
it on its page, and those after a failed block, are skipped too.

Blocks that train (and those after them on their page) are marked slow: the default `pytest` runs the
others, `pytest -m "slow or not slow" tests/docs/test_snippets.py` every block.

The tiny budget: every Python process a block starts (the `eacorl` command, python blocks, their children)
starts with tests/docs/tiny_budget/ first on PYTHONPATH, whose sitecustomize.py appends SNIPPET_OVERRIDES
to every config loaded and caps seeds, specialists and sweeps (its docstring lists each patch). Commands
and code are run as written; a failure's message names the page, block and line, and shows the block and
the end of its output.
"""

from __future__ import annotations

import ctypes.util
import importlib.util
import json
import os
import re
import select
import subprocess
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
TINY_BUDGET = HERE / "tiny_budget"
WORKER = HERE / "snippet_worker.py"
RUN_TAGS = ("bash", "python")
BLOCK_TIMEOUT_S = 600
OUTPUT_TAIL = 4000

_FENCE = re.compile(r"^(?P<indent>[ \t]*)(?P<fence>`{3,}|~{3,})[ \t]*(?P<info>[^`\n]*?)[ \t]*$")
_SKIP = re.compile(r"^\s*<!--\s*skip-test:(?P<reason>.*?)-->\s*$")


def _module(name: str) -> Callable[[], bool]:
    return lambda: importlib.util.find_spec(name) is not None


def _renders_offscreen() -> bool:
    """Whether MuJoCo can render here: a display, or the library of the offscreen backend that eacorl picks
    without one (eacorl.play.headless: OSMesa, or EGL where MUJOCO_GL or PYOPENGL_PLATFORM says egl)."""
    if os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"):
        return True
    chosen = os.environ.get("MUJOCO_GL", os.environ.get("PYOPENGL_PLATFORM", "osmesa")).lower()
    return ctypes.util.find_library("EGL" if chosen == "egl" else "OSMesa") is not None


# What a block needs beyond eacorl's own dependencies: (pattern in the block, whether it is here, what).
_NEEDS: tuple[tuple[re.Pattern[str], Callable[[], bool], str], ...] = (
    (re.compile(r"--ray\b|\bimport ray\b|\bray_address\b"), _module("ray"), "ray (eacorl[ray])"),
    (re.compile(r"\boptuna"), _module("optuna"), "optuna (eacorl[optuna])"),
    (re.compile(r"sim\.backend=warp|\bmujoco_warp\b"), _module("mujoco_warp"), "mujoco-warp (eacorl[gpu])"),
    (re.compile(r"--video\b"), _module("imageio_ffmpeg"), "imageio-ffmpeg (eacorl[video])"),
    (re.compile(r"--video\b|--filmstrip\b"), _renders_offscreen, "offscreen rendering (libOSMesa or EGL)"),
    (
        re.compile(r"--task[ =]cheetah\b|[\"']cheetah[\"']"),
        _module("gymnasium"),
        "gymnasium (eacorl[gymnasium])",
    ),
    (
        re.compile(r"--task[ =]reach\b|[\"']reach[\"']"),
        _module("reach"),
        "the reach example (examples/reach)",
    ),
    (re.compile(r"--task[ =]strider\b|[\"']strider[\"']"), _module("strider"), "the strider example"),
)


@dataclass(frozen=True)
class Block:
    page: str  # the page, relative to docs/ (README.md: the repository's)
    number: int  # among the page's bash and python blocks, from 1
    line: int  # of its opening fence
    language: str
    code: str
    skip: str | None  # the reason of its skip-test marker ('' : a marker without one); None: no marker

    @property
    def name(self) -> str:
        return f"{self.page}#{self.number}"


def pages() -> list[Path]:
    docs = REPO / "docs"
    found = [REPO / "README.md"] if (REPO / "README.md").is_file() else []
    return found + sorted(p for p in docs.rglob("*.md") if (docs / "results") not in p.parents)


def page_name(path: Path) -> str:
    """A docs page by its path under docs/ (`howto/ray.md`), any other page by its file name."""
    docs = REPO / "docs"
    return path.relative_to(docs).as_posix() if docs in path.parents else path.name


def blocks_of(path: Path) -> list[Block]:
    """The page's bash and python blocks, fenced with ``` or ~~~, also indented (in a list item)."""
    lines = path.read_text(encoding="utf-8").splitlines()
    blocks: list[Block] = []
    i = 0
    while i < len(lines):
        opening = _FENCE.match(lines[i])
        if opening is None:
            i += 1
            continue
        fence, indent = opening["fence"], len(opening["indent"])
        closing = re.compile(rf"^[ \t]*{re.escape(fence[0])}{{{len(fence)},}}[ \t]*$")
        end = next((j for j in range(i + 1, len(lines)) if closing.match(lines[j])), len(lines))
        language = (opening["info"].split() or [""])[0].strip("{}.")
        if language in RUN_TAGS:
            body = [
                line[indent:] if not line[:indent].strip() else line.lstrip() for line in lines[i + 1 : end]
            ]
            before = next((lines[j] for j in range(i - 1, -1, -1) if lines[j].strip()), "")
            marker = _SKIP.match(before)
            skip = marker["reason"].strip() if marker else None
            blocks.append(
                Block(page_name(path), len(blocks) + 1, i + 1, language, "\n".join(body) + "\n", skip)
            )
        i = end + 1
    return blocks


ALL_BLOCKS = [block for path in pages() for block in blocks_of(path)]
BY_PAGE: dict[str, list[Block]] = {}
for _block in ALL_BLOCKS:
    BY_PAGE.setdefault(_block.page, []).append(_block)

# A block that trains or evaluates policies (even at the tiny budget: seconds of CPU each, beside the
# seconds every `eacorl` command takes to start), and every later block of its page, which may use its runs.
_TRAINS = re.compile(
    r"\beacorl\s+(codesign|compare|benchmark|verify|resume|sweep|play|report)\b|\bbenchmarks/\w+\.py"
    r"|\b(start|resume|sweep|oracle|verify|run_compare|write_report|run_benchmark)\("
)


def is_slow(block: Block) -> bool:
    earlier = BY_PAGE[block.page][: block.number]
    return any(b.skip is None and _TRAINS.search(b.code) for b in earlier)


PARAMS = [
    pytest.param(block, id=block.name, marks=[pytest.mark.slow] if is_slow(block) else [])
    for block in ALL_BLOCKS
]


def missing_package(block: Block) -> str | None:
    for pattern, available, what in _NEEDS:
        if pattern.search(block.code) and not available():
            return what
    return None


def _tail(text: str) -> str:
    return text if len(text) <= OUTPUT_TAIL else "...\n" + text[-OUTPUT_TAIL:]


class PageSession:
    """One page's blocks so far: their folder, which ran, why the rest cannot (the first that failed or
    could not run here), its Python process."""

    def __init__(self, folder: Path) -> None:
        self.folder = folder
        self.ran: set[int] = set()
        self.stopped: str | None = None
        self.worker: subprocess.Popen[str] | None = None
        self.log = folder.parent / f"{folder.name}.python.log"
        path = os.environ.get("PYTHONPATH", "")
        self.env = {
            **os.environ,
            "PYTHONPATH": os.pathsep.join(p for p in (str(TINY_BUDGET), path) if p),
            "MPLBACKEND": "Agg",
            "PYTHONUNBUFFERED": "1",
        }

    def run(self, block: Block) -> str | None:
        """Run `block` here; the failure's message, or None (also for a block skipped here)."""
        self.ran.add(block.number)
        if block.skip is not None:
            return None
        missing = missing_package(block)
        if missing is not None:
            self.stopped = self.stopped or f"{block.name}, which needs {missing}, could not run before it"
            return None
        error = self._bash(block) if block.language == "bash" else self._python(block)
        if error is not None:
            self.stopped = self.stopped or f"{block.name} failed before it"
        return error

    def _bash(self, block: Block) -> str | None:
        try:
            done = subprocess.run(
                ["bash", "-euo", "pipefail", "-c", block.code],
                cwd=self.folder,
                env=self.env,
                stdout=subprocess.PIPE,
                stderr=subprocess.STDOUT,
                text=True,
                timeout=BLOCK_TIMEOUT_S,
            )
        except subprocess.TimeoutExpired as err:
            output = err.stdout if isinstance(err.stdout, str) else (err.stdout or b"").decode()
            return self._message(block, f"did not finish in {BLOCK_TIMEOUT_S} s", output)
        if done.returncode != 0:
            return self._message(block, f"exited with status {done.returncode}", done.stdout)
        return None

    def _python(self, block: Block) -> str | None:
        if self.worker is None:
            self.worker = subprocess.Popen(
                [sys.executable, str(WORKER), str(self.log)],
                cwd=self.folder,
                env=self.env,
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
                text=True,
            )
        assert self.worker.stdin is not None and self.worker.stdout is not None
        start = self.log.stat().st_size if self.log.exists() else 0
        self.worker.stdin.write(json.dumps({"name": block.name, "code": block.code}) + "\n")
        self.worker.stdin.flush()
        ready, _, _ = select.select([self.worker.stdout], [], [], BLOCK_TIMEOUT_S)
        answer = self.worker.stdout.readline() if ready else ""
        with open(self.log, encoding="utf-8", errors="replace") as log:
            log.seek(start)
            output = log.read()
        if not answer:
            self.close()
            why = f"did not finish in {BLOCK_TIMEOUT_S} s" if not ready else "ended its Python process"
            return self._message(block, why, output)
        result = json.loads(answer)
        if not result["ok"]:
            return self._message(block, "raised", output + result["error"])
        return None

    def _message(self, block: Block, what: str, output: str) -> str:
        return (
            f"{block.name} (docs page {block.page}, line {block.line}) {what}.\n"
            f"--- the block ({block.language}, run in {self.folder} with the tiny budget of "
            f"tests/docs/tiny_budget/sitecustomize.py):\n{block.code}"
            f"--- the end of its output:\n{_tail(output)}"
        )

    def close(self) -> None:
        if self.worker is not None:
            self.worker.kill()
            self.worker.wait()
            for stream in (self.worker.stdin, self.worker.stdout):
                if stream is not None:
                    stream.close()
            self.worker = None


@pytest.fixture(scope="module")
def sessions(tmp_path_factory: pytest.TempPathFactory):
    made: dict[str, PageSession] = {}

    def session(page: str) -> PageSession:
        if page not in made:
            made[page] = PageSession(tmp_path_factory.mktemp(re.sub(r"\W+", "_", page)))
        return made[page]

    yield session
    for page_session in made.values():
        page_session.close()


@pytest.mark.parametrize("block", PARAMS)
def test_snippet(block: Block, sessions) -> None:
    if block.skip == "":
        pytest.fail(f"{block.name} (line {block.line}): <!-- skip-test: --> must say why it is not run")
    if block.skip is not None:
        pytest.skip(f"skip-test: {block.skip}")
    missing = missing_package(block)
    if missing is not None:
        pytest.skip(f"needs {missing}, not installed")
    session = sessions(block.page)
    page_blocks = BY_PAGE[block.page]
    for earlier in page_blocks[: block.number - 1]:
        if earlier.number not in session.ran:
            session.run(earlier)
    if session.stopped is not None:
        pytest.skip(session.stopped)
    error = session.run(block)
    if block.number == len(page_blocks):
        session.close()
    if error is not None:
        pytest.fail(error, pytrace=False)


def test_blocks_are_found_with_their_markers(tmp_path: Path) -> None:
    page = tmp_path / "page.md"
    page.write_text(
        "# A page\n\n```bash\neacorl --help\n```\n\n"
        "<!-- skip-test: needs a GPU -->\n\n```bash\neacorl codesign --device cuda\n```\n\n"
        "```console\n$ eacorl config\n```\n\n"
        "1. In a list:\n\n   ```python\n   import eacorl\n   print(eacorl.__version__)\n   ```\n\n"
        "<!-- skip-test: -->\n~~~python\nraise SystemExit\n~~~\n"
    )
    blocks = blocks_of(page)
    assert [(b.number, b.language, b.skip) for b in blocks] == [
        (1, "bash", None),
        (2, "bash", "needs a GPU"),
        (3, "python", None),
        (4, "python", ""),
    ]
    assert blocks[2].code == "import eacorl\nprint(eacorl.__version__)\n"
    assert blocks[0].line == 3


def test_a_block_needs_its_package_only_where_it_is_missing() -> None:
    def block(code: str) -> Block:
        return Block("page.md", 1, 1, "bash", code, None)

    assert missing_package(block("eacorl codesign --task gearlift")) is None
    assert missing_package(block("eacorl codesign codesign.optimizer=optuna-tpe")) == (
        None if importlib.util.find_spec("optuna") else "optuna (eacorl[optuna])"
    )


def test_the_readme_is_among_the_pages() -> None:
    assert any(block.page == "README.md" and block.language == "bash" for block in ALL_BLOCKS)
