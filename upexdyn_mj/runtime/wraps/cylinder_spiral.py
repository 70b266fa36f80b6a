"""``WrapCylinder::_make_spiral_path`` of OpenSim 4.6, compiled: the helix between the tangent points and
OpenSim's tangent-point adjustment, each pass in a handful of operations.

OpenSim's adjustment slides r1 and r2 along the axis, each by 1.5 times its distance from where the line from
its end point through the helix's second (or second-to-last) sample point passes the axis line through it,
until both lines make the helix's angle with the axis to 0.1 degree, at most 100 passes. On MoBL-ARMS' tori and
finger cylinders most wraps run all 100 passes, and the passes oscillate and drift: over OpenSim's own module 2
elbow trajectory (6032 wraps at 100 passes) the 100th pass still moves the tangent points by 0.37 mm (median;
up to 16 mm) and the wrap by 6 um (up to 8 mm), only 1 % sit at a fixed point, and run to 20000 passes the
tori's tube wraps grow to 23 m (median). There is no converged answer to solve for: OpenSim's 100th pass is the
answer, and the engine must give it. Each pass is computed as OpenSim computes it, test for test, but from what
stays fixed across the passes:

- r1 and r2 move along the axis only (their x and y stay to the bit), so the helix's turn theta, the sample
  points' radial parts and their distance from r1, r2, pt1 and pt2 across the axis are fixed per sample count;
- a pass's quantities are then its heights alone: the helix's axial distance and length, the two angles of
  each test (``acos`` of a height over a distance, as OpenSim's ``NormalizeOrZero`` and ``acos``), and where the
  line from pt through the sample point passes the axis line through r: at the height of the line's point
  whose radial part is nearest r's (its parameter is fixed), which ``IntersectLines`` finds in general form.

Results differ from OpenSim's step-by-step computation by round-off alone (the same tests decide the same
moves); a pass whose line is within round-off of the degenerate cases of ``IntersectLines`` or
``NormalizeOrZero`` is computed as OpenSim computes it (:func:`_slid`, :func:`_misalignment`).
"""

from __future__ import annotations

import math

from numba import njit

from upexdyn_mj.runtime.registry import CACHE

from .wrap_math import (
    DN,
    EPS,
    P0,
    closest_point_on_line,
    cross,
    dot,
    intersect_lines,
    normalize_or_zero,
    rotate_about_z,
    sub,
    two_pi_minus,
    z_rotation_rows,
)

__all__ = ["spiral_path", "MAX_ITERATIONS", "TANGENCY_THRESHOLD_RAD", "SEGMENT_M"]

MAX_ITERATIONS = 100
"""``WrapCylinder.cpp``: passes of tangent-point adjustment"""
TANGENCY_THRESHOLD_RAD = 0.1 * math.pi / 180.0
"""``WrapCylinder.cpp``: 0.1 degree (its comment says 1)"""
SEGMENT_M = 0.002
"""length of one drawn wrap segment; the cylinder adjusts tangency only with two or more"""
_ABOVE2 = (TANGENCY_THRESHOLD_RAD * (1.0 + 1e-9)) ** 2
_BELOW2 = (TANGENCY_THRESHOLD_RAD * (1.0 - 1e-9)) ** 2
_BIN_MARGIN = 1e-12
"""a length this close (relative) to a whole number of segments has its count from OpenSim's division"""
_PARALLEL = 1e-12
"""a line pt -> sample point this close to the axis's direction (squared sine) or this flat [m] is left to
``IntersectLines`` itself, which calls lines parallel below 2e-13 and a direction zero below ``Eps``"""


@njit(cache=CACHE, error_model="numpy")
def _helix(r1, r2, radius_m, far_side_wrap):
    """(theta [rad], axial distance [m], length [m]) of the helix r1 -> r2, as the top of OpenSim's loop."""
    r1a, _ = closest_point_on_line(r1, P0, DN)
    r2a, _ = closest_point_on_line(r2, P0, DN)
    axial_m = dot(sub(r2a, r1a), DN)
    uu = sub(r1, r1a)
    vv = sub(r2, r2a)
    theta_rad = math.atan2(dot(cross(uu, vv), DN), dot(uu, vv))
    if far_side_wrap:
        theta_rad = two_pi_minus(theta_rad)
    x_m = radius_m * theta_rad
    return theta_rad, axial_m, math.sqrt(x_m * x_m + axial_m * axial_m)


