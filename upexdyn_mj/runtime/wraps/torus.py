"""OpenSim 4.6's ``WrapTorus::wrapLine``, compiled: :func:`wrap_torus`.

What OpenSim does (WrapTorus.cpp, WrapCylinder.cpp at opensim-core 4.6):

1. ``findClosestPoint`` finds the point c of the torus's centre circle (radius ``outer_radius``, in
   its z = 0 plane) nearest the line p1-p2, by two MINPACK runs (:mod:`.torus_math`); with a quadrant,
   a c off its side means no wrap (the only ``noWrap`` a torus returns).
2. A ``WrapCylinder`` of radius ``inner_radius`` and length 10000 is put at c, its axis the circle's
   tangent, its x axis towards the torus's centre, and the segment is wrapped over it. That cylinder
   is built in code and never finalized, so its quadrant is the ``WrapObject`` member default
   (``_wrapAxis`` 0, ``_wrapSign`` +1: "+x", towards the hole; ``set_quadrant("+x")`` changes only
   the property), it has no model (so ``_make_spiral_path`` always takes its sampled branch: the
   tangent points are slid towards tangency only when the path has more than one wrap), and the
   torus's ``quadrant`` plays no part in it.
3. The torus returns ``wrapped`` whatever the cylinder returned (``insideRadius``, ``noWrap`` or
   ``mandatoryWrap``): ``aFlag`` (FLAG) is the cylinder's, 0 unless it made a path. With FLAG 0 the
   tangent points are the previous wrap's times its (NaN) factor, so GeometryPath's length change is
   NaN and it keeps the straight line.

The cylinder's constrained logic is OpenSim's own, quirks included: with both end points on the
outer (-x) side of the tube no test is made and the path always wraps round the inside of the tube,
through the hole (that is why MoBL-ARMS's EDCM detours ~85 mm round its torus at neutral deviation).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from upexdyn_mj.runtime.registry import CACHE

from .common import C1, FACTOR, FLAG, LENGTH, NO_WRAP, R1, R2, SV, WRAPPED
from .torus_math import (
    add,
    closest_point_on_line,
    cross,
    dot,
    dsign,
    find_closest_point,
    intersect_line_seg_plane,
    intersect_lines,
    norm,
    normalize_or_zero,
    scale,
    sub,
    unit_vec,
)

__all__ = ["wrap_torus"]

_CYL_LENGTH_M = 10000.0
"""``CYL_LENGTH`` in WrapTorus.cpp"""
_P0 = (0.0, 0.0, -1.0)
_DN = (0.0, 0.0, 1.0)
"""WrapCylinder.cpp's static axis point and direction"""
_MAX_ITERATIONS = 100
_TANGENCY_THRESHOLD_RAD = 0.0017453292519943296
"""``0.1 * SimTK_DEGREE_TO_RADIAN`` is a long double; ``|alpha - omega| > it`` in double is ``> this``,
the largest double below it"""
_TWO_PI_HI, _TWO_PI_LO = 6.283185307179586, 2.45029690981724e-16
"""``2.0 * SimTK_PI`` (long double) as a double plus its remainder"""
_SEGMENT_M = 0.002
"""``_make_spiral_path``'s wrap point spacing"""


@njit(cache=CACHE, error_model="numpy")
def _dist_sq(a, b):
    d = sub(a, b)
    return d[0] * d[0] + d[1] * d[1] + d[2] * d[2]


@njit(cache=CACHE, error_model="numpy")
def _dist_sq_to_axis(pt):
    """``WrapMath::CalcDistanceSquaredPointToLine(pt, p0, dn)``."""
    d = sub(_P0, pt)
    n = unit_vec(_DN)
    return _dist_sq(d, scale(dot(d, n), n))


