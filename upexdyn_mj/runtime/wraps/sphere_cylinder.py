"""OpenSim 4.6's ``WrapSphere::wrapLine`` and ``WrapCylinder::wrapLine``, compiled.

Signature, buffers and codes: :mod:`upexdyn_mj.runtime.wraps.common`. Both functions follow
opensim-core 4.6 (``OpenSim/Simulation/Wrap/WrapSphere.cpp``, ``WrapCylinder.cpp``, ``WrapMath.cpp``)
statement by statement, quirks included; the ones a caller sees:

- ``result`` starts as the ``WrapResult wr`` that ``GeometryPath::applyWrapObjects`` makes (all NaN),
  then takes ``previous``'s r1 and r2 times its factor (NaN: ``WrapResult::operator=``), c1, sv and factor;
- sphere: a line passing within 1e-5 (relative) of the centre skips to the path with those NaN tangent
  points, so it returns WRAPPED with NaN r1 and r2 (and length pi r / 2: NormalizeOrZero makes NaN zero);
  ``applyWrapObjects`` then does not take the wrap (its length change is NaN, not < inf) and the path
  runs straight, through the sphere;
- sphere, constrained quadrant: "mandatory" needs the closest point within 1 (metre, not a fraction)
  of p1 along the line; a far-side wrap has a *negative* length, -radius (2 pi - angle);
- sphere: INSIDE_RADIUS and the quadrant's NO_WRAP keep flag 1 and length NaN; when r1 and r2 nearly
  coincide, acos of a dot product rounded above 1 gives a NaN length, and a mandatory wrap is taken anyway;
- cylinder: a line parallel to the axis reads IntersectLines' unset points as zero (see there);
- cylinder: with ``single_wrap`` false and a wrap longer than 4 mm, the tangent points slide along the
  axis until tangent to 0.1 degree (``_adjust_tangent_point``, up to 100 passes: :mod:`.cylinder_spiral`);
  with ``single_wrap`` true they stay where the apex-plane construction put them. OpenSim also adjusts a
  single wrap when the model's visualizer is on: pass ``single_wrap=False`` then.
"""

from __future__ import annotations

import math

from numba import njit

from upexdyn_mj.runtime.registry import CACHE

from .common import C1, FACTOR, FLAG, INSIDE_RADIUS, LENGTH, MANDATORY_WRAP, NO_WRAP, R1, R2, RESULT_SIZE, SV, WRAPPED
from .cylinder_spiral import spiral_path
from .wrap_math import (
    DN,
    ORIGIN,
    P0,
    add,
    closest_point_on_line,
    cross,
    dot,
    dsign,
    intersect_line_seg_plane,
    intersect_lines,
    norm,
    normalize_or_zero,
    scale,
    sub,
    two_pi_minus,
    unit_vec,
)

__all__ = ["wrap_sphere", "wrap_cylinder"]


@njit(cache=CACHE, error_model="numpy")
def _begin(previous, result):
    """A fresh ``WrapResult`` (NaN) given ``previous``'s r1 * factor, r2 * factor, c1, sv and factor.

    Returns r1 and r2 as tuples; c1 and sv are not used by the sphere or the cylinder, only carried.
    """
    for k in range(RESULT_SIZE):
        result[k] = math.nan
    factor = previous[FACTOR]
    result[FACTOR] = factor
    for k in range(3):
        result[C1 + k] = previous[C1 + k]
        result[SV + k] = previous[SV + k]
    r1 = (previous[R1] * factor, previous[R1 + 1] * factor, previous[R1 + 2] * factor)
    r2 = (previous[R2] * factor, previous[R2 + 1] * factor, previous[R2 + 2] * factor)
    return r1, r2


@njit(cache=CACHE, error_model="numpy")
def _end(result, code, r1, r2, length_m, flag):
    """Write r1, r2 [m], wrap_path_length [m] and aFlag; return ``code``."""
    for k in range(3):
        result[R1 + k] = r1[k]
        result[R2 + k] = r2[k]
    result[LENGTH] = length_m
    result[FLAG] = 1.0 if flag else 0.0
    return code


