"""Convert a model's muscle paths with OpenSim 4.6 as the reference (``upexdyn-run convert``).

The writer alone places every wrap it can (:mod:`converters.mjcf.muscle_paths`).
With OpenSim available this module makes the choices the writer cannot:

1. *which segment* a wrap applies to: the one it wraps most often in OpenSim
   over the fitting poses; a wrap that never wraps there is left out, and of
   two wraps on one segment the one that wraps more often is kept;
2. *conditional points*: kept or left out, whichever matches OpenSim's
   lengths better for that muscle;
3. *stand-ins* (ellipsoids, tori, a wrap standing in for several): their side
   site kept or dropped, then centre, radius and tilt fitted to OpenSim's
   lengths and moment arms (``-dL/dq``) by :func:`converters.mjcf.path_fit.fit_tendon`.

Fitting poses are drawn with their own seed, apart from the report's poses.

Every path the writer makes a tendon of is fitted, ligaments' as well as
muscles' (OpenSim's sampler samples every force with a path). A path OpenSim
returns no samples for is written as the writer places it and listed in
``PathFit.muscles`` with ``not_fitted`` and the reason, rather than failing the
conversion.
"""

from __future__ import annotations

import itertools
import time
from collections import Counter
from collections.abc import Callable
from pathlib import Path

import mujoco
import numpy as np

from converters.mjcf import Conversion, compile_spec, write_mjcf
from converters.mjcf.muscle_paths import PathOptions
from converters.mjcf.path_fit import FitTarget, PathFit, tendon_lengths_and_arms
from converters.mjcf.stand_ins import fit_stand_ins
from converters.model import GeometryPath, Model
from converters.readers import is_simm, read_model
from upexdyn_mj import opensim_engine
from upexdyn_mj.fitting import mujoco_paths
from upexdyn_mj.fitting.mujoco_paths import valid_reference
from upexdyn_mj.fitting.poses import random_poses, sweep_poses
from upexdyn_mj.progress import bar as progress_bar
from upexdyn_mj.runtime.model_info import describe

__all__ = ["PathFit", "fit_paths", "fit_model_paths", "fitting_poses", "FIT_SEED"]

FIT_SEED = 1000
_MM = 1e3
_FIT_ABOVE_MM = 0.5
_MAX_MOMENT_ARM_M = 0.08
_MIN_SHARE = 0.1  # a wrap goes on every segment that gets at least this share of its wraps in OpenSim


def fitting_poses(
    osim_path: Path, model: Model, n_random: int = 150, sweep_points: int = 15, seed: int = FIT_SEED
) -> list[dict[str, float]]:
    """Random poses plus a sweep of every coordinate about the default pose [rad or m]."""
    base = {c: model.coordinate(c).default_value for c in model.independent_coordinates}
    poses = random_poses(model, n_random, seed)
    poses += [pose for _, pose in sweep_poses(model, base, sweep_points)]
    return poses


def _choose_segments(model: Model, reference: opensim_engine.PathSamples) -> PathOptions:
    """Segments of each wrap from where OpenSim wraps it; one wrap per segment, the most frequent."""
    options = PathOptions()
    assert reference.wrapping is not None
    n = len(reference.wrapping)
    for k, name in enumerate(reference.muscles):
        path = model.path(name)
        counts: dict[str, Counter] = {w.wrap_object: Counter() for w in path.wraps}
        for pose in reference.wrapping:
            for wrap, segment in pose[k]:
                counts.setdefault(wrap, Counter())[segment] += 1
        owner: dict[int, tuple[int, str]] = {}
        for wrap, counter in counts.items():
            for segment, hits in counter.items():
                if hits >= max(2, _MIN_SHARE * sum(counter.values())) and hits > owner.get(segment, (0, ""))[0]:
                    owner[segment] = (hits, wrap)
        for wrap, counter in counts.items():
            mine = sorted((s for s, (_, w) in owner.items() if w == wrap), key=lambda s: -counter[s])
            if not counter:
                options.leave_out[(name, wrap)] = f"never wraps at the {n} fitting poses"
            elif not mine:
                segment, hits = counter.most_common(1)[0]
                other = owner.get(segment, (0, "nothing"))[1]
                options.leave_out[(name, wrap)] = (
                    f"wraps segment {segment + 1}-{segment + 2} at {hits} of {n} "
                    f"poses, where {other} wraps more often; {other}'s fitted "
                    "stand-in absorbs it"
                )
                if other != "nothing":
                    options.fit.add((name, other))
            else:
                options.segments[(name, wrap)] = mine
    return options


