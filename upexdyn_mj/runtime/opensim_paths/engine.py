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

Speed: 3-vectors are tuples and the buffers of one computation come from one allocation, since a
heap allocation costs as much as a small wrap; and within one ``compute_path`` a wrap called again
with bit-identical inputs (the same segment, the same previous wrap: the later passes of
``applyWrapObjects`` mostly repeat the first) returns its stored result instead of wrapping again.
Every wrap is a pure function of those inputs, so results are unchanged to the bit.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
from numba import njit

from upexdyn_mj.runtime.opensim_paths.geometry import (
    entry_ground,
    entry_location,
    point_active,
    point_location,
    to_body,
    to_ground,
)
from upexdyn_mj.runtime.opensim_paths.kept_wraps import ELLIPSOID, NEAR_COLUMNS, NEAR_SLOTS, keep_wrap, recall_kept
from upexdyn_mj.runtime.opensim_paths.produced_forces import generalized_force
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

__all__ = [
    "compute_path",
    "path_length",
    "generalized_force",
    "MAX_ENTRIES",
    "ENTRY_COLUMNS",
    "NEAR_SLOTS",
    "NEAR_COLUMNS",
]

MAX_ENTRIES = 64
ENTRY_COLUMNS = 6  # kind, row, body, local x, y, z
# compiled code cannot read MuJoCo's enums: their values, frozen into it by name
_MJ_HINGE, _MJ_SLIDE = int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE)
_SIGNIFICANT_M = np.finfo(float).eps ** 0.875  # SimTK::SignificantReal: closer points have no direction
_SLOTS = 8  # wrap results remembered per path wrap in one computation (one per segment it was tried on)
_KEY = 6 + RESULT_SIZE  # a remembered wrap's inputs: both ends in the wrap frame, the previous wrap
_MEMO = _KEY + 1 + RESULT_SIZE  # ... then its code and its result
_BUFFERS = 2 * RESULT_SIZE + 6  # a wrap's result, the best one, a segment's ends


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


@njit(cache=CACHE, error_model="numpy", inline="always")
def _remove(entries: np.ndarray, n: int, at: int) -> int:
    for k in range(at, n - 1):
        for c in range(ENTRY_COLUMNS):
            entries[k, c] = entries[k + 1, c]
    return n - 1


@njit(cache=CACHE, error_model="numpy", inline="always")
def _insert(entries: np.ndarray, n: int, at: int, kind: int, row: int, body: int, x: float, y: float, z: float) -> int:
    for k in range(n, at, -1):
        for c in range(ENTRY_COLUMNS):
            entries[k, c] = entries[k - 1, c]
    entries[at, 0], entries[at, 1], entries[at, 2] = kind, row, body
    entries[at, 3], entries[at, 4], entries[at, 5] = x, y, z
    return n + 1


@njit(cache=CACHE, error_model="numpy")
def _cache_tangent_point(entries: np.ndarray, k: int, xpos: np.ndarray, xmat: np.ndarray, cache: np.ndarray) -> None:
    """The ground location of tangent point entry ``k`` into ``cache`` unless it has one already."""
    w, j = int(entries[k, 1]), int(entries[k, 0]) - 1
    if cache[w, j, 0] == 0.0:
        cache[w, j, 1], cache[w, j, 2], cache[w, j, 3] = entry_location(entries, k, xpos, xmat)
        cache[w, j, 0] = 1.0


@njit(cache=CACHE, error_model="numpy", inline="always")
def _distance(a: tuple[float, float, float], b: tuple[float, float, float]) -> float:
    """``(a - b).norm()`` as SimTK's Vec3 computes it: sqrt of the squares summed in order."""
    dx, dy, dz = a[0] - b[0], a[1] - b[1], a[2] - b[2]
    return math.sqrt(dx * dx + dy * dy + dz * dz)


@njit(cache=CACHE, error_model="numpy", inline="always")
def _wrap_object_of(entries: np.ndarray, k: int, wraps: np.ndarray) -> int:
    """The wrap object of entry ``k`` (-1 for a path point)."""
    if int(entries[k, 0]) == 0:
        return -1
    return int(wraps[int(entries[k, 1]), 0])


