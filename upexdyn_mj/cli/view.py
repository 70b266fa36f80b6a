"""``upexdyn-run view``: a model in MuJoCo's interactive viewer, with the runtime installed."""

from __future__ import annotations

import argparse
from pathlib import Path

from upexdyn_mj.cli.options import HELP_FORMAT
from upexdyn_mj.errors import InputError

__all__ = ["add_command", "run_view"]


def add_command(commands: argparse._SubParsersAction) -> None:
    view = commands.add_parser(
        "view",
        help="open a model in MuJoCo's interactive viewer",
        formatter_class=HELP_FORMAT,
        description="Open an .osim file (converted on the fly, bone meshes where found) or a converted MJCF in "
        "MuJoCo's viewer, its restraints and muscles running (excitations from the viewer's control "
        "panel). Needs a display; without one, a run's --video or the report's pictures show the model.",
    )
    view.add_argument("model", help="an .osim file, a SIMM joint file (.jnt), a converted MJCF, or 'demo'")
    view.add_argument("--msl", metavar="FILE.msl", help="a SIMM joint file's muscle file (default: the one beside it)")
    view.add_argument("--geometry", metavar="DIR", help="a folder of bone meshes to look in first")
    view.add_argument(
        "--paths", choices=("opensim", "mujoco"), help="muscle paths (default: the model's recorded choice)"
    )
    view.set_defaults(handler=run_view)


_VIEWABLE = (".osim", ".jnt", ".xml")


def check_view_inputs(args: argparse.Namespace) -> None:
    """The model, --msl and --geometry of ``view``, checked before the display is looked for."""
    from upexdyn_mj.config import geometry_dirs

    if args.model != "demo":
        path = Path(args.model)
        if not path.is_file():
            raise InputError(f"{path}: no such model file")
        if path.suffix.lower() not in _VIEWABLE:
            raise InputError(
                f"{path}: unknown model file type {path.suffix!r} (valid: {', '.join(_VIEWABLE)}, or 'demo')"
            )
    if args.msl:
        if not Path(args.msl).is_file():
            raise InputError(f"--msl {args.msl}: no such muscle file")
        if not str(args.model).lower().endswith(".jnt"):
            raise InputError(f"--msl {args.msl}: a muscle file goes with a SIMM joint file (.jnt), not {args.model}")
    geometry_dirs(args.geometry)


def run_view(args: argparse.Namespace) -> int:
    from upexdyn_mj.pictures.gl import has_display

    check_view_inputs(args)
    if not has_display():
        raise InputError(
            "no display to open the viewer on (DISPLAY and WAYLAND_DISPLAY are unset); on this "
            "machine use a run's --video, or the start and end pictures of a run or the report"
        )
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
