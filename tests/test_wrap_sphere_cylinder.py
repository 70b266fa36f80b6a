"""wrap_sphere and wrap_cylinder against OpenSim 4.6's WrapSphere and WrapCylinder, through GeometryPath.

Each case is a small OpenSim model: a PathSpring from P1 (origin of body a) to P2 (origin of body c),
both bodies on FreeJoints to ground so their translations place P1 and P2 anywhere, and the wrap object on
ground (at the identity pose, so that both sides start from bit-identical points, or at a turned and
shifted one). A second, inactive sphere on the path makes GeometryPath pass singleWrap false. For each
configuration, in one state lineage, OpenSim's ``GeometryPath.getLength`` and the wrap points of
``getCurrentPath`` are compared with the path that ``GeometryPath::applyWrapObjects`` would build from our
``wrap_<kind>`` (:func:`our_path`), ``previous`` carried as it carries ``PathWrap``'s previous wrap.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from upexdyn_mj.runtime.wraps import common as wc
from upexdyn_mj.runtime.wraps.sphere_cylinder import wrap_cylinder, wrap_sphere

LENGTH_TOL_M = 1e-9
POINT_TOL_M = 1e-9
N_CONFIGS = 320
QUADRANTS = {"all": (0, 0), "x": (0, 1), "-x": (0, -1), "y": (1, 1), "-y": (1, -1), "z": (2, 1), "-z": (2, -1)}
METHODS = ("hybrid", "midpoint", "axial")
DIMS = {"sphere": np.array([0.05]), "cylinder": np.array([0.04, 0.2])}
POSE = ((0.3, -1.1, 0.7), (0.02, -0.05, 0.08))
"""xyz_body_rotation [rad] and translation [m] of the turned wrap objects"""
FUNCTIONS = {"sphere": wrap_sphere, "cylinder": wrap_cylinder}

CASES = [(kind, quadrant, single, False) for kind in DIMS for quadrant in QUADRANTS for single in (True, False)]
CASES += [(kind, quadrant, False, True) for kind in DIMS for quadrant in ("all", "-y")]


def build_model(osim, kind: str, quadrant: str, method: str, single: bool, posed: bool):
    """(model, state, path, P1's joint, P2's joint, wrap pose as (rotation matrix, translation) or None)."""
    model = osim.Model()
    ground = model.updGround()
    joints = []
    for name in ("a", "c"):
        body = osim.Body(name, 1.0, osim.Vec3(0), osim.Inertia(1.0))
        joint = osim.FreeJoint("j" + name, ground, body)
        model.addBody(body)
        model.addJoint(joint)
        joints.append(joint)
    dims = DIMS[kind]
    wrap = osim.WrapSphere() if kind == "sphere" else osim.WrapCylinder()
    wrap.setName("w")
    wrap.set_radius(float(dims[0]))
    if kind == "cylinder":
        wrap.set_length(float(dims[1]))
    wrap.set_quadrant(quadrant)
    pose = None
    if posed:
        wrap.set_xyz_body_rotation(osim.Vec3(*POSE[0]))
        wrap.set_translation(osim.Vec3(*POSE[1]))
        rot = osim.Rotation()
        rot.setRotationToBodyFixedXYZ(osim.Vec3(*POSE[0]))
        mat = rot.asMat33()
        pose = ([[mat.get(i, j) for j in range(3)] for i in range(3)], list(POSE[1]))
    ground.addWrapObject(wrap)
    wraps = [wrap]
    if not single:
        idle = osim.WrapSphere()
        idle.setName("idle")
        idle.set_radius(0.01)
        idle.set_active(False)
        ground.addWrapObject(idle)
        wraps.append(idle)
    spring = osim.PathSpring("s", 1.0, 1.0, 0.0)
    path = spring.updGeometryPath()
    path.appendNewPathPoint("p1", model.getBodySet().get("a"), osim.Vec3(0))
    path.appendNewPathPoint("p2", model.getBodySet().get("c"), osim.Vec3(0))
    for w in wraps:
        path.addPathWrap(w)
    path.getWrapSet().get(0).setMethod(getattr(osim.PathWrap, method))
    model.addForce(spring)
    state = model.initSystem()
    return model, state, spring.getGeometryPath(), joints, pose


def to_wrap_frame(pose, p_m) -> np.ndarray:
    """``Transform::shiftBaseStationToFrame``, ~R (p - t), summed in SimTK's order (numpy's may use FMA)."""
    rot, shift = pose
    v = [float(p_m[i]) - shift[i] for i in range(3)]
    return np.array([rot[0][i] * v[0] + rot[1][i] * v[1] + rot[2][i] * v[2] for i in range(3)])


def from_wrap_frame(pose, p_m) -> np.ndarray:
    """``Transform::shiftFrameStationToBase``, t + R p."""
    rot, shift = pose
    return np.array([shift[i] + (rot[i][0] * p_m[0] + rot[i][1] * p_m[1] + rot[i][2] * p_m[2]) for i in range(3)])


def _unit(rng: np.random.Generator, n: int) -> np.ndarray:
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=1)[:, None]


def configurations(kind: str, rng: np.random.Generator, n: int) -> np.ndarray:
    """(n, 2, 3) segment ends [m] in the wrap object's frame: a mix of random, crossing, grazing,
    through-the-centre, inside, far (beyond 1 m) and, for the cylinder, beyond-the-ends and near-axial ones."""
    r = DIMS[kind][0]
    half = DIMS[kind][1] / 2 if kind == "cylinder" else r
    out = np.empty((n, 2, 3))
    for k in range(n):
        kind_of = k % 8
        if kind_of in (0, 1):  # anywhere around, some inside
            p = _unit(rng, 2) * rng.uniform(0.8 * r, 5 * r, (2, 1))
            if kind == "cylinder":
                p[:, 2] = rng.uniform(-2 * half, 2 * half, 2)
        else:
            centre = _unit(rng, 1)[0] * rng.uniform(0, 1.5 * r)
            u = _unit(rng, 1)[0]
            if kind_of == 2 and kind == "cylinder":  # near the ends
                centre[2] = rng.choice([-1, 1]) * half * rng.uniform(0.8, 1.3)
            if kind_of == 3:  # grazing: the line passes r (1 + eps) from the centre or the axis
                axis = np.array([0.0, 0.0, 1.0]) if kind == "cylinder" else None
                if axis is not None:
                    u[2] *= 0.2
                    u /= np.linalg.norm(u)
                    normal = np.cross(u, axis)
                else:
                    normal = np.cross(u, _unit(rng, 1)[0])
                normal /= np.linalg.norm(normal)
                eps = rng.choice([-1e-3, -1e-6, -1e-9, 0.0, 1e-12, 1e-9, 1e-6, 1e-3])
                centre = normal * r * (1 + eps)
                if kind == "cylinder":
                    centre[2] = rng.uniform(-half, half)
            if kind_of == 4 and kind == "sphere":  # through the centre, or within 1e-5 of it
                centre = _unit(rng, 1)[0] * r * rng.choice([0.0, 1e-7, 1e-6, 1e-5, 3e-5])
            if kind_of == 4 and kind == "cylinder":  # near the axis' direction
                u = np.array([0.0, 0.0, 1.0]) + _unit(rng, 1)[0] * rng.choice([1e-8, 1e-4, 0.05, 0.3])
                u /= np.linalg.norm(u)
                centre = _unit(rng, 1)[0] * r * rng.uniform(1.05, 2.0)
            reach = rng.uniform(0.5 * r, 6 * r, 2)
            if kind_of == 5:  # far: beyond 1 m, where the sphere's "mandatory" test (tt < 1) changes
                reach = reach * rng.uniform(5, 40)
            p = np.array([centre + reach[0] * u, centre - reach[1] * u])
        out[k] = p
    return out


def our_path(
    fn,
    p1: np.ndarray,
    p2: np.ndarray,
    dims: np.ndarray,
    axis: int,
    sign: int,
    method: int,
    single: bool,
    previous: np.ndarray,
    result: np.ndarray,
) -> tuple[float, bool, int]:
    """``GeometryPath::applyWrapObjects`` + ``calcLengthAfterPathComputation`` for one wrap on P1-P2:
    (length [m], wrap taken, code). A mandatory wrap is taken; a wrapped one when its length change is
    < inf (so not when NaN); ``previous`` is kept then, reset otherwise."""
    code = fn(p1, p2, dims, axis, sign, method, single, previous, result)
    r1, r2 = result[wc.R1 : wc.R1 + 3], result[wc.R2 : wc.R2 + 3]
    straight = float(np.linalg.norm(p1 - p2))
    wrapped_length = float(np.linalg.norm(p1 - r1)) + result[wc.LENGTH] + float(np.linalg.norm(r2 - p2))
    taken = code == wc.MANDATORY_WRAP or (code == wc.WRAPPED and wrapped_length - straight < math.inf)
    if taken:
        wc.keep_as_previous(result, previous)
        return wrapped_length, True, code
    wc.reset_previous(previous)
    return straight, False, code


def compare_case(osim, kind: str, quadrant: str, single: bool, posed: bool, n: int = N_CONFIGS, seed: int = 0) -> dict:
    """Run one case; return the statistics and the list of mismatches (empty when OpenSim is matched)."""
    method_name = METHODS[(list(QUADRANTS).index(quadrant) + single) % 3]
    model, state, path, joints, pose = build_model(osim, kind, quadrant, method_name, single, posed)
    axis, sign = QUADRANTS[quadrant]
    method = {"hybrid": wc.HYBRID, "midpoint": wc.MIDPOINT, "axial": wc.AXIAL}[method_name]
    dims = DIMS[kind]
    fn = FUNCTIONS[kind]
    rng = np.random.default_rng(seed + 7919 * CASES.index((kind, quadrant, single, posed)))
    previous = np.empty(wc.RESULT_SIZE)
    wc.fresh_previous(previous)
    result = np.empty(wc.RESULT_SIZE)
    stats = {
        "n": 0,
        "taken": 0,
        "codes": [0, 0, 0, 0],
        "nan": 0,
        "shorter": 0,
        "shorter_rounding": 0,
        "negative_arc": 0,
        "wrapped_not_taken": 0,
        "dlength": 0.0,
        "dpoint": 0.0,
        "mismatch": [],
    }
    coords = [[j.get_coordinates(3 + i) for i in range(3)] for j in joints]
    for local in configurations(kind, rng, n):
        if pose is None:
            ends = local
            ours_in = local
        else:  # place the ends in ground, then bring them into the wrap frame as WrapObject does: ~R (p - t)
            ends = np.array([from_wrap_frame(pose, e) for e in local])
            ours_in = np.array([to_wrap_frame(pose, e) for e in ends])
        for c, e in zip(coords, ends, strict=True):
            for i in range(3):
                c[i].setValue(state, float(e[i]), False)
        model.realizePosition(state)
        length_os = path.getLength(state)
        current = path.getCurrentPath(state)
        length_ours, taken, code = our_path(
            fn, ours_in[0].copy(), ours_in[1].copy(), dims, axis, sign, method, single, previous, result
        )
        stats["n"] += 1
        stats["codes"][code] += 1
        straight = float(np.linalg.norm(ends[0] - ends[1]))
        if math.isnan(length_os):
            stats["nan"] += 1
        elif length_os < straight - LENGTH_TOL_M:
            stats["shorter"] += 1
        elif length_os < straight - 1e-12:
            stats["shorter_rounding"] += 1
        stats["negative_arc"] += taken and result[wc.LENGTH] < 0.0
        stats["wrapped_not_taken"] += code == wc.WRAPPED and not taken
        problems = []
        if not (abs(length_os - length_ours) <= LENGTH_TOL_M or (math.isnan(length_os) and math.isnan(length_ours))):
            problems.append(f"length {length_os!r} vs ours {length_ours!r}")
        if taken != (current.getSize() == 4):
            problems.append(f"taken: OpenSim {current.getSize() == 4}, ours {taken} (code {code})")
        elif taken:
            stats["taken"] += 1
            for k, offset in ((1, wc.R1), (2, wc.R2)):
                point = result[offset : offset + 3]
                if pose is not None:
                    point = from_wrap_frame(pose, point)
                loc = current.get(k).getLocation(state)
                diff = max(abs(loc.get(i) - point[i]) for i in range(3))
                if not (diff <= POINT_TOL_M or (math.isnan(diff) and np.isnan(point).all())):
                    problems.append(f"r{k} {loc} vs ours {point}")
                elif diff == diff:
                    stats["dpoint"] = max(stats["dpoint"], diff)
            wrap_len = osim.PathWrapPoint.safeDownCast(current.get(2)).getWrapLength(state)
            if not (abs(wrap_len - result[wc.LENGTH]) <= LENGTH_TOL_M or wrap_len != wrap_len):
                problems.append(f"wrap length {wrap_len!r} vs ours {result[wc.LENGTH]!r}")
        if abs(length_os - length_ours) == abs(length_os - length_ours):
            stats["dlength"] = max(stats["dlength"], abs(length_os - length_ours))
        if problems:
            stats["mismatch"].append((ends.tolist(), problems))
    return stats


@pytest.mark.parametrize(
    ("kind", "quadrant", "single", "posed"),
    CASES,
    ids=[f"{k}-{q}-{'single' if s else 'multi'}{'-posed' if p else ''}" for k, q, s, p in CASES],
)
def test_matches_opensim(osim, kind: str, quadrant: str, single: bool, posed: bool) -> None:
    stats = compare_case(osim, kind, quadrant, single, posed)
    assert not stats["mismatch"], f"{len(stats['mismatch'])} of {stats['n']}: {stats['mismatch'][:3]}"
    # the mix reaches every branch that matters: wraps taken, and misses
    assert stats["taken"] > 20 and stats["codes"][wc.NO_WRAP] > 20


QUIRKS = [  # (kind, quadrant, p1, p2 [m] in the wrap frame, what OpenSim does)
    ("sphere", "all", (0.1, 0.0, 0.0), (-0.2, 0.0, 0.0), "straight through the centre"),
    ("sphere", "all", (0.1, 1e-7, 0.0), (-0.2, 0.0, 1e-7), "straight within 1e-5 of the centre"),
    ("sphere", "x", (-0.0018, 0.035, -0.0451), (-0.0413, -0.0475, -0.0242), "far-side wrap with a negative arc"),
    ("sphere", "x", (1.5, 0.02, 0.0), (-0.2, 0.0, 0.0), "not mandatory: closest point > 1 m from p1"),
    ("cylinder", "-z", (0.05, 0.03, 0.08), (0.05, 0.03, -0.07), "parallel to the axis: near12 read as 0"),
    ("cylinder", "all", (0.06, 0.0, 0.15), (-0.06, 0.01, 0.16), "beyond the ends: no wrap, though it crosses"),
]


@pytest.mark.parametrize(("kind", "quadrant", "p1", "p2", "what"), QUIRKS, ids=[q[-1] for q in QUIRKS])
def test_quirks(osim, kind: str, quadrant: str, p1: tuple, p2: tuple, what: str) -> None:
    """Hand-made configurations of OpenSim's quirks, each in both OpenSim and ours, single and not."""
    axis, sign = QUADRANTS[quadrant]
    ends = np.array([p1, p2])
    straight = float(np.linalg.norm(ends[0] - ends[1]))
    for single in (True, False):
        model, state, path, joints, _ = build_model(osim, kind, quadrant, "hybrid", single, False)
        for joint, e in zip(joints, ends, strict=True):
            for i in range(3):
                joint.get_coordinates(3 + i).setValue(state, float(e[i]), False)
        model.realizePosition(state)
        previous, result = np.empty(wc.RESULT_SIZE), np.empty(wc.RESULT_SIZE)
        wc.fresh_previous(previous)
        ours, taken, code = our_path(
            FUNCTIONS[kind], ends[0].copy(), ends[1].copy(), DIMS[kind], axis, sign, wc.HYBRID, single, previous, result
        )
        assert abs(path.getLength(state) - ours) <= LENGTH_TOL_M, what
        if what.startswith("straight"):
            assert code == wc.WRAPPED and not taken and ours == straight
        if what.startswith("far-side"):
            assert taken and result[wc.LENGTH] < 0.0 and ours < straight
        if what.startswith("not mandatory"):
            assert code != wc.MANDATORY_WRAP
        if what.startswith("parallel"):
            assert taken and code == wc.WRAPPED
        if what.startswith("beyond"):
            assert code == wc.NO_WRAP and np.isfinite(result[wc.R1 : wc.R2 + 3]).all()


