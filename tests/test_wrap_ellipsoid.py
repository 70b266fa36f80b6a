"""wrap_ellipsoid against OpenSim 4.6's WrapEllipsoid, configuration by configuration.

Each case is a small OpenSim model: a PathSpring whose path runs from P1 on body A to P2 on body B (both on
FreeJoints, so their translations are coordinates) over one WrapEllipsoid on ground (or, in the posed case,
on a third free body, with the translation and rotation of MoBL-ARMS' Elbow_PT_ECRL). For every
configuration OpenSim's ``GeometryPath.getLength`` is compared with |p1 - r1| + wrap length + |r2 - p2|
(or |p1 - p2| when ours does not wrap), and the tangent points with the PathWrapPoints of
``getCurrentPath``. The configurations of a case run in one state lineage, in order, and ours carry
``previous`` as GeometryPath does (keep when wrapped, reset when not).
"""

from __future__ import annotations

import zlib

import numpy as np
import pytest

from upexdyn_mj.runtime.wraps import common
from upexdyn_mj.runtime.wraps.ellipsoid import wrap_ellipsoid

LENGTH_TOL_M = 1e-9
"""both sides are double-precision evaluations of the same algorithm (observed: < 1e-15 m)"""
POINT_TOL_M = 1e-9
"""tangent points, as lengths"""

DIMS = {  # [rx, ry, rz] [m]
    "sphere": (0.02, 0.02, 0.02),
    "near_sphere": (0.02, 0.0201, 0.0199),
    "Elbow_PT_ECRL": (0.018, 0.025, 0.035),
    "delt3hum": (0.01, 0.01, 0.05),
    "Extensor_ellipse": (0.05, 0.02, 0.013),
    "Thorax": (0.1, 0.135, 0.08),
    "needle": (0.002, 0.003, 0.08),
}
QUADRANTS = {"all": (0, 0), "x": (0, 1), "-x": (0, -1), "y": (1, 1), "-y": (1, -1), "z": (2, 1), "-z": (2, -1)}
METHODS = {"hybrid": common.HYBRID, "midpoint": common.MIDPOINT, "axial": common.AXIAL}
ELBOW_POSE = ((0.003, -0.2872, -0.0069), (-0.161094, -0.110828, 0.61453))
"""Elbow_PT_ECRL's translation [m] and xyz_body_rotation [rad] in the MoBL-ARMS models"""


# ---------------------------------------------------------------------------------------------------------------
# configurations (p1, p2 in the ellipsoid's frame [m])


def _unit(rng: np.random.Generator) -> np.ndarray:
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def _exits(c: np.ndarray, d: np.ndarray, a: np.ndarray) -> tuple[float, float]:
    """The line c + s d meets the surface at s_minus < 0 < s_plus (c inside)."""
    qa = np.sum((d / a) ** 2)
    qb = 2.0 * np.sum(c * d / a**2)
    qc = np.sum((c / a) ** 2) - 1.0
    root = np.sqrt(qb * qb - 4.0 * qa * qc)
    return (-qb - root) / (2.0 * qa), (-qb + root) / (2.0 * qa)


