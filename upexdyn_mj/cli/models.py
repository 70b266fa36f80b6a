"""``upexdyn-run convert``, ``paths`` and ``muscles``: a model to MJCF, and its checks against OpenSim 4.6."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from upexdyn_mj.cli.options import HELP_FORMAT, writable_folder
from upexdyn_mj.errors import InputError
from upexdyn_mj.harness.outcome import refuse_overwrite

if TYPE_CHECKING:  # the parser imports nothing heavy: MuJoCo comes with the command that needs it
    from converters.mjcf import Conversion

__all__ = ["add_commands"]


def add_commands(commands: argparse._SubParsersAction) -> None:
    _add_convert(commands)
    _add_paths(commands)
    _add_muscles(commands)


def _add_convert(commands: argparse._SubParsersAction) -> None:
    convert = commands.add_parser(
        "convert",
        help="convert an .osim (or SIMM .jnt) model to MJCF",
        formatter_class=HELP_FORMAT,
        description="Convert an OpenSim .osim model (or a SIMM joint file) to MJCF, in seconds: OpenSim's own muscle "
        "paths for the runtime's path engine, and MuJoCo tendons as the writer places them. --fit "
        "also fits those tendons against OpenSim 4.6 (minutes; only plain-MuJoCo runs use them); "
        "--report writes what was converted and how, measured against OpenSim.",
    )
    convert.add_argument("model", help="the .osim file, or a SIMM joint file (.jnt)")
    convert.add_argument(
        "--msl",
        metavar="FILE.msl",
        help="the muscle file of a SIMM joint file (default: the .msl of the same stem beside it, "
        "else the file its muscle_file line names); a SIMM model's paths are not fitted (it "
        "has no OpenSim counterpart) and its --report measures the MJCF against SIMM's own "
        "joint transform",
    )
    convert.add_argument("-o", "--output", required=True, metavar="FILE.xml", help="the MJCF to write")
    convert.add_argument(
        "--report",
        metavar="FILE.json",
        help="also write a conversion report (JSON): kinematics, mass, approximations with their "
        "measured errors, omissions (needs OpenSim 4.6)",
    )
    convert.add_argument("--poses", type=int, default=500, help="random poses of the report's kinematics check")
    convert.add_argument("--seed", type=int, default=0, help="seed of those poses")
    convert.add_argument("--overwrite", action="store_true", help="replace existing output files")
    convert.add_argument(
        "--geometry",
        metavar="DIR",
        help="a folder of bone meshes (.vtp, .stl, .obj) to look in after the model's own folder, "
        "its Geometry/ and ../Geometry, and before UPEXDYN_GEOMETRY; .vtp files are converted "
        "to STL into the cache's meshes/ and the MJCF names them there",
    )
    convert.add_argument(
        "--paths",
        choices=("opensim", "mujoco"),
        help="the muscle paths the MJCF runs by default (recorded as its paths:default text): "
        "opensim (OpenSim's own paths, computed by the runtime's path engine) or mujoco (the "
        "fitted spatial tendons: plain MuJoCo, e.g. for MJX); default: opensim where the model "
        "has muscle paths, else mujoco; the tendons are in the file either way, and a run's "
        "--paths overrides; mujoco implies --fit",
    )
    fitting = convert.add_mutually_exclusive_group()
    fitting.add_argument(
        "--fit",
        action="store_true",
        help="fit the MuJoCo tendons (segments, conditional points, stand-in wraps) against OpenSim "
        "4.6's paths: about 4 s per muscle path (3.5 min for MoBL-ARMS's 50 here)",
    )
    fitting.add_argument("--no-fit", action="store_true", help="the default, kept for older scripts")
    convert.add_argument("--cache", metavar="DIR", help="the cache folder (default: UPEXDYN_CACHE or the user's)")
    convert.set_defaults(handler=run_convert)


def _add_paths(commands: argparse._SubParsersAction) -> None:
    paths = commands.add_parser(
        "paths",
        help="muscle-path fidelity report: MuJoCo vs OpenSim 4.6",
        formatter_class=HELP_FORMAT,
        description="Every muscle's length and moment arms, MuJoCo against OpenSim 4.6, over 1-D sweeps and "
        "random poses (experiments/paths.toml). Writes paths.json, paths.md and plots/.",
    )
    paths.add_argument("model", help="the .osim file")
    paths.add_argument("--out", required=True, metavar="DIR", help="folder for paths.json, paths.md and plots/")
    paths.add_argument("--sweep-points", type=int, help="points per sweep (default: experiments/paths.toml)")
    paths.add_argument("--random-poses", type=int, help="random poses (default: experiments/paths.toml)")
    paths.add_argument("--no-plots", action="store_true", help="write no plots")
    paths.add_argument("--overwrite", action="store_true", help="replace an existing report")
    _conversion_options(paths)
    paths.set_defaults(handler=run_paths)


def _add_muscles(commands: argparse._SubParsersAction) -> None:
    muscles = commands.add_parser(
        "muscles",
        help="muscle check: tendon forces, MuJoCo vs OpenSim 4.6",
        formatter_class=HELP_FORMAT,
        description="Every muscle on a slider in both engines: equilibrium tendon forces over a grid of fibre "
        "lengths and activations, and a 1 s trajectory. Writes muscles.json, muscles.md and a plot.",
    )
    muscles.add_argument("model", help="the .osim file")
    muscles.add_argument("--out", required=True, metavar="DIR", help="folder for muscles.json, muscles.md, a plot")
    muscles.add_argument(
        "--answers", metavar="FILE.json", help="OpenSim answers to reuse if made from this file (else written there)"
    )
    muscles.add_argument("--cache", metavar="DIR", help="folder to keep OpenSim answers in, by model file hash")
    muscles.add_argument("--no-plots", action="store_true", help="write no plot")
    muscles.add_argument("--overwrite", action="store_true", help="replace an existing report")
    muscles.set_defaults(handler=run_muscles)


def _conversion_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--no-fit", action="store_true", help="write paths without OpenSim: no segment choices, no fitted stand-ins"
    )
    parser.add_argument("--cache", metavar="DIR", help="folder to keep OpenSim path samples in (default: none)")
    parser.add_argument("--verbose", action="store_true", help="print each muscle's fit")


def _model_file(args: argparse.Namespace) -> Path:
    """``args.model`` if it is a model file :func:`upexdyn_mj.convert` reads; each command checks it first."""
    from upexdyn_mj.converting import model_file

    return model_file(Path(args.model))


def _conversion(args: argparse.Namespace):
    from converters.readers import is_simm
    from upexdyn_mj.fitting.fit import fit_paths

    cache = Path(args.cache) if args.cache else None
    msl = _muscle_file(args)
    if not args.no_fit and not is_simm(args.model):
        print(
            "fitting muscle paths against OpenSim 4.6 (about a minute per 50 muscles) ...", file=sys.stderr, flush=True
        )
    return fit_paths(
        _model_file(args),
        cache_dir=cache,
        fit=not args.no_fit,
        progress=(lambda line: print(f"  {line}")) if args.verbose else None,
        show_progress=not args.no_fit and not is_simm(args.model),
        msl=msl,
    )


def _at_least(option: str, value: int, least: int) -> None:
    if value < least:
        raise InputError(f"{option} must be at least {least}, got {value}")


def _muscle_file(args: argparse.Namespace) -> Path | None:
    from converters.readers import is_simm

    msl = Path(args.msl) if getattr(args, "msl", None) else None
    if msl is not None and not msl.is_file():
        raise InputError(f"--msl {msl}: no such muscle file")
    if msl is not None and not is_simm(args.model):
        raise InputError(f"--msl {msl}: a muscle file goes with a SIMM joint file (.jnt), not {Path(args.model).name}")
    return msl


def run_convert(args: argparse.Namespace) -> int:
    from converters.mjcf.save import save_mjcf
    from upexdyn_mj.converting import convert
    from upexdyn_mj.staging import staged_files

    out = Path(args.output)
    _model_file(args)
    _muscle_file(args)
    _at_least("--poses", args.poses, 0)
    _at_least("--seed", args.seed, 0)  # numpy's generators take no negative seed
    writable_folder("-o", out.parent)
    if args.report:
        writable_folder("--report", Path(args.report).parent)
    refuse_overwrite([out] + ([Path(args.report)] if args.report else []), args.overwrite)
    from upexdyn_mj.config import geometry_dirs

    geometry_dirs(args.geometry)  # a bad --geometry is refused before the conversion, not after it
    fit = args.fit or (args.paths == "mujoco" and not args.no_fit)  # an explicit --no-fit wins over the implied one
    try:
        conversion = convert(
            args.model,
            fit=fit,
            paths=args.paths,
            msl=args.msl,
            geometry=args.geometry,
            cache=Path(args.cache) if args.cache else None,
            progress=fit,
            announce=lambda line: print(line, file=sys.stderr, flush=True),
        )
    except InputError as error:  # named as the user typed it
        raise InputError(str(error).replace(f"paths={args.paths!r}", f"--paths {args.paths}")) from None
    report_path = Path(args.report) if args.report else None
    # both files written aside, renamed into place together once both are complete
    with staged_files([out] + ([report_path] if report_path else []), overwrite=args.overwrite) as partial:
        save_mjcf(conversion.spec, partial[0])
        if report_path is not None:
            report = _conversion_check(args, partial[0], conversion)
            report["mjcf"] = str(out)
            partial[1].write_text(json.dumps(report, indent=2) + "\n")
    path_fit = conversion.path_fit
    fitted = (
        f"{len(path_fit.muscles)} muscles with choices or fits, OpenSim {path_fit.opensim_s:.0f} s, fitting "
        f"{path_fit.fit_s:.0f} s"
        if path_fit
        else "not fitted: --fit fits them against OpenSim 4.6"
    )
    print(
        f"wrote {out}: {len(conversion.coordinates)} coordinates, {len(conversion.couplings)} couplings, "
        f"{len(conversion.tendons)} tendons ({fitted})"
    )
    if report_path is not None:
        k = report["kinematics"]
        if k["poses"]:
            print(
                f"wrote {report_path}: {k['poses']} poses, max position error {k['max_position_error_mm']:.2e} mm, "
                f"max orientation error {k['max_orientation_error_deg']:.2e} deg"
            )
        else:
            print(f"wrote {report_path}: kinematics {k['note']}")
    return 0


def _conversion_check(args: argparse.Namespace, mjcf: Path, conversion: Conversion) -> dict:
    """The ``--report`` of ``convert``: the MJCF file ``mjcf`` measured against OpenSim 4.6 (or SIMM)."""
    from converters.mjcf.path_fit import PathFit
    from converters.readers import is_simm
    from upexdyn_mj.checks.conversion import conversion_report, muscle_approximations, path_approximations
    from upexdyn_mj.harness.run import MUSCLE_TIMESTEP_S

    model_path, cache = Path(args.model), Path(args.cache) if args.cache else None
    simm = is_simm(model_path)
    if simm:  # no OpenSim counterpart: measured against SIMM's own joint transform
        from upexdyn_mj.checks.simm_conversion import simm_conversion_report

        report = simm_conversion_report(
            model_path,
            mjcf,
            conversion,
            poses=args.poses,
            seed=args.seed,
            msl=Path(args.msl) if getattr(args, "msl", None) else None,
        )
    else:
        report = conversion_report(model_path, mjcf, conversion, poses=args.poses, seed=args.seed)
    fit = conversion.path_fit or PathFit()
    report["path_fit"] = {"poses": fit.poses, "opensim_s": fit.opensim_s, "fit_s": fit.fit_s, "muscles": fit.muscles}
    if simm:  # its "paths" section compares with SIMM's own paths, not OpenSim's
        report["path_fit"]["note"] = "not fitted: a SIMM model has no OpenSim counterpart to fit against"
    elif conversion.path_fit is None:
        report["path_fit"]["note"] = "not fitted (convert --fit fits the MuJoCo tendons against OpenSim 4.6)"
    elif conversion.tendons:
        report["paths"] = path_approximations(model_path, conversion, cache)
    if muscles := muscle_approximations(mjcf, model_path, cache, MUSCLE_TIMESTEP_S, conversion.source):
        report["muscles"] = muscles
    return report


def _refuse_simm(args: argparse.Namespace, command: str) -> None:
    from converters.readers import is_simm

    _model_file(args)
    if is_simm(args.model):
        raise InputError(
            f"{args.model}: 'upexdyn-run {command}' compares with OpenSim 4.6, which cannot read a SIMM "
            "model; 'upexdyn-run convert MODEL.jnt --report FILE.json' measures it against SIMM's own "
            "joint transform"
        )


def run_paths(args: argparse.Namespace) -> int:
    from converters.osim import read_osim
    from upexdyn_mj.checks.paths import PATH_REPORT_FILES, path_report, write_path_report
    from upexdyn_mj.staging import staged_folder

    _refuse_simm(args, "paths")
    if args.sweep_points is not None:
        _at_least("--sweep-points", args.sweep_points, 2)  # a sweep's ends
    if args.random_poses is not None:
        _at_least("--random-poses", args.random_poses, 1)  # the report's random-pose figures need one
    out = writable_folder("--out", Path(args.out))
    refuse_overwrite([out / name for name in PATH_REPORT_FILES], args.overwrite)
    with staged_folder(out, PATH_REPORT_FILES, overwrite=args.overwrite) as work:  # into place when complete
        conversion, _ = _conversion(args)
        report, arrays = path_report(
            Path(args.model),
            read_osim(args.model),
            conversion,
            cache_dir=Path(args.cache) if args.cache else None,
            sweep_points=args.sweep_points,
            random_poses=args.random_poses,
        )
        write_path_report(report, arrays, work, plots=not args.no_plots)
    s = report["summary"]
    print(
        f"wrote {out}/paths.json, paths.md: length RMS median {s['length_rms_median_mm']:.3f} mm "
        f"(worst {s['length_rms_worst_mm']:.2f}), moment arm RMS median {s['moment_arm_rms_median_mm']:.3f} mm "
        f"(worst {s['moment_arm_rms_worst_mm']:.2f}); {s['muscles_length_rms_over_1mm']} muscles and "
        f"{s['pairs_moment_arm_rms_over_1mm']} pairs over 1 mm"
    )
    return 0


def run_muscles(args: argparse.Namespace) -> int:
    from converters.osim import read_osim
    from upexdyn_mj.checks.muscles import (
        MUSCLE_CHECK_FILES,
        cached_answers_path,
        load_answers,
        muscle_check,
        opensim_answers,
        save_answers,
        write_muscle_check,
    )
    from upexdyn_mj.staging import staged_folder

    _refuse_simm(args, "muscles")
    out, model_path = writable_folder("--out", Path(args.out)), _model_file(args)
    refuse_overwrite([out / name for name in MUSCLE_CHECK_FILES], args.overwrite)
    model = read_osim(model_path)
    stored = Path(args.answers) if args.answers else None
    if stored is None and args.cache:
        stored = cached_answers_path(Path(args.cache), model_path)
    answers = load_answers(stored, model_path) if stored else None
    if answers is None:
        print("running the muscle bench in OpenSim 4.6 (minutes) ...", file=sys.stderr, flush=True)
        answers = opensim_answers(model_path, model)
        if stored:
            save_answers(answers, stored, overwrite=True)
    report, arrays = muscle_check(model, answers)
    with staged_folder(out, MUSCLE_CHECK_FILES, overwrite=args.overwrite) as work:  # into place when complete
        write_muscle_check(report, arrays, work, plots=not args.no_plots)
    s = report["summary"]
    print(
        f"wrote {out}/muscles.json, muscles.md: static worst {s['static_max_pct']:.4f} % of max isometric "
        f"force (goal {s['goals']['static_max_pct']}), dynamic RMS worst {s['dynamic_rms_worst_pct']:.3f} % "
        f"(goal {s['goals']['dynamic_rms_pct']}), median {s['dynamic_rms_median_pct']:.4f} %"
    )
    return 0