def _targets(
    conversion: Conversion,
    mj_model: mujoco.MjModel,
    poses: list[dict[str, float]],
    reference: opensim_engine.PathSamples,
) -> tuple[np.ndarray, np.ndarray]:
    """qpos (n, nq) and velocity maps (n, n_coordinate, nv) of the poses in the MuJoCo model."""
    return mujoco_paths.pose_arrays(mj_model, describe(conversion.spec), poses, reference.coordinates)


def _length_errors_mm(
    conversion: Conversion, poses: list[dict[str, float]], reference: opensim_engine.PathSamples
) -> dict[str, float]:
    mj_model = compile_spec(conversion.spec)
    qpos, maps = _targets(conversion, mj_model, poses, reference)
    data = mujoco.MjData(mj_model)
    out = {}
    for k, name in enumerate(reference.muscles):
        target = FitTarget(qpos, maps, reference.length_m[:, k], reference.moment_arm_m[:, k])
        lengths, _ = tendon_lengths_and_arms(mj_model, data, mj_model.tendon(name).id, target)
        out[name] = float(np.sqrt(np.nanmean((lengths - target.length_m) ** 2)) * _MM)
    return out


def _choose_conditionals(
    model: Model, options: PathOptions, poses: list[dict[str, float]], reference: opensim_engine.PathSamples
) -> dict[str, dict]:
    """Per muscle, keep, omit or slide each conditional point: every combination is built, the best kept."""
    conditional = {
        p.name: [pt.name for pt in p.points if pt.active_range is not None] for p in _sampled(model, reference)
    }
    most = max((len(v) for v in conditional.values()), default=0)
    if most == 0:
        return {}
    errors: dict[tuple[str, ...], dict[str, float]] = {}
    for combo in itertools.product(("active", "omit", "slide"), repeat=most):
        trial = PathOptions(options.segments, options.constructions, dict(options.conditionals), options.leave_out)
        for path, points in conditional.items():
            for j, point in enumerate(points):
                trial.conditionals[(path, point)] = combo[j]
        errors[combo] = _length_errors_mm(write_mjcf(model, paths=trial), poses, reference)
    chosen = {}
    for path, points in conditional.items():
        if not points:
            continue
        combos = {c[: len(points)]: e[path] for c, e in errors.items()}
        best = min(combos, key=combos.__getitem__)
        for point, choice in zip(points, best, strict=True):
            options.conditionals[(path, point)] = choice
        chosen[path] = {
            "conditionals": dict(zip(points, best, strict=True)),
            "length_rms_mm_by_choice": {"/".join(c): round(v, 3) for c, v in combos.items()},
        }
    return chosen


def _fit(
    model: Model,
    conversion: Conversion,
    poses: list[dict[str, float]],
    reference: opensim_engine.PathSamples,
    options: PathOptions,
    progress: Callable[[str], None] | None,
    only: set[str] | None = None,
    bar: bool = False,
) -> dict[str, dict]:
    """Choose and fit every stand-in and kept conditional point; the results go into ``options``."""
    mj_model = compile_spec(conversion.spec)
    qpos, maps = _targets(conversion, mj_model, poses, reference)
    out = {}
    for plan in progress_bar(conversion.tendons, desc="fitting paths", unit="muscle", requested=bar):
        if (only is not None and plan.tendon not in only) or plan.tendon not in reference.muscles:
            continue
        path = model.path(plan.tendon)
        conditional = any(p.active_range is not None and p.name in plan.points for p in path.points)
        if not any(w["fit"] for w in plan.wraps) and not conditional:
            continue
        k = reference.muscles.index(plan.tendon)
        target = FitTarget(
            qpos.copy(),
            maps.copy(),
            reference.length_m[:, k],
            reference.moment_arm_m[:, k],
            {c: reference.poses[:, j] for j, c in enumerate(reference.coordinates)},
            tuple(reference.coordinates),
        )
        assert reference.wrapping is not None
        wraps = {
            w.wrap_object: np.array([any(o == w.wrap_object for o, _ in pose[k]) for pose in reference.wrapping])
            for w in path.wraps
        }
        out[plan.tendon] = fit_stand_ins(
            model, conversion.body_frames, _only_tendon(conversion.spec, plan.tendon), plan, target, options, wraps
        )
        if progress:
            e = out[plan.tendon]
            progress(
                f"{plan.tendon}: {e['error_writer_mm']:.2f} -> {e['error_chosen_mm']:.2f} -> "
                f"{e['error_fitted_mm']:.2f} mm"
            )
    return out


