"""``WrapEllipsoid::CalcDistanceOnEllipsoid`` of OpenSim 4.6, compiled: the wrapped length over the surface.

A transcription with OpenSim's order of floating-point operations (see
:mod:`upexdyn_mj.runtime.wraps.ellipsoid`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from upexdyn_mj.runtime.registry import CACHE
from upexdyn_mj.runtime.wraps.ellipsoid_math import normalize_or_zero

__all__ = ["calc_distance_on_ellipsoid", "DESIRED_SEG_LENGTH_M", "MAX_PATH_SEGMENTS"]

DESIRED_SEG_LENGTH_M = 0.001
"""CalcDistanceOnEllipsoid: target length of one surface segment [m] (OpenSim assumes meters)"""
MAX_PATH_SEGMENTS = 499
"""CalcDistanceOnEllipsoid: at most 499 surface segments (its ``s[500][3]`` buffer)"""


@njit(cache=CACHE, error_model="numpy")
def calc_distance_on_ellipsoid(r1, r2, m, a, vs, vs4, far_side_wrap, factor, w_first, w_last):
    """``CalcDistanceOnEllipsoid``: the length of the surface path r1 -> r2 in the plane (vs, vs4).

    r1, r2, m, a, vs: float64[3] (normalized); vs4: float; far_side_wrap: bool (the long way round);
    factor: float, the normalization factor [1/m]. Returns (length, n_points): the length is normalized
    (wrapLine divides it by factor), n_points the size of OpenSim's ``wrap_pts``. w_first and w_last
    (float64[3]) receive ``wrap_pts[1]`` and ``wrap_pts[n_points - 2]``, which wrapLine's wrong-way
    test reads. The path is sampled by rotating about the point a0 where the plane cuts the coordinate
    axis most normal to it, in segments of about 1 mm (at most 499); r1 -> r2 shorter than 1 mm is one
    chord. When the chord is NaN or infinite OpenSim's ``(int)`` cast gives INT_MIN: no points at all.
    """
    dx = r1[0] - r2[0]
    dy = r1[1] - r2[1]
    dz = r1[2] - r2[2]
    chord = math.sqrt(dx * dx + dy * dy + dz * dz)
    length_m = chord / factor
    if length_m < DESIRED_SEG_LENGTH_M:
        return length_m * factor, 2
    if not (length_m / DESIRED_SEG_LENGTH_M < 2147483648.0):  # NaN, inf: x86's cast gives INT_MIN <= 0
        return length_m, 0
    n_segments = int(length_m / DESIRED_SEG_LENGTH_M)
    if n_segments <= 0:
        return length_m, 0
    if n_segments > MAX_PATH_SEGMENTS:
        n_segments = MAX_PATH_SEGMENTS
    n_interior = n_segments - 1

    imax = 0
    for i in range(1, 3):
        if abs(vs[i]) > abs(vs[imax]):
            imax = i
    work = np.empty((10, 3))  # every buffer below is a row: one allocation
    u = work[0]
    for i in range(3):
        u[i] = 0.0
    u[imax] = 1.0
    mu = (-(vs[0] * m[0] + vs[1] * m[1] + vs[2] * m[2]) - vs4) / (vs[0] * u[0] + vs[1] * u[1] + vs[2] * u[2])
    a0 = work[1]
    for i in range(3):
        a0[i] = m[i] + mu * u[i]
    ar1 = normalize_or_zero(r1[0] - a0[0], r1[1] - a0[1], r1[2] - a0[2])
    ar2 = normalize_or_zero(r2[0] - a0[0], r2[1] - a0[1], r2[2] - a0[2])
    phi0 = math.acos(ar1[0] * ar2[0] + ar1[1] * ar2[1] + ar1[2] * ar2[2])
    if far_side_wrap:
        dphi = -(2 * math.pi - phi0) / float(n_segments)
    else:
        dphi = phi0 / float(n_segments)
    vsz = normalize_or_zero(
        ar1[1] * ar2[2] - ar1[2] * ar2[1], ar1[2] * ar2[0] - ar1[0] * ar2[2], ar1[0] * ar2[1] - ar1[1] * ar2[0]
    )
    vsy = (vsz[1] * ar1[2] - vsz[2] * ar1[1], vsz[2] * ar1[0] - vsz[0] * ar1[2], vsz[0] * ar1[1] - vsz[1] * ar1[0])
    r0 = work[2:5]  # columns: ar1, vsy, vsz
    for i in range(3):
        r0[i, 0] = ar1[i]
        r0[i, 1] = vsy[i]
        r0[i, 2] = vsz[i]
    f2 = work[5]
    for j in range(3):
        f2[j] = (a0[j] - m[j]) / a[j]
    cc = (f2[0] * f2[0] + f2[1] * f2[1] + f2[2] * f2[2]) - 1.0

    r, f1, prev, cur = work[6], work[7], work[8], work[9]
    for j in range(3):
        prev[j] = r1[j]
    total = 0.0
    for i in range(n_interior):
        phi = (i + 1) * dphi
        c = math.cos(phi)
        s = math.sin(phi)
        # t = rphi @ ux = (cos, sin, 0), summed as OpenSim's triple loop does
        t0 = (0.0 + c * 1.0) + (-s) * 0.0 + 0.0 * 0.0
        t1 = (0.0 + s * 1.0) + c * 0.0 + 0.0 * 0.0
        t2 = (0.0 + 0.0 * 1.0) + 0.0 * 0.0 + 1.0 * 0.0
        for j in range(3):
            r[j] = ((0.0 + r0[j, 0] * t0) + r0[j, 1] * t1) + r0[j, 2] * t2
        for j in range(3):
            f1[j] = r[j] / a[j]
        aa = f1[0] * f1[0] + f1[1] * f1[1] + f1[2] * f1[2]
        bb = 2.0 * (f1[0] * f2[0] + f1[1] * f2[1] + f1[2] * f2[2])
        mu3 = (-bb + math.sqrt(bb * bb - 4.0 * aa * cc)) / (2.0 * aa)
        for j in range(3):
            cur[j] = a0[j] + mu3 * r[j]
        if i == 0:
            for j in range(3):
                w_first[j] = cur[j]
        if i == n_interior - 1:
            for j in range(3):
                w_last[j] = cur[j]
        dx = cur[0] - prev[0]
        dy = cur[1] - prev[1]
        dz = cur[2] - prev[2]
        total += math.sqrt(dx * dx + dy * dy + dz * dz)
        for j in range(3):
            prev[j] = cur[j]
    if n_interior == 0:  # a 1-2 mm path: wrap_pts is (r1, r2), so [1] is r2 and [n - 2] is r1
        for j in range(3):
            w_first[j] = r2[j]
            w_last[j] = r1[j]
    dx = r2[0] - prev[0]
    dy = r2[1] - prev[1]
    dz = r2[2] - prev[2]
    total += math.sqrt(dx * dx + dy * dy + dz * dz)
    return total, n_segments + 1
