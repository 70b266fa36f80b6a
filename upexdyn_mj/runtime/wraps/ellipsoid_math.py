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

__all__ = ["ROUNDOFF_ERROR", "ELLIPSOID_TINY", "closest_point_to_ellipse", "closest_point", "find_closest_point",
           "normalize_or_zero", "fan_sum"]

ROUNDOFF_ERROR = 0.0000000000002
"""SimmMacros.h: ``EQUAL_WITHIN_ERROR(a, b)`` is ``|a - b| <= ROUNDOFF_ERROR``"""
ELLIPSOID_TINY = 0.00000001
"""calcTangentPoint stops when the squared residual is below this"""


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
def fan_sum(a, b, c, r1, r1r2, d0, d1, d2, cx, cy, cz, blades):
    """wrapLine's hybrid fan: the sum of the unit vectors from the chord points r1 + (i/blades) r1r2,
    i = 1 .. blades - 2, to their closest surface points, a blade whose point is not found using the
    blade before's (starting from (cx, cy, cz), as OpenSim's t_c1[0]). Returns (sum x, y, z, the last
    closest point x, y, z, the last chord point x, y, z).

    The same arithmetic as :func:`closest_point` blade by blade, but four blades' Newton iterations in
    lockstep: each is a chain of dependent divisions, and four independent chains keep the CPU busy
    where one leaves it waiting (the fan is most of an ellipsoid's time). Blades on a coordinate plane
    go through :func:`closest_point` itself.
    """
    lanes = 4
    buf = np.empty((8, lanes))  # u, v, w, t, x, y, z, state (0 iterating, 1 found, 2 not found)
    a2, b2, c2 = a * a, b * b, c * c
    largest = b if b > a else a  # closest_point's comparisons
    largest = c if c > largest else largest
    vx, vy, vz = 0.0, 0.0, 0.0
    u, v, w = 0.0, 0.0, 0.0
    i = 1
    while i < blades - 1:
        k = min(lanes, blades - 1 - i)
        for lane in range(k):
            tt = float(i + lane) / blades
            u, v, w = r1[0] + tt * r1r2[0], r1[1] + tt * r1r2[1], r1[2] + tt * r1r2[2]
            buf[0, lane], buf[1, lane], buf[2, lane] = u, v, w
            if abs(0.0 - u) <= ROUNDOFF_ERROR or abs(0.0 - v) <= ROUNDOFF_ERROR or abs(0.0 - w) <= ROUNDOFF_ERROR:
                found, buf[4, lane], buf[5, lane], buf[6, lane], _ = closest_point(a, b, c, u, v, w, d0, d1, d2, -1)
                buf[7, lane] = 1.0 if found else 2.0
            else:
                inside = (u / a) * (u / a) + (v / b) * (v / b) + (w / c) * (w / c) < 1.0
                buf[3, lane] = 0.0 if inside else largest * math.sqrt(u * u + v * v + w * w)
                buf[7, lane] = 0.0
        for _ in range(64):
            running = False
            for lane in range(k):
                if buf[7, lane] != 0.0:
                    continue
                u, v, w, t = buf[0, lane], buf[1, lane], buf[2, lane], buf[3, lane]
                a2u2, b2v2, c2w2 = a2 * (u * u), b2 * (v * v), c2 * (w * w)
                p, q, r = t + a2, t + b2, t + c2
                p2, q2, r2 = p * p, q * q, r * r
                f = p2 * q2 * r2 - a2u2 * q2 * r2 - b2v2 * p2 * r2 - c2w2 * p2 * q2
                if abs(f) < 1e-09:
                    buf[4, lane], buf[5, lane], buf[6, lane] = a2 * u / p, b2 * v / q, c2 * w / r
                    buf[7, lane] = 1.0
                    continue
                pq, pr, qr, pqr = p * q, p * r, q * r, p * q * r
                fp = 2.0 * (pqr * (qr + pr + pq) - a2u2 * qr * (q + r) - b2v2 * pr * (p + r) - c2w2 * pq * (p + q))
                buf[3, lane] = t - f / fp
                running = True
            if not running:
                break
        for lane in range(k):  # in blade order, as OpenSim sums
            u, v, w = buf[0, lane], buf[1, lane], buf[2, lane]
            if buf[7, lane] == 1.0:
                cx, cy, cz = buf[4, lane], buf[5, lane], buf[6, lane]
            e = normalize_or_zero(cx - u, cy - v, cz - w)
            vx, vy, vz = vx + e[0], vy + e[1], vz + e[2]
        i += k
    return vx, vy, vz, cx, cy, cz, u, v, w
