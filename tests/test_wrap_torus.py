"""wrap_torus against OpenSim 4.6 itself: path lengths and tangent points, pose after pose.

Each case is a small OpenSim model: a PathSpring from P1 (origin of body a) to P2 (origin of body
b), both bodies on FreeJoints to ground, whose translations place the points anywhere; a WrapTorus on
ground with its own rotation and translation; one PathWrap (or, for ``single_wrap`` False, a second one
over an inactive sphere, which makes GeometryPath take its multi-wrap branch). The poses are
evaluated in sequence in one state, and ``previous`` is carried as ``GeometryPath::applyWrapObjects``
carries its PathWrap's previous wrap.
"""

from __future__ import annotations

import numpy as np
import pytest

from upexdyn_mj.runtime.wraps import common as wc
from upexdyn_mj.runtime.wraps.torus import wrap_torus

LENGTH_TOL_M = 1e-9
POINT_TOL_M = 1e-9
QUADRANTS = {"all": (0, 0), "+x": (0, 1), "-x": (0, -1), "+y": (1, 1), "-y": (1, -1), "+z": (2, 1), "-z": (2, -1)}
METHODS = {"hybrid": wc.HYBRID, "midpoint": wc.MIDPOINT, "axial": wc.AXIAL}
TORUS_ROTATION = (0.4, -0.3, 0.7)
TORUS_TRANSLATION_M = (0.01, -0.02, 0.005)


def _configurations(rng: np.random.Generator, inner_m: float, outer_m: float, n: int) -> np.ndarray:
    """n (p1, p2) pairs [m] in the torus frame: misses, hits, through the hole, inside, grazing, outer side."""
    size = outer_m + inner_m
    pairs = []
    kinds = 7
    for i in range(n):
        kind = i % kinds
        if kind == 0:  # anywhere around
            p1, p2 = rng.uniform(-2.5 * size, 2.5 * size, (2, 3))
        elif kind == 1:  # through the hole, top to bottom
            hole = max(outer_m - inner_m, 0.2 * outer_m)
            p1 = np.r_[rng.uniform(-hole, hole, 2), rng.uniform(1.2, 4.0) * inner_m]
            p2 = np.r_[rng.uniform(-hole, hole, 2), -rng.uniform(1.2, 4.0) * inner_m]
        elif kind in (2, 3):  # grazing the tube (kind 3: one end inside the tube)
            phi = rng.uniform(0, 2 * np.pi)
            ring = outer_m * np.array([np.cos(phi), np.sin(phi), 0.0])
            off = rng.normal(size=3)
            off /= np.linalg.norm(off)
            q = ring + inner_m * rng.uniform(0.97, 1.03) * off
            d = rng.normal(size=3)
            d -= d.dot(off) * off
            d /= np.linalg.norm(d)
            span = rng.uniform(0.5, 3.0) * size
            p1, p2 = q - span * d, q + span * d
            if kind == 3:
                p1 = ring + inner_m * rng.uniform(0.1, 0.95) * off
        elif kind == 4:  # both ends outside the ring, on opposite sides of its plane
            phi = rng.uniform(0, 2 * np.pi)
            radial = np.array([np.cos(phi), np.sin(phi), 0.0])
            p1 = radial * rng.uniform(outer_m + 1.1 * inner_m, 2.5 * size) + [0, 0, rng.uniform(0, 2 * size)]
            phi2 = phi + rng.normal(0, 0.5)
            radial2 = np.array([np.cos(phi2), np.sin(phi2), 0.0])
            p2 = radial2 * rng.uniform(outer_m + 1.1 * inner_m, 2.5 * size) - [0, 0, rng.uniform(0, 2 * size)]
        elif kind == 5:  # one end in the hole's plane near the axis, the other outside
            p1 = np.r_[rng.uniform(-0.5, 0.5, 2) * max(outer_m - inner_m, 1e-3), rng.uniform(-1, 1) * inner_m]
            p2 = rng.uniform(-2.5 * size, 2.5 * size, 3)
        else:  # far away, mostly missing
            p1, p2 = rng.uniform(-6 * size, 6 * size, (2, 3))
        pairs.append((p1, p2))
    return np.array(pairs)