@njit(cache=CACHE, error_model="numpy")
def _spiral_point(r1, theta, axial_m, sense, t):
    """``CalcSpiralWrapPoint``: ``Rotation(sense t theta, dn) * r1 + dn (t axial)``, SimTK's quaternion route."""
    a = sense * t * theta
    ca2, sa2 = math.cos(a / 2), math.sin(a / 2)
    if ca2 < 0:
        ca2, sa2 = -ca2, -sa2
    q0, q1, q2, q3 = ca2, sa2 * 0.0, sa2 * 0.0, sa2 * 1.0
    q00, q11, q22, q33 = q0 * q0, q1 * q1, q2 * q2, q3 * q3
    q01, q02, q03 = q0 * q1, q0 * q2, q0 * q3
    q12, q13, q23 = q1 * q2, q1 * q3, q2 * q3
    q00mq11, q22mq33 = q00 - q11, q22 - q33
    row0 = (q00 + q11 - q22 - q33, 2 * (q12 - q03), 2 * (q13 + q02))
    row1 = (2 * (q12 + q03), q00mq11 + q22mq33, 2 * (q23 - q01))
    row2 = (2 * (q13 - q02), 2 * (q23 + q01), q00mq11 - q22mq33)
    s = t * axial_m
    return add((dot(row0, r1), dot(row1, r1), dot(row2, r1)), scale(s, _DN))


@njit(cache=CACHE, error_model="numpy")
def _adjust_tangent_point(pt1, r1, w1):
    """``WrapCylinder::_adjust_tangent_point``: (adjusted, r1 slid 1.5x towards tangency)."""
    pr_vec, _ = normalize_or_zero(sub(r1, pt1))
    rw_vec, _ = normalize_or_zero(sub(w1, r1))
    alpha = math.acos(dot(pr_vec, _DN))
    omega = math.acos(dot(rw_vec, _DN))
    if abs(alpha - omega) > _TANGENCY_THRESHOLD_RAD:
        p1a, _ = closest_point_on_line(pt1, r1, _DN)
        w1a, _ = closest_point_on_line(w1, r1, _DN)
        _, _, _, p1aw1a_int, _ = intersect_lines(pt1, w1, p1a, w1a)
        return True, (r1[0] + 1.5 * (p1aw1a_int[0] - r1[0]), r1[1] + 1.5 * (p1aw1a_int[1] - r1[1]),
                      r1[2] + 1.5 * (p1aw1a_int[2] - r1[2]))
    return False, r1


@njit(cache=CACHE, error_model="numpy")
def _make_spiral_path(p1, p2, far_side_wrap, r1, r2, radius_m, single_wrap):
    """``WrapCylinder::_make_spiral_path`` without a model: (r1, r2, wrap_path_length [m])."""
    sense = -1.0 if far_side_wrap else 1.0
    iterations = 0
    while True:
        r1a, _ = closest_point_on_line(r1, _P0, _DN)
        r2a, _ = closest_point_on_line(r2, _P0, _DN)
        axial_m = dot(sub(r2a, r1a), _DN)
        uu = sub(r1, r1a)
        vv = sub(r2, r2a)
        theta = math.atan2(dot(cross(uu, vv), _DN), dot(uu, vv))
        if far_side_wrap:
            theta = (_TWO_PI_HI - theta) + _TWO_PI_LO  # long double 2 pi - theta, to an ulp
        x = radius_m * theta
        length_m = math.sqrt(x * x + axial_m * axial_m)
        # (int)(length / 0.002), at least 1; x86 turns NaN and overflow into INT_MIN, i.e. 1
        n_float = length_m / _SEGMENT_M
        n_segments = int(n_float) if 2.0 <= n_float < 2147483648.0 else 1
        if n_segments < 2 or iterations >= _MAX_ITERATIONS or single_wrap:
            return r1, r2, length_m
        t = 1.0 / n_segments  # the tangency check is made at i == 1
        wrap_pt = _spiral_point(r1, theta, axial_m, sense, t)
        adjusted1, r1 = _adjust_tangent_point(p1, r1, wrap_pt)
        # OpenSim's lambda reads aWrapResult.r1 by reference: the r2 check spins the adjusted r1
        temp_wrap_pt = _spiral_point(r1, theta, axial_m, sense, 1.0 - t)
        adjusted2, r2 = _adjust_tangent_point(p2, r2, temp_wrap_pt)
        if not (adjusted1 or adjusted2):
            return r1, r2, length_m
        iterations += 1