def _fit_native_where_needed(
    model: Model, options: PathOptions, poses: list[dict[str, float]], reference: opensim_engine.PathSamples
) -> None:
    """Also fit the native wraps of muscles the writer leaves more than 0.5 mm off.

    Their geometry is exact, but OpenSim wraps several objects on one segment,
    or moves a wrap between segments, which one MuJoCo geom per segment cannot
    follow; moving the geom absorbs part of that.
    """
    errors = _length_errors_mm(write_mjcf(model, paths=options), poses, reference)
    for path in model.paths:
        if errors.get(path.name, 0.0) > _FIT_ABOVE_MM:
            for wrap in path.wraps:
                if (path.name, wrap.wrap_object) not in options.leave_out:
                    options.fit.add((path.name, wrap.wrap_object))


def _copy(options: PathOptions) -> PathOptions:
    return PathOptions(
        segments=dict(options.segments),
        constructions=dict(options.constructions),
        conditionals=dict(options.conditionals),
        leave_out=dict(options.leave_out),
        fit=set(options.fit),
        locations=dict(options.locations),
        slides=dict(options.slides),
    )


def _try_sliding(
    model: Model,
    options: PathOptions,
    poses: list[dict[str, float]],
    reference: opensim_engine.PathSamples,
    fitted: dict[str, dict],
    chosen: dict[str, dict],
    progress: Callable[[str], None] | None,
) -> None:
    """Refit every muscle with conditional points as sliding points; keep that where it fits better.

    The choice among keep/omit/slide is made before fitting, when a slide is
    still OpenSim's step fitted by a quartic; only its fit to the lengths shows
    what sliding can do (BRA: 8 mm before, 0.2 mm after).
    """
    trial = _copy(options)
    muscles = set()
    for path in _sampled(model, reference):
        for point in path.points:
            if point.active_range is not None:
                trial.conditionals[(path.name, point.name)] = "slide"
                muscles.add(path.name)
    kept = _keep_if_better(
        model, options, trial, muscles, poses, reference, fitted, "sliding conditional points", progress
    )
    for name in kept:
        chosen.setdefault(name, {})["conditionals"] = {k[1]: v for k, v in trial.conditionals.items() if k[0] == name}


def _keep_if_better(
    model: Model,
    options: PathOptions,
    trial: PathOptions,
    muscles: set[str],
    poses: list[dict[str, float]],
    reference: opensim_engine.PathSamples,
    fitted: dict[str, dict],
    label: str,
    progress: Callable[[str], None] | None,
) -> list[str]:
    """Fit ``muscles`` under ``trial``; copy a muscle's choices into ``options`` where they fit better."""
    if not muscles:
        return []
    results = _fit(model, write_mjcf(model, paths=trial), poses, reference, trial, None, only=muscles)
    errors = _length_errors_mm(write_mjcf(model, paths=options), poses, reference)
    kept = []
    for name in sorted(muscles):
        before = fitted.get(name, {}).get("error_fitted_mm", errors.get(name, np.inf))
        if name not in results or results[name]["error_fitted_mm"] >= before:
            continue
        for store in ("constructions", "conditionals", "locations", "slides"):
            mine, theirs = getattr(options, store), getattr(trial, store)
            for key in [k for k in mine if k[0] == name]:
                del mine[key]
            mine.update({k: v for k, v in theirs.items() if k[0] == name})
        options.fit |= {k for k in trial.fit if k[0] == name}
        fitted[name] = {**results[name], "chosen_over": f"{before:.3f} mm fitted without {label}"}
        kept.append(name)
        if progress:
            progress(f"{name}: {label} fit better ({results[name]['error_fitted_mm']:.2f} mm)")
    return kept


def _sampled(model: Model, reference: opensim_engine.PathSamples) -> list[GeometryPath]:
    """The model's paths that OpenSim sampled (all of them unless OpenSim cannot read one)."""
    names = set(reference.muscles)
    return [p for p in model.paths if p.name in names]


def _only_tendon(spec: mujoco.MjSpec, tendon: str) -> mujoco.MjModel:
    """The model with one tendon: mj_tendon then costs a fiftieth, and the fit is about that tendon only."""
    single = spec.copy()
    for actuator in list(single.actuators):
        single.delete(actuator)
    for other in list(single.tendons):
        if other.name != tendon:
            single.delete(other)
    return compile_spec(single)


