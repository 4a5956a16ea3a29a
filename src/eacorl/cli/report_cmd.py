"""`eacorl report DIR`: figures and report.md of a comparison folder or of one run folder."""

from __future__ import annotations

import argparse
from pathlib import Path


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "report",
        help="write PNG figures and report.md for a comparison folder or one run folder",
        description="Read every run folder in DIR (DIR itself if it is a run) and write DIR/report.md with "
        "its figures in DIR/figures: fitness over design evaluations, learning curves, radar chart, "
        "heat-maps, best gear ratios in hardware units, each best policy's actuator demand (a few episodes "
        "on the original and its best design), final figures and the EA-CoRL vs PT-FT test. "
        "What is missing is listed in the report.",
    )
    p.add_argument("dir", help="comparison folder (DIR/<method>/seed_<k>) or run folder")
    p.set_defaults(func=report)


def report(args: argparse.Namespace) -> int:
    from eacorl.report.write import write_report
    from eacorl.utils.checkpoint import space_for

    with space_for(args.dir, "the run folders are as they were; free some space, then report again"):
        path = write_report(Path(args.dir))
    print(f"wrote {path} (figures in {path.parent / 'figures'})")
    return 0
