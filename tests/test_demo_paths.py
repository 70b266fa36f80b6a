"""The demo arm's muscle paths: every path feature converts, and MuJoCo's lengths and moment arms equal OpenSim 4.6's.

The demo arm (``assets/osim/demo_arm.osim`` and its 3.x twin ``demo_arm_30000.osim``, our own model) has six
Millard2012EquilibriumMuscle paths, together using every path feature the converter handles:

=========  =====================================================================  ===============================
muscle     points (body)                                                          wrap (PathWrap range)
=========  =====================================================================  ===============================
DEM_BIC    P1 shoulder_link, P2 P3 upper_arm, P4 MovingPathPoint on forearm       none; crosses shoulder + elbow
           (x, y SimmSpline, z PiecewiseLinearFunction of elbow_flexion)
DEM_TRI    P1 upper_arm, P2 forearm                                               WrapCylinder elbow_cylinder,
                                                                                  quadrant -x (1 2)
DEM_DELT   P1 shoulder_link, P2 upper_arm                                         WrapSphere humeral_head, all (1 2)
DEM_PEC    P1 thorax_link, P2 upper_arm                                           WrapEllipsoid thorax_ellipsoid (1 2)
DEM_BRA    P1 upper_arm, P2 ConditionalPathPoint upper_arm (elbow_flexion in      none
           [0, 1.3]), P3 forearm
DEM_ECR    P1 forearm, P2 hand                                                    WrapTorus wrist_torus (1 2)
=========  =====================================================================  ===============================

The muscles apply no force (``appliesForce`` false, ``isDisabled`` true in 3.x): the demo is the module-1 gravity
model, and its OpenSim references stay what they were (enabled, a 1 s elbow drop from 1 rad in OpenSim ends
0.37 rad off and takes 116 s instead of 0.3 s).

DEM_BIC's moving point follows cubic polynomials (a SimmSpline through cubic data is that cubic), so the
writer's quartic slide equalities are exact and the moment-arm check isolates the moving-point term; its only
neighbour (P3) is on another body, so OpenSim's computeMomentArm keeps that term too.

Measured MuJoCo vs OpenSim 4.6 (50 random poses, seed 0; moment arms vs computeMomentArm):

- DEM_BIC: length 4e-13 mm, moment arm 3e-13 mm; the moving point contributes -2.4 to +2.7 mm of the
  elbow moment arm.
- DEM_TRI: length 2.7e-4 mm, moment arm 6.5e-4 mm (wraps at 32 of 50 poses).
- DEM_DELT: length 2.5e-13 mm, moment arm 2.6e-13 mm (wraps at 10 of 50 poses).
- Stand-ins, bounded 5 % above these measured errors (the writer places them by rule, no fit: a change to the
  writer that moves them shows here): DEM_PEC (ellipsoid replaced by a cylinder)
  length max 4.3 mm (rms 1.9), moment arm max 5.5 mm; DEM_ECR (torus replaced by a sphere of the hole's radius)
  length max 3.2 mm (rms 0.9), moment arm max 14.7 mm; DEM_BRA (conditional point "always there") length max
  8.5 mm (rms 2.7), moment arm max 63 mm (with ``PathOptions.conditionals`` "omit": 2.2 mm and 7.0 mm).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import mujoco
import numpy as np
import pytest
from conftest import DEMO_OSIM, DEMO_OSIM_30000
from lxml import etree

from converters.mjcf import compile_spec, write_mjcf
from converters.model import Model
from converters.osim import read_osim
from upexdyn_mj import opensim_engine
from upexdyn_mj.fitting import mujoco_paths
from upexdyn_mj.fitting.poses import random_poses
from upexdyn_mj.runtime.model_info import describe

MUSCLES = ("DEM_BIC", "DEM_TRI", "DEM_DELT", "DEM_PEC", "DEM_BRA", "DEM_ECR")
EXACT = ("DEM_BIC", "DEM_TRI", "DEM_DELT")  # no ellipsoid, torus or conditional point: MuJoCo is exact
STAND_INS = ("DEM_PEC", "DEM_BRA", "DEM_ECR")  # ellipsoid, conditional point, torus
MOVING_BODY = "DEM_BIC/DEM_BIC-P4"
COMMITTED_MJCF = DEMO_OSIM.parent.parent / "mjcf" / "demo_arm.xml"
# Exact paths differ from OpenSim only where OpenSim iterates a cylinder's tangent points (to 0.1 deg):
# measured 2.7e-7 m in length and 6.5e-7 m in moment arm (DEM_TRI), 4e-16 m elsewhere.
LENGTH_ATOL_M = 1e-6
ARM_ATOL_M = 2e-6
N_POSES = 50
SEED = 0
FD_STEP = 1e-6  # rad


@pytest.fixture(scope="module")
def model() -> Model:
    return read_osim(DEMO_OSIM)


@pytest.fixture(scope="module")
def converted(model: Model):
    conversion = write_mjcf(model)
    mj_model = compile_spec(conversion.spec)
    return conversion, mj_model, describe(conversion.spec)


@pytest.fixture(scope="module")
def poses(model: Model) -> list[dict[str, float]]:
    ranges = {c: model.coordinate(c).range for c in model.independent_coordinates}
    return random_poses(ranges, N_POSES, SEED)


@pytest.fixture(scope="module")
def reference(osim, poses):
    return opensim_engine.path_samples(DEMO_OSIM, poses, wrapping=True)


@pytest.fixture(scope="module")
def ours(converted, poses, reference):
    _, mj_model, info = converted
    return mujoco_paths.sample_tendons(
        mj_model, info, poses, tendons=reference.muscles, coordinates=reference.coordinates
    )


def _column(samples, muscle: str) -> int:
    return samples.muscles.index(muscle)


# --- the two files ---------------------------------------------------------------


def test_both_layouts_load_in_opensim_with_six_disabled_millard_muscles(osim):
    for path in (DEMO_OSIM, DEMO_OSIM_30000):
        model = osim.Model(str(path))
        model.initSystem()
        muscles = model.getMuscles()
        names = [muscles.get(i).getName() for i in range(muscles.getSize())]
        assert names == list(MUSCLES), path.name
        for i in range(muscles.getSize()):
            muscle = osim.Millard2012EquilibriumMuscle.safeDownCast(muscles.get(i))
            assert muscle is not None and not muscle.get_appliesForce(), (path.name, names[i])
            assert muscle.get_max_isometric_force() > 0 and muscle.get_optimal_fiber_length() > 0
            assert muscle.get_tendon_slack_length() > 0 and 0 <= muscle.get_pennation_angle_at_optimal() < 0.5


def test_both_layouts_have_equal_muscle_parameters_and_opensim_lengths(osim, poses):
    parameters = []
    for path in (DEMO_OSIM, DEMO_OSIM_30000):
        model = osim.Model(str(path))
        model.initSystem()  # getMuscles() aborts the process on a model that is not connected yet
        muscles = model.getMuscles()
        parameters.append(
            [
                (
                    m.getName(),
                    m.getMaxIsometricForce(),
                    m.getOptimalFiberLength(),
                    m.getTendonSlackLength(),
                    m.getPennationAngleAtOptimalFiberLength(),
                )
                for m in (muscles.get(i) for i in range(muscles.getSize()))
            ]
        )
    assert parameters[0] == parameters[1]
    new, old = (opensim_engine.path_samples(p, poses[:10], moment_arms=False) for p in (DEMO_OSIM, DEMO_OSIM_30000))
    assert new.muscles == old.muscles == list(MUSCLES)
    np.testing.assert_allclose(new.length_m, old.length_m, rtol=0, atol=1e-9)


def test_both_layouts_read_to_the_same_paths_and_wrap_objects(model: Model):
    old = read_osim(DEMO_OSIM_30000)

    def bare(m: Model):
        paths = [
            dataclasses.replace(
                p,
                source="",
                points=tuple(dataclasses.replace(q, source="") for q in p.points),
                wraps=tuple(dataclasses.replace(w, source="") for w in p.wraps),
            )
            for p in m.paths
        ]
        return paths, [dataclasses.replace(w, source="") for w in m.wrap_objects]

    assert bare(model) == bare(old)
    assert [p.name for p in model.paths] == list(MUSCLES)


# --- what the writer builds --------------------------------------------------------


def test_demo_converts_with_one_tendon_per_muscle(model: Model, converted):
    conversion, mj_model, _ = converted
    in_file = [el.get("name") for el in etree.parse(str(DEMO_OSIM)).iter("Millard2012EquilibriumMuscle")]
    assert in_file == list(MUSCLES)
    assert [mj_model.tendon(i).name for i in range(mj_model.ntendon)] == in_file
    for path, plan in zip(model.paths, conversion.tendons, strict=True):
        assert plan.tendon == path.name
        assert plan.points == [p.name for p in path.points]  # the conditional point is kept (always there)
        tendon = mj_model.tendon(path.name)
        assert mj_model.tendon_num[tendon.id] == len(path.points) + len(plan.wraps)  # sites and wrap geoms


def test_moving_point_is_a_body_on_slides_tied_to_the_elbow_by_joint_equalities(converted):
    conversion, mj_model, _ = converted
    body = mj_model.body(MOVING_BODY)
    assert mj_model.body(body.parentid[0]).name == "forearm"
    assert mj_model.site(MOVING_BODY).bodyid[0] == body.id
    joints = range(body.jntadr[0], body.jntadr[0] + body.jntnum[0])
    assert [mj_model.joint(j).name for j in joints] == [f"{MOVING_BODY}/{a}" for a in "xyz"]
    elbow = mj_model.joint("elbow_flexion").id
    for j in joints:
        assert mj_model.jnt_type[j] == mujoco.mjtJoint.mjJNT_SLIDE
        (eq,) = [
            e
            for e in range(mj_model.neq)
            if mj_model.eq_type[e] == mujoco.mjtEq.mjEQ_JOINT and mj_model.eq_obj1id[e] == j
        ]
        assert mj_model.eq_obj2id[eq] == elbow
    assert sorted(a.joint for a in conversion.moving_axes) == [f"{MOVING_BODY}/{a}" for a in "xyz"]
    # x, y are cubic, z linear in elbow_flexion: the quartic equalities are exact, so no fit is reported
    assert not [a for a in conversion.moving_axes if a.max_error_m > 0]


def test_conditional_point_is_listed_in_path_notes(converted):
    conversion, _, _ = converted
    notes = [n for n in conversion.path_notes if n.path == "DEM_BRA" and "DEM_BRA-P2" in n.what]
    assert len(notes) == 1
    assert "conditional" in notes[0].what and "elbow_flexion" in notes[0].what
    assert "ConditionalPathPoint[@name='DEM_BRA-P2']" in notes[0].source


def test_every_wrap_kind_appears_native_or_as_the_writers_stand_in(model: Model, converted):
    conversion, mj_model, _ = converted
    geoms = {mj_model.geom(i).name: i for i in range(mj_model.ngeom)}
    sphere, cylinder = geoms["DEM_DELT/humeral_head"], geoms["DEM_TRI/elbow_cylinder"]
    assert mj_model.geom_type[sphere] == mujoco.mjtGeom.mjGEOM_SPHERE
    assert mj_model.geom_size[sphere][0] == pytest.approx(0.03)
    assert mj_model.geom_type[cylinder] == mujoco.mjtGeom.mjGEOM_CYLINDER
    assert mj_model.geom_size[cylinder][0] == pytest.approx(0.015)
    plans = {p.tendon: p for p in conversion.tendons}
    assert [w["sidesite"] for w in plans["DEM_DELT"].wraps] == [None]  # quadrant "all": the shorter way
    assert [w["sidesite"] for w in plans["DEM_TRI"].wraps] == ["DEM_TRI/elbow_cylinder/side"]
    for muscle, kind in (("DEM_PEC", "ellipsoid"), ("DEM_ECR", "torus")):
        wrap = model.path(muscle).wraps[0].wrap_object
        assert model.wrap_object(wrap).kind == kind
        notes = [n.what for n in conversion.path_notes if n.path == muscle and wrap in n.what]
        assert notes, f"the {kind} of {muscle} is neither reported as replaced nor as left out"
        name = f"{muscle}/{wrap}"
        if name in geoms:  # a stand-in geom, reported as such
            assert int(mj_model.geom_type[geoms[name]]) in (
                mujoco.mjtGeom.mjGEOM_SPHERE,
                mujoco.mjtGeom.mjGEOM_CYLINDER,
            )
            assert any("replaced by" in w for w in notes), notes
        else:
            assert any("left out" in w for w in notes), notes
    kinds = {model.wrap_object(w["wrap_object"]).kind for p in conversion.tendons for w in p.wraps}
    assert {"sphere", "cylinder"} <= kinds


# --- lengths and moment arms against OpenSim -------------------------------------------


@pytest.mark.parametrize("muscle", EXACT)
def test_length_and_moment_arms_equal_opensim(reference, ours, muscle):
    i, j = _column(reference, muscle), _column(ours, muscle)
    np.testing.assert_allclose(ours.length_m[:, j], reference.length_m[:, i], rtol=0, atol=LENGTH_ATOL_M)
    crossed = np.isfinite(reference.moment_arm_m[0, i])
    assert crossed.any()
    np.testing.assert_allclose(
        ours.moment_arm_m[:, j][:, crossed], reference.moment_arm_m[:, i][:, crossed], rtol=0, atol=ARM_ATOL_M
    )
    # MuJoCo's moment arms about the coordinates the path does not cross are zero
    np.testing.assert_allclose(ours.moment_arm_m[:, j][:, ~crossed], 0.0, rtol=0, atol=1e-12)


def test_biceps_crosses_two_joints(reference):
    i = _column(reference, "DEM_BIC")
    crossed = [
        c for c, arm in zip(reference.coordinates, reference.moment_arm_m[0, i], strict=True) if np.isfinite(arm)
    ]
    assert crossed == ["shoulder_elv", "elbow_flexion"]
    assert np.all(np.abs(reference.moment_arm_m[:, i, :2]) > 0)


def test_moving_point_motion_is_in_the_moment_arm(converted, poses, reference, ours):
    """MuJoCo's moment arm is -dL/dq (central differences of MuJoCo lengths) and equals OpenSim's
    computeMomentArm; leaving out the slides' part of the tendon Jacobian would be off by up to 2.7 mm."""
    _, mj_model, info = converted
    c = reference.coordinates.index("elbow_flexion")
    arm = ours.moment_arm_m[:, _column(ours, "DEM_BIC"), c]
    lengths = []
    for sign in (1.0, -1.0):
        shifted = [{**p, "elbow_flexion": p["elbow_flexion"] + sign * FD_STEP} for p in poses]
        lengths.append(mujoco_paths.sample_tendons(mj_model, info, shifted, tendons=["DEM_BIC"]).length_m[:, 0])
    np.testing.assert_allclose(arm, -(lengths[0] - lengths[1]) / (2 * FD_STEP), rtol=0, atol=1e-7)
    opensim_arm = reference.moment_arm_m[:, _column(reference, "DEM_BIC"), c]
    np.testing.assert_allclose(arm, opensim_arm, rtol=0, atol=ARM_ATOL_M)
    # the part of the moment arm that comes from the moving point's slides
    data = mujoco.MjData(mj_model)
    tendon = mj_model.tendon("DEM_BIC").id
    slides = [eq for eq in info.couplings if eq.joint.startswith(MOVING_BODY + "/")]
    assert len(slides) == 3
    slope = info.coordinates["elbow_flexion"].slope
    term = np.zeros(len(poses))
    for k, pose in enumerate(poses):
        qpos = info.joint_values(pose)
        for joint, value in qpos.items():
            data.qpos[mj_model.joint(joint).qposadr[0]] = value
        mujoco.mj_kinematics(mj_model, data)
        mujoco.mj_comPos(mj_model, data)
        mujoco.mj_tendon(mj_model, data)
        start, count = mj_model.ten_J_rowadr[tendon], mj_model.ten_J_rownnz[tendon]
        row = dict(zip(mj_model.ten_J_colind[start : start + count], data.ten_J[start : start + count], strict=True))
        for eq in slides:  # d slide / d elbow_flexion, through the joint equality's polynomial
            rate = (eq.value(qpos[eq.root_joint] + 1e-6) - eq.value(qpos[eq.root_joint] - 1e-6)) / 2e-6 * slope
            term[k] -= row.get(mj_model.jnt_dofadr[mj_model.joint(eq.joint).id], 0.0) * rate
    assert np.abs(term).max() > 1e-3  # the moving point matters here ...
    assert np.abs(arm - term - opensim_arm).max() > 1e-3  # ... and OpenSim's moment arm includes it


