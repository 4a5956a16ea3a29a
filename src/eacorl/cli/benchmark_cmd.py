"""`eacorl benchmark`: a suite of tasks x methods x seeds, each task a comparison folder, resumable."""

from __future__ import annotations

import argparse
from pathlib import Path

from eacorl.benchmark.shipped import shipped_suites
from eacorl.cli.compare_cmd import add_report_arguments
from eacorl.config.schema import ConfigError


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "benchmark",
        help="run a suite of tasks, each every method x seed (resumable; optionally on Ray), with reports",
        description="Run every task of SUITE as `eacorl compare` runs one, into DIR/<task>, all tasks' runs "
        "packed onto the cores by their thread counts (or as Ray tasks), each run of a task with `verify` "
        "going on to train the specialists of its best design; on the same DIR again it skips finished runs "
        "and specialists and resumes the others. Then each task's sweeps, filmstrips and "
        "DIR/<task>/report.md, and DIR/summary.md over all tasks.",
    )
    p.add_argument("suite", help=f"a suite .yaml file, or a shipped suite: {', '.join(shipped_suites())}")
    p.add_argument("--out", required=True, help="benchmark folder: one comparison folder per task")
    p.add_argument(
        "--only", default=None, help="comma-separated task names of the suite to run (default: all)"
    )
    p.add_argument(
        "--ray",
        default=None,
        metavar="ADDRESS",
        help="spread the runs over Ray: 'local', 'auto' or a cluster address (as for compare)",
    )
    p.add_argument(
        "--cores",
        type=int,
        default=None,
        help="cores the runs may take on this machine, packed by their thread counts (default: all; "
        "fewer leaves some free for other work); not with --ray",
    )
    p.add_argument(
        "--export",
        default=None,
        metavar="DEST",
        help="run nothing: export the finished runs and specialists in DIR (eacorl.benchmark.export). "
        "DEST a folder: the results to keep in git, each task's folder replaced whole, without checkpoints, "
        "ONNX files and TensorBoard logs but each method's best policy (RUN/best_policy/best.pt). "
        "DEST a FILE.tar.gz (or .tgz): an archive to continue the suite from elsewhere (--import), with "
        "each run's newest checkpoint; `eacorl benchmark SUITE --out` a copy of either continues the suite",
    )
    p.add_argument(
        "--import",
        dest="archive",
        default=None,
        metavar="FILE.tar.gz",
        help="first unpack an archive of --export into DIR (each of its tasks' folders, which DIR must not "
        "hold yet), then continue the suite there",
    )
    add_report_arguments(p)
    p.set_defaults(func=benchmark)


def benchmark(args: argparse.Namespace) -> int:
    from eacorl.benchmark.runner import run_benchmark
    from eacorl.benchmark.suite import load_suite
    from eacorl.utils.checkpoint import space_for

    if args.cores is not None and args.cores < 1:
        raise ConfigError(f"--cores: the runs need at least 1 core, got {args.cores}")
    if args.cores is not None and args.ray is not None:
        raise ConfigError("--cores packs runs on this machine; with --ray, Ray places them (drop one)")
    suite = load_suite(args.suite)
    only = [name.strip() for name in args.only.split(",") if name.strip()] if args.only else None
    # Absolute, because Ray workers do not run in this directory.
    out = Path(args.out).resolve()
    if args.archive is not None:
        from eacorl.benchmark.export import import_archive

        held = import_archive(Path(args.archive), out, suite.tasks)
        print(f"import: {', '.join(held)} from {args.archive} into {out}", flush=True)
    if args.export is not None:
        from eacorl.benchmark.export import export_benchmark

        for export in export_benchmark(suite.select(only), out, Path(args.export)):
            print(export.line(), flush=True)
        return 0
    then = "every committed generation is kept; free some space, then run the same command again"
    with space_for(out, then):
        run_benchmark(
            suite.select(only),
            out,
            args.ray,
            args.sweep_resolution,
            filmstrips=not args.no_filmstrip,
            cores=args.cores,
            summary_tasks=[entry.name for entry in suite.tasks],
        )
    return 0
