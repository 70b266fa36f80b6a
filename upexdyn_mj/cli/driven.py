"""``upexdyn-run emg`` (module 4) and ``reach`` (module 7): muscle-driven simulations of the benchmark."""

from __future__ import annotations

import argparse
from pathlib import Path

from upexdyn_mj.cli.gravity import FAMILIES, request_of
from upexdyn_mj.cli.options import HELP_FORMAT
from upexdyn_mj.cli.runs import add_run_options, execute
from upexdyn_mj.errors import InputError

__all__ = ["add_commands"]

_OUTPUTS = "Writes trajectory.csv, metrics.json, plot.png and states.sto to OUT/<experiment>_<family or model>/."


def add_commands(commands: argparse._SubParsersAction) -> None:
    emg = commands.add_parser(
        "emg",
        help="module 4: EMG-driven simulation of one joint",
        formatter_class=HELP_FORMAT,
        description="All 50 muscles excited by the release's recorded EMG (controls_EMG_<joint>.sto) for 6.52 s, "
        "fibres equilibrated, the other coordinates locked (BENCHMARK.md, module 4), scored against "
        f"the published CompareResults and OpenSim 4.6. {_OUTPUTS}",
    )
    emg.add_argument(
        "--joint",
        choices=("shoulder", "elbow", "wrist"),
        required=True,
        help="the free joint (wrist: deviation and flexion)",
    )
    _common(emg, duration="simulated time [s] (default: the experiment's, 6.52)")
    emg.set_defaults(handler=run_emg)

    reach = commands.add_parser(
        "reach",
        help="module 7: CMC-driven forward reach",
        formatter_class=HELP_FORMAT,
        description="The module 6 CMC controls drive all 50 muscles from 0.62 to 3.99 s, from the states CMC "
        "reached at 0.62 s, five arm coordinates free (BENCHMARK.md, module 7); scored against the "
        f"kinematics CMC tracked (ikfiltered.sto) and OpenSim 4.6. {_OUTPUTS}",
    )
    _common(reach, duration="simulated time [s] (default: the experiment's, 3.37)")
    reach.set_defaults(handler=run_reach)


def _common(parser: argparse.ArgumentParser, *, duration: str) -> None:
    parser.add_argument("--family", default="ms41", choices=FAMILIES, help="model family (BENCHMARK.md)")
    parser.add_argument(
        "--model",
        metavar="FILE",
        help="run this .osim file, SIMM joint file (.jnt, see --msl) or converted MJCF instead of "
        "the family's, with the family's inputs; results go to OUT/<experiment>_<file name>/",
    )
    add_run_options(
        parser, duration=duration, free="unlocked coordinate, repeatable or comma-separated (default: the experiment's)"
    )


def _run(name: str, args: argparse.Namespace) -> int:
    from upexdyn_mj.harness.experiments import load_experiment, load_family

    model_file = None
    if args.model:
        model_file = Path(args.model)
        if not model_file.is_file():
            raise InputError(f"--model {model_file}: no such file")
    return execute(request_of(args, load_experiment(name), load_family(args.family), model_file), args)


def run_emg(args: argparse.Namespace) -> int:
    from upexdyn_mj.harness.experiments import EMG_EXPERIMENTS

    return _run(EMG_EXPERIMENTS[args.joint], args)


def run_reach(args: argparse.Namespace) -> int:
    from upexdyn_mj.harness.experiments import REACH_EXPERIMENT

    return _run(REACH_EXPERIMENT, args)
