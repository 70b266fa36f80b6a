"""``upexdyn-run gravity``: modules 1-3, gravity-driven simulations of one joint."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from upexdyn_mj.cli.options import HELP_FORMAT, cache_option, data_options, writable_folder
from upexdyn_mj.errors import InputError

__all__ = ["add_command"]

_FAMILIES = ("ms41", "ms33", "millard41", "schutte2014")  # experiments/families.toml, less the demo arm


def add_command(commands: argparse._SubParsersAction) -> None:
    gravity = commands.add_parser(
        "gravity", help="modules 1-3: gravity-driven simulation of one joint", formatter_class=HELP_FORMAT,
        description="A gravity-driven simulation of one joint from rest, all other coordinates locked "
                    "(BENCHMARK.md, modules 1-3), scored against the published CompareResults and OpenSim 4.6. "
                    "Writes trajectory.csv, metrics.json and plot.png to OUT/<experiment>_<family or model>/.")
    gravity.add_argument("--joint", choices=("shoulder", "elbow", "wrist"), required=True,
                         help="the free joint")
    gravity.add_argument("--family", default="ms41", choices=_FAMILIES, help="model family (BENCHMARK.md)")
    gravity.add_argument("--muscles", default="none", choices=("none", "passive", "identical"),
                         help="none: module 1 (no muscles); passive: module 2 (all 50 muscles, excitation 0); "
                              "identical: module 3 (the 47 muscles SIMM and OpenSim share)")
    gravity.add_argument("--engine", default="mujoco", choices=("mujoco", "opensim"),
                         help="mujoco, or the same experiment in OpenSim 4.6 (slow)")
    gravity.add_argument("--model", metavar="demo|FILE.osim",
                         help="run this model instead of the family's: 'demo' for the committed demo arm, or an "
                              ".osim file; results go to OUT/<experiment>_<file name>/")
    gravity.add_argument("--set", action="append", default=[], metavar="COORD=VALUE",
                         help="initial value, repeatable: degrees for rotational coordinates, else the "
                              "coordinate's own unit (rad for the coupled wrist coordinates, m); must lie in the "
                              "coordinate's range")
    gravity.add_argument("--free", metavar="C1,C2",
                         help="comma-separated unlocked coordinates (default: the experiment's)")
    gravity.add_argument("--duration", type=float, metavar="S",
                         help="simulated time [s] (default: the experiment's, 5)")
    gravity.add_argument("--timestep", type=float, metavar="S",
                         help="MuJoCo RK4 step [s] (default: the experiment's; 1 ms without muscles, 0.5 ms for "
                              "muscle runs that state none)")
    gravity.add_argument("--out", default="results", metavar="DIR", help="results folder")
    gravity.add_argument("--overwrite", action="store_true", help="replace the results of an earlier run")
    data_options(gravity)
    cache_option(gravity, "fitted muscle-path conversions")
    gravity.set_defaults(handler=run_gravity)


def _parse_set(items: list[str]) -> dict[str, float]:
    values = {}
    for item in items:
        name, sep, value = item.partition("=")
        try:
            number = float(value)
        except ValueError:
            sep = ""
        if not sep or not name.strip():
            raise InputError(f"--set expects COORD=VALUE (degrees, or the coordinate's own unit), got {item!r}")
        values[name.strip()] = number
    return values


def run_gravity(args: argparse.Namespace) -> int:
    from converters.osim import read_osim
    from upexdyn_mj.harness.experiments import experiment_name, load_experiment, load_family
    from upexdyn_mj.harness.outcome import OUTPUT_FILES, refuse_overwrite
    from upexdyn_mj.harness.plotting import load_matplotlib
    from upexdyn_mj.harness.results import write_outputs
    from upexdyn_mj.harness.run import Request, check_request, run

    out = writable_folder("--out", Path(args.out))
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
    request = Request(
        experiment=experiment, family=family, engine=args.engine, set_values=_parse_set(args.set),
        free=tuple(c for c in args.free.split(",") if c) if args.free is not None else None,
        duration_s=args.duration, model_file=model_file, release=args.release, tutorial33=args.tutorial33,
        timestep_s=args.timestep, cache=Path(args.cache) if args.cache else None,
    )
    model = read_osim(request.model_path())
    check_request(request, model)
    directory = out / request.label
    refuse_overwrite([directory / name for name in OUTPUT_FILES], args.overwrite)
    # matplotlib (0.25 s) is imported while the simulations run: they let go of the GIL
    outcome = run(request, announce=lambda line: print(line, file=sys.stderr, flush=True), model=model,
                  meanwhile=load_matplotlib)
    write_outputs(outcome, directory, overwrite=args.overwrite)
    _summarise(outcome.metrics, directory)
    return 0


def _summarise(metrics: dict, directory: Path) -> None:
    print(f"{metrics['experiment']} [{metrics['family']}, {metrics['engine']}]: "
          f"{metrics['sim_time_s']:g} s simulated in {metrics['wall_s']:.3f} s wall -> {directory}")
    note = metrics.get("opensim_reference", "")
    for name, scores in metrics["scores"].items():
        for key, s in scores.items():
            if s is not None:
                print(f"  {name} vs {key}: RMSE {s['rmse_deg']:.4f} deg, max {s['max_abs_deg']:.4f} deg, "
                      f"final {s['final_mean_deg']:.3f} vs {s['reference_final_mean_deg']:.3f} deg")
            elif key == "opensim" and note.startswith("not run"):
                print(f"  {name} vs {key}: {note}")
            else:
                print(f"  {name} vs {key}: no reference")