@njit(cache=CACHE, error_model="numpy")
def _spiral_point(r1, theta_rad, axial_m, sense, t):
    """``CalcSpiralWrapPoint(t)``: r1 turned by sense t theta about the axis and moved t axial along it."""
    turned = rotate_about_z(sense * t * theta_rad, r1)
    shift_m = t * axial_m
    return (turned[0] + DN[0] * shift_m, turned[1] + DN[1] * shift_m, turned[2] + DN[2] * shift_m)


@njit(cache=CACHE, error_model="numpy")
def _misalignment(pt, r, w):
    """``_adjust_tangent_point``'s test: |alpha - omega| [rad], the angles pt -> r and r -> w make with the axis."""
    pr, _ = normalize_or_zero(sub(r, pt))
    rw, _ = normalize_or_zero(sub(w, r))
    return abs(math.acos(dot(pr, DN)) - math.acos(dot(rw, DN)))


@njit(cache=CACHE, error_model="numpy")
def _slid(pt, r, w):
    """``_adjust_tangent_point``'s move: r slid along the axis 1.5 times as far as where line pt-w passes it."""
    p1a, _ = closest_point_on_line(pt, r, DN)
    w1a, _ = closest_point_on_line(w, r, DN)
    _, _, _, hit, _ = intersect_lines(pt, w, p1a, w1a)
    return (r[0] + 1.5 * (hit[0] - r[0]), r[1] + 1.5 * (hit[1] - r[1]), r[2] + 1.5 * (hit[2] - r[2]))


@njit(cache=CACHE, error_model="numpy", inline="always")
def _cosine(dx, dy, dz):
    """``dot(NormalizeOrZero(d), dn)``, operation for operation: 0 where d is shorter than ``Eps`` (or NaN)."""
    mag = math.sqrt(dx * dx + dy * dy + dz * dz)
    if mag >= EPS:
        return dz * (1.0 / mag)
    return 0.0


@njit(cache=CACHE, error_model="numpy", inline="always")
def _tilted(ca, cb):
    """``abs(acos(ca) - acos(cb)) > 0.1 deg``, as OpenSim computes it, with the ``acos`` only near the threshold:
    the difference is |ca - cb| / sqrt(1 - xi^2) for some xi between them, so bounds by the smallest and
    largest |xi| decide it unless it lies within a billionth of the threshold (``acos``'s round-off is 1e-16)."""
    d2 = (ca - cb) * (ca - cb)
    hi = max(abs(ca), abs(cb))
    lo = 0.0 if (ca < 0.0) != (cb < 0.0) else min(abs(ca), abs(cb))
    if hi < 1.0:
        if d2 > _ABOVE2 * (1.0 - lo * lo):
            return True
        if d2 < _BELOW2 * (1.0 - hi * hi):
            return False
    return abs(math.acos(ca) - math.acos(cb)) > TANGENCY_THRESHOLD_RAD


@njit(cache=CACHE, error_model="numpy")
def _sample(pt, r, r1, theta_rad, sense, t):
    """What stays fixed of one test while the sample share is t: the sample point turned from r1 (x, y and the
    factor its height takes of r1's), and the parameter along pt -> sample point of the point whose radial part
    is nearest r's."""
    wx, wy, factor = _turned(sense * t * theta_rad, r1)
    ax, ay = wx - pt[0], wy - pt[1]
    flat = ax * ax + ay * ay
    return wx, wy, factor, ((r[0] - pt[0]) * ax + (r[1] - pt[1]) * ay) / flat, flat


@njit(cache=CACHE, error_model="numpy", inline="always")
def _adjusted_height(pt, here, w, flat, s):
    """A tangent point's new height after a pass that tilted it (``here``: its place now): slid along the line to
    ``w`` where that line is (nearly) flat, else OpenSim's 1.5 x step towards ``pt``'s height plus ``s`` of the rise."""
    rise = w[2] - pt[2]
    if flat <= _PARALLEL * (flat + rise * rise) or abs(rise) < _PARALLEL:
        return _slid(pt, here, w)[2]
    return here[2] + 1.5 * ((pt[2] + s * rise) - here[2])


