"""Every GeometryPath of the model as a spatial tendon: points, wraps, and what was approximated.

The wrap geom of a PathWrap sits between the two sites of one path segment.
OpenSim may wrap any segment of the PathWrap's range (the whole path for
``-1 -1``); MuJoCo needs one. The segment is given by ``PathOptions.segments``
(the harness measures it in OpenSim) or else chosen at the default pose as the
segment passing nearest the object's centre. A wrap without a side site may
sit on several segments (it only acts where a segment cuts it, as in
OpenSim); one with a side site sits on one, since MuJoCo would pull every
such segment round it. MuJoCo brackets each geom by sites, so two wraps on one
segment cannot both be kept: the first in path order stays, the other is
reported.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace

import mujoco
import numpy as np
from numpy.typing import NDArray

from converters.mjcf.conditional import anchor_of, sliding_point, step_fit
from converters.mjcf.coupling import CoordinateJoint
from converters.mjcf.tendons import MovingAxis, TendonPlan, add_point_sites, frame_in_body
from converters.mjcf.wraps import (
    Construction,
    add_wrap_geom,
    ellipsoid_stand_in,
    native_construction,
    torus_stand_in,
)
from converters.model import Frame, GeometryPath, Model, PathPoint, PathWrap, WrapObject

__all__ = ["PathOptions", "PathNote", "add_paths"]


@dataclass
class PathOptions:
    """Choices the writer cannot make alone; keys are ``(path name, wrap object or point name)``."""

    segments: dict[tuple[str, str], int | list[int]] = field(default_factory=dict)
    """segment(s) of a wrap: 0 is between the path's first and second point (PathPointSet order)"""
    constructions: dict[tuple[str, str], Construction | None] = field(default_factory=dict)
    """stand-in for a wrap object (None: leave the wrap out)"""
    conditionals: dict[tuple[str, str], str] = field(default_factory=dict)
    """``"active"`` (a fixed point, the default), ``"omit"``, or ``"slide"`` onto a same-body
    neighbour (:mod:`converters.mjcf.conditional`) for a ConditionalPathPoint"""
    leave_out: dict[tuple[str, str], str] = field(default_factory=dict)
    """wraps to leave out, with the reason (e.g. it never wraps in the reference)"""
    fit: set[tuple[str, str]] = field(default_factory=set)
    """native wraps to fit all the same (they stand in for others left out of their segment)"""
    locations: dict[tuple[str, str], tuple[float, float, float]] = field(default_factory=dict)
    """fitted location of a kept conditional point, in its frame [m]"""
    slides: dict[tuple[str, str], tuple[float, ...]] = field(default_factory=dict)
    """fitted quartic s(q) (highest degree first) of a ``"slide"`` conditional point"""


@dataclass(frozen=True)
class PathNote:
    """An approximation in one path, for the conversion report; the path report measures its effect."""

    path: str
    what: str
    source: str
    max_error: float = float("nan")
    unit: str = "m"


def _segments_in_range(path: GeometryPath, wrap: PathWrap, kept: list[int]) -> list[int]:
    """Segments (indices into ``kept``) a PathWrap may apply to."""
    first, last = wrap.point_range
    if first < 1 or last < 1:
        lo, hi = 0, len(path.points) - 1
    else:
        lo, hi = first - 1, last - 1
    return [k for k in range(len(kept) - 1) if lo <= kept[k] and kept[k + 1] <= hi]


def _segment_distance(center: NDArray[np.float64], a: NDArray[np.float64], b: NDArray[np.float64]) -> float:
    ab = b - a
    t = np.clip(float((center - a) @ ab) / max(float(ab @ ab), 1e-18), 0.0, 1.0)
    return float(np.linalg.norm(a + t * ab - center))