@njit(cache=CACHE, error_model="numpy")
def _sphere_candidates(p, n, radius_m):
    """``WrapSphere``'s two tangent points from p in the plane of normal n: (a, b) for +/- asin(r/|p|)."""
    y, _ = normalize_or_zero(sub(ORIGIN, p))
    z = cross(n, y)
    p_norm_m = norm(p)
    a1 = math.asin(radius_m / p_norm_m)
    ca = math.cos(a1)
    # column 1 of [n y z] * ~Rx(+-a1): SimTK's Rx(angle) has row 1 = (0, cos, -sin)
    c_pos, s_pos = math.cos(a1), -math.sin(a1)
    c_neg, s_neg = math.cos(-a1), -math.sin(-a1)
    col_a = (
        n[0] * 0.0 + y[0] * c_pos + z[0] * s_pos,
        n[1] * 0.0 + y[1] * c_pos + z[1] * s_pos,
        n[2] * 0.0 + y[2] * c_pos + z[2] * s_pos,
    )
    col_b = (
        n[0] * 0.0 + y[0] * c_neg + z[0] * s_neg,
        n[1] * 0.0 + y[1] * c_neg + z[1] * s_neg,
        n[2] * 0.0 + y[2] * c_neg + z[2] * s_neg,
    )
    ra = (p[0] + col_a[0] * p_norm_m * ca, p[1] + col_a[1] * p_norm_m * ca, p[2] + col_a[2] * p_norm_m * ca)
    rb = (p[0] + col_b[0] * p_norm_m * ca, p[1] + col_b[1] * p_norm_m * ca, p[2] + col_b[2] * p_norm_m * ca)
    return ra, rb


