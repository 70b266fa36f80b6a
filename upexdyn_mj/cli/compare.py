"""``upexdyn-run compare``: two trajectory files, RMSE, maximum and final-posture difference."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from upexdyn_mj.cli.options import HELP_FORMAT

__all__ = ["add_command"]


def add_command(commands: argparse._SubParsersAction) -> None:
    compare = commands.add_parser(
        "compare",
        help="compare two trajectory files (RMSE, maximum, final posture)",
        formatter_class=HELP_FORMAT,
        description="RMSE, maximum difference and final-posture difference (mean over the last second) of A "
        "against B over their common coordinates and time span, A interpolated onto B's samples. "
        "Each file is an OpenSim storage (.sto/.mot; coordinate names or OpenSim 4 state paths; "
        "inDegrees honoured, radians otherwise) or a run's trajectory.csv. Values in degrees.",
    )
    compare.add_argument("first", metavar="A", help="the run")
    compare.add_argument("second", metavar="B", help="the reference")
    compare.add_argument(
        "--translational",
        action="append",
        default=[],
        metavar="COORD",
        help="a coordinate in metres, compared as it is (repeatable)",
    )
    compare.add_argument("--json", action="store_true", help="print JSON instead of a table")
    compare.set_defaults(handler=run_compare)


def run_compare(args: argparse.Namespace) -> int:
    from upexdyn_mj.harness.compare import compare, read_trajectory

    first = read_trajectory(Path(args.first), args.translational)
    second = read_trajectory(Path(args.second), args.translational)
    result = compare(first, second)
    if args.json:
        print(
            json.dumps(
                {
                    "span_s": result.span_s,
                    "only_in_first": result.only_in_first,
                    "only_in_second": result.only_in_second,
                    "scores": {c: s.as_dict() for c, s in result.scores.items()},
                },
                indent=1,
            )
        )
        return 0
    print(f"{first.source} against {second.source}, {result.span_s[0]:g}-{result.span_s[1]:g} s")
    print(f"{'coordinate':18} {'RMSE':>9} {'max':>9} {'final A':>9} {'final B':>9}  (deg; m if translational)")
    for name, s in result.scores.items():
        print(
            f"{name:18} {s.rmse_deg:9.4f} {s.max_abs_deg:9.4f} {s.final_mean_deg:9.3f} "
            f"{s.reference_final_mean_deg:9.3f}"
        )
    for label, names in (("only in A", result.only_in_first), ("only in B", result.only_in_second)):
        if names:
            print(f"{label}: {', '.join(names)}")
    return 0
