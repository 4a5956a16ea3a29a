"""Fuzzed input, counted: how many generated inputs of each kind end in a success, a one-line error naming
the field or file, or anything else (a defect), as tests/fuzz/ judges them (tests/fuzz/kinds.py).

    python benchmarks/fuzz_inputs.py [--examples 2000] [--run-folders 200] [--reports 20] [--seed 0]

Kinds: config overrides, design maps (catalogs included), suite files (--examples each), damaged run folders
fed to `eacorl resume` or to the loading of their config.yaml (--run-folders), and to `eacorl report`
(--reports). Prints one line per kind: tried, success, one-line error, anything else; then the first few
inputs of anything else, with what went wrong.
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
from collections import Counter
from pathlib import Path

from hypothesis import HealthCheck, given, seed, settings
from hypothesis import strategies as st

TESTS = Path(__file__).resolve().parents[1] / "tests"
sys.path[:0] = [str(TESTS), str(TESTS / "fuzz")]

import kinds  # noqa: E402

SHOWN = 5  # inputs of anything else printed per kind


def count(name: str, examples: int, strategy: st.SearchStrategy, attempt, at: int) -> tuple[Counter, list]:
    """Run `attempt` on `examples` inputs drawn from `strategy`; the count of each outcome."""
    outcomes: Counter = Counter()
    others: list[str] = []

    @seed(at)
    @settings(
        max_examples=examples,
        deadline=None,
        database=None,
        suppress_health_check=list(HealthCheck),
    )
    @given(strategy)
    def trial(generated) -> None:
        outcome = attempt(generated)
        outcomes[outcome.kind] += 1
        if outcome.kind == kinds.OTHER and len(others) < SHOWN:
            others.append(f"{generated!r:.300} -> {outcome.detail:.300}")

    trial()
    tried = sum(outcomes.values())
    print(
        f"{name}: tried {tried}, {kinds.SUCCESS} {outcomes[kinds.SUCCESS]}, {kinds.ONE_LINE} "
        f"{outcomes[kinds.ONE_LINE]}, {kinds.OTHER} {outcomes[kinds.OTHER]}",
        flush=True,
    )
    return outcomes, others


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--examples", type=int, default=2000, help="inputs of each file kind (default 2000)")
    parser.add_argument("--run-folders", type=int, default=200, help="damaged run folders (default 200)")
    parser.add_argument("--reports", type=int, default=20, help="damaged run folders reported (default 20)")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="eacorl-fuzz-") as folder:
        root = Path(folder)
        scratch = root / "scratch"

        def fresh() -> Path:
            """An empty folder per input."""
            shutil.rmtree(scratch, ignore_errors=True)
            scratch.mkdir()
            return scratch

        finished = kinds.make_finished_run(root) if args.run_folders or args.reports else None
        runs = [
            (
                "config overrides",
                args.examples,
                st.tuples(st.sampled_from(kinds.OVERRIDE_TASKS), kinds.overrides),
                lambda g: kinds.try_overrides(*g),
            ),
            (
                "design maps",
                args.examples,
                st.tuples(
                    kinds.design_map_inputs,
                    st.sampled_from(kinds.ACTUATOR_MODELS),
                    st.sampled_from(kinds.COSTS),
                ),
                lambda g: kinds.try_design_map(fresh(), *g[0], g[1], g[2]),
            ),
            ("suite files", args.examples, kinds.suite_inputs, lambda g: kinds.try_suite(fresh(), *g)),
            (
                "damaged run folders (resume, config)",
                args.run_folders,
                st.tuples(kinds.damages, kinds.commands),
                lambda g: kinds.try_damaged_run(finished, fresh(), *g),
            ),
            (
                "damaged run folders (report)",
                args.reports,
                kinds.damages,
                lambda g: kinds.try_damaged_run(finished, fresh(), g, "report"),
            ),
        ]
        found = {}
        for name, examples, strategy, attempt in runs:
            if examples:
                found[name] = count(name, examples, strategy, attempt, args.seed)[1]
        for name, others in found.items():
            for line in others:
                print(f"{name}, {kinds.OTHER}: {line}")


if __name__ == "__main__":
    main()