class _Case:
    """An OpenSim model for one torus, quadrant and method, and its state."""

    def __init__(self, osim, inner_m, outer_m, quadrant, method, single_wrap):
        self.osim = osim
        model = osim.Model()
        ground = model.updGround()
        self.joints = []
        bodies = []
        for name in ("a", "b"):
            body = osim.Body(name, 1.0, osim.Vec3(0), osim.Inertia(1e-3))
            joint = osim.FreeJoint(f"{name}_free", ground, body)
            model.addBody(body)
            model.addJoint(joint)
            bodies.append(body)
            self.joints.append(joint)
        torus = osim.WrapTorus()
        torus.setName("torus")
        torus.set_inner_radius(inner_m)
        torus.set_outer_radius(outer_m)
        torus.set_quadrant(quadrant)
        torus.set_xyz_body_rotation(osim.Vec3(*TORUS_ROTATION))
        torus.set_translation(osim.Vec3(*TORUS_TRANSLATION_M))
        ground.addWrapObject(torus)
        spring = osim.PathSpring("spring", 0.1, 1.0, 0.0)
        path = spring.updGeometryPath()
        path.appendNewPathPoint("p1", bodies[0], osim.Vec3(0))
        path.appendNewPathPoint("p2", bodies[1], osim.Vec3(0))
        path.addPathWrap(torus)
        if not single_wrap:  # a second, inactive wrap: wrapSetSize 2, singleWrap false
            sphere = osim.WrapSphere()
            sphere.setName("idle")
            sphere.set_radius(0.001)
            sphere.set_active(False)
            sphere.set_translation(osim.Vec3(5, 5, 5))
            ground.addWrapObject(sphere)
            path.addPathWrap(sphere)
        path.updWrapSet().get(0).set_method(method)
        model.addForce(spring)
        self.model = model
        self.state = model.initSystem()
        self.path = spring.getGeometryPath()
        self.torus = osim.WrapTorus.safeDownCast(model.getGround().getWrapObject("torus"))
        self.pose = self.torus.getTransform()
        self.bodies = [model.getBodySet().get("a"), model.getBodySet().get("b")]

    def set_points(self, p1_torus, p2_torus):
        """Put P1 and P2 (given in the torus frame [m]) there through the free joints' translations."""
        for joint, p in zip(self.joints, (p1_torus, p2_torus), strict=True):
            g = self.pose.shiftFrameStationToBase(self.osim.Vec3(*p))
            for k in range(3):
                joint.get_coordinates(3 + k).setValue(self.state, g[k], False)
        self.model.realizePosition(self.state)

    def torus_frame_points(self):
        """P1, P2 in the torus frame as WrapObject::wrapPathSegment computes them."""
        out = []
        for body in self.bodies:
            g = body.findStationLocationInAnotherFrame(self.state, self.osim.Vec3(0), self.model.getGround())
            out.append(np.array(self.pose.shiftBaseStationToFrame(g).to_numpy()))
        return out

    def opensim_result(self):
        """(length [m], tangent points in the torus's body frame or None)."""
        length = self.path.getLength(self.state)
        current = self.path.getCurrentPath(self.state)
        if current.getSize() == 4:
            return length, [np.array(current.get(k).getLocation(self.state).to_numpy()) for k in (1, 2)]
        return length, None


def _ours(p1, p2, dims, quadrant, method, single_wrap, previous, result):
    """Our length as GeometryPath forms it, and whether the path wraps; ``previous`` updated as OpenSim does."""
    axis, sign = QUADRANTS[quadrant]
    code = wrap_torus(p1, p2, dims, axis, sign, METHODS[method], single_wrap, previous, result)
    straight = float(np.linalg.norm(p1 - p2))
    chosen = False
    if code in (wc.WRAPPED, wc.MANDATORY_WRAP) and result[wc.FLAG] == 1.0:
        r1, r2 = result[wc.R1 : wc.R1 + 3], result[wc.R2 : wc.R2 + 3]
        wrapped = float(np.linalg.norm(p1 - r1) + result[wc.LENGTH] + np.linalg.norm(r2 - p2))
        # GeometryPath picks a "wrapped" result only when its length change < inf (not NaN)
        chosen = code == wc.MANDATORY_WRAP or wrapped - straight < np.inf
    if chosen:
        wc.keep_as_previous(result, previous)
        return wrapped, True
    wc.reset_previous(previous)
    return straight, False