@njit(cache=CACHE, error_model="numpy")
def _tangent_candidates(pt, radius_m):
    """The two tangent points from ``pt`` on the cylinder (WrapCylinder's r1a/r1b), its axis point, distance."""
    p_axis, _ = closest_point_on_line(pt, _P0, _DN)
    vv, dist_m = normalize_or_zero(sub(pt, p_axis))
    sin_theta = radius_m / dist_m
    d = radius_m * sin_theta
    pp = (p_axis[0] + d * vv[0], p_axis[1] + d * vv[1], p_axis[2] + d * vv[2])
    d = math.sqrt(radius_m * radius_m - d * d)
    uu = cross(_DN, vv)
    ra = (pp[0] + d * uu[0], pp[1] + d * uu[1], pp[2] + d * uu[2])
    rb = (pp[0] - d * uu[0], pp[1] - d * uu[1], pp[2] - d * uu[2])
    return ra, rb, p_axis, dist_m


@njit(cache=CACHE, error_model="numpy")
def _cylinder_wrap(p1, p2, radius_m, single_wrap, r1, r2):
    """The torus's ``WrapCylinder::wrapLine`` (quadrant +x, length 10000) in the cylinder's frame.

    ``r1``/``r2`` come in as the previous wrap's times its factor. Returns (code, flag, r1, r2, length).
    """
    wrap_axis, wrap_sign = 0, 1
    r_squared = radius_m * radius_m
    if _dist_sq_to_axis(p1) < r_squared or _dist_sq_to_axis(p2) < r_squared:
        return 1, False, r1, r2, 0.0  # insideRadius
    half_l = 0.5 * _CYL_LENGTH_M
    _, near12, t12, near00, _ = intersect_lines(p1, p2, (0.0, 0.0, -half_l), (0.0, 0.0, half_l))
    code = WRAPPED
    r1a, r1b, p11, p11_dist = _tangent_candidates(p1, radius_m)
    r2a, r2b, p22, p22_dist = _tangent_candidates(p2, radius_m)
    s1, s2 = dsign(p1[wrap_axis]), dsign(p2[wrap_axis])
    if s1 == wrap_sign or s2 == wrap_sign:
        if _dist_sq(near12, near00) < r_squared and 0.0 < t12 < 1.0:
            code = 3  # mandatoryWrap
        elif not (s1 != s2 and dsign(near12[wrap_axis]) != wrap_sign):
            return NO_WRAP, False, r1, r2, 0.0
    r1am, r1bm = sub(r1a, p11), sub(r1b, p11)
    r2am, r2bm = sub(r2a, p22), sub(r2b, p22)
    alpha = math.acos(dot(r1am, r2bm) / (norm(r1am) * norm(r2bm)))
    beta = math.acos(dot(r1bm, r2am) / (norm(r1bm) * norm(r2am)))
    on_1a = dsign(r1a[wrap_axis]) == wrap_sign
    on_1b = dsign(r1b[wrap_axis]) == wrap_sign
    # which tangent pair lies on the active (+x) side; far_side_wrap as OpenSim sets it
    if on_1a and on_1b:
        use_b_a = dsign(r2a[wrap_axis]) == wrap_sign
        far_side_wrap = not (alpha > beta) if use_b_a else alpha > beta
    elif on_1a:
        use_b_a = False
        far_side_wrap = alpha > beta
    elif on_1b:
        use_b_a = True
        far_side_wrap = not (alpha > beta)
    elif dsign(r2a[wrap_axis]) == wrap_sign:
        use_b_a = True
        far_side_wrap = not (alpha > beta)
    elif dsign(r2b[wrap_axis]) == wrap_sign:
        use_b_a = False
        far_side_wrap = alpha > beta
    else:  # none of the four on the active side
        use_b_a = not (alpha > beta)
        far_side_wrap = True
    if use_b_a:
        r1, r2 = r1b, r2a
    else:
        r1, r2 = r1a, r2b
    sum_musc = add(sub(r1, p1), sub(r2, p2))
    sum_r = add(sub(r1, p11), sub(r2, p22))
    long_wrap = dot(sum_r, sum_musc) < 0.0
    # apex of the wrap: from the point of the line at the ratio of the end points' axis distances
    t = p11_dist / (p11_dist + p22_dist)
    mpt = (p1[0] + t * (p2[0] - p1[0]), p1[1] + t * (p2[1] - p1[1]), p1[2] + t * (p2[2] - p1[2]))
    axispt, _ = closest_point_on_line(mpt, _P0, _DN)
    l1, _ = normalize_or_zero(sub(p1, axispt))
    l2, _ = normalize_or_zero(sub(p2, axispt))
    plane_normal, _ = normalize_or_zero(unit_vec(cross(l1, l2)))
    vert1, _ = normalize_or_zero(cross(_DN, plane_normal))
    vert2, _ = normalize_or_zero(cross(plane_normal, _DN))
    apex1 = add(axispt, scale(radius_m, vert1))
    apex2 = add(axispt, scale(radius_m, vert2))
    nearer1 = _dist_sq(mpt, apex1) < _dist_sq(mpt, apex2)
    apex = apex1 if nearer1 != far_side_wrap else apex2
    # slide r1/r2 along their lines of tangency into the plane through p1, p2 and the apex
    uu, _ = normalize_or_zero(sub(p1, apex))
    vv, _ = normalize_or_zero(sub(p2, apex))
    plane_normal = unit_vec(cross(uu, vv))
    d = -p1[0] * plane_normal[0] - p1[1] * plane_normal[1] - p1[2] * plane_normal[2]
    ten_dn = scale(10.0, _DN)
    r1_inter, r1p = intersect_line_seg_plane(sub(r1, ten_dn), add(r1, ten_dn), plane_normal, d)
    r2_inter, r2p = intersect_line_seg_plane(sub(r2, ten_dn), add(r2, ten_dn), plane_normal, d)
    if r1_inter:
        q, _ = closest_point_on_line(r1p, p11, p22)  # OpenSim passes p22 as the line's direction
        if _dist_sq(q, p22) < _dist_sq(p11, p22):
            r1 = r1p
    if r2_inter:
        q, _ = closest_point_on_line(r2p, p11, p22)
        if _dist_sq(q, p11) < _dist_sq(p22, p11):
            r2 = r2p
    if (r1[2] < -half_l or r1[2] > half_l) and (r2[2] < -half_l or r2[2] > half_l):
        return NO_WRAP, False, r1, r2, 0.0
    r1, r2, length_m = _make_spiral_path(p1, p2, long_wrap, r1, r2, radius_m, single_wrap)
    return code, True, r1, r2, length_m


