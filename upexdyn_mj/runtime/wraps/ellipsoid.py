"""OpenSim 4.6's ``WrapEllipsoid::wrapLine``, compiled with numba.

:func:`wrap_ellipsoid` has the signature and buffers of :mod:`upexdyn_mj.runtime.wraps.common`. It is a
transcription of ``OpenSim/Simulation/Wrap/WrapEllipsoid.cpp`` (identical in 4.6 and later), with its
quirks kept:

- all coordinates are scaled by ``factor = 3 / (rx + ry + rz)``; r1, r2 and the length are scaled back at
  the end, c1 and sv are left normalized; the returns that do not wrap set r1/r2 to the previous wrap's
  times its factor, which is NaN (``WrapResult::operator=``), divided by the new factor;
- a point inside (``(p/a)^2 - 1 < -1e-4``) gives INSIDE_RADIUS, collinear p1/p2 as seen from the centre
  (``cos - 1`` within 1e-4) and a line that does not cross the ellipsoid between p1 and p2 give NO_WRAP;
  everything else is MANDATORY_WRAP (the ellipsoid never returns WRAPPED);
- the wrapping plane passes through p1, p2 and a surface point c1 found by the method: *midpoint* (closest
  point to the chord's midpoint), *axial* ("Frans": where the chord crosses the plane normal to the axis
  most parallel to it), *hybrid* (a blend of axial and the 300-blade "fan" average by how parallel the
  chord is to that axis, 0.7073 .. 0.9, with the axial one faded out near the chord's ends);
- a constrained quadrant mirrors c1 to the active side (and moves it towards the bisection with the fan's
  weight; the weight stays -inf when no fan was computed, because OpenSim compares ``-inf - -inf``, NaN,
  with its round-off tolerance), and redoes the surface path the long way round when its first or last
  segment folds back towards p1 or p2;
- ``previous.c1`` is the starting value of c1 and survives when every closest-point search that would set
  it fails to converge, and ``previous.sv`` is passed through on the returns that do not wrap.

OpenSim's failures are reproduced: the surface path is sampled along rays from a0, the point where the
wrapping plane cuts the coordinate axis most normal to it; when a0 lies outside the ellipsoid (flat planes
far from the centre, mostly on elongated ellipsoids) the rays miss the surface and the length is NaN.
FLAG is ``aFlag``, except that it is 0 also when OpenSim's surface path has no points at all (a NaN or
infinite r1 -> r2 chord, never seen in the tests): ``GeometryPath::applyWrapObjects``
then does not use the wrap (it tests ``wrap_pts.getSize() == 0``) and resets the previous wrap, keeping
that result's c1. Where SimTK throws (an exactly singular 4x4 system in the tangent-point search,
"lapackInverse(Mat<>): Matrix is singular", which aborts ``GeometryPath::getLength``) the result is
MANDATORY_WRAP with FLAG 1 and NaN r1, r2 and length, so that the path's length is NaN.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from upexdyn_mj.runtime.registry import CACHE
from upexdyn_mj.runtime.wraps.common import (
    AXIAL,
    C1,
    FACTOR,
    FLAG,
    HYBRID,
    INSIDE_RADIUS,
    LENGTH,
    MANDATORY_WRAP,
    NO_WRAP,
    R1,
    R2,
    SV,
)
from upexdyn_mj.runtime.wraps.ellipsoid_math import ROUNDOFF_ERROR, fan_sum, find_closest_point, normalize_or_zero
from upexdyn_mj.runtime.wraps.ellipsoid_surface import calc_distance_on_ellipsoid
from upexdyn_mj.runtime.wraps.ellipsoid_tangent import calc_tangent_point

__all__ = ["wrap_ellipsoid"]

MU_BLEND_MIN = 0.7073
"""hybrid: below this |cos| between the chord and its nearest axis, 100 % fan (must exceed cos 45 deg)"""
MU_BLEND_MAX = 0.9
"""hybrid: above this, 100 % axial ("Frans")"""
NUM_FAN_SAMPLES = 300
"""hybrid: the fan's blades are chord points i/300, i = 1 .. 298"""
SV_BOUNDARY_BLEND = 0.3
"""hybrid: the axial solution fades out when its chord parameter is within 0.3 of either end"""
_WORK_ROWS = 26  # wrap_ellipsoid's 3-vectors


@njit(cache=CACHE, error_model="numpy")
def _no_wrap(previous, result, factor, code):
    """The early returns: r1/r2 are the previous wrap's times its (NaN) factor, over the new factor."""
    for i in range(3):
        result[R1 + i] = previous[R1 + i] * previous[FACTOR] / factor
        result[R2 + i] = previous[R2 + i] * previous[FACTOR] / factor
        result[C1 + i] = previous[C1 + i]
        result[SV + i] = previous[SV + i]
    result[FACTOR] = factor
    result[LENGTH] = 0.0
    result[FLAG] = 0.0
    return code


