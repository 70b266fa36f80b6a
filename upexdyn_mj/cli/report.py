"""``upexdyn-run report``: every experiment of the benchmark in MuJoCo, and a report a reviewer reads."""

from __future__ import annotations

import argparse
from pathlib import Path

from upexdyn_mj.cli.options import HELP_FORMAT, writable_folder
from upexdyn_mj.errors import InputError

__all__ = ["add_command"]


def add_command(commands: argparse._SubParsersAction) -> None:
    from upexdyn_mj.report import SUITE_FAMILIES  # not from the suite: the parser should import no engine

    report = commands.add_parser(
        "report",
        help="run the whole benchmark in MuJoCo and write the report",
        formatter_class=HELP_FORMAT,
        description="Every stock experiment (modules 1-4 and 7) of the families in MuJoCo, scored against the "
        "published results and the committed OpenSim 4.6 runs; writes OUT/index.md, OUT/index.html "
        "(opens offline) and each run's folder under OUT/runs/.",
    )
    report.add_argument("--out", default="results/report", metavar="DIR", help="the report's folder")
    report.add_argument(
        "--family",
        action="append",
        choices=SUITE_FAMILIES + ("ms33", "millard41", "demo"),
        help=f"repeatable (default: {', '.join(SUITE_FAMILIES)})",
    )
    report.add_argument("--experiment", action="append", help="repeatable (default: every stock experiment)")
    report.add_argument(
        "--paths",
        choices=("opensim", "mujoco"),
        help="MuJoCo's muscle paths: opensim (OpenSim's own, the path engine; the default) or mujoco "
        "(the fitted tendons, several times faster)",
    )
    report.add_argument(
        "--geometry",
        metavar="DIR",
        help="a folder of bone meshes to look in first, for the pictures of each run's start and end",
    )
    report.add_argument(
        "--jobs",
        type=int,
        default=1,
        metavar="N",
        help="run N experiments at once in processes of their own (a run with a like-for-like "
        "twin already uses two cores)",
    )
    report.add_argument("--no-pictures", action="store_true", help="draw no start and end pictures")
    report.add_argument("--overwrite", action="store_true", help="replace an existing report")
    report.add_argument(
        "--readme", metavar="FILE", help="also put the headline table into FILE between its results marker lines"
    )
    report.set_defaults(handler=run_report)


def run_report(args: argparse.Namespace) -> int:
    from upexdyn_mj.harness.experiments import stock_experiments
    from upexdyn_mj.harness.outcome import refuse_overwrite
    from upexdyn_mj.report.suite import SUITE_FAMILIES, run_suite
    from upexdyn_mj.report.write import write_report

    out = writable_folder("--out", Path(args.out))
    if unknown := sorted(set(args.experiment or ()) - set(stock_experiments())):
        raise InputError(
            f"--experiment {unknown[0]}: not a stock experiment; choose from {', '.join(stock_experiments())}"
        )
    if args.jobs < 1:
        raise InputError(f"--jobs must be at least 1, got {args.jobs}")
    from upexdyn_mj.report.write import REPORT_FILES
    from upexdyn_mj.staging import staged_folder

    refuse_overwrite([out / name for name in REPORT_FILES], args.overwrite)
    from upexdyn_mj.harness.pictures import Painter

    painter = None if args.no_pictures else Painter(args.geometry)
    # written aside and moved into place whole: an interrupted or failed report leaves the earlier one as it was
    with staged_folder(out, REPORT_FILES, overwrite=args.overwrite) as work:
        entries = run_suite(
            work,
            tuple(args.family or SUITE_FAMILIES),
            args.experiment,
            paths=args.paths,
            painter=painter,
            workers=args.jobs,
        )
        write_report(entries, work)
        markdown, page = out / "index.md", out / "index.html"
        if args.readme:
            from upexdyn_mj.report.write import update_readme

            try:
                update_readme(entries, Path(args.readme), markdown)
            except (OSError, ValueError) as error:
                raise InputError(str(error)) from None
    failed = sum(e.outcome is None for e in entries)
    print(
        f"wrote {markdown} and {page}: {len(entries)} runs ({failed} without a MuJoCo figure), "
        f"{sum(e.metrics.get('wall_s', 0.0) for e in entries):.1f} s of simulation"
    )
    return 0
