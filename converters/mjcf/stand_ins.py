"""Choose and fit the MuJoCo stand-ins of one tendon's wrap objects, against reference samples.

A stand-in (a sphere or cylinder for an ellipsoid, a sphere for a torus, a
native wrap that also stands in for wraps MuJoCo could not place) is first
chosen among a few candidate constructions, with and without a side site, by
its error before fitting; then :func:`converters.mjcf.path_fit.fit_tendon`
fits its centre, radius and tilt. Everything happens on the compiled model
(geom, wrap and site arrays), and the result is expressed as
:class:`~converters.mjcf.wraps.Construction` in the wrap object's frame, so
the writer rebuilds the MJCF with it.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import mujoco
import numpy as np
from numpy.typing import NDArray

from converters.mjcf.conditional import anchor_of, step_fit
from converters.mjcf.muscle_paths import PathOptions
from converters.mjcf.path_fit import FitTarget, fit_tendon, residual_mm
from converters.mjcf.tendons import TendonPlan, frame_in_body
from converters.mjcf.transforms import matrix_from_quat, quat_from_matrix
from converters.mjcf.wraps import SIDE_DISTANCE, Construction, native_construction, quadrant_side
from converters.model import Frame, Model, WrapObject

__all__ = ["candidates", "fit_stand_ins"]

_MM = 1e3


def candidates(wrap: WrapObject, current: Construction) -> list[Construction]:
    """Constructions to try for ``wrap``; ``current`` is the writer's own choice."""
    if wrap.kind in ("sphere", "cylinder"):
        return [native_construction(wrap)]
    if wrap.kind == "torus":
        return [current]
    dims = np.asarray(wrap.dimensions_m, dtype=float)
    side = quadrant_side(wrap.quadrant)
    eye = np.eye(3)
    out = []
    for radius, label in (
        (float(dims.mean()), "mean"),
        (float(dims.min()), "smallest"),
        (float(dims.max()), "largest"),
    ):
        rotation = tuple(tuple(r) for r in eye)
        out.append(
            Construction(
                "sphere",
                (0.0, 0.0, 0.0),
                rotation,
                radius,
                0.0,
                None,
                f"sphere of the {label} semi-axis for an ellipsoid",
            )
        )
    for axis in range(3):
        frame = np.column_stack([eye[(axis + 1) % 3], eye[(axis + 2) % 3], eye[axis]])
        others = np.delete(dims, axis)
        for radius, label in ((float(others.mean()), "mean"), (float(others.max()), "larger")):
            out.append(
                Construction(
                    "cylinder",
                    (0.0, 0.0, 0.0),
                    tuple(tuple(r) for r in frame),
                    radius,
                    float(dims[axis]),
                    None,
                    f"cylinder along ellipsoid axis {'xyz'[axis]}, radius the {label} of the others",
                )
            )
    if side is None:
        return out
    with_side = []
    for c in out:
        axis = c.rotation_matrix[:, 2]
        if c.kind == "cylinder" and abs(float(side @ axis)) > 0.99:
            continue
        offset = side * c.radius_m * SIDE_DISTANCE
        with_side.append(
            replace(
                c,
                side_m=(float(offset[0]), float(offset[1]), float(offset[2])),
                description=f"{c.description}, side site on the {wrap.quadrant} side",
            )
        )
    return out + with_side


@dataclass
class _Slot:
    """One stand-in in the compiled model."""

    wrap: WrapObject
    geom: int
    side_site: int | None
    """None when the geom sits on several segments: a side site would act on all of them"""
    entries: list[int]
    local: NDArray[np.float64]
    """wrap frame in the geom's body"""


