"""Points of an OpenSim path in MuJoCo's kinematics: functions, coordinates, frames (compiled).

Everything here reads the tables of :mod:`upexdyn_mj.runtime.opensim_paths.tables` and MuJoCo's
``qpos``, ``xpos`` and ``xmat`` after ``mj_kinematics``; lengths in m.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from upexdyn_mj.runtime.opensim_paths.tables import CONDITIONAL, MOVING
from upexdyn_mj.runtime.registry import CACHE

__all__ = ["function_value", "function_slope", "coordinate_value", "point_location", "point_active",
           "point_slope", "to_ground", "to_body"]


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
    x = functions[offset + 2:offset + 2 + n]
    y = functions[offset + 2 + n:offset + 2 + 2 * n]
    b = functions[offset + 2 + 2 * n:offset + 2 + 3 * n]
    if n == 1 or v < x[0]:
        return y[0] + (v - x[0]) * b[0]
    if v > x[n - 1]:
        return y[n - 1] + (v - x[n - 1]) * b[n - 1]
    c = functions[offset + 2 + 3 * n:offset + 2 + 4 * n]
    d = functions[offset + 2 + 4 * n:offset + 2 + 5 * n]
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
    x = functions[offset + 2:offset + 2 + n]
    b = functions[offset + 2 + 2 * n:offset + 2 + 3 * n]
    if n == 1 or v < x[0]:
        return b[0]
    if v > x[n - 1]:
        return b[n - 1]
    c = functions[offset + 2 + 3 * n:offset + 2 + 4 * n]
    d = functions[offset + 2 + 4 * n:offset + 2 + 5 * n]
    k = _piece(x, n, v)
    dx = v - x[k]
    return b[k] + dx * (2.0 * c[k] + 3.0 * dx * d[k])


@njit(cache=CACHE, error_model="numpy")
def coordinate_value(coordinates: np.ndarray, k: int, qpos: np.ndarray) -> float:
    """Coordinate row ``k``'s value [rad or m]: from its joint, or the value it was locked at."""
    adr = int(coordinates[k, 0])
    if adr < 0:
        return coordinates[k, 4]
    return (qpos[adr] - coordinates[k, 3]) / coordinates[k, 2]


@njit(cache=CACHE, error_model="numpy")
def point_active(points: np.ndarray, i: int, coordinates: np.ndarray, qpos: np.ndarray) -> bool:
    """ConditionalPathPoint::isActive: ``lo <= value <= hi``; every other point is active."""
    if int(points[i, 16]) != CONDITIONAL:
        return True
    value = coordinate_value(coordinates, int(points[i, 23]), qpos)
    return points[i, 24] <= value <= points[i, 25]


@njit(cache=CACHE, error_model="numpy")
def point_location(points: np.ndarray, i: int, functions: np.ndarray, coordinates: np.ndarray,
                   qpos: np.ndarray, out: np.ndarray) -> None:
    """Point ``i`` in its MuJoCo body's frame [m] (a moving point's x, y, z from its functions)."""
    local = np.empty(3)
    if int(points[i, 16]) == MOVING:
        for axis in range(3):
            value = coordinate_value(coordinates, int(points[i, 17 + 2 * axis]), qpos)
            local[axis] = function_value(functions, int(points[i, 18 + 2 * axis]), value)
    else:
        local[:] = points[i, 13:16]
    for r in range(3):
        out[r] = points[i, 10 + r] + (points[i, 1 + 3 * r] * local[0] + points[i, 2 + 3 * r] * local[1]
                                      + points[i, 3 + 3 * r] * local[2])


@njit(cache=CACHE, error_model="numpy")
def point_slope(points: np.ndarray, i: int, functions: np.ndarray, coordinates: np.ndarray,
                qpos: np.ndarray, out: np.ndarray) -> None:
    """MovingPathPoint::getdPointdQ in the MuJoCo body's frame: each axis's function derivative."""
    local = np.empty(3)
    for axis in range(3):
        value = coordinate_value(coordinates, int(points[i, 17 + 2 * axis]), qpos)
        local[axis] = function_slope(functions, int(points[i, 18 + 2 * axis]), value)
    for r in range(3):
        out[r] = (points[i, 1 + 3 * r] * local[0] + points[i, 2 + 3 * r] * local[1]
                  + points[i, 3 + 3 * r] * local[2])


@njit(cache=CACHE, error_model="numpy")
def to_ground(xpos: np.ndarray, xmat: np.ndarray, body: int, local: np.ndarray, out: np.ndarray) -> None:
    for r in range(3):
        out[r] = xpos[body, r] + (xmat[body, 3 * r] * local[0] + xmat[body, 3 * r + 1] * local[1]
                                  + xmat[body, 3 * r + 2] * local[2])


@njit(cache=CACHE, error_model="numpy")
def to_body(xpos: np.ndarray, xmat: np.ndarray, body: int, ground: np.ndarray, out: np.ndarray) -> None:
    for r in range(3):
        out[r] = (xmat[body, r] * (ground[0] - xpos[body, 0]) + xmat[body, 3 + r] * (ground[1] - xpos[body, 1])
                  + xmat[body, 6 + r] * (ground[2] - xpos[body, 2]))
