"""``upexdyn-run gravity``: modules 1-3, gravity-driven simulations of one joint."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

from upexdyn_mj.cli.options import HELP_FORMAT
from upexdyn_mj.cli.runs import add_run_options, execute, parse_free, parse_set
from upexdyn_mj.errors import InputError

if TYPE_CHECKING:
    from upexdyn_mj.harness.run import Request

__all__ = ["add_command", "request_of", "FAMILIES"]

FAMILIES = ("ms41", "ms33", "millard41", "schutte2014")  # experiments/families.toml, less the demo arm


def add_command(commands: argparse._SubParsersAction) -> None:
    gravity = commands.add_parser(
        "gravity",
        help="modules 1-3: gravity-driven simulation of one joint",
        formatter_class=HELP_FORMAT,
        description="A gravity-driven simulation of one joint from rest, all other coordinates locked "
        "(BENCHMARK.md, modules 1-3), scored against the published CompareResults and OpenSim 4.6. "
        "Writes trajectory.csv, metrics.json, plot.png and states.sto to "
        "OUT/<experiment>_<family or model>/.",
    )
    gravity.add_argument("--joint", choices=("shoulder", "elbow", "wrist"), required=True, help="the free joint")
    gravity.add_argument("--family", default="ms41", choices=FAMILIES, help="model family (BENCHMARK.md)")
    gravity.add_argument(
        "--muscles",
        default="none",
        choices=("none", "passive", "identical"),
        help="none: module 1 (no muscles); passive: module 2 (all 50 muscles, excitation 0); "
        "identical: module 3 (the 47 muscles SIMM and OpenSim share)",
    )
    gravity.add_argument(
        "--model",
        metavar="demo|FILE",
        help="run this model instead of the family's: 'demo' for the committed demo arm, an "
        ".osim file, a SIMM joint file (.jnt, see --msl) or a converted MJCF; results go to "
        "OUT/<experiment>_<file name>/",
    )
    add_run_options(
        gravity,
        duration="simulated time [s] (default: the experiment's, 5)",
        free="unlocked coordinate, repeatable or comma-separated (default: the experiment's)",
    )
    gravity.set_defaults(handler=run_gravity)


def run_gravity(args: argparse.Namespace) -> int:
    from upexdyn_mj.harness.experiments import experiment_name, load_experiment, load_family

    experiment = load_experiment(experiment_name(args.joint, args.muscles))
    family = load_family(args.family)
    model_file = None
    if args.model == "demo":
        if args.muscles != "none":
            raise InputError("the demo arm's muscles apply no force: --model demo runs with --muscles none only")
        family = load_family("demo")
        experiment = experiment.for_family(family)
    elif args.model:
        model_file = Path(args.model)
        if not model_file.is_file():
            raise InputError(f"--model {model_file}: no such file")
    return execute(request_of(args, experiment, family, model_file), args)


def request_of(args: argparse.Namespace, experiment, family, model_file: Path | None) -> Request:  # type: ignore[no-untyped-def]
    """The request the shared run options of ``args`` make of ``experiment``."""
    from upexdyn_mj.harness.run import Request

    return Request(
        experiment=experiment,
        family=family,
        engine=args.engine,
        set_values=parse_set(args.set),
        free=parse_free(args.free),
        duration_s=args.duration,
        model_file=model_file,
        release=args.release,
        tutorial33=args.tutorial33,
        timestep_s=args.timestep,
        cache=Path(args.cache) if args.cache else None,
        paths=args.paths,
        path_evaluation=args.path_evaluation,
        muscle_file=Path(args.msl) if args.msl else None,
        long=args.long,
    )
