"""The cylinder's spiral path, its passes computed from their heights, against OpenSim's passes step by step.

``spiral_path`` computes each tangent-point pass from what stays fixed across the passes
(:mod:`upexdyn_mj.runtime.wraps.cylinder_spiral`); the reference here runs every pass with OpenSim's own
vector steps (``GetClosestPointOnLineToPoint``, ``IntersectLines``, ``NormalizeOrZero``), as
``WrapCylinder::_make_spiral_path`` does. Configurations: tangent points on cylinders of MoBL-ARMS' radii (the
fingers' cylinders and the tori's tubes, 3-10 mm), wraps of 20 to 300 deg (a quarter the long way round), ends
5-60 mm away and up to 5 mm off tangency: most run OpenSim's 100 passes, many drifting along the axis.
"""

from __future__ import annotations

import math

import numpy as np

from upexdyn_mj.runtime.wraps.cylinder_spiral import (
    MAX_ITERATIONS,
    SEGMENT_M,
    TANGENCY_THRESHOLD_RAD,
    _helix,
    _misalignment,
    _slid,
    _spiral_point,
    spiral_path,
)

N_CONFIGS = 400
PASSES_TOL_M = 1e-11
"""the same passes in other operations differ by round-off, 1e-17 m a pass, which the passes' map carries on
and, on wraps that drift (it expands up to 1.3 times a pass), grows: measured 1.7e-12 m here on heights of up
to 1.5 m, 4.6e-13 m over the 8011 adjusted wraps of the module 2 elbow sweep"""


def opensim_passes(pt1, pt2, r1, r2, radius_m, far_side_wrap):
    """``_make_spiral_path`` with every pass computed: (r1, r2, length [m], passes)."""
    sense = -1.0 if far_side_wrap else 1.0
    iterations = 0
    while True:
        theta, axial, length = _helix(r1, r2, radius_m, far_side_wrap)
        if iterations >= MAX_ITERATIONS or not length / SEGMENT_M >= 2.0:
            return r1, r2, length, iterations
        t = 1.0 / float(int(length / SEGMENT_M))
        w1 = _spiral_point(r1, theta, axial, sense, t)
        moved1 = _misalignment(pt1, r1, w1) > TANGENCY_THRESHOLD_RAD
        r1 = _slid(pt1, r1, w1) if moved1 else r1
        w2 = _spiral_point(r1, theta, axial, sense, 1.0 - t)
        moved2 = _misalignment(pt2, r2, w2) > TANGENCY_THRESHOLD_RAD
        r2 = _slid(pt2, r2, w2) if moved2 else r2
        if not (moved1 or moved2):
            return r1, r2, length, iterations
        iterations += 1


def configuration(rng: np.random.Generator):
    """(pt1, pt2, r1, r2, radius [m], far side): r1 and r2 where the lines from pt1 and pt2 touch the circle
    in the cross-section, at heights off tangency by up to 5 mm, as the apex construction leaves them."""
    radius = rng.uniform(0.003, 0.010)
    psi1 = rng.uniform(0.0, 2.0 * math.pi)
    psi2 = psi1 + rng.uniform(math.radians(20.0), math.radians(300.0))
    far = bool(rng.random() < 0.25)
    z1 = rng.uniform(-0.02, 0.02)
    z2 = z1 + rng.uniform(-0.03, 0.03)
    ends = []
    for psi, z, back in ((psi1, z1, 1.0), (psi2, z2, -1.0)):
        tangent = back * np.array([math.sin(psi), -math.cos(psi)])
        reach = rng.uniform(0.005, 0.06)
        xy = radius * np.array([math.cos(psi), math.sin(psi)]) + reach * tangent
        ends.append((float(xy[0]), float(xy[1]), z + back * rng.uniform(-1.0, 1.0) * reach))
    r1 = (radius * math.cos(psi1), radius * math.sin(psi1), z1 + rng.uniform(-0.005, 0.005))
    r2 = (radius * math.cos(psi2), radius * math.sin(psi2), z2 + rng.uniform(-0.005, 0.005))
    return ends[0], ends[1], r1, r2, radius, far


def test_passes_from_their_heights_are_opensims():
    """Every configuration takes as many passes as OpenSim's step-by-step computation (each test decides
    alike) and ends at its tangent points and length to round-off."""
    rng = np.random.default_rng(20)
    worst_m, hundred = 0.0, 0
    for _ in range(N_CONFIGS):
        pt1, pt2, r1, r2, radius, far = configuration(rng)
        want = opensim_passes(pt1, pt2, r1, r2, radius, far)
        got = spiral_path(pt1, pt2, r1, r2, radius, far, False)
        assert got[3] == want[3]
        hundred += want[3] == MAX_ITERATIONS
        worst_m = max(
            worst_m,
            abs(got[2] - want[2]),
            *(abs(a - b) for a, b in zip(got[0] + got[1], want[0] + want[1], strict=True)),
        )
    assert hundred > N_CONFIGS // 2  # as on MoBL-ARMS' wraps, most take all of OpenSim's passes
    assert worst_m < PASSES_TOL_M


def test_single_wrap_is_not_adjusted():
    rng = np.random.default_rng(3)
    pt1, pt2, r1, r2, radius, far = configuration(rng)
    got = spiral_path(pt1, pt2, r1, r2, radius, far, True)
    assert got[0] == r1 and got[1] == r2 and got[3] == 0
    assert got[2] == _helix(r1, r2, radius, far)[2]
