"""What every simulation command shares: its run options, and running a request to its results folder."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from upexdyn_mj.cli.options import cache_option, data_options
from upexdyn_mj.errors import InputError

if TYPE_CHECKING:
    from upexdyn_mj.harness.plot_process import PlotProcess
    from upexdyn_mj.harness.run import Request
    from upexdyn_mj.harness.subject import Subject

__all__ = ["add_run_options", "parse_set", "parse_free", "execute"]


def add_run_options(parser: argparse.ArgumentParser, *, duration: str, free: str) -> None:
    """--engine, --set, --free, --duration, --long, --timestep, --paths, --out, --overwrite, --pictures, --video,
    --geometry, the data folders and --cache."""
    parser.add_argument(
        "--engine",
        default="mujoco",
        choices=("mujoco", "opensim"),
        help="mujoco, or the same run in OpenSim 4.6 (slow)",
    )
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="COORD=VALUE",
        help="initial value, repeatable: degrees for rotational coordinates, else the "
        "coordinate's own unit (rad for the coupled wrist coordinates, m); must lie in the "
        "coordinate's range",
    )
    parser.add_argument("--free", action="append", metavar="COORD", help=free)
    parser.add_argument("--duration", type=float, metavar="S", help=duration)
    parser.add_argument(
        "--long",
        action="store_true",
        help="allow a run without controls longer than 60 s simulated, and any run of more than "
        "a million steps (a driven run never goes past its controls)",
    )
    parser.add_argument(
        "--timestep",
        type=float,
        metavar="S",
        help="MuJoCo RK4 step [s] (default: the experiment's; 1 ms without muscles, 0.5 ms for "
        "muscle runs that state none)",
    )
    parser.add_argument(
        "--paths",
        choices=("opensim", "mujoco"),
        help="muscle paths in MuJoCo: opensim (OpenSim 4.6's own paths, computed by the path engine; "
        "exact, slower) or mujoco (the converter's fitted spatial tendons); default: the model's "
        "recorded choice (opensim for conversions by this version, mujoco for older ones)",
    )
    parser.add_argument(
        "--path-evaluation",
        choices=("step", "stage"),
        default="step",
        help="with --paths opensim: compute each path once per RK4 step and carry it over to the "
        "step's other three evaluations (step), or at every evaluation (stage, 3-4 times slower)",
    )
    parser.add_argument("--out", default="results", metavar="DIR", help="results folder")
    parser.add_argument("--overwrite", action="store_true", help="replace the results of an earlier run")
    parser.add_argument(
        "--msl",
        metavar="FILE.msl",
        help="with a SIMM joint file as --model: its muscle file (default: the .msl of the same "
        "stem beside it, else the one its muscle_file line names)",
    )
    parser.add_argument(
        "--pictures",
        action="store_true",
        help="also write start.png and end.png: the model at the run's first and last pose "
        "(made ready while the simulation runs; about 0.75 s more for a short run)",
    )
    parser.add_argument(
        "--video", action="store_true", help="also write run.mp4: the run in real time, 30 frames per simulated second"
    )
    parser.add_argument(
        "--geometry",
        metavar="DIR",
        help="a folder of bone meshes (.vtp, .stl, .obj) to look in before the model's own and "
        "UPEXDYN_GEOMETRY, for start.png, end.png and the video",
    )
    data_options(parser)
    cache_option(parser, "fitted muscle-path conversions")


def parse_set(items: list[str]) -> dict[str, float]:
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


def parse_free(items: list[str] | None) -> tuple[str, ...] | None:
    """``--free a --free b`` and ``--free a,b`` alike; None when not given.

    An empty name (``a,,b``, a trailing comma, ``--free ''``) is refused: it is a slip, not a coordinate.
    """
    if items is None:
        return None
    names = tuple(name.strip() for item in items for name in item.split(","))
    if "" in names:
        given = " ".join(f"--free {item!r}" for item in items)
        raise InputError(f"{given}: an empty coordinate name; give names separated by single commas")
    return names


def execute(request: Request, args: argparse.Namespace, model: Subject | None = None) -> int:
    """Check ``request``, run it and write its results to ``OUT/<label>/``; prints a summary."""
    from upexdyn_mj import interrupts
    from upexdyn_mj.harness.plot_process import PlotProcess

    # the command's own process (it ends itself on a signal, with its children): plot.png is drawn in a child
    # forked now, before any thread starts, which imports matplotlib while this one reads the model and runs
    plotter = PlotProcess() if interrupts.handled() else None
    try:
        return _execute(request, args, model, plotter)
    finally:
        if plotter is not None:
            plotter.close()


def _execute(request: Request, args: argparse.Namespace, model: Subject | None, plotter: PlotProcess | None) -> int:
    from upexdyn_mj.cli.options import writable_folder
    from upexdyn_mj.harness.outcome import refuse_overwrite
    from upexdyn_mj.harness.pictures import Painter
    from upexdyn_mj.harness.plotting import load_matplotlib
    from upexdyn_mj.harness.results import RUN_FILES, write_outputs
    from upexdyn_mj.harness.run import check_request, run
    from upexdyn_mj.harness.subject import read_subject

    out = writable_folder("--out", Path(args.out))
    if request.engine == "mujoco":  # numba's import and the cached callbacks, in a thread while the model is read
        from upexdyn_mj.harness.mujoco_engine import start_loading_callbacks

        start_loading_callbacks(muscles=request.experiment.muscles != "none")
    model = model or read_subject(request.model_path(), msl=request.muscle_file)
    check_request(request, model)
    directory = out / request.label
    refuse_overwrite([directory / name for name in RUN_FILES], args.overwrite)
    painter = Painter(args.geometry)  # a bad --geometry is refused now, not after the run
    drawn = args.pictures or args.video

    def meanwhile() -> None:
        """While the simulations run (they let go of the GIL): matplotlib's import (0.3-0.5 s), unless the
        figure is drawn in its own process, and, if asked for, the model to draw and its GL context, in this
        thread, which draws the pictures after the run."""
        if plotter is None:
            load_matplotlib()
        if drawn:
            painter.prepare(request.model_path(), request.muscle_file)

    outcome = run(
        request, announce=lambda line: print(line, file=sys.stderr, flush=True), model=model, meanwhile=meanwhile
    )
    write_outputs(
        outcome,
        directory,
        overwrite=args.overwrite,
        painter=painter,
        pictures=args.pictures,
        video=args.video,
        plotter=plotter,
    )
    summarise(outcome.metrics, directory)
    return 0


def summarise(metrics: dict, directory: Path) -> None:
    print(
        f"{metrics['experiment']} [{metrics['family']}, {metrics['engine']}]: "
        f"{metrics['sim_time_s']:g} s simulated in {metrics['wall_s']:.3f} s wall -> {directory}"
    )
    if (load := metrics.get("machine_load")) and load["loaded"]:
        print(
            f"  timed on a loaded machine: other processes used {load['others_cores']:.2f} of {load['cores']} "
            "cores on average"
        )
    for engine_note in metrics.get("engine_notes", []):
        print(f"  note: {engine_note}")
    note = metrics.get("opensim_reference", "")
    for name, scores in metrics["scores"].items():
        for key, s in scores.items():
            if s is not None:
                print(
                    f"  {name} vs {key}: RMSE {s['rmse_deg']:.4f} deg, max {s['max_abs_deg']:.4f} deg, "
                    f"final {s['final_mean_deg']:.3f} vs {s['reference_final_mean_deg']:.3f} deg"
                )
            elif key == "opensim" and note.startswith("not run"):
                print(f"  {name} vs {key}: {note}")
            else:
                print(f"  {name} vs {key}: no reference")
        for key, s in metrics.get("opensim_scores", {}).get(name, {}).items():
            print(
                f"  ({name}, {key.replace('_vs_', ' vs ')}: RMSE {s['rmse_deg']:.4f} deg, "
                f"max {s['max_abs_deg']:.4f} deg)"
            )