@njit(cache=CACHE, error_model="numpy")
def wrap_sphere(p1, p2, dims, wrap_axis, wrap_sign, method, single_wrap, previous, result):
    """``WrapSphere::wrapLine``; dims = [radius_m]; returns the ``WrapAction`` code (int).

    p1, p2: float64[3] [m] in the sphere's frame; method and single_wrap are not read (as in OpenSim).
    """
    radius_m = dims[0]
    r1, r2 = _begin(previous, result)
    return_code = WRAPPED
    far_side_wrap = False
    pt1 = (p1[0], p1[1], p1[2])
    pt2 = (p2[0], p2[1], p2[2])
    mp = sub(ORIGIN, pt2)
    p1p2 = sub(pt1, pt2)
    if norm(pt1) < radius_m or norm(pt2) < radius_m:
        return _end(result, INSIDE_RADIUS, r1, r2, math.nan, True)
    # does segment p1p2 cross the sphere: both roots of |p2 + l (p1 - p2)| = r within (0, 1)
    a = dot(p1p2, p1p2)
    b = -2.0 * dot(mp, p1p2)
    c = dot(mp, mp) - radius_m * radius_m
    disc = b * b - 4.0 * a * c
    if disc < 0.0:
        return _end(result, NO_WRAP, r1, r2, 0.0, False)
    l1 = (-b + math.sqrt(disc)) / (2.0 * a)
    l2 = (-b - math.sqrt(disc)) / (2.0 * a)
    if not (0.0 < l1 < 1.0) or not (0.0 < l2 < 1.0) or l1 < l2:
        return _end(result, NO_WRAP, r1, r2, 0.0, False)
    p1p2, _ = normalize_or_zero(p1p2)
    np2, _ = normalize_or_zero(pt2)
    hp2 = cross(p1p2, np2)
    if not norm(hp2) < 0.00001:  # else "too close to the centre": straight to the path, r1 and r2 as they are
        n, _ = normalize_or_zero(hp2)
        r1a, r1b = _sphere_candidates(pt1, n, radius_m)
        r2a, r2b = _sphere_candidates(pt2, n, radius_m)
        r1am, _ = normalize_or_zero(r1a)
        r1bm, _ = normalize_or_zero(r1b)
        r2am, _ = normalize_or_zero(r2a)
        r2bm, _ = normalize_or_zero(r2b)
        # the pair closest in direction from the centre, r11 and r22 the other two
        j1, j2, j3, j4 = dot(r1am, r2am), dot(r1am, r2bm), dot(r1bm, r2am), dot(r1bm, r2bm)
        if j1 > j2 and j1 > j3 and j1 > j4:
            r1, r2, r11, r22 = r1a, r2a, r1b, r2b
        elif j2 > j3 and j2 > j4:
            r1, r2, r11, r22 = r1a, r2b, r1b, r2a
        elif j3 > j4:
            r1, r2, r11, r22 = r1b, r2a, r1a, r2b
        else:
            r1, r2, r11, r22 = r1b, r2b, r1a, r2a
        if wrap_sign != 0:
            s1, s2 = dsign(pt1[wrap_axis]), dsign(pt2[wrap_axis])
            if s1 == wrap_sign or s2 == wrap_sign:
                mm, tt = closest_point_on_line(ORIGIN, pt1, p1p2)
                tt = -tt  # p1p2 points from p2 to p1; tt is a distance [m] though compared with 1
                if dot(mm, mm) < radius_m * radius_m and 0.0 < tt < 1.0:
                    return_code = MANDATORY_WRAP
                elif s1 != s2 and dsign(mm[wrap_axis]) != wrap_sign:
                    return_code = WRAPPED
                else:
                    return _end(result, NO_WRAP, r1, r2, math.nan, True)
            if s1 != wrap_sign or s2 != wrap_sign:
                axis = (
                    1.0 * wrap_sign if wrap_axis == 0 else 0.0,
                    1.0 * wrap_sign if wrap_axis == 1 else 0.0,
                    1.0 * wrap_sign if wrap_axis == 2 else 0.0,
                )
                sum_musc, _ = normalize_or_zero(add(sub(ORIGIN, pt1), sub(ORIGIN, pt2)))
                if dot(r1am, sum_musc) > dot(r1bm, sum_musc):
                    r1, r11 = r1a, r1b
                else:
                    r1, r11 = r1b, r1a
                if dot(r2am, sum_musc) > dot(r2bm, sum_musc):
                    r2, r22 = r2a, r2b
                else:
                    r2, r22 = r2b, r2a
                sum_musc, _ = normalize_or_zero(add(sub(r1, pt1), sub(r2, pt2)))
                if dot(sum_musc, axis) < 0.0:  # the pair leaves towards the unconstrained side: flip
                    r1, r2 = r11, r22
                sum_musc = add(sub(r1, pt1), sub(r2, pt2))
                sum_r = add(sub(r1, ORIGIN), sub(r2, ORIGIN))
                if dot(sum_r, sum_musc) < 0.0:
                    far_side_wrap = True
    r1n, _ = normalize_or_zero(sub(r1, ORIGIN))
    r2n, _ = normalize_or_zero(sub(r2, ORIGIN))
    angle_rad = math.acos(dot(r1n, r2n))
    if far_side_wrap:
        angle_rad = -two_pi_minus(angle_rad)
    return _end(result, return_code, r1, r2, radius_m * angle_rad, True)


@njit(cache=CACHE, error_model="numpy")
def _distance_sq_to_axis(point):
    """``WrapMath::CalcDistanceSquaredPointToLine(point, p0, dn)`` [m^2]."""
    to_line = sub(P0, point)
    n = unit_vec(DN)
    off = sub(to_line, scale(n, dot(to_line, n)))
    return dot(off, off)