def _apply(model: mujoco.MjModel, slot: _Slot, c: Construction) -> None:
    rotation, origin = slot.local[:3, :3], slot.local[:3, 3]
    model.geom_pos[slot.geom] = rotation @ np.asarray(c.center_m) + origin
    model.geom_quat[slot.geom] = quat_from_matrix(rotation @ c.rotation_matrix)
    model.geom_size[slot.geom, :2] = [c.radius_m, max(c.half_length_m, c.radius_m)]
    cylinder = c.kind == "cylinder"
    model.geom_type[slot.geom] = mujoco.mjtGeom.mjGEOM_CYLINDER if cylinder else mujoco.mjtGeom.mjGEOM_SPHERE
    for entry in slot.entries:
        model.wrap_type[entry] = mujoco.mjtWrap.mjWRAP_CYLINDER if cylinder else mujoco.mjtWrap.mjWRAP_SPHERE
        if c.side_m is None or slot.side_site is None:
            model.wrap_prm[entry] = -1
        else:
            model.wrap_prm[entry] = slot.side_site
            model.site_pos[slot.side_site] = rotation @ (np.asarray(c.center_m) + np.asarray(c.side_m)) + origin


def _as_construction(model: mujoco.MjModel, slot: _Slot, kind: str, description: str) -> Construction:
    rotation_t, origin = slot.local[:3, :3].T, slot.local[:3, 3]
    center = rotation_t @ (model.geom_pos[slot.geom] - origin)
    rotation = rotation_t @ matrix_from_quat(model.geom_quat[slot.geom])
    side = None
    if model.wrap_prm[slot.entries[0]] >= 0 and slot.side_site is not None:
        side = tuple(float(v) for v in rotation_t @ (model.site_pos[slot.side_site] - origin) - center)
    return Construction(
        kind,
        tuple(float(v) for v in center),
        tuple(tuple(float(v) for v in r) for r in rotation),
        float(model.geom_size[slot.geom, 0]),
        float(model.geom_size[slot.geom, 1]),
        side,
        f"{description}; fitted to OpenSim 4.6",
    )


def _error(model: mujoco.MjModel, data: mujoco.MjData, tendon: int, target: FitTarget) -> float:
    """RMS of the fit's residual [mm], lengths and moment arms alike."""
    return float(np.sqrt(np.mean(residual_mm(model, data, tendon, target) ** 2)))


_SLIDE_SCALE = 0.1
_MIN_RECALL = 0.5


@dataclass
class _Slide:
    """A conditional point written as a point sliding onto its neighbour: its slides in the compiled model."""

    point: object
    coordinate: str
    s0: NDArray[np.float64]
    offset: NDArray[np.float64]
    active: NDArray[np.float64]
    joints: list[tuple[int, int, int, float]]
    """(axis k, qpos address, dof address, shift) per slide joint"""

    @staticmethod
    def of(
        model: Model, mj_model: mujoco.MjModel, path, plan: TendonPlan, point, options: PathOptions, target: FitTarget
    ) -> _Slide:
        index = [p.name for p in path.points].index(point.name)
        kept = {[p.name for p in path.points].index(n) for n in plan.points}
        anchor = anchor_of(path, index, kept)
        assert anchor is not None and point.active_range is not None
        s0 = np.asarray(options.slides.get((path.name, point.name)) or step_fit(model, point), dtype=float)
        active = np.asarray(point.location_m, dtype=float)
        offset = np.asarray(anchor.location_m, dtype=float) - active
        q = target.coordinate_values[point.active_range.coordinate]
        joints = []
        for k, axis in enumerate("xyz"):
            name = f"{path.name}/{point.name}/{axis}"
            if mujoco.mj_name2id(mj_model, mujoco.mjtObj.mjOBJ_JOINT, name) < 0:
                continue
            j = mj_model.joint(name).id
            adr, dof = int(mj_model.jnt_qposadr[j]), int(mj_model.jnt_dofadr[j])
            shift = float(np.polyval(s0 * offset[k], q[0]) + active[k] - target.qpos[0, adr])
            joints.append((k, adr, dof, shift))
        return _Slide(point, point.active_range.coordinate, s0, offset, active, joints)