def test_opensim_keeps_the_moving_point_term_with_neighbours_on_other_bodies(osim, poses, reference):
    fd = opensim_engine.path_samples(
        DEMO_OSIM,
        poses[:10],
        muscles=["DEM_BIC"],
        moment_arms={"DEM_BIC": ["elbow_flexion"]},
        method="finite_difference",
    )
    c = reference.coordinates.index("elbow_flexion")
    np.testing.assert_allclose(
        fd.moment_arm_m[:, 0, c], reference.moment_arm_m[:10, _column(reference, "DEM_BIC"), c], rtol=0, atol=1e-8
    )


def _tendon_wraps(mj_model, data, tendon: str, geom: str) -> np.ndarray:
    """World positions of the tangent points of ``tendon`` on ``geom`` (empty when it does not wrap)."""
    t, g = mj_model.tendon(tendon).id, mj_model.geom(geom).id
    adr, num = data.ten_wrapadr[t], data.ten_wrapnum[t]
    objects = data.wrap_obj.reshape(-1)[adr : adr + num]
    points = data.wrap_xpos.reshape(-1, 3)[adr : adr + num]
    return points[objects == g]


def test_cylinder_with_quadrant_wraps_on_its_side(converted, poses, reference, ours):
    _, mj_model, info = converted
    i, j = _column(reference, "DEM_TRI"), _column(ours, "DEM_TRI")
    wraps = np.array([bool(reference.wrapping[k][i]) for k in range(len(poses))])
    assert 10 <= wraps.sum() <= len(poses) - 10, "the triceps wraps at some poses and not at others"
    assert all(reference.wrapping[k][i] == [("elbow_cylinder", 0)] for k in np.flatnonzero(wraps))
    np.testing.assert_allclose(ours.length_m[wraps, j], reference.length_m[wraps, i], rtol=0, atol=LENGTH_ATOL_M)
    wrapped = [poses[k] for k in np.flatnonzero(wraps)]
    opensim_points = opensim_engine.path_points_in_ground(DEMO_OSIM, wrapped, "DEM_TRI")
    data = mujoco.MjData(mj_model)
    geom = mj_model.geom("DEM_TRI/elbow_cylinder").id
    for k, pose in enumerate(poses):
        for joint, value in info.joint_values(pose).items():
            data.qpos[mj_model.joint(joint).qposadr[0]] = value
        mujoco.mj_kinematics(mj_model, data)
        mujoco.mj_comPos(mj_model, data)
        mujoco.mj_tendon(mj_model, data)
        tangent = _tendon_wraps(mj_model, data, "DEM_TRI", "DEM_TRI/elbow_cylinder")
        assert len(tangent) == (2 if wraps[k] else 0), pose
        if not wraps[k]:
            continue
        local = (tangent - data.geom_xpos[geom]) @ data.geom_xmat[geom].reshape(3, 3)
        assert local[:, 0].sum() < 0, "the wrap arc lies on the cylinder's -x side"
        theirs = opensim_points[int(np.flatnonzero(wraps).tolist().index(k))]
        assert theirs.shape == (4, 3)  # origin, two tangent points, insertion
        theirs_local = (theirs[1:3] - data.geom_xpos[geom]) @ data.geom_xmat[geom].reshape(3, 3)
        # Same tangent points in the cross-section; along the axis OpenSim's differ by up to 0.09 mm (its
        # WrapCylinder places them axially by its own rule, MuJoCo on the helix), which changes lengths by < 1 um.
        np.testing.assert_allclose(local[:, :2], theirs_local[:, :2], rtol=0, atol=1e-6)
        np.testing.assert_allclose(local[:, 2], theirs_local[:, 2], rtol=0, atol=2e-4)


