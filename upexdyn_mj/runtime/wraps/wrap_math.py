"""The 3-vector arithmetic, ``WrapMath`` helpers and SimTK pieces OpenSim 4.6's wrap objects use (the
sphere, the cylinder, and the torus, which wraps over a cylinder and shares ``DSIGN``).

Vectors are float64 3-tuples (no allocation in numba). Every helper evaluates in the order SimTK's
small-matrix code does (``dot`` left to right, ``normSqr`` then ``sqrt``, ``NormalizeOrZero`` multiplying
by ``1 / mag``, ``UnitVec3(v)`` dividing by ``v.norm()``), so that results agree with OpenSim's to the last
bits wherever the same libm is used, and the branch decisions on them agree too.
"""

from __future__ import annotations

import math

from numba import njit

from upexdyn_mj.runtime.registry import CACHE

__all__ = [
    "EPS",
    "ORIGIN",
    "P0",
    "DN",
    "add",
    "sub",
    "scale",
    "dot",
    "cross",
    "norm",
    "normalize_or_zero",
    "unit_vec",
    "closest_point_on_line",
    "intersect_lines",
    "intersect_line_seg_plane",
    "dsign",
    "two_pi_minus",
    "rotate_about_z",
    "z_rotation_rows",
]

EPS = 2.220446049250313e-16
"""``SimTK::Eps``, the threshold of ``WrapMath::NormalizeOrZero``"""
ROUNDOFF_ERROR = 0.0000000000002
"""``SimmMacros.h``: ``IntersectLines`` calls lines parallel when |cross|^2 <= this"""
LINE_EPSILON = 0.00001
"""``WrapMath.cpp``: ``IntersectLineSegPlane``'s tolerance"""
_TWO_PI_HI = 2.0 * math.pi
_TWO_PI_LO = 2.4492935982947064e-16
"""2 pi - _TWO_PI_HI: OpenSim's ``2 * SimTK_PI - x`` is evaluated in long double (SimTK_PI is an ``L`` literal)"""
ORIGIN = (0.0, 0.0, 0.0)
P0 = (0.0, 0.0, -1.0)
"""``WrapCylinder.cpp``'s static ``p0``: a point on the cylinder's axis"""
DN = (0.0, 0.0, 1.0)
"""``WrapCylinder.cpp``'s static ``dn``: the cylinder's axis"""


@njit(cache=CACHE, error_model="numpy")
def add(a, b):
    """a + b; (float, float, float) each."""
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


@njit(cache=CACHE, error_model="numpy")
def sub(a, b):
    """a - b."""
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


@njit(cache=CACHE, error_model="numpy")
def scale(a, s):
    """a * s (s: float)."""
    return (a[0] * s, a[1] * s, a[2] * s)