@njit(cache=CACHE, error_model="numpy")
def path_length(
    entries: np.ndarray,
    n: int,
    wraps: np.ndarray,
    wrap_length: np.ndarray,
    xpos: np.ndarray,
    xmat: np.ndarray,
    cache: np.ndarray,
) -> float:
    """calcLengthAfterPathComputation: straight segments, and each wrap's own length over its surface."""
    length = 0.0
    a = entry_ground(entries, 0, xpos, xmat, cache)
    for k in range(1, n):
        b = entry_ground(entries, k, xpos, xmat, cache)
        w1, w2 = _wrap_object_of(entries, k - 1, wraps), _wrap_object_of(entries, k, wraps)
        if w1 >= 0 and w1 == w2:
            if int(entries[k, 0]) == 2:  # PathWrapPoint 2 carries the wrap length; point 1 carries 0
                length += wrap_length[int(entries[k, 1])]
        else:
            length += _distance(a, b)
        a = b
    return length


@njit(cache=CACHE, error_model="numpy")
def _segment_ends(
    entries: np.ndarray,
    k1: int,
    k2: int,
    obj: int,
    objects: np.ndarray,
    xpos: np.ndarray,
    xmat: np.ndarray,
    ends: np.ndarray,
) -> None:
    """WrapObject::wrapPathSegment's first half: the two entries in the wrap object's frame (ends[0:6])."""
    body = int(objects[obj, 1])
    for j in range(2):
        g = entry_location(entries, k1 if j == 0 else k2, xpos, xmat)
        local = to_body(xpos, xmat, body, g[0], g[1], g[2])
        for r in range(3):  # R^T (local - t): the wrap frame in its body is (R, t)
            ends[3 * j + r] = (
                objects[obj, 2 + r] * (local[0] - objects[obj, 11])
                + objects[obj, 5 + r] * (local[1] - objects[obj, 12])
                + objects[obj, 8 + r] * (local[2] - objects[obj, 13])
            )


@njit(cache=CACHE, error_model="numpy")
def _wrap_ends(
    obj: int, objects: np.ndarray, method: int, single: bool, previous: np.ndarray, result: np.ndarray, ends: np.ndarray
) -> int:
    """WrapObject::wrapPathSegment's second half: wrapLine, and the tangent points back in the wrap
    object's body frame when it wrapped."""
    code = wrap_line(
        int(objects[obj, 0]),
        ends[0:3],
        ends[3:6],
        objects[obj, 14:17],
        int(objects[obj, 17]),
        int(objects[obj, 18]),
        method,
        single,
        previous,
        result,
    )
    if result[FLAG] == 1.0 and code > 0:
        for start in (R1, R2):
            v0, v1, v2 = result[start], result[start + 1], result[start + 2]
            for r in range(3):
                result[start + r] = objects[obj, 11 + r] + (
                    objects[obj, 2 + 3 * r] * v0 + objects[obj, 3 + 3 * r] * v1 + objects[obj, 4 + 3 * r] * v2
                )
    return code


@njit(cache=CACHE, error_model="numpy")
def _recall(
    memo: np.ndarray,
    bits: np.ndarray,
    count: int,
    i: int,
    ends_bits: np.ndarray,
    previous_bits: np.ndarray,
    result: np.ndarray,
) -> int:
    """The code of a remembered wrap of path wrap ``i`` with these exact inputs (its result into
    ``result``), or -1. Inputs are compared as bits: NaN equals NaN, -0 differs from 0."""
    for s in range(min(count, _SLOTS)):
        same = True
        for k in range(6):
            if bits[i, s, k] != ends_bits[k]:
                same = False
                break
        if same:
            for k in range(RESULT_SIZE):
                if bits[i, s, 6 + k] != previous_bits[k]:
                    same = False
                    break
        if same:
            for k in range(RESULT_SIZE):
                result[k] = memo[i, s, _KEY + 1 + k]
            return int(memo[i, s, _KEY])
    return -1


