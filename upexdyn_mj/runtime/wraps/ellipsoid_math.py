"""The helpers of OpenSim 4.6's ``WrapEllipsoid::wrapLine``, compiled with numba.

Each function is a transcription of its namesake in ``OpenSim/Simulation/Wrap/WrapEllipsoid.cpp``
with the same order of floating-point operations, so that results agree with OpenSim to round-off:

- :func:`closest_point_to_ellipse`: ``closestPointToEllipse`` (Eberly, Graphics Gems IV, 2-d);
- :func:`find_closest_point`: ``findClosestPoint`` (3-d, or 2-d on a coordinate plane);
- ``calcTangentPoint`` is :mod:`upexdyn_mj.runtime.wraps.ellipsoid_tangent`.

(``CalcDistanceOnEllipsoid`` is :func:`upexdyn_mj.runtime.wraps.ellipsoid.calc_distance_on_ellipsoid`.)

All coordinates are OpenSim's *normalized* ones (multiplied by ``factor = 3 / sum(dims)``), except the
dimensions ``dims_m`` that ``findClosestPoint`` reads for its choice of coordinate plane (OpenSim reads
``get_dimensions()`` there, not the normalized radii).

The one part that is not OpenSim's own code is the 4x4 inverse: SimTK's ``Mat44::invert`` calls LAPACK
``dgetrf``/``dgetri`` (OpenBLAS in the opensim wheel). :func:`invert4` is the reference-LAPACK
algorithm (right-looking LU with partial pivoting, reciprocal scaling, ``dtrti2`` and the unblocked
``dgetri``); OpenBLAS' kernels may sum in another order, so the inverse can differ in its last bits.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from upexdyn_mj.runtime.registry import CACHE

__all__ = [
    "ROUNDOFF_ERROR",
    "ELLIPSOID_TINY",
    "closest_point_to_ellipse",
    "closest_point",
    "find_closest_point",
    "normalize_or_zero",
    "fan_sum",
]

ROUNDOFF_ERROR = 0.0000000000002
"""SimmMacros.h: ``EQUAL_WITHIN_ERROR(a, b)`` is ``|a - b| <= ROUNDOFF_ERROR``"""
ELLIPSOID_TINY = 0.00000001
"""calcTangentPoint stops when the squared residual is below this"""
_FAN_ROWS = 11  # a fan blade's chord point (3), Newton's t, its state, its closest point (3), unit vector (3)
_ITERATING, _CONVERGED, _FOUND, _LOST = 0.0, 1.0, 2.0, 3.0
"""a fan blade's state: in Newton's iteration, converged there, found by the 2-d problem, not found"""


@njit(cache=CACHE, error_model="numpy")
def closest_point_to_ellipse(a, b, u, v):
    """``closestPointToEllipse``: the point (x, y) of the ellipse (x/a)^2 + (y/b)^2 = 1 closest to (u, v).

    a, b, u, v: float (normalized units). Returns (x, y, distance). Newton on Eberly's t, at most 64
    steps; when it does not converge the last step's P and Q are used, as in OpenSim.
    """
    a2 = a * a
    b2 = b * b
    u2 = u * u
    v2 = v * v
    a2u2 = a2 * u2
    b2v2 = b2 * v2
    near_x_origin = abs(0.0 - u) <= ROUNDOFF_ERROR
    near_y_origin = abs(0.0 - v) <= ROUNDOFF_ERROR

    # points near the coordinate axes, where Eberly's iteration is unstable
    if near_x_origin and near_y_origin:
        if a < b:
            return (-a if u < 0.0 else a), v, a
        return u, (-b if v < 0.0 else b), b
    if near_x_origin:
        if a >= b or abs(v) >= b - a2 / b:
            y = b if v >= 0 else -b
            return u, y, abs(y - v)
        y = b2 * v / (b2 - a2)
        dy = y - v
        ydb = y / b
        x = a * math.sqrt(abs(1 - ydb * ydb))
        return x, y, math.sqrt(x * x + dy * dy)
    if near_y_origin:
        if b >= a or abs(u) >= a - b2 / a:
            x = a if u >= 0 else -a
            return x, v, abs(x - u)
        x = a2 * u / (a2 - b2)
        dx = x - u
        xda = x / a
        y = b * math.sqrt(abs(1 - xda * xda))
        return x, y, math.sqrt(dx * dx + y * y)

    if (u / a) * (u / a) + (v / b) * (v / b) < 1.0:
        t = 0.0
    else:
        t = max(a, b) * math.sqrt(u * u + v * v)
    p = 0.0
    q = 0.0
    for _ in range(64):
        p = t + a2
        p2 = p * p
        q = t + b2
        q2 = q * q
        f = p2 * q2 - a2u2 * q2 - b2v2 * p2
        if abs(f) < 1e-09:
            break
        fp = 2.0 * (p * q * (p + q) - a2u2 * q - b2v2 * p)
        t -= f / fp
    x = a2 * u / p
    y = b2 * v / q
    dx = x - u
    dy = y - v
    return x, y, math.sqrt(dx * dx + dy * dy)


@njit(cache=CACHE, error_model="numpy")
def closest_point(a, b, c, u, v, w, d0, d1, d2, special_case_axis):
    """``findClosestPoint``: the point of the ellipsoid (x/a)^2+(y/b)^2+(z/c)^2 = 1 closest to (u, v, w).

    a, b, c, u, v, w: float (normalized); dims_m: float64[3], the unnormalized radii [m] (only for the
    choice of plane); special_case_axis: int, -1 lets the function pick a coordinate plane the point
    lies on (within ROUNDOFF_ERROR), 0/1/2 forces the 2-d problem in the plane where that coordinate is
    constant. Returns (found, x, y, z, distance); found is False when the 3-d Newton iteration does not
    converge in 64 steps (OpenSim leaves its output untouched then, and wrapLine goes on with whatever
    was there). It writes no array: the fan calls it 298 times, and a compiled function that writes an
    array pays for reference counting at each call; :func:`find_closest_point` is the writing form.
    """
    if special_case_axis < 0:
        min_ellipse_radii_sum = np.inf
        for i in range(3):
            uvw_i = u if i == 0 else (v if i == 1 else w)
            if abs(0.0 - uvw_i) <= ROUNDOFF_ERROR:
                ellipse_radii_sum = 0.0
                for j in range(3):
                    if j != i:
                        ellipse_radii_sum += d0 if j == 0 else (d1 if j == 1 else d2)
                if min_ellipse_radii_sum > ellipse_radii_sum:
                    special_case_axis = i
                    min_ellipse_radii_sum = ellipse_radii_sum
    if special_case_axis == 0:  # elliptical cross-section in the yz plane
        y, z, d = closest_point_to_ellipse(b, c, v, w)
        return True, u, y, z, d
    if special_case_axis == 1:  # in the xz plane (OpenSim passes (c, a, w, u))
        z, x, d = closest_point_to_ellipse(c, a, w, u)
        return True, x, v, z, d
    if special_case_axis == 2:  # in the xy plane
        x, y, d = closest_point_to_ellipse(a, b, u, v)
        return True, x, y, w, d

    a2 = a * a
    b2 = b * b
    c2 = c * c
    u2 = u * u
    v2 = v * v
    w2 = w * w
    a2u2 = a2 * u2
    b2v2 = b2 * v2
    c2w2 = c2 * w2
    if (u / a) * (u / a) + (v / b) * (v / b) + (w / c) * (w / c) < 1.0:
        t = 0.0
    else:
        largest = a
        if b > largest:
            largest = b
        if c > largest:
            largest = c
        t = largest * math.sqrt(u * u + v * v + w * w)
    for _ in range(64):
        p = t + a2
        p2 = p * p
        q = t + b2
        q2 = q * q
        r = t + c2
        r2 = r * r
        f = p2 * q2 * r2 - a2u2 * q2 * r2 - b2v2 * p2 * r2 - c2w2 * p2 * q2
        if abs(f) < 1e-09:
            x = a2 * u / p
            y = b2 * v / q
            z = c2 * w / r
            dx = x - u
            dy = y - v
            dz = z - w
            return True, x, y, z, math.sqrt(dx * dx + dy * dy + dz * dz)
        pq = p * q
        pr = p * r
        qr = q * r
        pqr = p * q * r
        fp = 2.0 * (pqr * (qr + pr + pq) - a2u2 * qr * (q + r) - b2v2 * pr * (p + r) - c2w2 * pq * (p + q))
        t -= f / fp
    return False, math.nan, math.nan, math.nan, -1.0


@njit(cache=CACHE, error_model="numpy")
def find_closest_point(a, b, c, u, v, w, dims_m, special_case_axis, out, row):
    """:func:`closest_point` into out[row, :] (out: float64[n, 3]; dims_m: float64[3]), left as it was when
    not found; returns the distance, or -1.0 when not found."""
    found, x, y, z, d = closest_point(a, b, c, u, v, w, dims_m[0], dims_m[1], dims_m[2], special_case_axis)
    if found:
        out[row, 0] = x
        out[row, 1] = y
        out[row, 2] = z
    return d


@njit(cache=CACHE, error_model="numpy")
def normalize_or_zero(x, y, z):
    """WrapMath::NormalizeOrZero: (x, y, z) times 1/|.|, or zero below machine epsilon."""
    mag = math.sqrt(x * x + y * y + z * z)
    if mag >= 2.220446049250313e-16:
        rec = 1.0 / mag
        return x * rec, y * rec, z * rec
    return 0.0, 0.0, 0.0


@njit(cache=CACHE, error_model="numpy")
def _newton_pass(u, v, w, t, state, a2, b2, c2):
    """closest_point's Newton step for every fan blade still iterating (float64[n] each; the radii squared):
    how many stepped. A loop without branches, in a function of its own, so that the compiler makes it
    four blades an instruction (inside fan_sum it did not)."""
    running = 0
    for j in range(t.shape[0]):
        uj, vj, wj, tj = u[j], v[j], w[j], t[j]
        a2u2, b2v2, c2w2 = a2 * (uj * uj), b2 * (vj * vj), c2 * (wj * wj)
        p, q, r = tj + a2, tj + b2, tj + c2
        p2, q2, r2 = p * p, q * q, r * r
        f = p2 * q2 * r2 - a2u2 * q2 * r2 - b2v2 * p2 * r2 - c2w2 * p2 * q2
        pq, pr, qr, pqr = p * q, p * r, q * r, p * q * r
        fp = 2.0 * (pqr * (qr + pr + pq) - a2u2 * qr * (q + r) - b2v2 * pr * (p + r) - c2w2 * pq * (p + q))
        iterating = state[j] == _ITERATING
        converged = abs(f) < 1e-09
        step = iterating & (not converged)
        t[j] = tj - f / fp if step else tj
        state[j] = _CONVERGED if iterating & converged else state[j]
        running += step
    return running


@njit(cache=CACHE, error_model="numpy")
def _chord_starts(r1, r1r2, blades, a, b, c, largest, u, v, w, t, state):
    """The fan's chord points r1 + (i / blades) r1r2 into u, v, w and closest_point's start for each (Eberly's:
    0 inside, ``largest`` |p| outside) into t; every blade iterating."""
    for j in range(t.shape[0]):
        tt = float(j + 1) / blades
        uj, vj, wj = r1[0] + tt * r1r2[0], r1[1] + tt * r1r2[1], r1[2] + tt * r1r2[2]
        u[j], v[j], w[j] = uj, vj, wj
        inside = (uj / a) * (uj / a) + (vj / b) * (vj / b) + (wj / c) * (wj / c) < 1.0
        t[j] = 0.0 if inside else largest * math.sqrt(uj * uj + vj * vj + wj * wj)
        state[j] = _ITERATING


@njit(cache=CACHE, error_model="numpy")
def _closest_points(u, v, w, t, state, x, y, z, a2, b2, c2, ex, ey, ez):
    """closest_point's answer x, y, z for every fan blade its Newton iteration converged on, and for every blade
    with its own point the unit vector from its chord point (``NormalizeOrZero``) into ex, ey, ez."""
    for j in range(t.shape[0]):
        converged = state[j] == _CONVERGED
        tj = t[j]
        xj = a2 * u[j] / (tj + a2) if converged else x[j]
        yj = b2 * v[j] / (tj + b2) if converged else y[j]
        zj = c2 * w[j] / (tj + c2) if converged else z[j]
        x[j], y[j], z[j] = xj, yj, zj
        dx, dy, dz = xj - u[j], yj - v[j], zj - w[j]
        mag = math.sqrt(dx * dx + dy * dy + dz * dz)
        rec = 1.0 / mag
        big = mag >= 2.220446049250313e-16
        ex[j] = dx * rec if big else 0.0
        ey[j] = dy * rec if big else 0.0
        ez[j] = dz * rec if big else 0.0


@njit(cache=CACHE, error_model="numpy")
def fan_sum(a, b, c, r1, r1r2, d0, d1, d2, cx, cy, cz, blades):
    """wrapLine's hybrid fan: the sum of the unit vectors from the chord points r1 + (i/blades) r1r2,
    i = 1 .. blades - 2, to their closest surface points, a blade whose point is not found using the
    blade before's (starting from (cx, cy, cz), as OpenSim's t_c1[0]). Returns (sum x, y, z, the last
    closest point x, y, z, the last chord point x, y, z).

    The same arithmetic as :func:`closest_point` blade by blade, but every blade's Newton iteration in
    lockstep, each pass over the blades a loop without branches (the CPU takes four blades per instruction,
    divisions included), the unit vectors too; only the sum runs blade after blade, in OpenSim's order. Blades
    on a coordinate plane go through :func:`closest_point` itself.
    """
    n = max(blades - 2, 0)
    work = np.empty((_FAN_ROWS, n))
    u, v, w, t, state = work[0], work[1], work[2], work[3], work[4]
    x, y, z, ex, ey, ez = work[5], work[6], work[7], work[8], work[9], work[10]
    a2, b2, c2 = a * a, b * b, c * c
    largest = b if b > a else a  # closest_point's comparisons
    largest = c if c > largest else largest
    _chord_starts(r1, r1r2, float(blades), a, b, c, largest, u, v, w, t, state)
    for j in range(n):  # a point on a coordinate plane is closest_point's 2-d problem
        uj, vj, wj = u[j], v[j], w[j]
        if abs(0.0 - uj) <= ROUNDOFF_ERROR or abs(0.0 - vj) <= ROUNDOFF_ERROR or abs(0.0 - wj) <= ROUNDOFF_ERROR:
            found, x[j], y[j], z[j], _ = closest_point(a, b, c, uj, vj, wj, d0, d1, d2, -1)
            state[j] = _FOUND if found else _LOST
    for _ in range(64):
        if _newton_pass(u, v, w, t, state, a2, b2, c2) == 0:
            break
    _closest_points(u, v, w, t, state, x, y, z, a2, b2, c2, ex, ey, ez)
    vx, vy, vz = 0.0, 0.0, 0.0
    for j in range(n):  # in blade order, as OpenSim sums
        if state[j] == _FOUND or state[j] == _CONVERGED:
            cx, cy, cz = x[j], y[j], z[j]
            vx, vy, vz = vx + ex[j], vy + ey[j], vz + ez[j]
        else:  # no point of its own: the one before's
            e = normalize_or_zero(cx - u[j], cy - v[j], cz - w[j])
            vx, vy, vz = vx + e[0], vy + e[1], vz + e[2]
    if n == 0:
        return vx, vy, vz, cx, cy, cz, 0.0, 0.0, 0.0
    return vx, vy, vz, cx, cy, cz, u[n - 1], v[n - 1], w[n - 1]