@njit(cache=CACHE, error_model="numpy")
def dot(a, b):
    """``~a * b``, summed left to right as SimTK does."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@njit(cache=CACHE, error_model="numpy")
def cross(a, b):
    """``a % b``."""
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


@njit(cache=CACHE, error_model="numpy")
def norm(a):
    """``a.norm()`` = sqrt(normSqr)."""
    return math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])


@njit(cache=CACHE, error_model="numpy")
def normalize_or_zero(a):
    """``WrapMath::NormalizeOrZero``: (a * (1 / |a|), |a|), or (0, |a|) when |a| < Eps (also when |a| is NaN)."""
    mag = norm(a)
    if mag >= EPS:
        inv = 1.0 / mag
        return (a[0] * inv, a[1] * inv, a[2] * inv), mag
    return (0.0, 0.0, 0.0), mag


@njit(cache=CACHE, error_model="numpy")
def unit_vec(a):
    """``SimTK::UnitVec3(a)``: a / |a|, NaN for a zero vector (no check)."""
    mag = norm(a)
    return (a[0] / mag, a[1] / mag, a[2] / mag)


@njit(cache=CACHE, error_model="numpy")
def closest_point_on_line(pt, line_pt, line):
    """``WrapMath::GetClosestPointOnLineToPoint``: (closest point, t) with t in units of |line|.

    ``line`` is a direction (any length): OpenSim passes a point as ``line`` in places, kept as it is.
    """
    v1, mag = normalize_or_zero(sub(pt, line_pt))
    v2, mag2 = normalize_or_zero(line)
    t = dot(v1, v2) * mag
    closest = add(line_pt, scale(v2, t))
    return closest, t / mag2


@njit(cache=CACHE, error_model="numpy")
def _det_rows(a, b, c):
    """``SimTK::det`` of the 3x3 matrix with rows a, b, c."""
    return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0])


@njit(cache=CACHE, error_model="numpy")
def intersect_lines(p1, p2, p3, p4):
    """``WrapMath::IntersectLines``: (ok, point on p1p2, s, point on p3p4, t), s and t as fractions.

    Parallel lines (|cross|^2 <= 2e-13) give s = t = NaN and leave OpenSim's output points uninitialized;
    OpenSim 4.6's build behaves as if they were zero there (a cylinder constrained to +-z reads
    ``near12[2]``: tests/test_wrap_sphere_cylinder.py checks it), so they are zero here.
    """
    vec1, mag1 = normalize_or_zero(sub(p2, p1))
    vec2, mag2 = normalize_or_zero(sub(p4, p3))
    cross_prod = cross(vec1, vec2)
    denom = dot(cross_prod, cross_prod)
    if abs(denom - 0.0) <= ROUNDOFF_ERROR:
        nan = math.nan
        return False, (0.0, 0.0, 0.0), nan, (0.0, 0.0, 0.0), nan
    row0 = sub(p3, p1)
    t = _det_rows(row0, vec1, cross_prod) / denom
    p_int2 = add(p3, scale(vec2, t))
    s = _det_rows(row0, vec2, cross_prod) / denom
    p_int1 = add(p1, scale(vec1, s))
    return True, p_int1, s / mag1, p_int2, t / mag2


@njit(cache=CACHE, error_model="numpy")
def intersect_line_seg_plane(pt1, pt2, plane, d):
    """``WrapMath::IntersectLineSegPlane``: (ok, intersection) of segment pt1pt2 and plane.x + d = 0."""
    vec = sub(pt2, pt1)
    dotprod = dot(vec, plane)
    if abs(dotprod) < LINE_EPSILON:
        return False, (math.nan, math.nan, math.nan)
    t = (-d - plane[0] * pt1[0] - plane[1] * pt1[1] - plane[2] * pt1[2]) / dotprod
    if t < -LINE_EPSILON or t > 1.0 + LINE_EPSILON:
        return False, (math.nan, math.nan, math.nan)
    return True, add(pt1, scale(vec, t))


@njit(cache=CACHE, error_model="numpy")
def dsign(a):
    """``DSIGN``: 1 for a >= 0, else -1 (NaN too)."""
    return 1 if a >= 0.0 else -1


@njit(cache=CACHE, error_model="numpy")
def two_pi_minus(x):
    """``2 * SimTK_PI - x`` [rad] as OpenSim's long double evaluation rounds it (to within an ulp)."""
    s = _TWO_PI_HI - x
    # two-sum: the rounding error of s, then the low part of 2 pi
    bb = s - _TWO_PI_HI
    err = (_TWO_PI_HI - (s - bb)) + (-x - bb)
    return s + (err + _TWO_PI_LO)


@njit(cache=CACHE, error_model="numpy", inline="always")
def z_rotation_rows(angle_rad):
    """The rows of ``SimTK::Rotation(angle, dn)`` for dn = z, as SimTK builds it from the quaternion
    (cos a/2, sin a/2 dn)."""
    ca2 = math.cos(angle_rad / 2.0)
    sa2 = math.sin(angle_rad / 2.0)
    if ca2 < 0.0:  # SimTK's canonical quaternion has a non-negative scalar part
        ca2 = -ca2
        sa2 = -sa2
    q0, q1, q2, q3 = ca2, sa2 * DN[0], sa2 * DN[1], sa2 * DN[2]
    q00, q11, q22, q33 = q0 * q0, q1 * q1, q2 * q2, q3 * q3
    q01, q02, q03 = q0 * q1, q0 * q2, q0 * q3
    q12, q13, q23 = q1 * q2, q1 * q3, q2 * q3
    q00mq11, q22mq33 = q00 - q11, q22 - q33
    row0 = (q00 + q11 - q22 - q33, 2.0 * (q12 - q03), 2.0 * (q13 + q02))
    row1 = (2.0 * (q12 + q03), q00mq11 + q22mq33, 2.0 * (q23 - q01))
    row2 = (2.0 * (q13 - q02), 2.0 * (q23 + q01), q00mq11 - q22mq33)
    return row0, row1, row2


@njit(cache=CACHE, error_model="numpy")
def rotate_about_z(angle_rad, v):
    """``SimTK::Rotation(angle, dn) * v`` for dn = z (:func:`z_rotation_rows`)."""
    row0, row1, row2 = z_rotation_rows(angle_rad)
    return (dot(row0, v), dot(row1, v), dot(row2, v))
