"""Points of an OpenSim path in MuJoCo's kinematics: functions, coordinates, frames (compiled).

Everything here reads the tables of :mod:`upexdyn_mj.runtime.opensim_paths.tables` and MuJoCo's
``qpos``, ``xpos`` and ``xmat`` after ``mj_kinematics``; lengths in m.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from upexdyn_mj.runtime.opensim_paths.tables import CONDITIONAL, MOVING
from upexdyn_mj.runtime.registry import CACHE

__all__ = [
    "entry_location",
    "entry_ground",
    "function_value",
    "function_slope",
    "coordinate_value",
    "point_location",
    "point_active",
    "point_slope",
    "to_ground",
    "to_body",
]


@njit(cache=CACHE, error_model="numpy")
def _piece(x: np.ndarray, n: int, v: float) -> int:
    """SIMM's piece of ``v``: the knot interval it lies in (searchsorted left, minus one, clipped)."""
    lo, hi = 0, n
    while lo < hi:
        mid = (lo + hi) // 2
        if x[mid] < v:
            lo = mid + 1
        else:
            hi = mid
    return min(max(lo - 1, 0), n - 2)


@njit(cache=CACHE, error_model="numpy")
def function_value(functions: np.ndarray, offset: int, v: float) -> float:
    """A function record at ``v`` (its kinds: :mod:`~upexdyn_mj.runtime.opensim_paths.tables`)."""
    kind, n = int(functions[offset]), int(functions[offset + 1])
    if kind == 1:  # polynomial, highest degree first
        out = 0.0
        for k in range(n):
            out = out * v + functions[offset + 2 + k]
        return out
    x = functions[offset + 2 : offset + 2 + n]
    y = functions[offset + 2 + n : offset + 2 + 2 * n]
    b = functions[offset + 2 + 2 * n : offset + 2 + 3 * n]
    if n == 1 or v < x[0]:
        return y[0] + (v - x[0]) * b[0]
    if v > x[n - 1]:
        return y[n - 1] + (v - x[n - 1]) * b[n - 1]
    c = functions[offset + 2 + 3 * n : offset + 2 + 4 * n]
    d = functions[offset + 2 + 4 * n : offset + 2 + 5 * n]
    k = _piece(x, n, v)
    dx = v - x[k]
    return y[k] + dx * (b[k] + dx * (c[k] + dx * d[k]))


@njit(cache=CACHE, error_model="numpy")
def function_slope(functions: np.ndarray, offset: int, v: float) -> float:
    """The first derivative of a function record at ``v``."""
    kind, n = int(functions[offset]), int(functions[offset + 1])
    if kind == 1:
        out = 0.0
        for k in range(n - 1):
            out = out * v + (n - 1 - k) * functions[offset + 2 + k]
        return out
    x = functions[offset + 2 : offset + 2 + n]
    b = functions[offset + 2 + 2 * n : offset + 2 + 3 * n]
    if n == 1 or v < x[0]:
        return b[0]
    if v > x[n - 1]:
        return b[n - 1]
    c = functions[offset + 2 + 3 * n : offset + 2 + 4 * n]
    d = functions[offset + 2 + 4 * n : offset + 2 + 5 * n]
    k = _piece(x, n, v)
    dx = v - x[k]
    return b[k] + dx * (2.0 * c[k] + 3.0 * dx * d[k])


@njit(cache=CACHE, error_model="numpy", inline="always")
def coordinate_value(coordinates: np.ndarray, k: int, qpos: np.ndarray) -> float:
    """Coordinate row ``k``'s value [rad or m]: from its joint, or the value it was locked at."""
    adr = int(coordinates[k, 0])
    if adr < 0:
        return coordinates[k, 4]
    return (qpos[adr] - coordinates[k, 3]) / coordinates[k, 2]


_ACTIVE_MARGIN = 1e-5
"""rad or m: ConditionalPathPoint::isActive's tolerance on its range"""


@njit(cache=CACHE, error_model="numpy", inline="always")
def point_active(points: np.ndarray, i: int, coordinates: np.ndarray, qpos: np.ndarray) -> bool:
    """ConditionalPathPoint::isActive: ``lo - 1e-5 <= value <= hi + 1e-5`` (rad or m, OpenSim 4.6's own
    margin, so a point is active at a range bound written with fewer digits than the coordinate's);
    every other point is active."""
    if int(points[i, 16]) != CONDITIONAL:
        return True
    value = coordinate_value(coordinates, int(points[i, 23]), qpos)
    return points[i, 24] - _ACTIVE_MARGIN <= value <= points[i, 25] + _ACTIVE_MARGIN


