"""``upexdyn-run``: run benchmark simulations and convert models."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from converters.errors import ConversionError
from upexdyn_mj.data import REPO, DataNotFound
from upexdyn_mj.experiment import JOINT_EXPERIMENTS, experiment_name, load_experiment, load_family

__all__ = ["main"]

DEMO_MODEL = REPO / "assets" / "osim" / "demo_arm.osim"


def _parse_set(items: list[str]) -> dict[str, float]:
    values = {}
    for item in items:
        name, sep, value = item.partition("=")
        try:
            values[name.strip()] = float(value)
        except ValueError:
            sep = ""
        if not sep or not name.strip():
            raise SystemExit(f"--set expects COORD=VALUE (degrees, or the coordinate's own unit), got {item!r}")
    return values


def _data_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--release", help="folder 'MoBL-ARMS Upper Extremity Model' (else $UPEXDYN_RELEASE)")
    parser.add_argument(
        "--tutorial33", help="folder holding ModelFiles/ of the 2014 tutorial (else $UPEXDYN_TUTORIAL33)"
    )


def _gravity(args: argparse.Namespace) -> int:
    from upexdyn_mj.runner import Request, run, write_outputs

    experiment = load_experiment(experiment_name(args.joint, args.muscles))
    model_file = None
    family = load_family(args.family)
    if args.model == "demo":
        if args.muscles != "none":
            raise KeyError("the demo arm's muscles apply no force: --model demo runs with --muscles none only")
        family = load_family("demo")
        experiment = experiment.for_family(family)
    elif args.model:
        model_file = Path(args.model)
    request = Request(
        experiment=experiment, family=family, engine=args.engine, set_values=_parse_set(args.set),
        free=tuple(c for c in args.free.split(",") if c) if args.free else None,
        duration_s=args.duration, model_file=model_file, release=args.release, tutorial33=args.tutorial33,
        timestep_s=args.timestep,
    )
    outcome = run(request)
    directory = write_outputs(outcome, Path(args.out) / request.label, overwrite=args.overwrite)
    _summarise(outcome.metrics, directory)
    return 0


def _summarise(metrics: dict, directory: Path) -> None:
    print(f"{metrics['experiment']} [{metrics['family']}, {metrics['engine']}]: "
          f"{metrics['sim_time_s']:g} s simulated in {metrics['wall_s']:.3f} s wall -> {directory}")
    for name, scores in metrics["scores"].items():
        for key, s in scores.items():
            if s is None:
                print(f"  {name} vs {key}: no reference")
            else:
                print(f"  {name} vs {key}: RMSE {s['rmse_deg']:.4f} deg, max {s['max_abs_deg']:.4f} deg, "
                      f"final {s['final_mean_deg']:.3f} vs {s['reference_final_mean_deg']:.3f} deg")


def _refuse_overwrite(targets: list[Path], overwrite: bool) -> None:
    for target in targets:
        if target.exists() and not overwrite:
            raise FileExistsError(f"{target} exists; pass --overwrite to replace it")


def _conversion(args: argparse.Namespace):  # noqa: ANN202 (Conversion, PathFit)
    from upexdyn_mj.path_conversion import convert_with_reference

    cache = Path(args.cache) if args.cache else None
    return convert_with_reference(Path(args.model), cache_dir=cache, fit=not args.no_fit,
                                  progress=(lambda line: print(f"  {line}")) if args.verbose else None)


def _convert(args: argparse.Namespace) -> int:
    from upexdyn_mj.mjcf_file import save_mjcf

    out = Path(args.output)
    _refuse_overwrite([out] + ([Path(args.report)] if args.report else []), args.overwrite)
    conversion, fit = _conversion(args)
    save_mjcf(conversion.spec, out)
    print(f"wrote {out}: {len(conversion.coordinates)} coordinates, {len(conversion.couplings)} couplings, "
          f"{len(conversion.tendons)} tendons ({len(fit.muscles)} muscles with choices or fits, "
          f"OpenSim {fit.opensim_s:.0f} s, fitting {fit.fit_s:.0f} s)")
    if args.report:
        from upexdyn_mj.conversion_report import conversion_report

        report = conversion_report(Path(args.model), out, conversion, poses=args.poses, seed=args.seed)
        report["path_fit"] = {"poses": fit.poses, "opensim_s": fit.opensim_s, "fit_s": fit.fit_s,
                              "muscles": fit.muscles}
        if conversion.tendons:
            report["paths"] = _path_approximations(args, conversion)
        if mujoco_muscles := _muscle_approximations(out, Path(args.model), Path(args.cache) if args.cache else None):
            report["muscles"] = mujoco_muscles
        Path(args.report).write_text(json.dumps(report, indent=2) + "\n")
        k = report["kinematics"]
        print(f"wrote {args.report}: {k['poses']} poses, max position error {k['max_position_error_mm']:.2e} mm, "
              f"max orientation error {k['max_orientation_error_deg']:.2e} deg")
    return 0


def _path_approximations(args: argparse.Namespace, conversion) -> dict:  # noqa: ANN001
    """Each path's approximations with their measured effect (a short path check: 10-point sweeps, 100 poses)."""
    from converters.osim import read_osim
    from upexdyn_mj.path_report import path_report

    report, _ = path_report(Path(args.model), read_osim(args.model), conversion,
                            cache_dir=Path(args.cache) if args.cache else None, sweep_points=10, random_poses=100)
    muscles = {}
    for name, m in report["muscles"].items():
        if not m["causes"]:
            continue
        worst = max(m["coordinates"].items(), key=lambda kv: kv[1]["moment_arm_rms_mm"], default=(None, {}))
        muscles[name] = {"approximations": m["causes"], "length_rms_mm": m["length_rms_mm"],
                         "length_max_mm": m["length_max_mm"], "worst_moment_arm": worst[0],
                         "moment_arm_rms_mm": worst[1].get("moment_arm_rms_mm"),
                         "invalid_reference_poses": m["invalid_reference_poses"]}
    return {"check": "upexdyn-run paths for the full report", "poses": report["poses"],
            "summary": report["summary"], "muscles": muscles}