def configurations(rng: np.random.Generator, dims: tuple[float, float, float]) -> list[tuple[np.ndarray, np.ndarray]]:
    """About 420 segments of every kind, shuffled, then a smooth sweep (where previousWrap carries over)."""
    a = np.array(dims)
    big = a.max()
    out: list[tuple[np.ndarray, np.ndarray]] = []
    for _ in range(60):  # anywhere around: mostly misses, some inside, some wraps
        out.append((rng.uniform(-3, 3, 3) * a, rng.uniform(-3, 3, 3) * a))
    for _ in range(20):  # far away
        out.append((rng.uniform(-20, 20, 3) * a, rng.uniform(-20, 20, 3) * a))
    for _ in range(120):  # chords through the ellipsoid: the wrapping cases
        c = a * _unit(rng) * rng.uniform(0.0, 0.95)
        d = _unit(rng)
        s_minus, s_plus = _exits(c, d, a)
        e1, e2 = big * 10.0 ** rng.uniform(-3, 0.5, 2)
        out.append((c + (s_plus + e1) * d, c + (s_minus - e2) * d))
    for _ in range(50):  # grazing: tangent lines shifted in or out by 1e-7 .. 1e-2 of the size
        s = a * _unit(rng)
        n = s / a**2
        n /= np.linalg.norm(n)
        t = np.cross(n, _unit(rng))
        t /= np.linalg.norm(t)
        off = s + n * big * rng.choice([-1.0, 1.0]) * 10.0 ** rng.uniform(-7, -2)
        out.append((off + t * big * rng.uniform(0.5, 4), off - t * big * rng.uniform(0.5, 4)))
    for _ in range(30):  # an end point on or near the surface (|p1e| < 1e-4: r1 = p1; < -1e-4: inside)
        c = a * _unit(rng) * rng.uniform(0.0, 0.9)
        d = _unit(rng)
        s_minus, s_plus = _exits(c, d, a)
        delta = rng.choice([-1.0, 1.0]) * 10.0 ** rng.uniform(-7, -3.5)
        out.append(((c + s_plus * d) * (1.0 + delta), c + (s_minus - big * rng.uniform(0.1, 2)) * d))
    for _ in range(25):  # one end inside
        out.append((a * _unit(rng) * rng.uniform(0.0, 0.999), rng.uniform(-3, 3, 3) * a))
    for _ in range(30):  # in a coordinate plane (findClosestPoint's 2-d special cases) or along an axis
        k = rng.integers(3)
        c = a * _unit(rng) * rng.uniform(0.0, 0.9)
        d = _unit(rng)
        if rng.uniform() < 0.5:
            c[k] = 0.0
            d[k] = 0.0
        else:
            d = np.zeros(3)
            d[k] = 1.0
            c[k] = 0.0
            c *= rng.choice([0.0, 1.0])
        d /= np.linalg.norm(d)
        s_minus, s_plus = _exits(c, d, a)
        p1 = c + (s_plus + big * rng.uniform(0.01, 2)) * d
        p2 = c + (s_minus - big * rng.uniform(0.01, 2)) * d
        if d[k] == 0.0:
            p1[k] = 0.0
            p2[k] = 0.0
        out.append((p1, p2))
    for _ in range(25):  # nearly the same direction from the centre (the collinear test at 1e-4)
        u = _unit(rng)
        w = np.cross(u, _unit(rng))
        w /= np.linalg.norm(w)
        angle = np.sqrt(2.0 * 10.0 ** rng.uniform(-5, -3))
        v = np.cos(angle) * u + np.sin(angle) * w
        out.append((u * big * rng.uniform(1.1, 4), v * big * rng.uniform(1.1, 4) * rng.choice([-1.0, 1.0])))
    order = rng.permutation(len(out))
    out = [out[i] for i in order]
    # a sweep: p2 circles round the ellipsoid in small steps, in and out of contact
    p1 = a * _unit(rng) * 2.5
    e1 = _unit(rng)
    e2 = np.cross(e1, _unit(rng))
    e2 /= np.linalg.norm(e2)
    for phi in np.linspace(0.0, 2.0 * np.pi, 60):
        out.append((p1, (np.cos(phi) * e1 + np.sin(phi) * e2) * 2.0 * a + a * 0.2 * e1))
    out.append(out[-1])  # the same pose twice
    return out


# ---------------------------------------------------------------------------------------------------------------
# OpenSim side