@njit(cache=CACHE, error_model="numpy")
def point_location(
    points: np.ndarray, i: int, functions: np.ndarray, coordinates: np.ndarray, qpos: np.ndarray
) -> tuple[float, float, float]:
    """Point ``i`` in its MuJoCo body's frame [m] (a moving point's x, y, z from its functions)."""
    if int(points[i, 16]) == MOVING:
        x = function_value(functions, int(points[i, 18]), coordinate_value(coordinates, int(points[i, 17]), qpos))
        y = function_value(functions, int(points[i, 20]), coordinate_value(coordinates, int(points[i, 19]), qpos))
        z = function_value(functions, int(points[i, 22]), coordinate_value(coordinates, int(points[i, 21]), qpos))
    else:
        x, y, z = points[i, 13], points[i, 14], points[i, 15]
    return (
        points[i, 10] + (points[i, 1] * x + points[i, 2] * y + points[i, 3] * z),
        points[i, 11] + (points[i, 4] * x + points[i, 5] * y + points[i, 6] * z),
        points[i, 12] + (points[i, 7] * x + points[i, 8] * y + points[i, 9] * z),
    )


@njit(cache=CACHE, error_model="numpy")
def point_slope(
    points: np.ndarray, i: int, functions: np.ndarray, coordinates: np.ndarray, qpos: np.ndarray
) -> tuple[float, float, float]:
    """MovingPathPoint::getdPointdQ in the MuJoCo body's frame: each axis's function derivative."""
    x = function_slope(functions, int(points[i, 18]), coordinate_value(coordinates, int(points[i, 17]), qpos))
    y = function_slope(functions, int(points[i, 20]), coordinate_value(coordinates, int(points[i, 19]), qpos))
    z = function_slope(functions, int(points[i, 22]), coordinate_value(coordinates, int(points[i, 21]), qpos))
    return (
        points[i, 1] * x + points[i, 2] * y + points[i, 3] * z,
        points[i, 4] * x + points[i, 5] * y + points[i, 6] * z,
        points[i, 7] * x + points[i, 8] * y + points[i, 9] * z,
    )


# frames as 3-tuples: no heap allocation in compiled code (the engine calls these in its inner loops)
@njit(cache=CACHE, error_model="numpy", inline="always")
def to_ground(
    xpos: np.ndarray, xmat: np.ndarray, body: int, x: float, y: float, z: float
) -> tuple[float, float, float]:
    return (
        xpos[body, 0] + (xmat[body, 0] * x + xmat[body, 1] * y + xmat[body, 2] * z),
        xpos[body, 1] + (xmat[body, 3] * x + xmat[body, 4] * y + xmat[body, 5] * z),
        xpos[body, 2] + (xmat[body, 6] * x + xmat[body, 7] * y + xmat[body, 8] * z),
    )


@njit(cache=CACHE, error_model="numpy", inline="always")
def to_body(xpos: np.ndarray, xmat: np.ndarray, body: int, x: float, y: float, z: float) -> tuple[float, float, float]:
    dx, dy, dz = x - xpos[body, 0], y - xpos[body, 1], z - xpos[body, 2]
    return (
        xmat[body, 0] * dx + xmat[body, 3] * dy + xmat[body, 6] * dz,
        xmat[body, 1] * dx + xmat[body, 4] * dy + xmat[body, 7] * dz,
        xmat[body, 2] * dx + xmat[body, 5] * dy + xmat[body, 8] * dz,
    )


@njit(cache=CACHE, error_model="numpy", inline="always")
def entry_location(entries: np.ndarray, k: int, xpos: np.ndarray, xmat: np.ndarray) -> tuple[float, float, float]:
    """Entry ``k`` in ground from its location now (what ``getLocation`` and a frame transform give)."""
    return to_ground(xpos, xmat, int(entries[k, 2]), entries[k, 3], entries[k, 4], entries[k, 5])


@njit(cache=CACHE, error_model="numpy")
def entry_ground(
    entries: np.ndarray, k: int, xpos: np.ndarray, xmat: np.ndarray, cache: np.ndarray
) -> tuple[float, float, float]:
    """Entry ``k`` in ground as ``Point::getLocationInGround`` gives it: a tangent point's is cached at its
    first query in the path computation and kept when the wrap moves the point later on
    (``PathWrapPoint::setLocation`` does not invalidate the cache), so OpenSim 4.6 measures lengths and
    force directions from the tangent points of an earlier pass of ``applyWrapObjects``.

    Every tangent point inserted is queried (by ``path_length``) before it is moved or removed, so
    caching it at its first insertion (``engine._cache_tangent_point``) is the same; this reads only (a
    compiled function that writes an array costs two atomic reference counts a call, in inner loops)."""
    kind = int(entries[k, 0])
    if kind == 0:
        return entry_location(entries, k, xpos, xmat)
    w, j = int(entries[k, 1]), kind - 1
    return cache[w, j, 1], cache[w, j, 2], cache[w, j, 3]