def _mask_invalid(
    conversion: Conversion, poses: list[dict[str, float]], reference: opensim_engine.PathSamples
) -> dict[str, int]:
    """Set reference samples OpenSim got wrong to NaN (see :func:`valid_reference`); counts per muscle."""
    mj_model = compile_spec(conversion.spec)
    mine = mujoco_paths.sample_tendons(
        mj_model, describe(conversion.spec), poses, reference.muscles, reference.coordinates
    )
    valid = valid_reference(reference.length_m, mine.straight_m, reference.suspect)
    reference.length_m[~valid] = np.nan
    reference.moment_arm_m[~valid] = np.nan
    # -dL/dq across a jump of OpenSim's wrapping is the jump over the step, not a moment arm (up to 1 m
    # seen); no MoBL-ARMS moment arm exceeds 8 cm.
    reference.moment_arm_m[np.abs(np.nan_to_num(reference.moment_arm_m)) > _MAX_MOMENT_ARM_M] = np.nan
    return {name: int((~valid[:, k]).sum()) for k, name in enumerate(reference.muscles) if (~valid[:, k]).any()}


def fit_paths(
    osim_path: Path,
    *,
    cache_dir: Path | None = None,
    fit: bool = True,
    progress: Callable[[str], None] | None = None,
    show_progress: bool = False,
    msl: Path | None = None,
) -> tuple[Conversion, PathFit]:
    """Read ``osim_path`` and write its MJCF, paths chosen and fitted against OpenSim 4.6 (:func:`fit_model_paths`)."""
    return fit_model_paths(
        read_model(osim_path, msl=msl),
        osim_path,
        cache_dir=cache_dir,
        fit=fit,
        progress=progress,
        show_progress=show_progress,
    )


def fit_model_paths(
    model: Model,
    osim_path: Path,
    *,
    cache_dir: Path | None = None,
    fit: bool = True,
    progress: Callable[[str], None] | None = None,
    show_progress: bool = False,
) -> tuple[Conversion, PathFit]:
    """Write ``model`` (read from ``osim_path``, which OpenSim 4.6 loads for the reference) as MJCF, its paths
    chosen and fitted against OpenSim 4.6.

    ``progress`` hears a line per fitted muscle; ``show_progress`` draws progress bars (tqdm, on
    stderr) over the OpenSim samples and the fits, the two slow stages (about 15 s and 60 s for 50 muscles).
    """
    report = PathFit()
    if is_simm(osim_path):
        # A SIMM model has no OpenSim counterpart to fit against: its tendons are as the writer places them.
        fit = False
    if not model.paths or not fit:
        return write_mjcf(model), report
    start = time.perf_counter()
    poses = fitting_poses(osim_path, model)
    reference = opensim_engine.path_samples(
        osim_path, poses, wrapping=True, method="finite_difference", cache_dir=cache_dir, progress=show_progress
    )
    report.poses, report.opensim_s = len(poses), time.perf_counter() - start
    start = time.perf_counter()
    options = _choose_segments(model, reference)
    invalid = _mask_invalid(write_mjcf(model, paths=options), poses, reference)
    report.stages_s["segments and reference check"] = time.perf_counter() - start
    chosen = _choose_conditionals(model, options, poses, reference)
    report.stages_s["conditional points"] = time.perf_counter() - start - sum(report.stages_s.values())
    _fit_native_where_needed(model, options, poses, reference)
    fitted = _fit(model, write_mjcf(model, paths=options), poses, reference, options, progress, bar=show_progress)
    _try_sliding(model, options, poses, reference, fitted, chosen, progress)
    report.stages_s["fitting"] = time.perf_counter() - start - sum(report.stages_s.values())
    conversion = write_mjcf(model, paths=options)
    for path in model.paths:
        if path.name not in reference.muscles:
            report.muscles[path.name] = {
                "not_fitted": f"OpenSim 4.6 returned no samples of this {path.owner_kind}'s "
                "path; its tendon is as the writer places it"
            }
    for name in reference.muscles:
        entry = {**chosen.get(name, {}), **fitted.get(name, {})}
        if name in invalid:
            entry["invalid_reference_poses"] = invalid[name]
        if entry:
            report.muscles[name] = entry
    report.fit_s = time.perf_counter() - start
    return conversion, report
