"""An OpenSim path computed as OpenSim 4.6's GeometryPath computes it (compiled).

``compute_path`` is ``GeometryPath::computePath``: the active points, then ``applyWrapObjects`` (each
path wrap in order over the segments of its point range, the segment whose wrapping lengthens the
path least, a mandatory wrap at once, up to 8 passes while the length changes by 0.5 mm or more, the
first two wraps swapped once when the first misses and the second has a point inside it), then
``calcLengthAfterPathComputation``. The path is a list of entries: a path point (kind 0, its row) or
the first or second tangent point of a path wrap (kinds 1 and 2, the wrap's row), each with its
MuJoCo body and its location in that body.

``generalized_force`` is ``GeometryPath::produceForces`` for a unit tension, as MuJoCo generalized
forces: a point force wherever the path changes body, through each body's point Jacobian, and the
work of a moving point moving on its body, on its coordinate. Moment arms are then OpenSim's by
construction (its MomentArmSolver applies the same forces), and the lengthening speed is
``-Q . qvel``.

The wraps' previous results (``PathWrap::getPreviousWrap``) live in ``previous``, one row per path wrap,
kept between calls as OpenSim keeps them between realizations.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
from numba import njit

from upexdyn_mj.runtime.opensim_paths.geometry import point_active, point_location, point_slope, to_body, to_ground
from upexdyn_mj.runtime.opensim_paths.tables import MOVING
from upexdyn_mj.runtime.opensim_paths.wrapping import wrap_line
from upexdyn_mj.runtime.registry import CACHE
from upexdyn_mj.runtime.wraps.common import (
    FLAG,
    INSIDE_RADIUS,
    LENGTH,
    MANDATORY_WRAP,
    NO_WRAP,
    R1,
    R2,
    RESULT_SIZE,
    WRAPPED,
)

__all__ = ["compute_path", "path_length", "generalized_force", "MAX_ENTRIES", "ENTRY_COLUMNS"]

MAX_ENTRIES = 64
ENTRY_COLUMNS = 6  # kind, row, body, local x, y, z
# compiled code cannot read MuJoCo's enums: their values, frozen into it by name
_MJ_HINGE, _MJ_SLIDE = int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE)
_SIGNIFICANT_M = np.finfo(float).eps ** 0.875  # SimTK::SignificantReal: closer points have no direction


@njit(cache=CACHE, error_model="numpy")
def _keep(result: np.ndarray, previous: np.ndarray) -> None:
    previous[:] = result
    previous[12] = np.nan  # WrapResult::operator= leaves factor NaN


@njit(cache=CACHE, error_model="numpy")
def _reset(previous: np.ndarray) -> None:
    for k in range(3):
        previous[R1 + k] = -np.inf
        previous[R2 + k] = -np.inf
        previous[9 + k] = -np.inf
    previous[LENGTH] = 0.0


@njit(cache=CACHE, error_model="numpy")
def _remove(entries: np.ndarray, n: int, at: int) -> int:
    for k in range(at, n - 1):
        entries[k, :] = entries[k + 1, :]
    return n - 1


@njit(cache=CACHE, error_model="numpy")
def _insert(entries: np.ndarray, n: int, at: int, kind: int, row: int, body: int, local: np.ndarray) -> int:
    for k in range(n, at, -1):
        entries[k, :] = entries[k - 1, :]
    entries[at, 0], entries[at, 1], entries[at, 2] = kind, row, body
    entries[at, 3:6] = local
    return n + 1


@njit(cache=CACHE, error_model="numpy")
def _fresh(entries: np.ndarray, k: int, xpos: np.ndarray, xmat: np.ndarray, out: np.ndarray) -> None:
    """Entry ``k`` in ground from its location now (what ``getLocation`` and a frame transform give)."""
    to_ground(xpos, xmat, int(entries[k, 2]), entries[k, 3:6], out)


@njit(cache=CACHE, error_model="numpy")
def _ground(entries: np.ndarray, k: int, xpos: np.ndarray, xmat: np.ndarray, cache: np.ndarray,
            out: np.ndarray) -> None:
    """Entry ``k`` in ground as ``Point::getLocationInGround`` gives it: a tangent point's is cached at its
    first query in the path computation and kept when the wrap moves the point later on
    (``PathWrapPoint::setLocation`` does not invalidate the cache), so OpenSim 4.6 measures lengths and
    force directions from the tangent points of an earlier pass of ``applyWrapObjects``."""
    kind = int(entries[k, 0])
    if kind == 0:
        _fresh(entries, k, xpos, xmat, out)
        return
    w, j = int(entries[k, 1]), kind - 1
    if cache[w, j, 0] == 0.0:
        _fresh(entries, k, xpos, xmat, cache[w, j, 1:4])
        cache[w, j, 0] = 1.0
    out[:] = cache[w, j, 1:4]


@njit(cache=CACHE, error_model="numpy")
def _wrap_object_of(entries: np.ndarray, k: int, wraps: np.ndarray) -> int:
    """The wrap object of entry ``k`` (-1 for a path point)."""
    if int(entries[k, 0]) == 0:
        return -1
    return int(wraps[int(entries[k, 1]), 0])


@njit(cache=CACHE, error_model="numpy")
def path_length(entries: np.ndarray, n: int, wraps: np.ndarray, wrap_length: np.ndarray, xpos: np.ndarray,
                xmat: np.ndarray, cache: np.ndarray) -> float:
    """calcLengthAfterPathComputation: straight segments, and each wrap's own length over its surface."""
    length = 0.0
    a, b = np.empty(3), np.empty(3)
    _ground(entries, 0, xpos, xmat, cache, a)
    for k in range(1, n):
        _ground(entries, k, xpos, xmat, cache, b)
        w1, w2 = _wrap_object_of(entries, k - 1, wraps), _wrap_object_of(entries, k, wraps)
        if w1 >= 0 and w1 == w2:
            if int(entries[k, 0]) == 2:  # PathWrapPoint 2 carries the wrap length; point 1 carries 0
                length += wrap_length[int(entries[k, 1])]
        else:
            length += math.sqrt((a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2 + (a[2] - b[2]) ** 2)
        a[:] = b
    return length


@njit(cache=CACHE, error_model="numpy")
def _wrap_segment(entries: np.ndarray, k1: int, k2: int, obj: int, objects: np.ndarray, method: int,
                  single: bool, previous: np.ndarray, result: np.ndarray, xpos: np.ndarray, xmat: np.ndarray) -> int:
    """WrapObject::wrapPathSegment: the two entries in the wrap object's frame, wrapLine, and the
    tangent points back in the wrap object's body frame when it wrapped."""
    body = int(objects[obj, 1])
    g, local = np.empty(3), np.empty(3)
    p = np.empty((2, 3))
    for j, k in enumerate((k1, k2)):
        _fresh(entries, k, xpos, xmat, g)
        to_body(xpos, xmat, body, g, local)
        for r in range(3):  # R^T (local - t): the wrap frame in its body is (R, t)
            p[j, r] = (objects[obj, 2 + r] * (local[0] - objects[obj, 11]) + objects[obj, 5 + r]
                       * (local[1] - objects[obj, 12]) + objects[obj, 8 + r] * (local[2] - objects[obj, 13]))
    code = wrap_line(int(objects[obj, 0]), p[0], p[1], objects[obj, 14:17], int(objects[obj, 17]),
                     int(objects[obj, 18]), method, single, previous, result)
    if result[FLAG] == 1.0 and code > 0:
        for start in (R1, R2):
            v = result[start:start + 3].copy()
            for r in range(3):
                result[start + r] = objects[obj, 11 + r] + (objects[obj, 2 + 3 * r] * v[0]
                                                             + objects[obj, 3 + 3 * r] * v[1]
                                                             + objects[obj, 4 + 3 * r] * v[2])
    return code


@njit(cache=CACHE, error_model="numpy")
def _length_change(entries: np.ndarray, k1: int, k2: int, result: np.ndarray, body: int, xpos: np.ndarray,
                   xmat: np.ndarray, cache: np.ndarray) -> float:
    """GeometryPath::calcPathLengthChange: the wrapped segment's length less the straight one's."""
    a, b, r1, r2 = np.empty(3), np.empty(3), np.empty(3), np.empty(3)
    _ground(entries, k1, xpos, xmat, cache, a)
    _ground(entries, k2, xpos, xmat, cache, b)
    to_ground(xpos, xmat, body, result[R1:R1 + 3], r1)
    to_ground(xpos, xmat, body, result[R2:R2 + 3], r2)
    return (np.linalg.norm(a - r1) + result[LENGTH] + np.linalg.norm(r2 - b)) - np.linalg.norm(a - b)


@njit(cache=CACHE, error_model="numpy")
def _find_wrap_points(entries: np.ndarray, n: int, w: int) -> int:
    for k in range(n):
        if int(entries[k, 0]) == 1 and int(entries[k, 1]) == w:
            return k
    return -1


@njit(cache=CACHE, error_model="numpy")
def compute_path(path: np.ndarray, points: np.ndarray, functions: np.ndarray, coordinates: np.ndarray,
                 wraps: np.ndarray, objects: np.ndarray, qpos: np.ndarray, xpos: np.ndarray, xmat: np.ndarray,
                 previous: np.ndarray, wrap_length: np.ndarray, entries: np.ndarray,
                 cache: np.ndarray) -> tuple[int, float]:
    """(number of entries, length [m]) of the path ``path`` (a row of the paths table); ``cache`` (path
    wraps x 2 x 4) holds the tangent points' ground locations for this computation and what follows it
    (:func:`generalized_force`)."""
    first_point, n_points, first_wrap, n_wraps = path[0], path[1], path[2], path[3]
    cache[first_wrap:first_wrap + n_wraps, :, 0] = 0.0
    n = 0
    local = np.empty(3)
    for i in range(first_point, first_point + n_points):
        if point_active(points, i, coordinates, qpos):
            point_location(points, i, functions, coordinates, qpos, local)
            n = _insert(entries, n, n, 0, i, int(points[i, 0]), local)
    if n_wraps > 0:
        n = _apply_wraps(first_point, n_points, first_wrap, n_wraps, points, coordinates, wraps, objects, qpos,
                         xpos, xmat, previous, wrap_length, entries, n, cache)
    return n, path_length(entries, n, wraps, wrap_length, xpos, xmat, cache)


@njit(cache=CACHE, error_model="numpy")
def _apply_wraps(first_point, n_points, first_wrap, n_wraps, points, coordinates, wraps, objects, qpos,  # type: ignore[no-untyped-def]
                 xpos, xmat, previous, wrap_length, entries, n, cache) -> int:
    order = np.arange(n_wraps)
    result_codes = np.zeros(n_wraps, dtype=np.int64)
    result, best = np.empty(RESULT_SIZE), np.empty(RESULT_SIZE)
    max_iterations = 1 if n_wraps < 2 else 8
    last_length = np.inf
    for kk in range(max_iterations):
        for i in range(n_wraps):
            result_codes[i] = NO_WRAP
            w = first_wrap + order[i]
            at = _find_wrap_points(entries, n, w)
            if at >= 0:
                n = _remove(entries, n, at)
                n = _remove(entries, n, at)
            obj = int(wraps[w, 0])
            if objects[obj, 19] == 0.0:
                continue
            start_point, end_point = int(wraps[w, 2]), int(wraps[w, 3])
            wrap_start = 0 if start_point < 1 else start_point - 1
            wrap_end = n_points - 1 if end_point < 1 else end_point - 1
            jfwd = wrap_start
            while jfwd <= wrap_end and not point_active(points, first_point + jfwd, coordinates, qpos):
                jfwd += 1
            if jfwd > wrap_end:
                return n
            jrev = wrap_end
            while jrev >= wrap_start and not point_active(points, first_point + jrev, coordinates, qpos):
                jrev -= 1
            if jrev < wrap_start:
                return n
            start, end = -1, -1
            for k in range(n):
                if int(entries[k, 0]) == 0 and int(entries[k, 1]) == first_point + jfwd:
                    start = k
                if int(entries[k, 0]) == 0 and int(entries[k, 1]) == first_point + jrev:
                    end = k
            if start == -1 or end == -1:
                return n
            found, best_end = False, -1
            min_change = np.inf
            for pt1 in range(start, end):
                pt2 = pt1 + 1
                o1, o2 = _wrap_object_of(entries, pt1, wraps), _wrap_object_of(entries, pt2, wraps)
                if o1 < 0 or o2 < 0 or o1 != o2:
                    code = _wrap_segment(entries, pt1, pt2, obj, objects, int(wraps[w, 1]), n_wraps == 1,
                                         previous[w], result, xpos, xmat)
                    result_codes[i] = code
                    if code == MANDATORY_WRAP:
                        best[:] = result
                        best_end = pt2
                        _keep(result, previous[w])
                        found = True
                        break
                    if code == WRAPPED:
                        change = _length_change(entries, pt1, pt2, result, int(objects[obj, 1]), xpos, xmat,
                                                cache)
                        if change < min_change:
                            best[:] = result
                            best_end = pt2
                            _keep(result, previous[w])
                            min_change = change
                            found = True
            if not found:
                _reset(previous[w])
            else:
                wrap_length[w] = best[LENGTH]
                body = int(objects[obj, 1])
                n = _insert(entries, n, best_end, 1, w, body, best[R1:R1 + 3])
                n = _insert(entries, n, best_end + 1, 2, w, body, best[R2:R2 + 3])
        length = path_length(entries, n, wraps, wrap_length, xpos, xmat, cache)
        if abs(length - last_length) < 0.0005:
            break
        last_length = length
        if kk == 0 and n_wraps > 1 and result_codes[0] == NO_WRAP and result_codes[1] == INSIDE_RADIUS:
            order[0], order[1] = 1, 0
            at = _find_wrap_points(entries, n, first_wrap)
            if at >= 0:
                n = _remove(entries, n, at)
                n = _remove(entries, n, at)
    return n


@njit(cache=CACHE, error_model="numpy")
def _add_point_force(body: int, point: np.ndarray, force: np.ndarray, body_parentid: np.ndarray,
                     body_jntadr: np.ndarray, body_jntnum: np.ndarray, jnt_type: np.ndarray,
                     jnt_dofadr: np.ndarray, xanchor: np.ndarray, xaxis: np.ndarray, out: np.ndarray) -> None:
    """out += J(point)^T force for a point on ``body``: every hinge and slide from it to the world."""
    while body > 0:
        for j in range(body_jntadr[body], body_jntadr[body] + body_jntnum[body]):
            dof = jnt_dofadr[j]
            a = xaxis[j]
            if jnt_type[j] == _MJ_HINGE:
                r0, r1, r2 = point[0] - xanchor[j, 0], point[1] - xanchor[j, 1], point[2] - xanchor[j, 2]
                out[dof] += (force[0] * (a[1] * r2 - a[2] * r1) + force[1] * (a[2] * r0 - a[0] * r2)
                             + force[2] * (a[0] * r1 - a[1] * r0))
            elif jnt_type[j] == _MJ_SLIDE:
                out[dof] += force[0] * a[0] + force[1] * a[1] + force[2] * a[2]
        body = body_parentid[body]


@njit(cache=CACHE, error_model="numpy")
def generalized_force(entries: np.ndarray, n: int, points: np.ndarray, functions: np.ndarray,
                      coordinates: np.ndarray, qpos: np.ndarray, xpos: np.ndarray, xmat: np.ndarray,
                      body_parentid: np.ndarray, body_jntadr: np.ndarray, body_jntnum: np.ndarray,
                      jnt_type: np.ndarray, jnt_dofadr: np.ndarray, xanchor: np.ndarray, xaxis: np.ndarray,
                      cache: np.ndarray, out: np.ndarray) -> None:
    """``out`` (nv) = the generalized forces of a unit tension along the path (GeometryPath::produceForces):
    directions between the points' (cached) ground locations, each force at the point's location now."""
    out[:] = 0.0
    here, there, direction, force, slope, slope_g = (np.empty(3), np.empty(3), np.empty(3), np.empty(3),
                                                     np.empty(3), np.empty(3))
    previous_body = -1
    previous_direction = np.zeros(3)
    at = np.empty(3)
    for i in range(n):
        body = int(entries[i, 2])
        _ground(entries, i, xpos, xmat, cache, here)
        force[:] = 0.0
        if previous_body >= 0 and body != previous_body:
            force -= previous_direction
        if i < n - 1 and int(entries[i + 1, 2]) != body:
            _ground(entries, i + 1, xpos, xmat, cache, there)
            direction[:] = there - here
            norm = np.linalg.norm(direction)
            if norm >= _SIGNIFICANT_M:
                direction /= norm
            else:
                direction[:] = np.nan  # coincident points: NaN, as OpenSim's direction
            force += direction
            for k, sign in ((i, 1.0), (i + 1, -1.0)):  # a moving point's own motion, on its x coordinate
                if int(entries[k, 0]) == 0 and int(points[int(entries[k, 1]), 16]) == MOVING:
                    row = int(entries[k, 1])
                    point_slope(points, row, functions, coordinates, qpos, slope)
                    b = int(entries[k, 2])
                    for r in range(3):
                        slope_g[r] = xmat[b, 3 * r] * slope[0] + xmat[b, 3 * r + 1] * slope[1] + xmat[b, 3 * r + 2] \
                            * slope[2]
                    c = int(points[row, 17])
                    dof = int(coordinates[c, 1])
                    if dof >= 0:  # value = (qpos - offset) / slope: a force on the value is force / slope on qpos
                        out[dof] += sign * np.dot(slope_g, direction) / coordinates[c, 2]
            previous_body = body
            previous_direction[:] = direction
        else:
            previous_body = -1
            previous_direction[:] = 0.0
        if force[0] != 0.0 or force[1] != 0.0 or force[2] != 0.0:
            _fresh(entries, i, xpos, xmat, at)
            _add_point_force(body, at, force, body_parentid, body_jntadr, body_jntnum, jnt_type, jnt_dofadr,
                             xanchor, xaxis, out)
