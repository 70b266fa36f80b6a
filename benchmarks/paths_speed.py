"""Muscle-path benchmark: conversion time, MJCF compile time, and path evaluation MuJoCo vs OpenSim 4.6.

For each family's module 6/7 model (all muscles), prints:

- ``convert_s``: wall time of :func:`~upexdyn_mj.fitting.fit.fit_paths` on the whole
  model, reading, OpenSim sampling (a fresh cache directory, so nothing is reused) and fitting included;
  goal 5 min;
- ``compile_s``: ``mujoco.MjModel.from_xml_path`` of the saved MJCF, best of 5; goal 1 s;
- ``mujoco_s`` / ``opensim_s``: lengths and moment arms of every muscle at the same 200 random poses,
  MuJoCo (:func:`upexdyn_mj.fitting.mujoco_paths.path_samples`, every muscle and independent coordinate, on the
  compiled model) and OpenSim 4.6 (:func:`upexdyn_mj.opensim_engine.paths.path_samples`, ``computeMomentArm`` for
  every crossed pair, model loading included), and their ratio, also without OpenSim's model loading (the
  time of a one-pose call taken off).

Families whose data are missing are skipped with a message (the data are found through
``UPEXDYN_RELEASE`` / ``UPEXDYN_TUTORIAL33``, which ``make benchmark`` exports).
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import mujoco

from converters.errors import ConversionError
from converters.mjcf.save import save_mjcf
from upexdyn_mj import opensim_engine
from upexdyn_mj.config import DataNotFound
from upexdyn_mj.fitting import mujoco_paths
from upexdyn_mj.fitting.fit import fit_paths
from upexdyn_mj.fitting.poses import random_poses
from upexdyn_mj.harness.experiments import load_family
from upexdyn_mj.runtime.model_info import describe

FAMILIES = ("ms41", "schutte2014")
N_POSES = 200
SEED = 0
CONVERT_GOAL_S = 300.0
COMPILE_GOAL_S = 1.0


def _model_file(family: str) -> Path | None:
    try:
        path = load_family(family).model_path("module6_7")
    except DataNotFound as exc:
        print(f"{family:12} skipped: {str(exc).splitlines()[0]}")
        return None
    if not path.is_file():
        print(f"{family:12} skipped: {path} not found")
        return None
    return path


def measure(osim_path: Path, work: Path) -> dict[str, float | int]:
    start = time.perf_counter()
    conversion, fit = fit_paths(osim_path, cache_dir=work / "cache")
    convert_s = time.perf_counter() - start
    xml = save_mjcf(conversion.spec, work / "model.xml")
    compile_s = min(_timed(lambda: mujoco.MjModel.from_xml_path(str(xml))) for _ in range(5))
    mj_model = mujoco.MjModel.from_xml_path(str(xml))
    info = describe(mujoco.MjSpec.from_file(str(xml)))
    poses = random_poses(osim_path, N_POSES, SEED)
    start = time.perf_counter()
    reference = opensim_engine.path_samples(osim_path, poses)  # no cache: OpenSim computes every pose
    opensim_s = time.perf_counter() - start
    opensim_load_s = _timed(lambda: opensim_engine.path_samples(osim_path, poses[:1]))
    start = time.perf_counter()
    mujoco_paths.sample_tendons(mj_model, info, poses, reference.muscles, reference.coordinates)
    mujoco_s = time.perf_counter() - start
    return {
        "muscles": len(conversion.tendons),
        "convert_s": convert_s,
        "opensim_fit_s": fit.opensim_s,
        "fit_s": fit.fit_s,
        "compile_s": compile_s,
        "mujoco_s": mujoco_s,
        "opensim_s": opensim_s,
        "opensim_load_s": opensim_load_s,
    }


def _timed(call) -> float:
    start = time.perf_counter()
    call()
    return time.perf_counter() - start


def main() -> None:
    import opensim  # noqa: F401 (import time is not the benchmark's)

    print(
        f"{'family':12} {'muscles':>7} {'convert_s':>9} {'(opensim':>9} {'fit)':>7} {'compile_s':>9} "
        f"{'mujoco_s':>9} {'opensim_s':>9} {'ratio':>7} {'ratio_no_load':>13}"
    )
    for family in FAMILIES:
        path = _model_file(family)
        if path is None:
            continue
        with tempfile.TemporaryDirectory(prefix="upexdyn_paths_speed_", dir="/tmp") as work:
            try:
                m = measure(path, Path(work))
            except (ConversionError, ValueError) as exc:  # a conversion bug: report it, go on with the next
                print(f"{family:12} failed: {type(exc).__name__}: {exc}")
                continue
        flags = []
        if m["convert_s"] > CONVERT_GOAL_S:
            flags.append("conversion over the 5 min goal")
        if m["compile_s"] > COMPILE_GOAL_S:
            flags.append("compile over the 1 s goal")
        print(
            f"{family:12} {m['muscles']:7d} {m['convert_s']:9.1f} {m['opensim_fit_s']:9.1f} {m['fit_s']:7.1f} "
            f"{m['compile_s']:9.3f} {m['mujoco_s']:9.3f} {m['opensim_s']:9.3f} "
            f"{m['opensim_s'] / m['mujoco_s']:7.1f} {(m['opensim_s'] - m['opensim_load_s']) / m['mujoco_s']:13.1f}"
            + (f"  ({'; '.join(flags)})" if flags else "")
        )
    print(
        f"({N_POSES} random poses, lengths and moment arms of every muscle; opensim_s includes loading the model, "
        "ratio_no_load takes off the time of a 1-pose call)"
    )


if __name__ == "__main__":
    main()