def _model(osim, dims, quadrant: str, method: str, posed: bool = False):
    """The test model, its state, the GeometryPath and the coordinates."""
    model = osim.Model()
    model.setName("wrap_ellipsoid")
    ground = model.getGround()
    bodies = {}
    for name in ("A", "B", "W") if posed else ("A", "B"):
        body = osim.Body(name, 1.0, osim.Vec3(0), osim.Inertia(1e-3))
        model.addBody(body)
        model.addJoint(osim.FreeJoint("j" + name, ground, body))
        bodies[name] = body
    wrap = osim.WrapEllipsoid()
    wrap.setName("ellipsoid")
    wrap.set_dimensions(osim.Vec3(*dims))
    wrap.set_quadrant(quadrant)
    if posed:
        wrap.set_translation(osim.Vec3(*ELBOW_POSE[0]))
        wrap.set_xyz_body_rotation(osim.Vec3(*ELBOW_POSE[1]))
        bodies["W"].addWrapObject(wrap)
    else:
        ground.addWrapObject(wrap)
    spring = osim.PathSpring("spring", 0.1, 1.0, 0.0)
    path = spring.updGeometryPath()
    path.appendNewPathPoint("P1", bodies["A"], osim.Vec3(0))
    path.appendNewPathPoint("P2", bodies["B"], osim.Vec3(0))
    path.addPathWrap(wrap)
    path.updWrapSet().get(0).set_method(method)
    model.addForce(spring)
    state = model.initSystem()
    path = osim.PathSpring.safeDownCast(model.getForceSet().get("spring")).getGeometryPath()
    coords = {c.getName(): c for c in model.getCoordinateSet()}
    return model, state, path, coords, bodies


def _pose_matrix(osim, xyz) -> np.ndarray:
    rot = osim.Rotation()
    rot.setRotationToBodyFixedXYZ(osim.Vec3(*xyz))
    return np.array([[rot.get(i, j) for j in range(3)] for i in range(3)])


def _vec(v) -> np.ndarray:
    return np.array([v[0], v[1], v[2]])


def _to_frame(rot: np.ndarray, trans: np.ndarray, s: np.ndarray) -> np.ndarray:
    """SimTK's ``Transform::shiftBaseStationToFrame``, ~R * (s - p), summed in SimTK's order.

    numpy's ``@`` may sum in another order (or fuse): 1e-17 differences in the inputs, which flip
    OpenSim's branch decisions in ill-conditioned configurations (a chord through the centre).
    """
    d = [float(s[k]) - float(trans[k]) for k in range(3)]
    return np.array([rot[0, i] * d[0] + rot[1, i] * d[1] + rot[2, i] * d[2] for i in range(3)])


def _to_base(rot: np.ndarray, trans: np.ndarray, s: np.ndarray) -> np.ndarray:
    """SimTK's ``Transform::shiftFrameStationToBase``, p + R * s."""
    return np.array([trans[i] + (rot[i, 0] * s[0] + rot[i, 1] * s[1] + rot[i, 2] * s[2]) for i in range(3)])