def _slides_hook(mj_model: mujoco.MjModel, slides: list[_Slide], target: FitTarget):
    """``extra`` for fit_tendon: 5 polynomial coefficients per sliding point update the target's poses."""

    def apply(x: NDArray[np.float64]) -> None:
        for n, slide in enumerate(slides):
            s = slide.s0 + x[5 * n : 5 * n + 5] * _SLIDE_SCALE
            q = target.coordinate_values[slide.coordinate]
            column = target.coordinates.index(slide.coordinate)
            value, slope = np.polyval(s, q), np.polyval(np.polyder(s), q)
            for k, adr, dof, shift in slide.joints:
                target.qpos[:, adr] = value * slide.offset[k] + slide.active[k] - shift
                target.velocity_maps[:, column, dof] = slope * slide.offset[k]

    return 5 * len(slides), apply


def _recall(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    tendon: int,
    geom: int,
    target: FitTarget,
    opensim: NDArray[np.bool_] | None,
) -> float:
    """Share of the poses where OpenSim wraps the object at which MuJoCo wraps ``geom`` (1 if none)."""
    if opensim is None or opensim.sum() < max(2, 0.05 * len(opensim)):
        return 1.0
    hits = 0
    for i in np.flatnonzero(opensim):
        data.qpos[:] = target.qpos[i]
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        mujoco.mj_tendon(model, data)
        adr, num = data.ten_wrapadr[tendon], data.ten_wrapnum[tendon]
        hits += bool(np.any(data.wrap_obj.ravel()[adr : adr + num] == geom))
    return hits / int(opensim.sum())


def _slot(mj_model: mujoco.MjModel, body_frames: dict, wrap, wrap_plan: dict, entries_of: dict) -> _Slot:  # type: ignore[no-untyped-def]
    """The stand-in geom of ``wrap_plan`` in ``mj_model``, with its side site where the geom has one entry."""
    geom = mj_model.geom(wrap_plan["geom"]).id
    side_name = f"{wrap_plan['geom']}/side"
    side = (
        mj_model.site(side_name).id if mujoco.mj_name2id(mj_model, mujoco.mjtObj.mjOBJ_SITE, side_name) >= 0 else None
    )
    local = frame_in_body(body_frames, Frame(wrap.body, wrap.translation_m, wrap.orientation_xyz_rad))
    return _Slot(wrap, geom, side if len(entries_of[geom]) == 1 else None, entries_of[geom], local)


def _best_construction(  # type: ignore[no-untyped-def]
    mj_model: mujoco.MjModel,
    data: mujoco.MjData,
    tendon: int,
    target: FitTarget,
    slot: _Slot,
    wrap_plan: dict,
    wraps_in_opensim,
):
    """The writer's construction of ``slot`` or one of its candidates, whichever fits best, applied to ``mj_model``."""
    geom = slot.geom
    current = _as_construction(
        mj_model,
        slot,
        "cylinder" if int(mj_model.geom_type[geom]) == int(mujoco.mjtGeom.mjGEOM_CYLINDER) else "sphere",
        wrap_plan["construction"],
    )
    trials = [current] + [c for c in candidates(slot.wrap, current) if c.side_m is None or slot.side_site is not None]
    scored = []
    for c in trials:
        _apply(mj_model, slot, c)
        recall = _recall(mj_model, data, tendon, geom, target, wraps_in_opensim)
        scored.append((_error(mj_model, data, tendon, target), recall, c))
    # A stand-in that never wraps where OpenSim does scores well on a muscle that is mostly straight,
    # but then the fit sees no gradient: prefer candidates that wrap at half of OpenSim's wrapping poses.
    wrapping = [t for t in scored if t[1] >= _MIN_RECALL] or scored
    best = min(wrapping, key=lambda t: t[0])[2]
    _apply(mj_model, slot, best)
    return best


def _move_conditionals(body_frames: dict, path, tendon: str, conditional: list, result, options: PathOptions) -> dict:  # type: ignore[no-untyped-def]
    """The kept conditional points' fitted locations into ``options``; returns how far each moved [mm]."""
    moved = {}
    for point_name, site in conditional:
        point = next(p for p in path.points if p.name == point_name)
        offset = np.asarray(result.geoms[f"site:{site}"]["offset"])
        rotation = frame_in_body(body_frames, point.frame)[:3, :3]
        location = np.asarray(point.location_m) + rotation.T @ offset
        options.locations[(tendon, point_name)] = (float(location[0]), float(location[1]), float(location[2]))
        moved[point_name] = round(float(np.linalg.norm(offset)) * _MM, 2)
    return moved