def _muscle_approximations(mjcf: Path, model_path: Path, cache: Path | None) -> dict | None:
    """The muscles the runtime relaxes at the muscle runs' step, with their measured force errors when
    OpenSim's muscle-check answers for ``model_path`` are at hand (``cache`` or the committed ones)."""
    import mujoco

    from converters.osim import read_osim
    from upexdyn_mj.muscle_callbacks import muscle_table, relaxation_steps
    from upexdyn_mj.muscle_check import cached_answers_path, load_answers, muscle_check
    from upexdyn_mj.runner import MUSCLE_TIMESTEP_S, REFERENCES

    model = mujoco.MjModel.from_xml_path(str(mjcf))
    table = muscle_table(model)
    if not np.any(table.rows[:, 0]):
        return None
    steps = relaxation_steps(table, MUSCLE_TIMESTEP_S)
    relaxed = [model.actuator(i).name for i in range(model.nu) if steps[i] > 0]
    section = {"timestep_s": MUSCLE_TIMESTEP_S, "integrator": "RK4", "relaxed_fibers": relaxed,
               "approximation": "stiff fibres are taken at their backward-Euler point "
                                "(muscle_callbacks._relaxed_fiber)",
               "check": "upexdyn-run muscles MODEL --out DIR measures every muscle's force error against OpenSim 4.6"}
    stored = [cached_answers_path(cache, model_path)] if cache else []
    stored += sorted(REFERENCES.glob("*/muscle_check.json"))
    answers = next((a for a in (load_answers(p, model_path) for p in stored) if a is not None), None)
    if answers is None:
        section["measured"] = "not measured: no OpenSim answers for this file (upexdyn-run muscles ... --cache DIR)"
        return section
    report, _ = muscle_check(read_osim(model_path), answers)
    section["measured"] = {"summary": report["summary"],
                           "relaxed_muscles": {n: {k: report["muscles"][n][k] for k in
                                                   ("static_max_pct", "dynamic_rms_pct", "dynamic_max_pct")}
                                               for n in relaxed}}
    return section


def _paths(args: argparse.Namespace) -> int:
    from converters.osim import read_osim
    from upexdyn_mj.path_report import path_report, write_path_report

    out = Path(args.out)
    _refuse_overwrite([out / "paths.json", out / "paths.md"], args.overwrite)
    conversion, _ = _conversion(args)
    report, arrays = path_report(Path(args.model), read_osim(args.model), conversion,
                                 cache_dir=Path(args.cache) if args.cache else None,
                                 sweep_points=args.sweep_points, random_poses=args.random_poses)
    write_path_report(report, arrays, out, plots=not args.no_plots, overwrite=args.overwrite)
    s = report["summary"]
    print(f"wrote {out}/paths.json, paths.md: length RMS median {s['length_rms_median_mm']:.3f} mm "
          f"(worst {s['length_rms_worst_mm']:.2f}), moment arm RMS median {s['moment_arm_rms_median_mm']:.3f} mm "
          f"(worst {s['moment_arm_rms_worst_mm']:.2f}); {s['muscles_length_rms_over_1mm']} muscles and "
          f"{s['pairs_moment_arm_rms_over_1mm']} pairs over 1 mm")
    return 0