def compare(osim, dims, quadrant: str, method: str, configs, posed: bool = False, seed: int = 0) -> dict:
    """Evaluate every configuration in OpenSim and here, in order; returns the statistics."""
    model, state, path, coords, bodies = _model(osim, dims, quadrant, method, posed)
    axis, sign = QUADRANTS[quadrant]
    previous = np.empty(common.RESULT_SIZE)
    common.fresh_previous(previous)
    result = np.empty(common.RESULT_SIZE)
    dims_m = np.array(dims, dtype=float)
    rng = np.random.default_rng(seed)
    rot = _pose_matrix(osim, ELBOW_POSE[1]) if posed else np.eye(3)
    trans = np.array(ELBOW_POSE[0]) if posed else np.zeros(3)
    stats = {
        "n": 0,
        "wrapped": 0,
        "inside": 0,
        "no_wrap": 0,
        "nan": 0,
        "throws": 0,
        "shorter": 0,
        "max_dl": 0.0,
        "max_dp": 0.0,
        "bad": [],
    }
    for q1, q2 in configs:
        if posed:  # the configurations are about the ellipsoid; move W too and put A and B where they belong
            angles = rng.uniform(-np.pi, np.pi, 3)
            where = rng.uniform(-0.1, 0.1, 3)
            for k in range(3):
                coords[f"jW_coord_{k}"].setValue(state, float(angles[k]), False)
                coords[f"jW_coord_{k + 3}"].setValue(state, float(where[k]), False)
            model.realizePosition(state)
            x_gw = bodies["W"].getTransformInGround(state)
            r_gw = np.array([[x_gw.R().get(i, j) for j in range(3)] for i in range(3)])
            p_gw = _vec(x_gw.p())
            g1 = p_gw + r_gw @ (trans + rot @ q1)
            g2 = p_gw + r_gw @ (trans + rot @ q2)
        else:
            g1, g2 = q1, q2
        for k in range(3):
            coords[f"jA_coord_{k + 3}"].setValue(state, float(g1[k]), False)
            coords[f"jB_coord_{k + 3}"].setValue(state, float(g2[k]), False)
        model.realizePosition(state)
        tangent_osim = None
        try:
            length_osim = path.getLength(state)
        except RuntimeError as error:  # SimTK's "Matrix is singular" in WrapEllipsoid::calcTangentPoint
            assert "singular" in str(error)
            length_osim = np.nan
            stats["throws"] += 1
        else:
            current = path.getCurrentPath(state)
            if current.getSize() == 4:  # P1, the two PathWrapPoints (in the wrap body's frame), P2
                tangent_osim = np.array([_vec(current.get(i).getLocation(state)) for i in (1, 2)])
        if posed:  # our inputs as WrapObject::wrapPathSegment forms them: in W, then in the ellipsoid's frame
            w1 = _vec(bodies["A"].findStationLocationInAnotherFrame(state, osim.Vec3(0), bodies["W"]))
            w2 = _vec(bodies["B"].findStationLocationInAnotherFrame(state, osim.Vec3(0), bodies["W"]))
            p1 = _to_frame(rot, trans, w1)
            p2 = _to_frame(rot, trans, w2)
        else:
            p1, p2 = np.asarray(q1, dtype=float), np.asarray(q2, dtype=float)

        code = wrap_ellipsoid(p1, p2, dims_m, axis, sign, METHODS[method], True, previous, result)
        wrapped = code in (common.WRAPPED, common.MANDATORY_WRAP) and result[common.FLAG] == 1.0
        straight = float(np.linalg.norm(p1 - p2))
        threw = False
        if wrapped:
            r1, r2 = result[common.R1 : common.R1 + 3].copy(), result[common.R2 : common.R2 + 3].copy()
            ours = float(np.linalg.norm(p1 - r1) + result[common.LENGTH] + np.linalg.norm(r2 - p2))
            threw = bool(np.isnan(result[common.LENGTH]) and np.isnan(r1).all())
            if not threw:  # where OpenSim throws, GeometryPath never gets to setPreviousWrap
                common.keep_as_previous(result, previous)
        else:
            ours = straight
            common.reset_previous(previous)

        stats["n"] += 1
        stats["wrapped"] += wrapped
        stats["inside"] += code == common.INSIDE_RADIUS
        stats["no_wrap"] += code == common.NO_WRAP
        stats["nan"] += bool(np.isnan(length_osim))
        stats["shorter"] += bool(length_osim < straight - LENGTH_TOL_M)
        both_nan = np.isnan(length_osim) and np.isnan(ours)
        dl = 0.0 if both_nan else abs(length_osim - ours)
        if not dl <= LENGTH_TOL_M or wrapped != (tangent_osim is not None or threw):
            stats["bad"].append((p1, p2, length_osim, ours, code, tangent_osim is not None))
        if not np.isnan(dl):
            stats["max_dl"] = max(stats["max_dl"], dl)
        if wrapped and tangent_osim is not None:
            mine = np.array([_to_base(rot, trans, r1), _to_base(rot, trans, r2)])
            diff = np.abs(mine - tangent_osim)
            dp = 0.0 if np.isnan(diff).all() and np.isnan(tangent_osim).all() else float(np.nanmax(diff))
            if not dp <= POINT_TOL_M:
                stats["bad"].append((p1, p2, "tangent", mine, tangent_osim))
            stats["max_dp"] = max(stats["max_dp"], dp)
    return stats


