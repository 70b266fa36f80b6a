"""``upexdyn-run forward``: any model driven by any controls, from its default pose or a states file."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from upexdyn_mj.cli.options import HELP_FORMAT
from upexdyn_mj.cli.runs import add_run_options, execute, parse_free, parse_set
from upexdyn_mj.errors import InputError

__all__ = ["add_command"]


def add_command(commands: argparse._SubParsersAction) -> None:
    forward = commands.add_parser(
        "forward",
        help="a forward simulation of any model driven by a controls file",
        formatter_class=HELP_FORMAT,
        description="Drive an .osim model (its muscle paths fitted against OpenSim 4.6 once, cached) or a "
        "converted MJCF with OpenSim controls (.sto/.mot, a column per actuator, or ControlSet XML), "
        "from the model's default pose, --set values and/or a states file. Coordinates locked in the "
        "file stay locked unless --free names them. Writes trajectory.csv, metrics.json, plot.png and "
        "states.sto (OpenSim state names) to OUT/forward_<model file name>/; --engine opensim runs "
        "the same inputs in OpenSim 4.6, --compare scores a MuJoCo run against it.",
    )
    forward.add_argument(
        "--model",
        required=True,
        metavar="FILE",
        help="an .osim file, a SIMM joint file (.jnt; see --msl) or a converted MJCF",
    )
    forward.add_argument(
        "--controls", required=True, metavar="FILE", help="controls: a storage file (.sto/.mot) or a ControlSet XML"
    )
    forward.add_argument(
        "--states",
        metavar="FILE",
        help="initial states (.sto): coordinate values and speeds, activations and fibre lengths, "
        "OpenSim 4 paths or 3.x names; what it leaves out is equilibrated",
    )
    forward.add_argument(
        "--start",
        type=float,
        metavar="S",
        help="start time [s] (default: the states file's first row, else 0); a states file must have a row there",
    )
    forward.add_argument(
        "--compare",
        action="store_true",
        help="also run OpenSim 4.6 on the same inputs and score the MuJoCo run against it",
    )
    add_run_options(
        forward,
        duration="simulated time [s] (default: to the end of the controls)",
        free="unlocked coordinate, repeatable or comma-separated (default: every independent "
        "coordinate the file does not lock)",
    )
    forward.set_defaults(handler=run_forward)


def run_forward(args: argparse.Namespace) -> int:
    from upexdyn_mj.harness.controls import read_controls
    from upexdyn_mj.harness.experiments import Experiment, Family
    from upexdyn_mj.harness.run import Request
    from upexdyn_mj.harness.storage import read_storage
    from upexdyn_mj.harness.subject import read_subject

    model_file, controls_file = Path(args.model), Path(args.controls)
    states_file = Path(args.states) if args.states else None
    for option, path in (("--model", model_file), ("--controls", controls_file), ("--states", states_file)):
        if path is not None and not path.is_file():
            raise InputError(f"{option} {path}: no such file")
    muscle_file = Path(args.msl) if args.msl else None
    if muscle_file is not None and not muscle_file.is_file():
        raise InputError(f"--msl {muscle_file}: no such file")
    model = read_subject(model_file, msl=muscle_file)
    start = args.start
    if start is not None and not (math.isfinite(start) and start >= 0):
        raise InputError(f"--start must be a time >= 0 s, got {start}")
    if start is None and states_file is not None:
        rows = read_storage(states_file).time_s
        if not len(rows):
            raise InputError(f"--states {states_file}: no rows")
        start = float(rows[0])
    if start is None:
        start = 0.0
    duration = args.duration
    if duration is None:
        duration = read_controls(controls_file).span_s[1] - start
        if duration <= 0:
            raise InputError(
                f"--controls {controls_file}: the controls end before the start ({start:g} s); give --duration"
            )
    free = parse_free(args.free)
    if free is None:
        free = tuple(n for n in model.independent if not model.coordinates[n].locked)
    pose = {n: model.coordinates[n].display(model.coordinates[n].default_value) for n in model.independent}
    experiment = Experiment(
        name="forward",
        module=0,
        description=f"{model_file.name} driven by {controls_file.name}",
        model="",
        free=free,
        pose=pose,
        duration_s=duration,
        muscles="driven",
        published="",
        source=controls_file,
        initial_activation=None,
        start_s=start,
    )
    family = Family("user", "repo", ".", "", False, {})
    request = Request(
        experiment=experiment,
        family=family,
        engine=args.engine,
        set_values=parse_set(args.set),
        model_file=model_file,
        release=args.release,
        tutorial33=args.tutorial33,
        timestep_s=args.timestep,
        cache=Path(args.cache) if args.cache else None,
        controls_file=controls_file,
        states_file=states_file,
        start_s=start,
        compare=args.compare,
        paths=args.paths,
        path_evaluation=args.path_evaluation,
        muscle_file=muscle_file,
        duration_s=args.duration,
        long=args.long,
    )
    return execute(request, args, model)