def test_flipping_the_cylinder_quadrant_flips_the_side_in_both_engines(osim, tmp_path: Path):
    """With quadrant +x the triceps must pass in front of the elbow; both engines take that side, even
    where the straight line misses the cylinder (elbow extended), and lengths differ by centimetres."""
    text = DEMO_OSIM.read_text()
    assert text.count("<quadrant>-x</quadrant>") == 1
    flipped = tmp_path / "demo_arm_plus_x.osim"
    flipped.write_text(text.replace("<quadrant>-x</quadrant>", "<quadrant>+x</quadrant>"))
    sweep = [{"shoulder_elv": 0.5, "elbow_flexion": float(q)} for q in np.linspace(0.0, 2.5, 11)]
    lengths = {}
    for path in (DEMO_OSIM, flipped):
        conversion = write_mjcf(read_osim(path))
        mj_model = compile_spec(conversion.spec)
        ref = opensim_engine.path_samples(path, sweep, muscles=["DEM_TRI"], moment_arms=False)
        mine = mujoco_paths.sample_tendons(mj_model, describe(conversion.spec), sweep, tendons=["DEM_TRI"])
        np.testing.assert_allclose(mine.length_m[:, 0], ref.length_m[:, 0], rtol=0, atol=LENGTH_ATOL_M)
        lengths[path] = ref.length_m[:, 0]
    assert np.abs(lengths[DEMO_OSIM] - lengths[flipped]).max() > 0.02