@njit(cache=CACHE, error_model="numpy")
def _remember(
    memo: np.ndarray, counts: np.ndarray, i: int, ends: np.ndarray, previous: np.ndarray, code: int, result: np.ndarray
) -> None:
    s = int(counts[i]) % _SLOTS
    counts[i] += 1.0
    for k in range(6):
        memo[i, s, k] = ends[k]
    for k in range(RESULT_SIZE):
        memo[i, s, 6 + k] = previous[k]
        memo[i, s, _KEY + 1 + k] = result[k]
    memo[i, s, _KEY] = code


@njit(cache=CACHE, error_model="numpy")
def _length_change(
    entries: np.ndarray,
    k1: int,
    k2: int,
    result: np.ndarray,
    body: int,
    xpos: np.ndarray,
    xmat: np.ndarray,
    cache: np.ndarray,
) -> float:
    """GeometryPath::calcPathLengthChange: the wrapped segment's length less the straight one's."""
    a = entry_ground(entries, k1, xpos, xmat, cache)
    b = entry_ground(entries, k2, xpos, xmat, cache)
    r1 = to_ground(xpos, xmat, body, result[R1], result[R1 + 1], result[R1 + 2])
    r2 = to_ground(xpos, xmat, body, result[R2], result[R2 + 1], result[R2 + 2])
    return (_distance(a, r1) + result[LENGTH] + _distance(r2, b)) - _distance(a, b)


@njit(cache=CACHE, error_model="numpy", inline="always")
def _find_wrap_points(entries: np.ndarray, n: int, w: int) -> int:
    for k in range(n):
        if int(entries[k, 0]) == 1 and int(entries[k, 1]) == w:
            return k
    return -1


@njit(cache=CACHE, error_model="numpy")
def compute_path(
    path: np.ndarray,
    points: np.ndarray,
    functions: np.ndarray,
    coordinates: np.ndarray,
    wraps: np.ndarray,
    objects: np.ndarray,
    qpos: np.ndarray,
    xpos: np.ndarray,
    xmat: np.ndarray,
    previous: np.ndarray,
    wrap_length: np.ndarray,
    entries: np.ndarray,
    cache: np.ndarray,
    near=None,
) -> tuple[int, float]:  # type: ignore[no-untyped-def]
    """(number of entries, length [m]) of the path ``path`` (a row of the paths table); ``cache`` (path
    wraps x 2 x 4) holds the tangent points' ground locations for this computation and what follows it
    (:func:`generalized_force`). ``near`` (path wraps + 1 x :data:`NEAR_SLOTS` x :data:`NEAR_COLUMNS`,
    zeros at first; its last row counts the computations) keeps wraps between computations: a segment
    back at its ends (:data:`NEAR_M`) reuses its wrap instead of computing it again."""
    first_point, n_points, first_wrap, n_wraps = path[0], path[1], path[2], path[3]
    for w in range(first_wrap, first_wrap + n_wraps):
        cache[w, 0, 0] = 0.0
        cache[w, 1, 0] = 0.0
    n = 0
    for i in range(first_point, first_point + n_points):
        if point_active(points, i, coordinates, qpos):
            x, y, z = point_location(points, i, functions, coordinates, qpos)
            entries[n, 0], entries[n, 1], entries[n, 2] = 0, i, int(points[i, 0])  # here, not in a helper that
            entries[n, 3], entries[n, 4], entries[n, 5] = x, y, z  # writes an array (atomic reference counts)
            n += 1
    if n_wraps > 0:
        if near is not None:  # the clock of least recent use: its last row counts the computations
            near[near.shape[0] - 1, 0, 0] += 1.0
        n = _apply_wraps(
            first_point,
            n_points,
            first_wrap,
            n_wraps,
            points,
            coordinates,
            wraps,
            objects,
            qpos,
            xpos,
            xmat,
            previous,
            wrap_length,
            entries,
            n,
            cache,
            near,
        )
    return n, path_length(entries, n, wraps, wrap_length, xpos, xmat, cache)