@njit(cache=CACHE, error_model="numpy")
def _turned(angle_rad, v):
    """:func:`~.wrap_math.rotate_about_z` of v, operation for operation, as (x, y, and the factor its height
    takes): the rotation's third row is (0, 0, zz), so a sample point's height is zz times r1's."""
    row0, row1, row2 = z_rotation_rows(angle_rad)
    return dot(row0, v), dot(row1, v), row2[2]


@njit(cache=CACHE, error_model="numpy")
def spiral_path(pt1, pt2, r1, r2, radius_m, far_side_wrap, single_wrap):
    """``WrapCylinder::_make_spiral_path`` without the drawn points: (r1, r2, wrap_path_length [m], passes).

    The helix from r1 to r2 is measured; unless the wrap is single (no visualizer), whenever it has two or
    more 2 mm segments the tangent points are adjusted against its second and second-to-last sample points
    and the helix restarts, at most 100 times.
    """
    theta_rad, axial_m, length_m = _helix(r1, r2, radius_m, far_side_wrap)
    if single_wrap:
        return r1, r2, length_m, 0
    sense = -1.0 if far_side_wrap else 1.0
    x_m = radius_m * theta_rad
    z1, z2 = r1[2], r2[2]
    off1x, off1y, off2x, off2y = r1[0] - pt1[0], r1[1] - pt1[1], r2[0] - pt2[0], r2[1] - pt2[1]
    t = -1.0
    w1x = w1y = f1 = s1 = flat1 = w2x = w2y = f2 = s2 = flat2 = 0.0
    above2, below2 = math.inf, -math.inf  # squared lengths between which the sample count stays
    iterations = 0
    while iterations < MAX_ITERATIONS:
        counted = iterations == 0
        if iterations > 0:  # the top of OpenSim's loop from the heights (theta does not change)
            axial_m = z2 - z1
            length2 = x_m * x_m + axial_m * axial_m
            if not above2 < length2 < below2:  # else well inside the sample count's bin: no need of its length
                length_m = math.sqrt(length2)
                counted = True
        if counted:  # OpenSim's sample count, from the length
            segments = length_m / SEGMENT_M
            if not segments >= 2.0:  # (int) segments < 2: the loop never reaches its point i = 1
                break
            count = float(int(segments))
            above2 = (count * SEGMENT_M * (1.0 + _BIN_MARGIN)) ** 2
            below2 = ((count + 1.0) * SEGMENT_M * (1.0 - _BIN_MARGIN)) ** 2
            if 1.0 / count != t:
                t = 1.0 / count
                w1x, w1y, f1, s1, flat1 = _sample(pt1, r1, r1, theta_rad, sense, t)
                w2x, w2y, f2, s2, flat2 = _sample(pt2, r2, r1, theta_rad, sense, 1.0 - t)
        here1, here2 = (r1[0], r1[1], z1), (r2[0], r2[1], z2)
        w1z = f1 * z1 + t * axial_m
        moved1 = _tilted(_cosine(off1x, off1y, z1 - pt1[2]), _cosine(w1x - r1[0], w1y - r1[1], w1z - z1))
        new1 = _adjusted_height(pt1, here1, (w1x, w1y, w1z), flat1, s1) if moved1 else z1
        # OpenSim's lambda reads the r1 just adjusted, with the old theta and axial distance
        w2z = f2 * new1 + (1.0 - t) * axial_m
        moved2 = _tilted(_cosine(off2x, off2y, z2 - pt2[2]), _cosine(w2x - r2[0], w2y - r2[1], w2z - z2))
        if moved2:
            z2 = _adjusted_height(pt2, here2, (w2x, w2y, w2z), flat2, s2)
        z1 = new1
        if not (moved1 or moved2):  # OpenSim's length of this pass, from its own formula
            if iterations > 0:
                length_m = _helix(here1, here2, radius_m, far_side_wrap)[2]
            return here1, here2, length_m, iterations
        iterations += 1
    r1, r2 = (r1[0], r1[1], z1), (r2[0], r2[1], z2)
    return r1, r2, _helix(r1, r2, radius_m, far_side_wrap)[2], iterations
