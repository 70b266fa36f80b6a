"""``upexdyn-run view``: a model in MuJoCo's interactive viewer, with the runtime installed."""

from __future__ import annotations

import argparse
from pathlib import Path

from upexdyn_mj.cli.options import HELP_FORMAT
from upexdyn_mj.errors import InputError

__all__ = ["add_command", "run_view"]


def add_command(commands: argparse._SubParsersAction) -> None:
    view = commands.add_parser(
        "view", help="open a model in MuJoCo's interactive viewer", formatter_class=HELP_FORMAT,
        description="Open an .osim file (converted on the fly, bone meshes where found) or a converted MJCF in "
                    "MuJoCo's viewer, its restraints and muscles running (excitations from the viewer's control "
                    "panel). Needs a display; without one, a run's --video or the report's pictures show the model.")
    view.add_argument("model", help="an .osim file, a SIMM joint file (.jnt), a converted MJCF, or 'demo'")
    view.add_argument("--msl", metavar="FILE.msl", help="a SIMM joint file's muscle file (default: the one beside it)")
    view.add_argument("--geometry", metavar="DIR", help="a folder of bone meshes to look in first")
    view.add_argument("--paths", choices=("opensim", "mujoco"),
                      help="muscle paths (default: the model's recorded choice)")
    view.set_defaults(handler=run_view)


def run_view(args: argparse.Namespace) -> int:
    from upexdyn_mj.pictures.gl import has_display

    if not has_display():
        raise InputError("no display to open the viewer on (DISPLAY and WAYLAND_DISPLAY are unset); on this "
                         "machine use a run's --video, or the start and end pictures of a run or the report")
    import mujoco
    import mujoco.viewer

    from upexdyn_mj.config import demo_model
    from upexdyn_mj.harness.pictures import viewable_model
    from upexdyn_mj.runtime.install import equilibrate, installed

    path = demo_model() if args.model == "demo" else Path(args.model)
    model = viewable_model(path, args.geometry, msl=Path(args.msl) if args.msl else None)
    data = mujoco.MjData(model)
    with installed(model, data, paths=args.paths):
        equilibrate(model, data)
        mujoco.viewer.launch(model, data)
    return 0