@njit(cache=CACHE, error_model="numpy")
def _mat_vec(r0, r1, r2, v):
    return (dot(r0, v), dot(r1, v), dot(r2, v))


@njit(cache=CACHE, error_model="numpy")
def wrap_torus(p1, p2, dims, wrap_axis, wrap_sign, method, single_wrap, previous, result):
    """``WrapTorus::wrapLine``: see :mod:`upexdyn_mj.runtime.wraps.common` for the arguments and result.

    :param p1, p2: float64[3], the segment's ends in the torus frame [m]
    :param dims: float64[2], ``[inner_radius, outer_radius]`` [m] (tube radius, centre circle radius)
    :param wrap_axis, wrap_sign: the torus's quadrant (used only to pick the centre circle point)
    :param method: unused (only ellipsoids read it)
    :param single_wrap: bool, the path has one wrap: no tangency iteration in the spiral path
    :param previous: float64[RESULT_SIZE], read
    :param result: float64[RESULT_SIZE], written
    :returns: int, :data:`NO_WRAP` or :data:`WRAPPED` (never anything else, whatever the cylinder did)
    """
    inner_m, outer_m = dims[0], dims[1]
    a = (p1[0], p1[1], p1[2])
    b = (p2[0], p2[1], p2[2])
    found, closest = find_closest_point(outer_m, a, b, wrap_sign, wrap_axis)
    if not found:
        result[:] = np.nan  # GeometryPath's fresh WrapResult, untouched; aFlag was set true first
        result[FLAG] = 1.0
        return NO_WRAP
    # cylinder frame: x from c towards the torus's centre, y = -z, z = x % y (the circle's tangent);
    # SimTK::Rotation(Mat33) re-orthogonalizes through a quaternion, so do the same
    c = (-closest[0], -closest[1], -closest[2])
    x_axis, _ = normalize_or_zero(c)
    y_axis = (0.0, 0.0, -1.0)
    z_axis = cross(x_axis, y_axis)
    m0, m1, m2 = _rotation_from_approximate(x_axis, y_axis, z_axis)
    origin = add((0.0, 0.0, 0.0), _mat_vec(m0, m1, m2, c))
    q1 = add(origin, _mat_vec(m0, m1, m2, a))
    q2 = add(origin, _mat_vec(m0, m1, m2, b))
    # the cylinder starts from the previous wrap: r1, r2 scaled by its factor (NaN: operator= drops it)
    factor = previous[FACTOR]
    r1 = (previous[R1] * factor, previous[R1 + 1] * factor, previous[R1 + 2] * factor)
    r2 = (previous[R2] * factor, previous[R2 + 1] * factor, previous[R2 + 2] * factor)
    code, flag, r1, r2, length_m = _cylinder_wrap(q1, q2, inner_m, single_wrap, r1, r2)
    if flag and code > 0:  # back to the torus frame: ~R (r - origin)
        m0, m1, m2 = (m0[0], m1[0], m2[0]), (m0[1], m1[1], m2[1]), (m0[2], m1[2], m2[2])
        r1 = _mat_vec(m0, m1, m2, sub(r1, origin))
        r2 = _mat_vec(m0, m1, m2, sub(r2, origin))
    for i in range(3):
        result[R1 + i] = r1[i]
        result[R2 + i] = r2[i]
        result[C1 + i] = previous[C1 + i]
        result[SV + i] = previous[SV + i]
    result[FACTOR] = factor
    result[LENGTH] = length_m
    result[FLAG] = 1.0 if flag else 0.0
    return WRAPPED