def add_paths(
    model: Model,
    spec: mujoco.MjSpec,
    body_frames: dict[str, NDArray[np.float64]],
    primaries: dict[str, CoordinateJoint],
    default_qpos: Callable[[mujoco.MjModel, list[MovingAxis]], NDArray[np.float64]],
    options: PathOptions | None = None,
) -> tuple[list[TendonPlan], list[MovingAxis], list[PathNote]]:
    """Add sites, moving-point bodies, wrap geoms and one spatial tendon per path."""
    options = options or PathOptions()
    moving: list[MovingAxis] = []
    notes: list[PathNote] = []
    plans: list[TendonPlan] = []
    kept_points: list[list[int]] = []
    for path in model.paths:
        kept, points = _kept_points(model, path, options, notes)
        sites = add_point_sites(model, spec, path, points, body_frames, primaries, moving)
        plans.append(TendonPlan(path.name, [p.name for p in points], sites))
        kept_points.append(kept)
    for axis in moving:
        if axis.max_error_m > 0:
            notes.append(
                PathNote(
                    axis.joint.split("/")[0],
                    f"moving point slide {axis.joint} follows {axis.coordinate} through a quartic fit",
                    axis.source,
                    axis.max_error_m,
                    "m",
                )
            )
    compiled = spec.compile()
    data = mujoco.MjData(compiled)
    data.qpos[:] = default_qpos(compiled, moving)
    mujoco.mj_kinematics(compiled, data)
    for path, plan, kept in zip(model.paths, plans, kept_points, strict=True):
        _place_wraps(model, spec, compiled, data, body_frames, path, plan, kept, options, notes)
        _add_tendon(spec, path, plan)
    return plans, moving, notes


def _kept_points(
    model: Model, path: GeometryPath, options: PathOptions, notes: list[PathNote]
) -> tuple[list[int], list[PathPoint]]:
    """Indices of the points that get a site, and the points as written (conditionals resolved)."""
    choices = {
        p.name: options.conditionals.get((path.name, p.name), "active")
        for p in path.points
        if p.active_range is not None
    }
    kept = {i for i, p in enumerate(path.points) if choices.get(p.name, "active") != "omit"}
    points = []
    for index in sorted(kept):
        point = path.points[index]
        key = (path.name, point.name)
        if point.active_range is None:
            points.append(point)
            continue
        r, choice = point.active_range, choices[point.name]
        anchor = anchor_of(path, index, kept) if choice == "slide" else None
        if anchor is not None:
            coefficients = options.slides.get(key) or step_fit(model, point)
            point = sliding_point(point, anchor, coefficients)
            what = f"slides onto {anchor.name} by a quartic of {r.coordinate} (OpenSim: a step)"
        else:
            what = "is always there"
            if key in options.locations:
                point = replace(point, location_m=options.locations[key])
                what += ", at a fitted location"
        notes.append(
            PathNote(
                path.name,
                f"conditional point {point.name} ({r.coordinate} in [{r.lo:.4g}, {r.hi:.4g}]) {what}",
                point.source,
            )
        )
        points.append(point)
    for point in path.points:
        if point.active_range is not None and choices[point.name] == "omit":
            r = point.active_range
            notes.append(
                PathNote(
                    path.name,
                    f"conditional point {point.name} ({r.coordinate} in [{r.lo:.4g}, {r.hi:.4g}]) is left out",
                    point.source,
                )
            )
    return sorted(kept), points


def _wrap_pose_in_ground(
    compiled: mujoco.MjModel, data: mujoco.MjData, body_frames: dict, model: Model, wrap: WrapObject
) -> NDArray[np.float64]:
    local = frame_in_body(body_frames, Frame(wrap.body, wrap.translation_m, wrap.orientation_xyz_rad))
    body = np.eye(4)
    if wrap.body != model.ground:
        body[:3, :3] = data.xmat[compiled.body(wrap.body).id].reshape(3, 3)
        body[:3, 3] = data.xpos[compiled.body(wrap.body).id]
    return body @ local


