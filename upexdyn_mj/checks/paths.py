"""Muscle-path fidelity: every muscle's length and moment arms, MuJoCo vs OpenSim 4.6.

Poses (``experiments/paths.toml``): 1-D sweeps of each independent coordinate
across its range with the others at each benchmark posture, and uniform random
poses. The MuJoCo moment arm is ``-ten_J . dqpos/dq`` (what MuJoCo's dynamics
applies; :mod:`upexdyn_mj.fitting.mujoco_paths`); OpenSim's is ``computeMomentArm``.
Where OpenSim's reference is not believable (NaN, or a failed ellipsoid wrap
metres long; :func:`~upexdyn_mj.fitting.mujoco_paths.valid_reference`) the sample is
left out and counted. Each miss is traced to the path's approximations and to
a known OpenSim 4.6 limitation: ``computeMomentArm`` drops a MovingPathPoint's
own motion on a segment to a point of the same body, where MuJoCo's tendon
Jacobian keeps it (so MuJoCo follows ``-dL/dq``; the report gives both).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from converters.mjcf import Conversion, compile_spec
from converters.model import Model
from upexdyn_mj import opensim_engine
from upexdyn_mj.checks import path_failures
from upexdyn_mj.config import experiments_dir, read_toml
from upexdyn_mj.fitting import mujoco_paths
from upexdyn_mj.fitting import poses as pose_sets
from upexdyn_mj.runtime.model_info import describe

__all__ = ["PathPoses", "load_poses", "path_report", "write_path_report", "moving_point_caveats", "PATH_REPORT_FILES"]

PATH_REPORT_FILES = ("paths.json", "paths.md", "plots")
"""what :func:`write_path_report` writes (``plots/``: one figure per muscle)"""

_MM = 1e3
_JUMP_MM = 1.0


@dataclass
class PathPoses:
    poses: list[dict[str, float]]
    sweeps: list[tuple[str, str, slice]]
    """(posture, coordinate, slice of ``poses``) of each sweep"""
    random: slice


def load_poses(
    model: Model,
    info,
    *,
    experiment: Path | None = None,  # type: ignore[no-untyped-def]
    sweep_points: int | None = None,
    random_poses: int | None = None,
) -> PathPoses:
    """The poses of ``experiments/paths.toml`` (or ``experiment``): sweeps at each posture, then random ones."""
    spec = read_toml(experiment or experiments_dir() / "paths.toml")
    points = sweep_points or int(spec["sweep_points"])
    n_random = int(spec["random_poses"]) if random_poses is None else random_poses
    ranges = pose_sets.coordinate_ranges(model)
    poses: list[dict[str, float]] = []
    sweeps = []
    for posture, values in spec["postures"].items():
        base = {k: info.coordinates[k].to_internal(v) for k, v in values.items() if k in info.coordinates}
        for coordinate, (lo, hi) in ranges.items():
            start = len(poses)
            poses += [{**base, coordinate: float(v)} for v in np.linspace(lo, hi, points)]
            sweeps.append((posture, coordinate, slice(start, len(poses))))
    start = len(poses)
    poses += pose_sets.random_poses(ranges, n_random, int(spec["seed"]))
    return PathPoses(poses, sweeps, slice(start, len(poses)))


def moving_point_caveats(model: Model) -> dict[str, list[str]]:
    """Per muscle, the coordinates for which OpenSim's computeMomentArm misses a moving point's term."""
    out: dict[str, list[str]] = {}
    for path in model.paths:
        for k, point in enumerate(path.points):
            if point.moving is None:
                continue
            neighbours = [path.points[j] for j in (k - 1, k + 1) if 0 <= j < len(path.points)]
            if any(n.body == point.body for n in neighbours):
                for location in point.moving:
                    out.setdefault(path.name, [])
                    if location.coordinate not in out[path.name]:
                        out[path.name].append(location.coordinate)
    return out


def _causes(conversion: Conversion, name: str) -> list[str]:
    return [n.what for n in conversion.path_notes if n.path == name]


def path_report(
    osim_path: Path,
    model: Model,
    conversion: Conversion,
    *,
    cache_dir: Path | None = None,
    sweep_points: int | None = None,
    random_poses: int | None = None,
) -> tuple[dict, dict]:
    """The JSON report and the arrays behind it (for plots)."""
    info = describe(conversion.spec)
    mj_model = compile_spec(conversion.spec)
    plan = load_poses(model, info, sweep_points=sweep_points, random_poses=random_poses)
    reference = opensim_engine.path_samples(osim_path, plan.poses, wrapping=True, cache_dir=cache_dir)
    random = plan.poses[plan.random]
    derivative = opensim_engine.path_samples(osim_path, random, method="finite_difference", cache_dir=cache_dir)
    mine = mujoco_paths.sample_tendons(mj_model, info, plan.poses, reference.muscles, reference.coordinates)
    valid = mujoco_paths.valid_reference(reference.length_m, mine.straight_m, reference.suspect)
    length_error = np.where(valid, mine.length_m - reference.length_m, np.nan) * _MM
    arm_error = np.where(valid[..., None], mine.moment_arm_m - reference.moment_arm_m, np.nan) * _MM
    arm_error_dl = (mine.moment_arm_m[plan.random] - derivative.moment_arm_m) * _MM
    arm_error_dl[~valid[plan.random]] = np.nan
    caveats = moving_point_caveats(model)
    kinds = path_failures.classify(reference, mine.straight_m)
    engine = _engine_errors(mj_model, info, plan, reference, derivative, ~path_failures.failed(kinds))
    muscles = {}
    for k, name in enumerate(reference.muscles):
        entry: dict = {
            "length_rms_mm": _rms(length_error[:, k]),
            "length_max_mm": _max(length_error[:, k]),
            "invalid_reference_poses": int((~valid[:, k]).sum()),
            "coordinates": {},
            "opensim_samples_left_out": path_failures.counts(kinds, k),
            "jumps": _jumps(mine.length_m[:, k], reference.length_m[:, k], valid[:, k], plan),
            "causes": _causes(conversion, name),
            "length_rms_mm_by_opensim_wrap": _by_wrap(length_error[:, k], reference.wrapping, k),
            "length_rms_mm_by_conditional_point": _by_conditional(model, name, length_error[:, k], reference),
        }
        entry["causes"] += _located_errors(entry)
        if engine is not None:
            entry["opensim_paths"] = _engine_entry(engine, k, reference.coordinates, kinds)
        for j, coordinate in enumerate(reference.coordinates):
            if not np.isfinite(reference.moment_arm_m[:, k, j]).any():
                continue
            entry["coordinates"][coordinate] = {
                "moment_arm_rms_mm": _rms(arm_error[:, k, j]),
                "moment_arm_max_mm": _max(arm_error[:, k, j]),
                "moment_arm_rms_mm_vs_dLdq": _rms(arm_error_dl[:, k, j]),
                "opensim_drops_moving_point": coordinate in caveats.get(name, []),
            }
        muscles[name] = entry
    report = {
        "model": str(osim_path),
        "opensim_version": reference.opensim_version,
        "poses": {
            "sweeps": len(plan.sweeps),
            "sweep_points": plan.sweeps[0][2].stop - plan.sweeps[0][2].start if plan.sweeps else 0,
            "random": plan.random.stop - plan.random.start,
            "total": len(plan.poses),
        },
        "summary": _summary(muscles),
        "muscles": muscles,
    }
    if engine is not None:
        report["opensim_paths_summary"] = _engine_summary(muscles)
    arrays = {"plan": plan, "reference": reference, "mine": mine, "valid": valid}
    return report, arrays


def _engine_errors(mj_model, info, plan, reference, derivative, valid):  # type: ignore[no-untyped-def]
    """The path engine (``--paths opensim``) against OpenSim at its samples other than failures (``valid``)
    [mm]: length error (n_pose, n_muscle), moment-arm error against OpenSim's -dL/dq at the random poses
    and against computeMomentArm everywhere (n, n_muscle, n_coordinate), and the largest length
    difference at each failure (NaN where one side is NaN, 0 where both are); None where the MJCF holds
    no OpenSim paths."""
    from upexdyn_mj.fitting.engine_paths import sample_engine
    from upexdyn_mj.runtime.opensim_paths.tables import has_opensim_paths

    if not has_opensim_paths(mj_model):
        return None
    exact = sample_engine(mj_model, info, plan.poses, reference.muscles, reference.coordinates)
    difference = (exact.length_m - reference.length_m) * _MM
    length = np.where(valid, difference, np.nan)
    arm_dl = (exact.moment_arm_m[plan.random] - derivative.moment_arm_m) * _MM
    arm_dl[~valid[plan.random]] = np.nan
    arm = np.where(valid[..., None], exact.moment_arm_m - reference.moment_arm_m, np.nan) * _MM
    both_nan = ~np.isfinite(exact.length_m) & ~np.isfinite(reference.length_m)
    at_failures = np.where(valid, np.nan, np.where(both_nan, 0.0, np.abs(difference)))
    return length, arm_dl, arm, at_failures


def _engine_entry(engine, k: int, coordinates: list[str], kinds: dict) -> dict:  # type: ignore[no-untyped-def]
    length, arm_dl, arm, at_failures = engine
    failures = at_failures[path_failures.failed(kinds)[:, k], k]
    detours = kinds["detour_over_70_mm"][:, k]
    return {
        "length_rms_mm": _rms(length[:, k]),
        "length_max_mm": _max(length[:, k]),
        "length_rms_mm_at_detours": _rms(length[detours, k]) if detours.any() else None,
        "moment_arm_rms_mm_vs_dLdq": {
            c: _rms(arm_dl[:, k, j]) for j, c in enumerate(coordinates) if np.isfinite(arm_dl[:, k, j]).any()
        },
        "moment_arm_rms_mm_vs_computeMomentArm": {
            c: _rms(arm[:, k, j]) for j, c in enumerate(coordinates) if np.isfinite(arm[:, k, j]).any()
        },
        "failures": int(len(failures)),
        "failures_reproduced_to_1e-3_mm": int((np.nan_to_num(failures, nan=np.inf) <= 1e-3).sum()),
    }


def _engine_summary(muscles: dict) -> dict:
    engine = {n: m["opensim_paths"] for n, m in muscles.items()}
    lengths = [e["length_rms_mm"] for e in engine.values()]
    maxima = [e["length_max_mm"] for e in engine.values()]
    worst_dl = {n: max(e["moment_arm_rms_mm_vs_dLdq"].values(), default=float("nan")) for n, e in engine.items()}
    worst_arm = {
        n: max(e["moment_arm_rms_mm_vs_computeMomentArm"].values(), default=float("nan")) for n, e in engine.items()
    }
    finite = [v for v in lengths if np.isfinite(v)]
    left_out: dict[str, int] = {}
    for m in muscles.values():
        for kind, n in m["opensim_samples_left_out"].items():
            left_out[kind] = left_out.get(kind, 0) + n
    return {
        "length_rms_mm_median": float(np.median(finite)) if finite else float("nan"),
        "length_rms_mm_worst": float(np.nanmax(lengths)),
        "length_max_mm_worst": float(np.nanmax(maxima)),
        "moment_arm_rms_mm_vs_dLdq_worst": float(np.nanmax(list(worst_dl.values()))),
        "moment_arm_rms_mm_vs_computeMomentArm_worst": float(np.nanmax(list(worst_arm.values()))),
        "muscles_over_0.1_mm": sorted(n for n, e in engine.items() if e["length_rms_mm"] > 0.1),
        "muscles_max_over_0.5_mm": sorted(n for n, e in engine.items() if e["length_max_mm"] > 0.5),
        "muscles_moment_arm_vs_dLdq_over_0.1_mm": sorted(n for n, v in worst_dl.items() if v > 0.1),
        "opensim_samples_left_out": left_out,
        "failures": sum(e["failures"] for e in engine.values()),
        "failures_reproduced_to_1e-3_mm": sum(e["failures_reproduced_to_1e-3_mm"] for e in engine.values()),
    }


def _by_wrap(error_mm: np.ndarray, wrapping: list | None, column: int) -> dict[str, dict]:
    """Length RMS at the poses where OpenSim wraps each object, and where it wraps none."""
    if wrapping is None:
        return {}
    active: dict[str, list[int]] = {}
    bare = []
    for i, pose in enumerate(wrapping):
        names = {w for w, _ in pose[column]}
        if not names:
            bare.append(i)
        for w in names:
            active.setdefault(w, []).append(i)
    rest = {w: np.setdiff1d(np.arange(len(wrapping)), ix) for w, ix in active.items()}
    out = {
        w: {
            "poses": len(ix),
            "length_rms_mm": _rms(error_mm[ix]),
            "length_rms_mm_elsewhere": _rms(error_mm[rest[w]]) if len(rest[w]) else float("nan"),
        }
        for w, ix in sorted(active.items())
    }
    out["(none)"] = {"poses": len(bare), "length_rms_mm": _rms(error_mm[bare]) if bare else float("nan")}
    return out


def _by_conditional(model: Model, name: str, error_mm: np.ndarray, reference) -> dict[str, dict]:
    """Length RMS where each conditional point of the muscle is active in OpenSim, and where it is not."""
    out = {}
    for point in model.path(name).points:
        r = point.active_range
        if r is None or r.coordinate not in reference.coordinates:
            continue
        q = reference.poses[:, reference.coordinates.index(r.coordinate)]
        active = (q >= r.lo - 1e-5) & (q <= r.hi + 1e-5)
        out[point.name] = {
            "active_poses": int(active.sum()),
            "length_rms_mm_active": _rms(error_mm[active]),
            "length_rms_mm_inactive": _rms(error_mm[~active]),
        }
    return out


def _located_errors(entry: dict) -> list[str]:
    """Where a muscle misses by over 1 mm, the wraps at whose OpenSim poses the error gathers."""
    if not entry["length_rms_mm"] > 1.0:
        return []
    out = []
    wraps = {w: e for w, e in entry["length_rms_mm_by_opensim_wrap"].items() if w != "(none)"}
    for wrap, e in wraps.items():
        elsewhere = e.get("length_rms_mm_elsewhere", float("nan"))
        # a wrap acting at every pose can only be blamed when it is the muscle's only wrap
        alone = not np.isfinite(elsewhere) and len(wraps) == 1
        if e["length_rms_mm"] > 1.0 and (e["length_rms_mm"] > 2.0 * elsewhere or alone):
            out.append(
                f"error gathers where OpenSim wraps {wrap}: {e['length_rms_mm']:.1f} mm RMS at {e['poses']} poses"
            )
    for point, e in entry["length_rms_mm_by_conditional_point"].items():
        on, off = e["length_rms_mm_active"], e["length_rms_mm_inactive"]
        if max(on, off) > 1.0 and not (min(on, off) * 2.0 >= max(on, off)):
            state = "active" if on > off else "inactive"
            out.append(
                f"error gathers where conditional point {point} is {state} in OpenSim: "
                f"{max(on, off):.1f} vs {min(on, off):.1f} mm RMS"
            )
    return out


def _rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.nanmean(x**2))) if np.isfinite(x).any() else float("nan")


def _max(x: np.ndarray) -> float:
    return float(np.nanmax(np.abs(x))) if np.isfinite(x).any() else float("nan")


def _jumps(mine: np.ndarray, reference: np.ndarray, valid: np.ndarray, plan: PathPoses) -> list[dict]:
    """Sweep steps where MuJoCo's length jumps by more than 1 mm and OpenSim's does not.

    A jump is a step that differs from the mean of its neighbouring steps by
    more than 1 mm: a smooth length changes its step slowly, however steep.
    """
    out = []
    for posture, coordinate, s in plan.sweeps:
        ok = valid[s][1:] & valid[s][:-1]
        jm, jr = _step_anomaly(mine[s]) * _MM, _step_anomaly(reference[s]) * _MM
        # a jump also shows, halved, in its neighbours' anomalies: keep the peak only
        peak = np.abs(jm) >= np.maximum(np.abs(np.roll(jm, 1)), np.abs(np.roll(jm, -1)))
        for i in np.flatnonzero(ok & peak & (np.abs(jm) > _JUMP_MM) & (np.abs(jr) <= _JUMP_MM)):
            out.append(
                {
                    "posture": posture,
                    "coordinate": coordinate,
                    "step": int(i),
                    "mujoco_mm": round(float(np.diff(mine[s])[i] * _MM), 3),
                    "opensim_mm": round(float(np.diff(reference[s])[i] * _MM), 3),
                }
            )
    return out


def _step_anomaly(length: np.ndarray) -> np.ndarray:
    """Each step minus the mean of its neighbouring steps (one neighbour at the ends)."""
    steps = np.diff(length)
    padded = np.concatenate([steps[1:2], steps, steps[-2:-1]])
    return steps - 0.5 * (padded[:-2] + padded[2:])


def _summary(muscles: dict) -> dict:
    lengths = np.array([m["length_rms_mm"] for m in muscles.values()])
    pairs = [(n, c, v) for n, m in muscles.items() for c, v in m["coordinates"].items()]
    arms = np.array([v["moment_arm_rms_mm"] for _, _, v in pairs])
    arms_dl = np.array([v["moment_arm_rms_mm_vs_dLdq"] for _, _, v in pairs])
    sound = np.array([not v["opensim_drops_moving_point"] for _, _, v in pairs], dtype=bool)
    return {
        "muscles": len(muscles),
        "pairs": len(pairs),
        "length_rms_median_mm": float(np.nanmedian(lengths)),
        "length_rms_worst_mm": float(np.nanmax(lengths)),
        "muscles_length_rms_over_1mm": int((lengths > 1).sum()),
        "moment_arm_rms_median_mm": float(np.nanmedian(arms)),
        "moment_arm_rms_worst_mm": float(np.nanmax(arms)),
        "pairs_moment_arm_rms_over_1mm": int((arms > 1).sum()),
        "pairs_where_opensim_drops_moving_point": int((~sound).sum()),
        "moment_arm_rms_median_mm_other_pairs": float(np.nanmedian(arms[sound])) if sound.any() else float("nan"),
        "moment_arm_rms_median_mm_vs_dLdq": float(np.nanmedian(arms_dl)),
        "pairs_moment_arm_rms_over_1mm_vs_dLdq": int((arms_dl > 1).sum()),
        "muscles_with_jumps": sorted(n for n, m in muscles.items() if m["jumps"]),
    }


def _markdown(report: dict) -> str:
    s = report["summary"]
    lines = [
        f"# Muscle paths: MuJoCo vs OpenSim {report['opensim_version']}",
        "",
        f"Model `{report['model']}`; {report['poses']['sweeps']} sweeps of {report['poses']['sweep_points']} "
        f"points and {report['poses']['random']} random poses.",
        "",
        f"- length RMS: median {s['length_rms_median_mm']:.3f} mm, worst {s['length_rms_worst_mm']:.2f} mm, "
        f"{s['muscles_length_rms_over_1mm']} of {s['muscles']} muscles over 1 mm",
        f"- moment-arm RMS vs computeMomentArm: median {s['moment_arm_rms_median_mm']:.3f} mm, worst "
        f"{s['moment_arm_rms_worst_mm']:.2f} mm, {s['pairs_moment_arm_rms_over_1mm']} of {s['pairs']} pairs "
        "over 1 mm",
        f"- the same without the {s['pairs_where_opensim_drops_moving_point']} pairs where computeMomentArm drops "
        f"a moving point's motion: median {s['moment_arm_rms_median_mm_other_pairs']:.3f} mm",
        f"- moment-arm RMS vs OpenSim's -dL/dq (random poses): median {s['moment_arm_rms_median_mm_vs_dLdq']:.3f}"
        f" mm, {s['pairs_moment_arm_rms_over_1mm_vs_dLdq']} pairs over 1 mm",
        f"- muscles with length jumps OpenSim does not have: {', '.join(s['muscles_with_jumps']) or 'none'}",
        *_engine_markdown(report),
        "",
        "## Worst ten muscles (fitted tendons)",
        "",
        "| muscle | length RMS / max [mm] | worst moment arm RMS [mm] | invalid OpenSim poses | causes |",
        "|---|---|---|---|---|",
    ]
    ranked = sorted(report["muscles"].items(), key=lambda kv: -_worst(kv[1]))
    for name, m in ranked[:10]:
        worst = max(m["coordinates"].items(), key=lambda kv: kv[1]["moment_arm_rms_mm"], default=(None, None))
        arm = f"{worst[1]['moment_arm_rms_mm']:.2f} ({worst[0]})" if worst[0] else "-"
        if worst[0] and worst[1]["opensim_drops_moving_point"]:
            arm += f"; vs -dL/dq {worst[1]['moment_arm_rms_mm_vs_dLdq']:.2f}"
        causes = "; ".join(m["causes"]) or "-"
        lines.append(
            f"| {name} | {m['length_rms_mm']:.2f} / {m['length_max_mm']:.2f} | {arm} | "
            f"{m['invalid_reference_poses']} | {causes} |"
        )
    return "\n".join(lines) + "\n"


def _engine_markdown(report: dict) -> list[str]:
    if "opensim_paths_summary" not in report:
        return []
    e = report["opensim_paths_summary"]
    left_out = ", ".join(f"{n} {kind.replace('_', ' ')}" for kind, n in e["opensim_samples_left_out"].items())
    return [
        "",
        "## The path engine (`--paths opensim`)",
        "",
        "OpenSim's samples other than its failures, its detours (EDCM's torus) included:",
        "",
        f"- length RMS: median {e['length_rms_mm_median']:.1e} mm, worst {e['length_rms_mm_worst']:.2e} mm "
        f"({', '.join(e['muscles_over_0.1_mm']) or 'no muscle'} over 0.1 mm); worst maximum "
        f"{e['length_max_mm_worst']:.2e} mm ({', '.join(e['muscles_max_over_0.5_mm']) or 'none'} over 0.5 mm)",
        f"- moment arm vs OpenSim's computeMomentArm (the force OpenSim applies): worst RMS "
        f"{e['moment_arm_rms_mm_vs_computeMomentArm_worst']:.2e} mm",
        f"- moment arm vs OpenSim's -dL/dq: worst RMS {e['moment_arm_rms_mm_vs_dLdq_worst']:.3f} mm "
        f"({', '.join(e['muscles_moment_arm_vs_dLdq_over_0.1_mm']) or 'no muscle'} over 0.1 mm)",
        f"- OpenSim samples left out of every figure: {left_out or 'none'}; the engine reproduces "
        f"{e['failures_reproduced_to_1e-3_mm']} of the {e['failures']} failures to 1e-3 mm",
    ]


def _worst(m: dict) -> float:
    arms = [v["moment_arm_rms_mm"] for v in m["coordinates"].values()]
    return max([m["length_rms_mm"], *arms])


def write_path_report(report: dict, arrays: dict, out: Path, *, plots: bool = True, overwrite: bool = False) -> None:
    """``paths.json``, ``paths.md`` and ``plots/<muscle>.png`` in ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    for name in ("paths.json", "paths.md"):
        if (out / name).exists() and not overwrite:
            raise FileExistsError(f"{out / name} exists; pass overwrite to replace it")
    (out / "paths.json").write_text(json.dumps(report, indent=1, allow_nan=True))
    (out / "paths.md").write_text(_markdown(report))
    if plots:
        from upexdyn_mj.checks.plots import plot_paths  # matplotlib only when plotting

        for k, name in enumerate(arrays["reference"].muscles):
            plot_paths(name, k, arrays, out / "plots" / f"{name}.png")