def fit_stand_ins(
    model: Model,
    body_frames: dict,
    mj_model: mujoco.MjModel,
    plan: TendonPlan,
    target: FitTarget,
    options: PathOptions,
    opensim_wraps: dict[str, NDArray[np.bool_]] | None = None,
) -> dict:
    """Choose and fit the stand-ins and kept conditional points of ``plan``; returns a report entry.

    The fitted constructions and locations go into ``options`` for the writer.
    ``opensim_wraps`` gives, per wrap object, the poses at which OpenSim wraps it.
    """
    opensim_wraps = opensim_wraps or {}
    data = mujoco.MjData(mj_model)
    tendon = mj_model.tendon(plan.tendon).id
    adr, num = mj_model.tendon_adr[tendon], mj_model.tendon_num[tendon]
    geom_types = (int(mujoco.mjtWrap.mjWRAP_SPHERE), int(mujoco.mjtWrap.mjWRAP_CYLINDER))
    entries_of: dict[int, list[int]] = {}
    for i in range(adr, adr + num):
        if int(mj_model.wrap_type[i]) in geom_types:
            entries_of.setdefault(int(mj_model.wrap_objid[i]), []).append(i)
    slots, chosen = [], []
    start_error = _error(mj_model, data, tendon, target)
    for wrap_plan in (w for w in plan.wraps if w["fit"]):
        wrap = model.wrap_object(wrap_plan["wrap_object"])
        slot = _slot(mj_model, body_frames, wrap, wrap_plan, entries_of)
        slots.append(slot)
        chosen.append(_best_construction(mj_model, data, tendon, target, slot, wrap_plan, opensim_wraps.get(wrap.name)))
    geoms = [
        (
            mj_model.geom(s.geom).name,
            mj_model.site(s.side_site).name
            if s.side_site is not None and mj_model.wrap_prm[s.entries[0]] >= 0
            else None,
        )
        for s in slots
    ]
    path = model.path(plan.tendon)
    conditional, sliding = [], []
    for point_name, site in zip(plan.points, plan.sites, strict=True):
        point = next(p for p in path.points if p.name == point_name)
        if point.active_range is None:
            continue
        if mujoco.mj_name2id(mj_model, mujoco.mjtObj.mjOBJ_BODY, site) >= 0:
            sliding.append(_Slide.of(model, mj_model, path, plan, point, options, target))
        else:
            conditional.append((point_name, site))
    extra = _slides_hook(mj_model, sliding, target) if sliding else None
    result = fit_tendon(mj_model, plan.tendon, geoms, target, sites=[site for _, site in conditional], extra=extra)
    for k, slide in enumerate(sliding):
        coefficients = slide.s0 + np.asarray(result.extra[5 * k : 5 * k + 5]) * _SLIDE_SCALE
        options.slides[(plan.tendon, slide.point.name)] = tuple(float(c) for c in coefficients)
    for slot, c in zip(slots, chosen, strict=True):
        options.constructions[(plan.tendon, slot.wrap.name)] = _as_construction(
            mj_model, slot, c.kind, c.description.split("; fitted")[0]
        )
    moved = _move_conditionals(body_frames, path, plan.tendon, conditional, result, options)
    return {
        "stand_ins": {s.wrap.name: c.description for s, c in zip(slots, chosen, strict=True)},
        "conditional_points_moved_mm": moved,
        "sliding_points": {
            sl.point.name: [round(c, 4) for c in options.slides[(plan.tendon, sl.point.name)]] for sl in sliding
        },
        "error_writer_mm": round(start_error, 3),
        "error_chosen_mm": round(result.rms_before_mm, 3),
        "error_fitted_mm": round(result.rms_after_mm, 3),
        "evaluations": result.evaluations,
    }
