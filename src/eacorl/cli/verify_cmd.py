"""`eacorl verify RUN`: specialists (fresh policies on one design each) of a run's designs, beside the
co-design's own fitness of them."""

from __future__ import annotations

import argparse

from eacorl.specialists import DEFAULT_SEEDS


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "verify",
        help="train a fresh policy on each of a run's designs alone and score it by the run's fitness",
        description="For RUN's best design, the original design and every --design, train specialists "
        "(fresh policies on that design alone, seeds 0..K-1, the same PPO budget for every design) as fixed "
        "runs in RUN/verify/<design>_s<seed>, one after another or as Ray tasks; evaluate each as the "
        "co-design evaluates a design, and write RUN/verify/verify.csv beside the co-design's own fitness "
        "of each design. On the same RUN again it skips finished specialists and resumes the others.",
    )
    p.add_argument("run", help="run folder")
    p.add_argument(
        "--design",
        action="append",
        default=[],
        help="a design to verify too: factors in group order (2,1.5) or by name (leg=2,...); several "
        "separated by ';', or the option repeated",
    )
    p.add_argument(
        "--iterations",
        type=int,
        default=None,
        help="PPO iterations of every specialist (default: the co-design's whole budget, base_iterations "
        "+ (generations - 1) * adaptation_iterations)",
    )
    p.add_argument(
        "--seeds",
        type=int,
        default=DEFAULT_SEEDS,
        help=f"specialist seeds, 0..K-1 (default: {DEFAULT_SEEDS})",
    )
    p.add_argument(
        "--ray",
        default=None,
        metavar="ADDRESS",
        help="train the specialists in parallel on Ray: 'local', 'auto' or a cluster address; RUN must be on "
        "a file system all nodes share",
    )
    p.set_defaults(func=verify)


def verify(args: argparse.Namespace) -> int:
    from eacorl.report.verify import summary_table
    from eacorl.specialists import verify

    designs = [d.strip() for text in args.design for d in text.split(";") if d.strip()]
    result = verify(args.run, designs, args.iterations, args.seeds, args.ray)
    print("\n".join(summary_table(result.table, result.run)))
    print(f"wrote {result.summary}")
    return 0
