"""Outer-loop optimizers on the gearlift validation task: designs evaluated until the best so far is within
1 % of the oracle's optimum in every group.

Runs `eacorl codesign --task gearlift --seed S codesign.optimizer=O` (the default preset: 40 generations of
8 designs) for every optimizer and seed, one after another, into OUT/<optimizer>/seed_<S> (a folder that
already holds a finished run is only read; a killed one is resumed), takes the optimum from `eacorl sweep
--task gearlift --oracle`, and prints a Markdown table: per seed, the number of designs evaluated (in the
order of generations.csv) when the best design so far, d* (the lowest fitness so far), first lies within
1 % of the optimum in every group, and d*'s offsets from the optimum at the end of the run.

    python benchmarks/optimizer_comparison.py --out runs/optimizers_gearlift
"""

from __future__ import annotations

import argparse
import csv
import statistics
import subprocess
import sys
from pathlib import Path

import yaml

TOLERANCE = 0.01


def eacorl(*args: str) -> str:
    done = subprocess.run([sys.executable, "-m", "eacorl.cli.main", *args], capture_output=True, text=True)
    if done.returncode:
        sys.exit(f"eacorl {' '.join(args)}: exit code {done.returncode}\n{done.stderr}")
    return done.stdout


def oracle() -> dict[str, float]:
    line = eacorl("sweep", "--task", "gearlift", "--oracle").strip().splitlines()[-1]
    pairs = (item.split("=") for item in line.removeprefix("optimum: ").split(","))
    return {name: float(value) for name, value in pairs}


def ensure_run(folder: Path, optimizer: str, seed: int) -> None:
    if (folder / "config.yaml").exists():
        if not _finished(folder):
            print(f"resuming {folder}", file=sys.stderr, flush=True)
            eacorl("resume", str(folder))
        return
    print(f"running {folder}", file=sys.stderr, flush=True)
    eacorl(
        "codesign", "--task", "gearlift", "--seed", str(seed), "--out", str(folder),
        f"codesign.optimizer={optimizer}",
    )  # fmt: skip


def _finished(folder: Path) -> bool:
    rows = _rows(folder) if (folder / "generations.csv").exists() else []
    generations = yaml.safe_load((folder / "config.yaml").read_text())["cmaes"]["generations"]
    return bool(rows) and int(rows[-1]["generation"]) == generations


def _rows(folder: Path) -> list[dict[str, str]]:
    with (folder / "generations.csv").open(newline="") as f:
        return list(csv.DictReader(f))


def designs_to_tolerance(folder: Path, optimum: dict[str, float]) -> tuple[int | None, dict[str, float]]:
    """(designs evaluated when d* first lies within TOLERANCE of the optimum in every group, or None; the
    final d*'s relative offsets per group)."""
    best_fitness, best, reached = float("inf"), None, None
    for n, row in enumerate(_rows(folder), start=1):
        if float(row["fitness"]) < best_fitness:
            best_fitness, best = float(row["fitness"]), {g: float(row[g]) for g in optimum}
        offsets = {g: best[g] / optimum[g] - 1 for g in optimum}
        if reached is None and all(abs(v) <= TOLERANCE for v in offsets.values()):
            reached = n
    return reached, offsets


def main() -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--out", type=Path, required=True, help="folder of the run folders")
    parser.add_argument("--optimizers", default="cmaes,optuna-tpe")
    parser.add_argument("--seeds", default="0,1,2,3,4")
    args = parser.parse_args()
    optimizers = args.optimizers.split(",")
    seeds = [int(s) for s in args.seeds.split(",")]

    optimum = oracle()
    print("oracle: " + ", ".join(f"{g}={v:.3f}" for g, v in optimum.items()))
    results: dict[str, list[tuple[int | None, dict[str, float]]]] = {}
    for optimizer in optimizers:
        for seed in seeds:
            folder = args.out / optimizer / f"seed_{seed}"
            ensure_run(folder, optimizer, seed)
            results.setdefault(optimizer, []).append(designs_to_tolerance(folder, optimum))

    total = len(_rows(args.out / optimizers[0] / f"seed_{seeds[0]}"))
    print(
        f"\ndesigns evaluated until d* is within {TOLERANCE:.0%} of the oracle in every group (of {total}):"
    )
    print()
    print("| optimizer | " + " | ".join(f"seed {s}" for s in seeds) + " | median |")
    print("| --- |" + " --- |" * (len(seeds) + 1))
    for optimizer, runs in results.items():
        # A run that never got there counts as more than any that did (the median stays defined).
        median = statistics.median(n if n is not None else float("inf") for n, _ in runs)
        cells = [_count(n, total) for n, _ in runs] + [_count(median, total)]
        print(f"| {optimizer} | " + " | ".join(cells) + " |")
    print("\nd* at the end of the run, off the oracle:\n")
    print("| optimizer | " + " | ".join(f"seed {s}" for s in seeds) + " |")
    print("| --- |" + " --- |" * len(seeds))
    for optimizer, runs in results.items():
        cells = [", ".join(f"{v:+.1%}" for v in offsets.values()) for _, offsets in runs]
        print(f"| {optimizer} | " + " | ".join(cells) + " |")
    return 0


def _count(n: float | None, total: int) -> str:
    return f"> {total}" if n is None or n == float("inf") else f"{n:g}"


if __name__ == "__main__":
    sys.exit(main())