@njit(cache=CACHE, error_model="numpy")
def _rotation_from_approximate(row0, row1, row2):
    """``Rotation_::setRotationFromApproximateMat33``: matrix -> quaternion (Spurrier) -> matrix."""
    r00, r01, r02 = row0
    r10, r11, r12 = row1
    r20, r21, r22 = row2
    tr = r00 + r11 + r22
    if tr >= r00 and tr >= r11 and tr >= r22:
        q = (1 + tr, r21 - r12, r02 - r20, r10 - r01)
    elif r00 >= r11 and r00 >= r22:
        q = (r21 - r12, 1 - (tr - 2 * r00), r01 + r10, r02 + r20)
    elif r11 >= r22:
        q = (r02 - r20, r01 + r10, 1 - (tr - 2 * r11), r12 + r21)
    else:
        q = (r10 - r01, r02 + r20, r12 + r21, 1 - (tr - 2 * r22))
    s = math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    if q[0] < 0:
        s = -s
    q0, q1, q2, q3 = q[0] / s, q[1] / s, q[2] / s, q[3] / s
    q00, q11, q22, q33 = q0 * q0, q1 * q1, q2 * q2, q3 * q3
    q01, q02, q03 = q0 * q1, q0 * q2, q0 * q3
    q12, q13, q23 = q1 * q2, q1 * q3, q2 * q3
    q00mq11, q22mq33 = q00 - q11, q22 - q33
    return ((q00 + q11 - q22 - q33, 2 * (q12 - q03), 2 * (q13 + q02)),
            (2 * (q12 + q03), q00mq11 + q22mq33, 2 * (q23 - q01)),
            (2 * (q13 - q02), 2 * (q23 + q01), q00mq11 - q22mq33))