@njit(cache=CACHE, error_model="numpy")
def _cylinder_candidates(p, radius_m):
    """The preliminary tangent points from p: (p11, |p - p11| [m], a, b), p11 p's foot on the axis."""
    p11, _ = closest_point_on_line(p, P0, DN)
    vv, p11_dist_m = normalize_or_zero(sub(p, p11))
    sin_theta = radius_m / p11_dist_m
    dist_m = radius_m * sin_theta
    pp = add(p11, scale(vv, dist_m))
    dist_m = math.sqrt(radius_m * radius_m - dist_m * dist_m)
    uu = cross(DN, vv)
    return p11, p11_dist_m, add(pp, scale(uu, dist_m)), sub(pp, scale(uu, dist_m))


@njit(cache=CACHE, error_model="numpy")
def wrap_cylinder(p1, p2, dims, wrap_axis, wrap_sign, method, single_wrap, previous, result):
    """``WrapCylinder::wrapLine``; dims = [radius_m, length_m], axis z, centred; returns the ``WrapAction``.

    p1, p2: float64[3] [m] in the cylinder's frame; method is not read (as in OpenSim).
    """
    radius_m = dims[0]
    r_squared = radius_m * radius_m
    r1, r2 = _begin(previous, result)
    constrained = wrap_sign != 0
    pt1 = (p1[0], p1[1], p1[2])
    pt2 = (p2[0], p2[1], p2[2])
    if _distance_sq_to_axis(pt1) < r_squared or _distance_sq_to_axis(pt2) < r_squared:
        return _end(result, INSIDE_RADIUS, r1, r2, 0.0, False)
    # closest approach of the muscle line to the axis (infinite; s along p1p2 as a fraction)
    _, near12, t12, near00, _ = intersect_lines(pt1, pt2, (0.0, 0.0, -0.5 * dims[1]), (0.0, 0.0, 0.5 * dims[1]))
    gap = sub(near12, near00)
    hits = dot(gap, gap) < r_squared and 0.0 < t12 < 1.0
    return_code = WRAPPED
    if not constrained:
        if not hits:
            return _end(result, NO_WRAP, r1, r2, 0.0, False)
        return_code = MANDATORY_WRAP
    p11, p11_dist_m, r1a, r1b = _cylinder_candidates(pt1, radius_m)
    p22, p22_dist_m, r2a, r2b = _cylinder_candidates(pt2, radius_m)
    far_side_wrap = False
    long_wrap = False
    if constrained:
        s1, s2 = dsign(pt1[wrap_axis]), dsign(pt2[wrap_axis])
        if s1 == wrap_sign or s2 == wrap_sign:
            if hits:
                return_code = MANDATORY_WRAP
            elif not (s1 != s2 and dsign(near12[wrap_axis]) != wrap_sign):
                return _end(result, NO_WRAP, r1, r2, 0.0, False)
        r1am, r1bm, r2am, r2bm = sub(r1a, p11), sub(r1b, p11), sub(r2a, p22), sub(r2b, p22)
        alpha = math.acos(dot(r1am, r2bm) / (norm(r1am) * norm(r2bm)))
        beta = math.acos(dot(r1bm, r2am) / (norm(r1bm) * norm(r2am)))
        # pick the pair on the active side; alpha > beta tells which way round is the near side
        on1a, on1b = dsign(r1a[wrap_axis]) == wrap_sign, dsign(r1b[wrap_axis]) == wrap_sign
        on2a, on2b = dsign(r2a[wrap_axis]) == wrap_sign, dsign(r2b[wrap_axis]) == wrap_sign
        # OpenSim's four cases (r1a and r1b both on, only r1a, only r1b, neither), each ending in one of
        # these three choices
        if on1a and on1b:
            use_b_a = on2a
        elif on1a or on1b:
            use_b_a = on1b
        else:
            use_b_a = on2a
        if use_b_a:
            r1, r2 = r1b, r2a
            far_side_wrap = not alpha > beta
        elif on1a or on1b or on2b:
            r1, r2 = r1a, r2b
            far_side_wrap = alpha > beta
        else:  # none of the four on the active side
            r1, r2 = (r1a, r2b) if alpha > beta else (r1b, r2a)
            far_side_wrap = True
        sum_musc = add(sub(r1, pt1), sub(r2, pt2))
        sum_r = add(sub(r1, p11), sub(r2, p22))
        long_wrap = dot(sum_r, sum_musc) < 0.0
    else:
        r1am, _ = normalize_or_zero(sub(r1a, p11))
        r1bm, _ = normalize_or_zero(sub(r1b, p11))
        r2am, _ = normalize_or_zero(sub(r2a, p22))
        r2bm, _ = normalize_or_zero(sub(r2b, p22))
        dot1, dot2, dot3, dot4 = dot(r1am, r2am), dot(r1am, r2bm), dot(r1bm, r2am), dot(r1bm, r2bm)
        if dot1 > dot2 and dot1 > dot3 and dot1 > dot4:
            r1, r2 = r1a, r2a
        elif dot2 > dot3 and dot2 > dot4:
            r1, r2 = r1a, r2b
        elif dot3 > dot4:
            r1, r2 = r1b, r2a
        else:
            r1, r2 = r1b, r2b
    # the apex: where the plane through p1, p2 and the axis point under their "midpoint" meets the surface
    t = p11_dist_m / (p11_dist_m + p22_dist_m)
    mpt = add(pt1, scale(sub(pt2, pt1), t))
    axispt, _ = closest_point_on_line(mpt, P0, DN)
    l1, _ = normalize_or_zero(sub(pt1, axispt))
    l2, _ = normalize_or_zero(sub(pt2, axispt))
    plane_normal, _ = normalize_or_zero(unit_vec(cross(l1, l2)))
    vert1, _ = normalize_or_zero(cross(DN, plane_normal))
    vert2, _ = normalize_or_zero(cross(plane_normal, DN))
    apex1 = add(axispt, scale(vert1, radius_m))
    apex2 = add(axispt, scale(vert2, radius_m))
    d1, d2 = sub(mpt, apex1), sub(mpt, apex2)
    nearer1 = dot(d1, d1) < dot(d2, d2)
    apex = (apex2 if nearer1 else apex1) if far_side_wrap else (apex1 if nearer1 else apex2)
    # slide r1 and r2 along their lines of tangency to the plane through p1, p2 and the apex
    uu, _ = normalize_or_zero(sub(pt1, apex))
    vv, _ = normalize_or_zero(sub(pt2, apex))
    plane_normal = unit_vec(cross(uu, vv))
    d = -pt1[0] * plane_normal[0] - pt1[1] * plane_normal[1] - pt1[2] * plane_normal[2]
    reach = scale(DN, 10.0)
    hit1, r1p = intersect_line_seg_plane(sub(r1, reach), add(r1, reach), plane_normal, d)
    hit2, r2p = intersect_line_seg_plane(sub(r2, reach), add(r2, reach), plane_normal, d)
    if hit1:
        foot, _ = closest_point_on_line(r1p, p11, p22)  # (sic) p22 as the line's direction
        e1, e2 = sub(foot, p22), sub(p11, p22)
        if dot(e1, e1) < dot(e2, e2):
            r1 = r1p
    if hit2:
        foot, _ = closest_point_on_line(r2p, p11, p22)  # (sic) as for r1: WrapCylinder.cpp passes p11, p22
        e1, e2 = sub(foot, p11), sub(p22, p11)
        if dot(e1, e1) < dot(e2, e2):
            r2 = r2p
    half_length_m = dims[1] / 2.0
    if (r1[2] < -half_length_m or r1[2] > half_length_m) and (r2[2] < -half_length_m or r2[2] > half_length_m):
        return _end(result, NO_WRAP, r1, r2, 0.0, False)
    r1, r2, length_m, _ = spiral_path(pt1, pt2, r1, r2, radius_m, long_wrap, single_wrap)
    return _end(result, return_code, r1, r2, length_m, True)