def _run_case(osim, inner_m, outer_m, quadrant="all", method="hybrid", single_wrap=True, n=350, seed=0):
    case = _Case(osim, inner_m, outer_m, quadrant, method, single_wrap)
    rng = np.random.default_rng(seed)
    dims = np.array([inner_m, outer_m])
    previous = np.empty(wc.RESULT_SIZE)
    wc.fresh_previous(previous)
    result = np.empty(wc.RESULT_SIZE)
    stats = {"n": 0, "wrapped": 0, "max_length_diff": 0.0, "max_point_diff": 0.0, "opensim_nan": 0, "opensim_short": 0}
    for p1_set, p2_set in _configurations(rng, inner_m, outer_m, n):
        case.set_points(p1_set, p2_set)
        p1, p2 = case.torus_frame_points()
        length_os, points_os = case.opensim_result()
        length, chosen = _ours(p1, p2, dims, quadrant, method, single_wrap, previous, result)
        if not single_wrap:  # GeometryPath's second pass (8-iteration loop): the same wrap again
            length, chosen = _ours(p1, p2, dims, quadrant, method, single_wrap, previous, result)
        straight = float(np.linalg.norm(p1 - p2))
        stats["n"] += 1
        if np.isnan(length_os):
            stats["opensim_nan"] += 1
            assert np.isnan(length), (p1, p2)
            continue
        if length_os < straight - 1e-12:
            stats["opensim_short"] += 1
        diff = abs(length - length_os)
        assert diff <= LENGTH_TOL_M, (quadrant, p1.tolist(), p2.tolist(), length, length_os)
        stats["max_length_diff"] = max(stats["max_length_diff"], diff)
        assert chosen == (points_os is not None), (p1, p2)
        if chosen:
            stats["wrapped"] += 1
            for k, off in enumerate((wc.R1, wc.R2)):
                ours = np.array(case.pose.shiftFrameStationToBase(osim.Vec3(*result[off : off + 3])).to_numpy())
                d = float(np.linalg.norm(ours - points_os[k]))
                assert d <= POINT_TOL_M, (p1, p2, ours, points_os[k])
                stats["max_point_diff"] = max(stats["max_point_diff"], d)
    print(f"\ntorus {inner_m}/{outer_m} {quadrant} {method} single_wrap={single_wrap}: {stats}")
    assert stats["wrapped"] > n // 10  # the configurations do reach the interesting branches
    return stats


@pytest.mark.parametrize("quadrant", list(QUADRANTS))
def test_torus_quadrants(osim, quadrant) -> None:
    # a seed of its own per quadrant, the same in every process (hash() of a str is salted per process)
    _run_case(osim, 0.01, 0.05, quadrant=quadrant, seed=list(QUADRANTS).index(quadrant))


@pytest.mark.parametrize(("inner_m", "outer_m"), [(0.009, 0.012), (0.04, 0.06), (0.008, 0.019)])
def test_torus_mobl_shapes(osim, inner_m, outer_m) -> None:
    """EDCM's (hole radius 3 mm), Delt3's and INFSP's tori from MoBL-ARMS 4.1."""
    _run_case(osim, inner_m, outer_m, seed=int(inner_m * 1e4))


@pytest.mark.parametrize("method", ["midpoint", "axial"])
def test_torus_ignores_method(osim, method) -> None:
    _run_case(osim, 0.01, 0.05, method=method, n=210, seed=7)


@pytest.mark.parametrize("quadrant", ["all", "-y"])
def test_torus_multi_wrap_path(osim, quadrant) -> None:
    """singleWrap false: _make_spiral_path slides the tangent points towards tangency."""
    _run_case(osim, 0.01, 0.05, quadrant=quadrant, single_wrap=False, seed=11)


def test_torus_never_reads_previous_factor() -> None:
    """A previous wrap's factor is NaN (WrapResult::operator=): after FLAG 0 the tangent points are NaN."""
    previous = np.empty(wc.RESULT_SIZE)
    wc.fresh_previous(previous)
    result = np.empty(wc.RESULT_SIZE)
    dims = np.array([0.01, 0.05])
    # P1 inside the tube: the cylinder says insideRadius, the torus still returns WRAPPED with FLAG 0
    code = wrap_torus(np.array([0.05, 0.0, 0.002]), np.array([0.0, 0.0, 0.1]), dims, 0, 0, 0, True, previous, result)
    assert code == wc.WRAPPED and result[wc.FLAG] == 0.0
    assert np.isnan(result[wc.R1 : wc.R1 + 3]).all() and result[wc.LENGTH] == 0.0
    # a quadrant that excludes both circle points: NO_WRAP
    code = wrap_torus(
        np.array([0.06, 0.01, 0.02]), np.array([0.06, -0.01, -0.02]), dims, 0, -1, 0, True, previous, result
    )
    assert code == wc.NO_WRAP


