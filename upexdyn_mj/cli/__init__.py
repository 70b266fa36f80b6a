"""``upexdyn-run``: run benchmark simulations, convert models and check them against OpenSim 4.6.

Each subcommand lives in its own module; this one builds the parser and is the
only place that turns a user error (:class:`~upexdyn_mj.errors.UpexdynError`)
into a message and exit code 2. Anything else is a bug and keeps its traceback.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path
from typing import NoReturn

from upexdyn_mj.errors import UpexdynError

__all__ = ["main", "console", "build_parser", "interrupted_line"]

PROG = "upexdyn-run"


class OneLineParser(argparse.ArgumentParser):
    """argparse that reports a bad option in one line (``prog: error: ...``), exit code 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    from upexdyn_mj.cli import compare, driven, forward, gravity, models, report, view

    parser = OneLineParser(
        prog=PROG, description=__doc__.split("\n")[0], formatter_class=argparse.ArgumentDefaultsHelpFormatter
    )
    parser.add_argument(
        "--quiet", action="store_true", help="no progress bars (they are drawn only when stderr is a terminal anyway)"
    )
    commands = parser.add_subparsers(dest="command", required=True, parser_class=OneLineParser)
    gravity.add_command(commands)
    driven.add_commands(commands)
    forward.add_command(commands)
    models.add_commands(commands)
    compare.add_command(commands)
    report.add_command(commands)
    view.add_command(commands)
    return parser


def main(argv: list[str] | None = None) -> int:
    from upexdyn_mj.progress import set_quiet

    args = build_parser().parse_args(argv)
    set_quiet(args.quiet)
    try:
        return args.handler(args)
    except UpexdynError as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return 2


def interrupted_line(reached_s: float | None, written: list[Path] | None = None) -> str:
    """What ``upexdyn-run`` says when SIGINT or SIGTERM ends it; ``reached_s``: the simulated time a run
    reached; ``written``: the results that were in place, complete, before the signal."""
    where = "" if reached_s is None else f" at t = {reached_s:.3f} s"
    done = f"written before it, complete: {', '.join(map(str, written))}" if written else "nothing written"
    return f"{PROG}: interrupted{where}; {done}"


def console() -> NoReturn:
    """The ``upexdyn-run`` command: :func:`main`, then the process ends without Python's teardown.

    SIGINT and SIGTERM end it at once with :func:`interrupted_line` and exit code 130, its partial
    outputs removed (:mod:`upexdyn_mj.interrupts`).

    After a muscle run, tearing the interpreter down frees numba's compiled code and MuJoCo's
    models one object at a time, 0.25-0.45 s of what the operating system frees at once. Every
    file ``main`` writes is closed when it returns; standard output and error are flushed here.
    """
    from upexdyn_mj import interrupts

    interrupts.install(lambda reached_s, written: print(interrupted_line(reached_s, written), file=sys.stderr))
    code = main()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)