def _place_wraps(
    model: Model,
    spec: mujoco.MjSpec,
    compiled: mujoco.MjModel,
    data: mujoco.MjData,
    body_frames: dict,
    path: GeometryPath,
    plan: TendonPlan,
    kept: list[int],
    options: PathOptions,
    notes: list[PathNote],
) -> None:
    site_xpos = np.array([data.site(s).xpos for s in plan.sites])
    taken: dict[int, str] = {}
    for wrap_use in path.wraps:
        wrap = model.wrap_object(wrap_use.wrap_object)
        key = (path.name, wrap.name)
        if not wrap.active:
            continue  # OpenSim skips inactive wrap objects too
        if key in options.leave_out:
            notes.append(PathNote(path.name, f"wrap {wrap.name} left out: {options.leave_out[key]}", wrap_use.source))
            continue
        candidates = _segments_in_range(path, wrap_use, kept)
        if not candidates:
            notes.append(
                PathNote(
                    path.name,
                    f"wrap {wrap.name} left out: no segment of its range {wrap_use.point_range} remains",
                    wrap_use.source,
                )
            )
            continue
        pose = _wrap_pose_in_ground(compiled, data, body_frames, model, wrap)
        if key in options.segments:
            wanted = options.segments[key]
            wanted = [wanted] if isinstance(wanted, int) else list(wanted)
            # OpenSim's segment s starts at point s; with points left out it lies in the segment spanning it
            segments = sorted({k for k in candidates for w in wanted if kept[k] <= w < kept[k + 1]}) or candidates[:1]
        else:
            segments = [min(candidates, key=lambda k: _segment_distance(pose[:3, 3], site_xpos[k], site_xpos[k + 1]))]
        first = segments[0]
        if key in options.constructions:
            construction = options.constructions[key]
        elif wrap.kind in ("sphere", "cylinder"):
            construction = native_construction(wrap)
        elif wrap.kind == "ellipsoid":
            construction = ellipsoid_stand_in(wrap, _bend_normal(pose, site_xpos[first], site_xpos[first + 1]))
        else:
            construction = torus_stand_in(wrap)
        if construction is None:
            notes.append(PathNote(path.name, f"{wrap.kind} {wrap.name} left out (no MuJoCo counterpart)", wrap.source))
            continue
        if len(segments) > 1 and construction.side_m is not None:
            # A side site pulls the path round on every segment it is on. OpenSim's ellipsoid only wraps a
            # segment that cuts it, so its stand-in loses the side; a constrained cylinder keeps one segment.
            if wrap.kind == "ellipsoid":
                construction = replace(construction, side_m=None)
            else:
                segments = segments[:1]
        free = [k for k in segments if k not in taken]
        for k in segments:
            if k in taken:
                notes.append(
                    PathNote(
                        path.name,
                        f"wrap {wrap.name} left out of segment {kept[k] + 1}-"
                        f"{kept[k + 1] + 1}, which already wraps {taken[k]}",
                        wrap_use.source,
                    )
                )
        if not free:
            continue
        for k in free:
            taken[k] = wrap.name
        if wrap.kind not in ("sphere", "cylinder") or key in options.constructions:
            notes.append(
                PathNote(path.name, f"{wrap.kind} {wrap.name} replaced by {construction.description}", wrap.source)
            )
        if len(free) > 1:
            notes.append(
                PathNote(
                    path.name,
                    f"wrap {wrap.name} placed on segments "
                    f"{', '.join(f'{kept[k] + 1}-{kept[k + 1] + 1}' for k in free)} (OpenSim "
                    "picks one of them per pose)",
                    wrap_use.source,
                )
            )
        parent = spec.worldbody if wrap.body == model.ground else spec.body(wrap.body)
        local = frame_in_body(body_frames, Frame(wrap.body, wrap.translation_m, wrap.orientation_xyz_rad))
        fitted = key in options.constructions
        to_fit = not fitted and (wrap.kind in ("ellipsoid", "torus") or key in options.fit)
        geom, side = add_wrap_geom(
            spec, parent, local, f"{path.name}/{wrap.name}", construction, wrap.source, spare_side=to_fit
        )
        plan.wraps.append(
            {
                "wrap_object": wrap.name,
                "kind": wrap.kind,
                "geom": geom,
                "sidesite": side,
                "segments": free,
                "construction": construction.description,
                "geom_kind": construction.kind,
                "fit": to_fit,
            }
        )


def _bend_normal(pose: NDArray[np.float64], a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    """Normal of the plane through ``a``, ``b`` and the wrap centre, in the wrap frame."""
    normal = np.cross(a - pose[:3, 3], b - pose[:3, 3])
    return pose[:3, :3].T @ normal


def _add_tendon(spec: mujoco.MjSpec, path: GeometryPath, plan: TendonPlan) -> None:
    tendon = spec.add_tendon(name=path.name)
    tendon.info = path.source
    tendon.group = 0
    wraps = {k: w for w in plan.wraps for k in w["segments"]}
    for k, site in enumerate(plan.sites):
        tendon.wrap_site(site)
        if k in wraps:
            tendon.wrap_geom(wraps[k]["geom"], wraps[k]["sidesite"] or "")