@njit(cache=CACHE, error_model="numpy")
def _crossing(p1_m, p2_m, dims_m, factor):
    """wrapLine's tests before it wraps, in scalars (nine calls in ten end here: no buffers for them): (the code
    of an early return or -1, p1e, p2e, l1, l2), p1e and p2e the ends' (p/a)^2 - 1, l1 and l2 where the line
    p2 + l (p1 - p2) meets the surface."""
    p1e = -1.0
    p2e = -1.0
    m = 0.0 * factor  # the centre, kept as in OpenSim (origin * factor)
    for i in range(3):
        a = dims_m[i] * factor
        q1 = (p1_m[i] * factor - m) / a
        q2 = (p2_m[i] * factor - m) / a
        p1e += q1 * q1
        p2e += q2 * q2
    if p1e < -0.0001 or p2e < -0.0001:
        return INSIDE_RADIUS, p1e, p2e, 0.0, 0.0
    p1x, p1y, p1z = p1_m[0] * factor, p1_m[1] * factor, p1_m[2] * factor
    p2x, p2y, p2z = p2_m[0] * factor, p2_m[1] * factor, p2_m[2] * factor
    p1m = normalize_or_zero(p1x - m, p1y - m, p1z - m)
    p2m = normalize_or_zero(p2x - m, p2y - m, p2z - m)
    ppm = (p1m[0] * p2m[0] + p1m[1] * p2m[1] + p1m[2] * p2m[2]) - 1.0
    if abs(ppm) < 0.0001:  # p1 and p2 in the same direction from the centre
        return NO_WRAP, p1e, p2e, 0.0, 0.0
    # does the line p1 -> p2 cross the ellipsoid between them?
    ax, ay, az = dims_m[0] * factor, dims_m[1] * factor, dims_m[2] * factor
    f1x, f1y, f1z = (p1x - p2x) / ax, (p1y - p2y) / ay, (p1z - p2z) / az
    f2x, f2y, f2z = (p2x - m) / ax, (p2y - m) / ay, (p2z - m) / az
    aa = f1x * f1x + f1y * f1y + f1z * f1z
    bb = 2.0 * (f1x * f2x + f1y * f2y + f1z * f2z)
    cc = (f2x * f2x + f2y * f2y + f2z * f2z) - 1.0
    disc = bb * bb - 4.0 * aa * cc
    if disc < 0.0:
        return NO_WRAP, p1e, p2e, 0.0, 0.0
    l1 = (-bb + np.sqrt(disc)) / (2.0 * aa)
    l2 = (-bb - np.sqrt(disc)) / (2.0 * aa)
    if not (0.0 < l1 and l1 < 1.0) or not (0.0 < l2 and l2 < 1.0):
        return NO_WRAP, p1e, p2e, 0.0, 0.0
    return -1, p1e, p2e, l1, l2