def test_previous_is_kept_and_reset_as_geometry_path_does() -> None:
    """A wrapped call leaves a result that keep_as_previous turns into a NaN-factor previous; the sphere's
    through-the-centre branch then reads NaN tangent points (so its wrap is never taken), whose
    NormalizeOrZero is zero, so its arc is acos(0) r = pi r / 2."""
    previous = np.empty(wc.RESULT_SIZE)
    wc.fresh_previous(previous)
    result = np.empty(wc.RESULT_SIZE)
    dims = DIMS["sphere"]
    code = wrap_sphere(
        np.array([0.1, 0.01, 0.0]), np.array([-0.1, 0.01, 0.0]), dims, 0, 0, wc.HYBRID, True, previous, result
    )
    assert code == wc.WRAPPED and result[wc.FLAG] == 1.0 and result[wc.LENGTH] > 0
    wc.keep_as_previous(result, previous)
    code = wrap_sphere(
        np.array([0.1, 0.0, 0.0]), np.array([-0.1, 0.0, 0.0]), dims, 0, 0, wc.HYBRID, True, previous, result
    )
    assert code == wc.WRAPPED and np.isnan(result[wc.R1 : wc.R2 + 3]).all()
    assert result[wc.LENGTH] == dims[0] * math.pi / 2 and np.isnan(result[wc.FACTOR])
    code = wrap_cylinder(
        np.array([0.0, 0.1, 0.0]), np.array([0.0, 0.5, 0.0]), DIMS["cylinder"], 0, 0, wc.HYBRID, True, previous, result
    )
    assert code == wc.NO_WRAP and result[wc.FLAG] == 0.0 and result[wc.LENGTH] == 0.0