def _check(stats: dict, label: str) -> None:
    print(
        f"{label}: {stats['n']} configurations, {stats['wrapped']} wrapped, {stats['no_wrap']} no wrap, "
        f"{stats['inside']} inside; OpenSim NaN {stats['nan']} (of which singular-matrix exceptions "
        f"{stats['throws']}), shorter than straight {stats['shorter']}; "
        f"max |dL| {stats['max_dl']:.1e} m, max |d tangent point| {stats['max_dp']:.1e} m"
    )
    assert not stats["bad"], f"{label}: {len(stats['bad'])} differ, first: {stats['bad'][0]}"
    assert stats["n"] >= 400
    assert stats["wrapped"] >= 100 and stats["no_wrap"] >= 50 and stats["inside"] >= 10


# ---------------------------------------------------------------------------------------------------------------
# tests


CASES = [(d, q, m) for d in ("Elbow_PT_ECRL", "delt3hum", "sphere") for q in QUADRANTS for m in METHODS]
CASES += [
    (d, q, m)
    for d in ("near_sphere", "Extensor_ellipse", "Thorax", "needle")
    for q in ("all", "x", "-y", "z")
    for m in METHODS
]


@pytest.mark.parametrize(("dims", "quadrant", "method"), CASES)
def test_against_opensim(osim, dims: str, quadrant: str, method: str) -> None:
    seed = zlib.crc32(f"{dims} {quadrant} {method}".encode())
    configs = configurations(np.random.default_rng(seed), DIMS[dims])
    _check(compare(osim, DIMS[dims], quadrant, method, configs), f"{dims} {quadrant} {method}")


@pytest.mark.parametrize("method", list(METHODS))
def test_posed_on_a_moving_body(osim, method: str) -> None:
    """Elbow_PT_ECRL as in MoBL-ARMS (quadrant x, translated and rotated) on a body that moves too."""
    configs = configurations(np.random.default_rng(7), DIMS["Elbow_PT_ECRL"])
    _check(
        compare(osim, DIMS["Elbow_PT_ECRL"], "x", method, configs, posed=True, seed=3),
        f"posed Elbow_PT_ECRL x {method}",
    )


def test_early_returns_keep_openSim_quirks() -> None:
    """No wrap: r1/r2 are previous * NaN factor, c1/sv pass through, length 0, flag 0."""
    dims = np.array([0.02, 0.03, 0.04])
    previous = np.empty(common.RESULT_SIZE)
    common.fresh_previous(previous)
    previous[common.C1 : common.C1 + 3] = (1.0, 2.0, 3.0)
    result = np.full(common.RESULT_SIZE, 7.0)
    inside = wrap_ellipsoid(np.zeros(3), np.array([0.1, 0.0, 0.0]), dims, 0, 0, common.HYBRID, True, previous, result)
    assert inside == common.INSIDE_RADIUS
    assert np.isnan(result[common.R1 : common.R2 + 3]).all()
    assert list(result[common.C1 : common.C1 + 3]) == [1.0, 2.0, 3.0]
    assert np.isneginf(result[common.SV : common.SV + 3]).all()
    assert result[common.FACTOR] == 3.0 / 0.09 and result[common.LENGTH] == 0.0 and result[common.FLAG] == 0.0
    miss = wrap_ellipsoid(
        np.array([0.1, 0.05, 0.0]), np.array([-0.1, 0.05, 0.0]), dims, 0, 0, common.HYBRID, True, previous, result
    )
    assert miss == common.NO_WRAP
    p1, p2 = np.array([0.1, 0.01, 0.005]), np.array([-0.1, 0.005, -0.004])
    wrap = wrap_ellipsoid(p1, p2, dims, 1, 1, common.MIDPOINT, True, previous, result)
    assert wrap == common.MANDATORY_WRAP and result[common.FLAG] == 1.0
    r1, r2 = result[common.R1 : common.R1 + 3], result[common.R2 : common.R2 + 3]
    for r in (r1, r2):  # on the surface (to calcTangentPoint's tolerance), on the +y side
        assert abs(np.sum((r / dims) ** 2) - 1.0) < 1e-3 and r[1] > 0.0
    assert np.linalg.norm(p1 - r1) + result[common.LENGTH] + np.linalg.norm(r2 - p2) > np.linalg.norm(p1 - p2)