def test_edcm_torus_in_mobl_arms(osim, release_dir) -> None:
    """MoBL-ARMS 4.1's EDCM over its WrapTorus: our wrap of its range (points 1-4, GeometryPath's
    least-change segment, singleWrap false: EDCM has 4 wraps) against OpenSim's own wrap points."""
    model = osim.Model(str(release_dir / "Model" / "4.1" / "MOBL_ARMS_41.osim"))
    state = model.initSystem()
    path = model.getMuscles().get("EDCM").getGeometryPath()
    pw = path.getWrapSet().get(0)
    torus = pw.getWrapObject()
    assert torus.getConcreteClassName() == "WrapTorus" and torus.getName() == "EDCM"
    frame = torus.getFrame()
    pose = torus.getTransform()
    dims = np.array(
        [osim.WrapTorus.safeDownCast(torus).get_inner_radius(), osim.WrapTorus.safeDownCast(torus).get_outer_radius()]
    )
    points = [path.getPathPointSet().get(k) for k in range(4)]
    coords = model.getCoordinateSet()
    previous = np.empty(wc.RESULT_SIZE)
    wc.fresh_previous(previous)
    result = np.empty(wc.RESULT_SIZE)
    max_len = max_pt = 0.0
    detour_neutral = None
    n = 0
    deviation_range = coords.get("deviation").getRangeMin(), coords.get("deviation").getRangeMax()
    deviations = np.r_[0.0, np.linspace(*deviation_range, 8)]
    for deviation in deviations:
        for flexion in np.linspace(-1.0, 1.0, 7):
            for elbow in (0.2, 1.5):
                coords.get("deviation").setValue(state, deviation, False)
                coords.get("flexion").setValue(state, flexion, False)
                coords.get("elbow_flexion").setValue(state, elbow, False)
                model.realizePosition(state)
                active = [pt for pt in points if pt.isActive(state)]
                local = [
                    np.array(
                        pose.shiftBaseStationToFrame(
                            pt.getParentFrame().findStationLocationInAnotherFrame(state, pt.getLocation(state), frame)
                        ).to_numpy()
                    )
                    for pt in active
                ]
                best = None
                for j in range(len(active) - 1):
                    code = wrap_torus(local[j], local[j + 1], dims, 0, 0, wc.HYBRID, False, previous, result)
                    if code not in (wc.WRAPPED, wc.MANDATORY_WRAP) or result[wc.FLAG] != 1.0:
                        continue
                    r1, r2 = result[wc.R1 : wc.R1 + 3].copy(), result[wc.R2 : wc.R2 + 3].copy()
                    straight = np.linalg.norm(local[j] - local[j + 1])
                    change = (
                        np.linalg.norm(local[j] - r1) + result[wc.LENGTH] + np.linalg.norm(r2 - local[j + 1]) - straight
                    )
                    if change < (np.inf if best is None else best[0]):
                        best = (change, j, r1, r2, result[wc.LENGTH], straight)
                current = path.getCurrentPath(state)
                os_wrap = [
                    k
                    for k in range(current.getSize())
                    if current.get(k).getWrapObject() is not None and current.get(k).getWrapObject().getName() == "EDCM"
                ]
                n += 1
                assert (best is not None) == bool(os_wrap)
                if best is None:
                    continue
                change, j, r1, r2, wrap_len, straight = best
                assert current.get(os_wrap[0] - 1).getName() == active[j].getName()
                w1, w2 = (np.array(current.get(k).getLocation(state).to_numpy()) for k in os_wrap)
                for ours, theirs in ((r1, w1), (r2, w2)):
                    mine = np.array(pose.shiftFrameStationToBase(osim.Vec3(*ours)).to_numpy())
                    max_pt = max(max_pt, float(np.linalg.norm(mine - theirs)))
                theirs_len = osim.PathWrapPoint.safeDownCast(current.get(os_wrap[1])).getWrapLength(state)
                max_len = max(max_len, abs(wrap_len - theirs_len))
                if deviation == 0.0 and flexion == 0.0 and elbow == 1.5:
                    detour_neutral = change
    print(
        f"\nEDCM: {n} poses, max wrap length diff {max_len:.3g} m, max tangent point diff {max_pt:.3g} m, "
        f"detour at neutral {detour_neutral}"
    )
    assert max_len <= LENGTH_TOL_M and max_pt <= POINT_TOL_M
