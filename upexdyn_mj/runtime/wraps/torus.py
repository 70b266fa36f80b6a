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

from .common import FLAG, NO_WRAP, R1, R2, WRAPPED
from .sphere_cylinder import wrap_cylinder
from .torus_math import find_closest_point
from .wrap_math import add, cross, dot, normalize_or_zero, sub

__all__ = ["wrap_torus"]

_CYL_LENGTH_M = 10000.0
"""``CYL_LENGTH`` in WrapTorus.cpp"""
_CYLINDER_AXIS, _CYLINDER_SIGN = 0, 1
"""the never-finalized cylinder's quadrant: ``WrapObject``'s member defaults (+x)"""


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
    # the cylinder's own wrapLine, on the same previous wrap and result (it starts from the previous
    # wrap's r1, r2 times its factor, NaN: operator= drops it)
    code = wrap_cylinder(
        q1, q2, (inner_m, _CYL_LENGTH_M), _CYLINDER_AXIS, _CYLINDER_SIGN, method, single_wrap, previous, result
    )
    if result[FLAG] == 1.0 and code > 0:  # back to the torus frame: ~R (r - origin)
        m0, m1, m2 = (m0[0], m1[0], m2[0]), (m0[1], m1[1], m2[1]), (m0[2], m1[2], m2[2])
        for start in (R1, R2):
            r = _mat_vec(m0, m1, m2, sub((result[start], result[start + 1], result[start + 2]), origin))
            result[start], result[start + 1], result[start + 2] = r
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
    return (
        (q00 + q11 - q22 - q33, 2 * (q12 - q03), 2 * (q13 + q02)),
        (2 * (q12 + q03), q00mq11 + q22mq33, 2 * (q23 - q01)),
        (2 * (q13 - q02), 2 * (q23 + q01), q00mq11 - q22mq33),
    )