def _muscles(args: argparse.Namespace) -> int:
    from converters.osim import read_osim
    from upexdyn_mj.muscle_check import (
        cached_answers_path,
        load_answers,
        muscle_check,
        opensim_answers,
        save_answers,
        write_muscle_check,
    )

    out, model_path = Path(args.out), Path(args.model)
    _refuse_overwrite([out / "muscles.json", out / "muscles.md"], args.overwrite)
    model = read_osim(model_path)
    stored = Path(args.answers) if args.answers else None
    if stored is None and args.cache:
        stored = cached_answers_path(Path(args.cache), model_path)
    answers = load_answers(stored, model_path) if stored else None
    if answers is None:
        print("running the muscle bench in OpenSim 4.6 (minutes) ...", flush=True)
        answers = opensim_answers(model_path, model)
        if stored:
            save_answers(answers, stored, overwrite=True)
    report, arrays = muscle_check(model, answers)
    write_muscle_check(report, arrays, out, plots=not args.no_plots, overwrite=args.overwrite)
    s = report["summary"]
    print(f"wrote {out}/muscles.json, muscles.md: static worst {s['static_max_pct']:.4f} % of max isometric "
          f"force (goal {s['goals']['static_max_pct']}), dynamic RMS worst {s['dynamic_rms_worst_pct']:.3f} % "
          f"(goal {s['goals']['dynamic_rms_pct']}), median {s['dynamic_rms_median_pct']:.4f} %")
    return 0


def _conversion_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--no-fit", action="store_true",
                        help="write paths without OpenSim: no segment choices, no fitted stand-ins")
    parser.add_argument("--cache", help="directory to cache OpenSim path samples in")
    parser.add_argument("--verbose", action="store_true", help="print each muscle's fit")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="upexdyn-run", description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True)
    gravity = commands.add_parser("gravity", help="modules 1-3: gravity-driven simulations")
    gravity.add_argument("--joint", choices=sorted(JOINT_EXPERIMENTS), required=True)
    gravity.add_argument("--family", default="ms41", choices=["ms41", "ms33", "millard41", "schutte2014"])
    gravity.add_argument("--engine", default="mujoco", choices=["mujoco", "opensim"])
    gravity.add_argument("--muscles", default="none", choices=["none", "passive", "identical"],
                         help="none: module 1; passive: module 2 (all muscles, excitation 0); identical: module 3")
    gravity.add_argument("--set", action="append", default=[], metavar="COORD=VALUE",
                         help="initial value: degrees for rotational coordinates, else the coordinate's unit")
    gravity.add_argument("--free", help="comma-separated unlocked coordinates (default: the experiment's)")
    gravity.add_argument("--duration", type=float, help="simulated time [s]")
    gravity.add_argument("--model", help="an .osim file, or 'demo' for the demo arm")
    gravity.add_argument("--timestep", type=float,
                         help="MuJoCo timestep [s] (default: 1 ms; with muscles the experiment's, else 0.5 ms)")
    gravity.add_argument("--out", default="results")
    gravity.add_argument("--overwrite", action="store_true")
    _data_options(gravity)
    gravity.set_defaults(handler=_gravity)
    convert = commands.add_parser("convert", help="convert an .osim model to MJCF")
    convert.add_argument("model")
    convert.add_argument("-o", "--output", required=True)
    convert.add_argument("--report", help="write a conversion report (JSON) comparing with OpenSim 4.6")
    convert.add_argument("--poses", type=int, default=500)
    convert.add_argument("--seed", type=int, default=0)
    convert.add_argument("--overwrite", action="store_true")
    _conversion_options(convert)
    convert.set_defaults(handler=_convert)
    paths = commands.add_parser("paths", help="muscle-path fidelity report: MuJoCo vs OpenSim 4.6")
    paths.add_argument("model")
    paths.add_argument("--out", required=True, help="directory for paths.json, paths.md and plots/")
    paths.add_argument("--sweep-points", type=int, help="points per sweep (default: experiments/paths.toml)")
    paths.add_argument("--random-poses", type=int, help="random poses (default: experiments/paths.toml)")
    paths.add_argument("--no-plots", action="store_true")
    paths.add_argument("--overwrite", action="store_true")
    _conversion_options(paths)
    paths.set_defaults(handler=_paths)
    muscles = commands.add_parser("muscles", help="muscle check: tendon forces, MuJoCo vs OpenSim 4.6")
    muscles.add_argument("model")
    muscles.add_argument("--out", required=True, help="directory for muscles.json, muscles.md and a plot")
    muscles.add_argument("--answers", help="OpenSim answers to reuse if made from this file (else written there)")
    muscles.add_argument("--cache", help="directory to keep OpenSim answers in, by model file hash")
    muscles.add_argument("--no-plots", action="store_true")
    muscles.add_argument("--overwrite", action="store_true")
    muscles.set_defaults(handler=_muscles)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.handler(args)
    except (DataNotFound, ConversionError, KeyError, FileExistsError) as exc:
        message = exc.args[0] if isinstance(exc, KeyError) and exc.args else str(exc)
        print(f"upexdyn-run: error: {message}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