def test_committed_mjcf_loads_with_a_tendon_per_muscle_and_exact_paths(reference, poses):
    """assets/mjcf/demo_arm.xml (``upexdyn-run convert``, with OpenSim-fitted stand-ins) is current."""
    spec = mujoco.MjSpec.from_file(str(COMMITTED_MJCF))
    mj_model = mujoco.MjModel.from_xml_path(str(COMMITTED_MJCF))
    assert [mj_model.tendon(i).name for i in range(mj_model.ntendon)] == list(MUSCLES)
    assert mj_model.body(MOVING_BODY).jntnum[0] == 3
    samples = mujoco_paths.sample_tendons(
        compile_spec(spec), describe(spec), poses, tendons=list(EXACT), coordinates=reference.coordinates
    )
    for j, muscle in enumerate(EXACT):
        i = _column(reference, muscle)
        np.testing.assert_allclose(samples.length_m[:, j], reference.length_m[:, i], rtol=0, atol=LENGTH_ATOL_M)


STAND_IN_MAX_M = {"DEM_PEC": (4.5e-3, 5.8e-3), "DEM_ECR": (3.4e-3, 15.5e-3), "DEM_BRA": (9.0e-3, 66e-3)}
"""(length, moment arm) largest errors [m] of the writer's stand-ins: the measured ones (module docstring) + 5 %"""


@pytest.mark.parametrize("muscle", STAND_INS)
def test_stand_in_errors_stay_at_their_measured_sizes(reference, ours, muscle):
    """Ellipsoid, torus and conditional point are approximated; the sizes are in the module docstring."""
    i, j = _column(reference, muscle), _column(ours, muscle)
    length_error = np.abs(ours.length_m[:, j] - reference.length_m[:, i])
    crossed = np.isfinite(reference.moment_arm_m[0, i])
    arm_error = np.abs(ours.moment_arm_m[:, j][:, crossed] - reference.moment_arm_m[:, i][:, crossed])
    print(f"{muscle}: length max {1e3 * length_error.max():.2f} mm, moment arm max {1e3 * arm_error.max():.2f} mm")
    length_max_m, arm_max_m = STAND_IN_MAX_M[muscle]
    assert length_error.max() <= length_max_m and arm_error.max() <= arm_max_m