@njit(cache=CACHE, error_model="numpy")
def wrap_ellipsoid(p1_m, p2_m, dims_m, wrap_axis, wrap_sign, method, single_wrap, previous, result):
    """``WrapEllipsoid::wrapLine`` of the segment p1_m -> p2_m (see :mod:`upexdyn_mj.runtime.wraps.common`).

    p1_m, p2_m: float64[3], in the ellipsoid's frame [m]; dims_m: float64[3], radii [rx, ry, rz] [m];
    wrap_axis: int 0..2; wrap_sign: int -1, 0, +1; method: HYBRID, MIDPOINT or AXIAL; single_wrap: bool
    (unused by the ellipsoid); previous: float64[RESULT_SIZE] (read); result: float64[RESULT_SIZE]
    (written). Returns NO_WRAP, INSIDE_RADIUS or MANDATORY_WRAP.
    """
    factor = 3.0 / (dims_m[0] + dims_m[1] + dims_m[2])
    code, p1e, p2e, l1, l2 = _crossing(p1_m, p2_m, dims_m, factor)
    if code >= 0:
        return _no_wrap(previous, result, factor, code)
    work = np.empty((_WORK_ROWS, 3))  # every 3-vector below is a row: one allocation, not 26
    p1, p2, a = work[0], work[1], work[2]
    m = work[3]  # the centre, kept as in OpenSim (origin * factor)
    p1p2 = work[4]
    for i in range(3):
        p1[i] = p1_m[i] * factor
        p2[i] = p2_m[i] * factor
        m[i] = 0.0 * factor
        a[i] = dims_m[i] * factor
        p1p2[i] = p1[i] - p2[i]

    r1, r2 = work[7], work[8]  # the chord's intersections with the surface, later the tangent points
    c1, sv = work[9], work[10]
    for i in range(3):
        r1[i] = p2[i] + l1 * p1p2[i]
        r2[i] = p2[i] + l2 * p1p2[i]
        c1[i] = previous[C1 + i]
        sv[i] = previous[SV + i]
    r1r2 = work[11]
    for i in range(3):
        r1r2[i] = r2[i] - r1[i]

    # ==== the wrapping plane ====
    # axial ("Frans"): for each axis, where the chord crosses the plane normal to it, and the closest
    # surface point in that plane (the 2-d problem)
    mu0, mu1, mu2 = normalize_or_zero(p1p2[0], p1p2[1], p1p2[2])
    mu, t = work[12], work[13]
    mu[0], mu[1], mu[2] = abs(mu0), abs(mu1), abs(mu2)
    t_sv, t_c1 = work[14:17], work[17:20]
    for i in range(3):
        t[i] = (m[i] - r1[i]) / r1r2[i]
        for j in range(3):
            t_sv[i, j] = r1[j] + t[i] * r1r2[j]
        find_closest_point(a[0], a[1], a[2], t_sv[i, 0], t_sv[i, 1], t_sv[i, 2], dims_m, i, t_c1, i)
    best = 0
    for i in range(1, 3):
        if mu[i] > mu[best]:
            best = i

    fan_weight = -np.inf
    if method == HYBRID or method == AXIAL:
        if method == HYBRID and mu[best] > MU_BLEND_MIN:
            # an axial sv outside r1 -> r2 lies outside the ellipsoid and points c1 the other way than
            # the fan would: fade the axial solution out near the chord's ends
            s = 1.0
            if t[best] < 0.0 or t[best] > 1.0:
                s = 0.0
            elif t[best] < SV_BOUNDARY_BLEND:
                s = t[best] / SV_BOUNDARY_BLEND
            elif t[best] > (1.0 - SV_BOUNDARY_BLEND):
                s = (1.0 - t[best]) / SV_BOUNDARY_BLEND
            if s < 1.0:
                mu[best] = MU_BLEND_MIN + s * (mu[best] - MU_BLEND_MIN)
        if method == AXIAL or mu[best] > MU_BLEND_MIN:
            for i in range(3):
                c1[i] = t_c1[best, i]
                sv[i] = t_sv[best, i]
        if method == HYBRID and mu[best] < MU_BLEND_MAX:
            # fan: average the unit vectors from chord points to their closest surface points
            v_sum = work[20]
            for i in range(3):
                t_sv[2, i] = r1[i] + 0.5 * r1r2[i]
            # the closest point of a blade not found keeps the one before (t_c1[0], as OpenSim)
            vx, vy, vz, t_c1[0, 0], t_c1[0, 1], t_c1[0, 2], t_sv[0, 0], t_sv[0, 1], t_sv[0, 2] = fan_sum(
                a[0],
                a[1],
                a[2],
                (r1[0], r1[1], r1[2]),
                (r1r2[0], r1r2[1], r1r2[2]),
                dims_m[0],
                dims_m[1],
                dims_m[2],
                t_c1[0, 0],
                t_c1[0, 1],
                t_c1[0, 2],
                NUM_FAN_SAMPLES,
            )
            v_sum[0], v_sum[1], v_sum[2] = vx, vy, vz
            vx, vy, vz = normalize_or_zero(v_sum[0], v_sum[1], v_sum[2])
            t_c1[0, 0] = t_sv[2, 0] + vx
            t_c1[0, 1] = t_sv[2, 1] + vy
            t_c1[0, 2] = t_sv[2, 2] + vz
            out = work[21:22]
            if mu[best] <= MU_BLEND_MIN:
                out[0, :] = c1
                find_closest_point(a[0], a[1], a[2], t_c1[0, 0], t_c1[0, 1], t_c1[0, 2], dims_m, -1, out, 0)
                for i in range(3):
                    c1[i] = out[0, i]
                    sv[i] = t_sv[2, i]
                fan_weight = 1.0
            else:
                tt = (mu[best] - MU_BLEND_MIN) / (MU_BLEND_MAX - MU_BLEND_MIN)
                one_minus_t = 1.0 - tt
                find_closest_point(a[0], a[1], a[2], t_c1[0, 0], t_c1[0, 1], t_c1[0, 2], dims_m, -1, t_c1, 1)
                for i in range(3):
                    t_c1[2, i] = tt * c1[i] + one_minus_t * t_c1[1, i]
                    sv[i] = tt * sv[i] + one_minus_t * t_sv[2, i]
                out[0, :] = c1
                find_closest_point(a[0], a[1], a[2], t_c1[2, 0], t_c1[2, 1], t_c1[2, 2], dims_m, -1, out, 0)
                for i in range(3):
                    c1[i] = out[0, i]
                fan_weight = one_minus_t
    else:  # midpoint
        out = work[21:22]
        for i in range(3):
            sv[i] = r1[i] + 0.5 * (r2[i] - r1[i])
            out[0, i] = c1[i]
        find_closest_point(a[0], a[1], a[2], sv[0], sv[1], sv[2], dims_m, -1, out, 0)
        for i in range(3):
            c1[i] = out[0, i]

    # start the tangent-point searches at c1, so that the path stays on c1's side (axial: only when its
    # sv lies on the chord, otherwise from the intersection points)
    if method != AXIAL or (t[best] > 0.0 and t[best] < 1.0):
        for i in range(3):
            r1[i] = c1[i]
            r2[i] = c1[i]

    if wrap_sign != 0:
        # a constrained quadrant: mirror c1 to the active side
        dist = c1[wrap_axis] - m[wrap_axis]
        if (1 if dist >= 0.0 else -1) != wrap_sign:
            orig_c1_axis = c1[wrap_axis]
            c1[wrap_axis] = -c1[wrap_axis]
            for i in range(3):
                r1[i] = c1[i]
                r2[i] = c1[i]
            if abs(fan_weight - (-np.inf)) <= ROUNDOFF_ERROR:  # never true: -inf - -inf is NaN
                fan_weight = 1.0 - (mu[best] - MU_BLEND_MIN) / (MU_BLEND_MAX - MU_BLEND_MIN)
            if fan_weight > 1.0:
                fan_weight = 1.0
            if fan_weight > 0.0:
                bisection = (orig_c1_axis + c1[wrap_axis]) / 2.0
                c1[wrap_axis] = c1[wrap_axis] + fan_weight * (bisection - c1[wrap_axis])
                out = work[21:22]
                out[0, :] = c1
                find_closest_point(a[0], a[1], a[2], c1[0], c1[1], c1[2], dims_m, -1, out, 0)
                for i in range(3):
                    c1[i] = out[0, i]

    # the plane through p1, p2 and c1
    p1c1, vs = work[22], work[23]
    for i in range(3):
        p1c1[i] = p1[i] - c1[i]
    vs[0], vs[1], vs[2] = normalize_or_zero(
        p1p2[1] * p1c1[2] - p1p2[2] * p1c1[1],
        p1p2[2] * p1c1[0] - p1p2[0] * p1c1[2],
        p1p2[0] * p1c1[1] - p1p2[1] * p1c1[0],
    )
    vs4 = -(vs[0] * c1[0] + vs[1] * c1[1] + vs[2] * c1[2])

    if not (calc_tangent_point(p1e, r1, p1, m, a, vs, vs4) and calc_tangent_point(p2e, r2, p2, m, a, vs, vs4)):
        # SimTK throws on the singular matrix and the path has no length: a NaN one here
        for i in range(3):
            result[R1 + i] = np.nan
            result[R2 + i] = np.nan
            result[C1 + i] = c1[i]
            result[SV + i] = sv[i]
        result[FACTOR] = factor
        result[LENGTH] = np.nan
        result[FLAG] = 1.0
        return MANDATORY_WRAP

    w1, w2 = work[24], work[25]
    length, n_points = calc_distance_on_ellipsoid(r1, r2, m, a, vs, vs4, False, factor, w1, w2)
    if wrap_sign != 0 and n_points > 2:
        # a wrong-way wrap: the first or last surface segment folds back towards p1 or p2
        r1p1 = normalize_or_zero(p1[0] - r1[0], p1[1] - r1[1], p1[2] - r1[2])
        r1w1 = normalize_or_zero(w1[0] - r1[0], w1[1] - r1[1], w1[2] - r1[2])
        r2p2 = normalize_or_zero(p2[0] - r2[0], p2[1] - r2[1], p2[2] - r2[2])
        r2w2 = normalize_or_zero(w2[0] - r2[0], w2[1] - r2[1], w2[2] - r2[2])
        if (r1p1[0] * r1w1[0] + r1p1[1] * r1w1[1] + r1p1[2] * r1w1[2]) > 0.0 or (
            r2p2[0] * r2w2[0] + r2p2[1] * r2w2[1] + r2p2[2] * r2w2[2]
        ) > 0.0:
            length, n_points = calc_distance_on_ellipsoid(r1, r2, m, a, vs, vs4, True, factor, w1, w2)

    for i in range(3):
        result[R1 + i] = r1[i] / factor
        result[R2 + i] = r2[i] / factor
        result[C1 + i] = c1[i]
        result[SV + i] = sv[i]
    result[FACTOR] = factor
    result[LENGTH] = length / factor
    result[FLAG] = 1.0 if n_points > 0 else 0.0
    return MANDATORY_WRAP