@njit(cache=CACHE, error_model="numpy")
def _apply_wraps(
    first_point,
    n_points,
    first_wrap,
    n_wraps,
    points,
    coordinates,
    wraps,
    objects,
    qpos,  # type: ignore[no-untyped-def]
    xpos,
    xmat,
    previous,
    wrap_length,
    entries,
    n,
    cache,
    near,
) -> int:
    # one allocation: result, best, the segment's ends, the memo's counts, then the memo (no need to clear)
    buffers = np.empty(_BUFFERS + n_wraps + n_wraps * _SLOTS * _MEMO)
    buffers[: _BUFFERS + n_wraps] = 0.0
    result, best, ends = (
        buffers[:RESULT_SIZE],
        buffers[RESULT_SIZE : 2 * RESULT_SIZE],
        buffers[2 * RESULT_SIZE : _BUFFERS],
    )
    counts = buffers[_BUFFERS : _BUFFERS + n_wraps]
    ends_bits, previous_bits = ends.view(np.uint64), previous.view(np.uint64)
    clock = near[near.shape[0] - 1, 0, 0] if near is not None else 0.0
    memo = buffers[_BUFFERS + n_wraps :].reshape((n_wraps, _SLOTS, _MEMO))
    memo_bits = memo.view(np.uint64)
    swapped = False  # the first two wraps' order
    code0, code1 = NO_WRAP, NO_WRAP
    max_iterations = 1 if n_wraps < 2 else 8
    last_length = np.inf
    for kk in range(max_iterations):
        for i in range(n_wraps):
            code_i = NO_WRAP
            wi = (1 - i) if swapped and i < 2 else i
            w = first_wrap + wi
            at = _find_wrap_points(entries, n, w)
            if at >= 0:
                n = _remove(entries, n, at)
                n = _remove(entries, n, at)
            obj = int(wraps[w, 0])
            if objects[obj, 19] == 0.0:
                if i == 0:
                    code0 = code_i
                elif i == 1:
                    code1 = code_i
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
                    _segment_ends(entries, pt1, pt2, obj, objects, xpos, xmat, ends)
                    code = _recall(memo, memo_bits, int(counts[wi]), wi, ends_bits, previous_bits[w], result)
                    if code < 0 and near is not None:
                        code = recall_kept(
                            near, w, ends, previous_bits[w], result, clock, int(objects[obj, 0]) == ELLIPSOID
                        )
                    if code < 0:
                        code = _wrap_ends(obj, objects, int(wraps[w, 1]), n_wraps == 1, previous[w], result, ends)
                        if near is not None:
                            keep_wrap(near, w, ends, previous[w], code, result, clock)
                    _remember(memo, counts, wi, ends, previous[w], code, result)
                    code_i = code
                    if code == MANDATORY_WRAP:
                        best[:] = result
                        best_end = pt2
                        _keep(result, previous[w])
                        found = True
                        break
                    if code == WRAPPED:
                        change = _length_change(entries, pt1, pt2, result, int(objects[obj, 1]), xpos, xmat, cache)
                        if change < min_change:
                            best[:] = result
                            best_end = pt2
                            _keep(result, previous[w])
                            min_change = change
                            found = True
            if i == 0:
                code0 = code_i
            elif i == 1:
                code1 = code_i
            if not found:
                _reset(previous[w])
            else:
                wrap_length[w] = best[LENGTH]
                body = int(objects[obj, 1])
                n = _insert(entries, n, best_end, 1, w, body, best[R1], best[R1 + 1], best[R1 + 2])
                n = _insert(entries, n, best_end + 1, 2, w, body, best[R2], best[R2 + 1], best[R2 + 2])
                _cache_tangent_point(entries, best_end, xpos, xmat, cache)
                _cache_tangent_point(entries, best_end + 1, xpos, xmat, cache)
        length = path_length(entries, n, wraps, wrap_length, xpos, xmat, cache)
        if abs(length - last_length) < 0.0005:
            break
        last_length = length
        if kk == 0 and n_wraps > 1 and code0 == NO_WRAP and code1 == INSIDE_RADIUS:
            swapped = True
            at = _find_wrap_points(entries, n, first_wrap)
            if at >= 0:
                n = _remove(entries, n, at)
                n = _remove(entries, n, at)
    return n
