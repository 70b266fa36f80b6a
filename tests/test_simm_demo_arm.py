"""The demo arm in SIMM form converts to the same MuJoCo model as its OpenSim form (issue 13, item 3).

``assets/simm/demo_arm.jnt`` and ``demo_arm.msl`` were written by hand from ``assets/osim/demo_arm.osim``
(their headers give the mapping). Both forms go through their own reader and the same writer
(``write_mjcf`` with its default ``PathOptions``: no fitting on either side); then, at random poses:

- body frames: the OpenSim body frames (the MJCF sites named after the bodies) of the five .osim bodies.
  The SIMM form has two more, massless segments (``elbow_frame``, ``wrist_link``): a SIMM joint has one
  translation and three rotations, and the .osim's elbow and wrist need more. They are not compared.
- tendon lengths: MuJoCo's ``ten_length`` of each muscle's tendon. For a wrapped path that is the length
  of the tendon the writer builds (sites and wrap geoms, with its stand-ins for the ellipsoid, the torus
  and the conditional point), not OpenSim's wrapped length: equal lengths mean the two forms gave the
  writer the same paths, points and wrap objects. How close those tendons are to OpenSim's paths is
  ``tests/test_demo_paths.py``'s business.
- muscle parameters: the ones both muscle models have. The .osim's muscles are Millard2012; SIMM has no
  Millard model and the SIMM form uses muscle_model 4 (Schutte1993, exportOpenSimModel.c), so the curves,
  Millard's activation and damping parameters and appliesForce (false in the .osim; SIMM has no such flag)
  cannot match and are not compared.

Not compared: the .osim's CoordinateLimitForces. SIMM's restraints are functions of the coordinate alone
that start at the range ends, while the CoordinateLimitForces have limits inside the ranges, transitions
and damping, and exportOpenSimModel.c drops SIMM restraints; the SIMM form has none.

Measured (100 poses, seed 13, converters.simm as of 2026-12-19): body frames 6.7e-16 m and 2.6e-15 rad apart,
tendon lengths 3.9e-16 m, moment arms 2.0e-15 m; muscle parameters equal (pennation too, exactly); gencoord
ranges 7.3e-9 rad (the braces' 6 decimals). Before the reader existed the .jnt was also checked against a
literal port of SIMM's calc_joint_transform (convert.c): body frames 6.7e-16 m.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
from conftest import DEMO_OSIM, REPO

import converters.simm  # the SIMM reader: this test is about it, so a missing reader must fail, not skip
from converters.mjcf import compile_spec, write_mjcf
from converters.mjcf.wraps import quadrant_side
from converters.model import MotionType
from converters.osim import read_osim
from upexdyn_mj.fitting import mujoco_paths
from upexdyn_mj.runtime.model_info import describe

SIMM_JNT = REPO / "assets" / "simm" / "demo_arm.jnt"
SIMM_MSL = REPO / "assets" / "simm" / "demo_arm.msl"
BODIES = ("thorax_link", "shoulder_link", "upper_arm", "forearm", "hand")
EXTRA_SEGMENTS = ("elbow_frame", "wrist_link")
MUSCLES = ("DEM_BIC", "DEM_TRI", "DEM_DELT", "DEM_PEC", "DEM_BRA", "DEM_ECR")
N_POSES = 100
SEED = 13

# The bounds. What is left between the two forms is double round-off: the .jnt's constants are the
# .osim's numbers turned into degrees (and, for offset frames a SIMM joint has no slot for, into one axis and
# angle, or a translation folded through a rotation) and printed with 16-17 significant digits, which the
# reader's deg -> rad conversion returns to within an ulp or two; through five joints on ~1.5 m that is
# ~1e-15 m, so 1e-9 m leaves six orders of magnitude for the reader's own arithmetic.
POSITION_ATOL_M = 1e-9
ORIENTATION_ATOL_RAD = 1e-9
LENGTH_ATOL_M = 1e-9
MOMENT_ARM_ATOL_M = 1e-9
# Muscle parameters: forces and lengths have the same decimal digits in both files (exact); pennation is
# radians in the .osim and degrees with 16-17 significant digits in the .msl: equal to a few ulp.
PENNATION_RTOL = 1e-14
# Wrap frames: xyz_body_rotation in degrees with 16-17 digits (a few ulp); translations and sizes exact.
WRAP_ROTATION_ATOL = 1e-14
# Gencoord ranges are brace expressions, {2.6 * RAD2DEG}: acpp prints them with 6 decimals (at most
# 5e-7 deg = 8.7e-9 rad off); defaults are literal degrees.
RANGE_ATOL_RAD = 1e-8
DEFAULT_ATOL_RAD = 1e-14


@pytest.fixture(scope="module")
def osim_model():
    return read_osim(DEMO_OSIM)


@pytest.fixture(scope="module")
def simm_model():
    return converters.simm.read_simm(SIMM_JNT, SIMM_MSL)


def _compiled(model):
    conversion = write_mjcf(model)  # default PathOptions for both forms: no fitting
    return conversion, compile_spec(conversion.spec), describe(conversion.spec)


@pytest.fixture(scope="module")
def osim_mj(osim_model):
    return _compiled(osim_model)


@pytest.fixture(scope="module")
def simm_mj(simm_model):
    return _compiled(simm_model)


@pytest.fixture(scope="module")
def poses(osim_model, simm_model):
    """Each independent coordinate uniform within the ranges both forms agree on (seed fixed)."""
    ranges = {}
    for name in osim_model.independent_coordinates:
        (lo_o, hi_o), (lo_s, hi_s) = osim_model.coordinate(name).range, simm_model.coordinate(name).range
        ranges[name] = (max(lo_o, lo_s), min(hi_o, hi_s))
    rng = np.random.default_rng(SEED)
    return [{name: float(rng.uniform(lo, hi)) for name, (lo, hi) in ranges.items()} for _ in range(N_POSES)]


def _set_pose(model: mujoco.MjModel, data: mujoco.MjData, info, pose: dict[str, float]) -> None:
    data.qpos[:] = model.qpos0
    for joint, value in info.joint_values(pose).items():
        data.qpos[model.joint(joint).qposadr[0]] = value
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    mujoco.mj_tendon(model, data)


# --- the model as read ------------------------------------------------------------------------------


def test_simm_form_has_the_osim_bodies_coordinates_and_gravity(osim_model, simm_model):
    names = {b.name for b in simm_model.bodies}
    assert set(BODIES) | set(EXTRA_SEGMENTS) <= names
    assert set(simm_model.independent_coordinates) == set(osim_model.independent_coordinates)
    np.testing.assert_array_equal(simm_model.gravity_m_s2, osim_model.gravity_m_s2)
    for name in BODIES:
        mine, theirs = simm_model.body(name), osim_model.body(name)
        assert mine.mass_kg == theirs.mass_kg, name
        np.testing.assert_array_equal(mine.mass_center_m, theirs.mass_center_m, err_msg=name)
        np.testing.assert_array_equal(mine.inertia_matrix, theirs.inertia_matrix, err_msg=name)
    for name in names - set(BODIES):
        assert simm_model.body(name).mass_kg == 0.0, f"{name} stands in for an OpenSim frame: no mass"
    assert simm_model.total_mass_kg == pytest.approx(osim_model.total_mass_kg, rel=0, abs=1e-12)


def test_gencoord_ranges_and_defaults_are_the_osim_coordinates(osim_model, simm_model):
    for name in osim_model.independent_coordinates:
        mine, theirs = simm_model.coordinate(name), osim_model.coordinate(name)
        # SIMM knows rotational and translational gencoords only; OpenSim calls wrist_dev and wrist_flex
        # Coupled (their axis functions are SimmSplines), which changes only the units of their
        # CoordinateLimitForces (not part of the SIMM form).
        assert mine.motion_type is MotionType.ROTATIONAL, name
        assert theirs.motion_type in (MotionType.ROTATIONAL, MotionType.COUPLED), name
        np.testing.assert_allclose(mine.range, theirs.range, rtol=0, atol=RANGE_ATOL_RAD, err_msg=name)
        assert mine.default_value == pytest.approx(theirs.default_value, rel=0, abs=DEFAULT_ATOL_RAD), name
        assert mine.clamped == theirs.clamped, name


def test_muscle_parameters_both_models_have_are_equal(osim_model, simm_model):
    assert [m.name for m in simm_model.muscles] == list(MUSCLES)
    for name in MUSCLES:
        mine, theirs = simm_model.muscle(name), osim_model.muscle(name)
        assert theirs.kind == "Millard2012EquilibriumMuscle"
        assert "Schutte1993" in mine.kind, f"{name}: muscle_model 4 is Schutte1993 (exportOpenSimModel.c)"
        assert mine.max_isometric_force == theirs.max_isometric_force, name
        assert mine.optimal_fiber_length == theirs.optimal_fiber_length, name
        assert mine.tendon_slack_length == theirs.tendon_slack_length, name
        assert math.isclose(
            mine.pennation_angle_at_optimal, theirs.pennation_angle_at_optimal, rel_tol=PENNATION_RTOL, abs_tol=1e-300
        ), name
        assert mine.max_contraction_velocity == theirs.max_contraction_velocity, name


def test_wrap_objects_are_the_osim_wrap_objects(osim_model, simm_model):
    assert sorted(w.name for w in simm_model.wrap_objects) == sorted(w.name for w in osim_model.wrap_objects)
    for theirs in osim_model.wrap_objects:
        mine = simm_model.wrap_object(theirs.name)
        assert (mine.kind, mine.body, mine.active) == (theirs.kind, theirs.body, theirs.active), theirs.name
        np.testing.assert_array_equal(mine.translation_m, theirs.translation_m, err_msg=theirs.name)
        np.testing.assert_array_equal(mine.dimensions_m, theirs.dimensions_m, err_msg=theirs.name)
        np.testing.assert_allclose(mine.rotation, theirs.rotation, rtol=0, atol=WRAP_ROTATION_ATOL, err_msg=theirs.name)
        side_mine, side_theirs = quadrant_side(mine.quadrant), quadrant_side(theirs.quadrant)
        assert (side_mine is None) == (side_theirs is None), (theirs.name, mine.quadrant, theirs.quadrant)
        if side_theirs is not None:
            np.testing.assert_array_equal(side_mine, side_theirs, err_msg=theirs.name)


def test_path_points_are_the_osim_path_points(osim_model, simm_model):
    """Also what the tendon lengths cannot see: the writer's default keeps a conditional point always."""
    q = np.linspace(-0.5, 3.0, 351)  # elbow_flexion, past both ends of its range (the splines extrapolate)
    for name in MUSCLES:
        mine, theirs = simm_model.path(name), osim_model.path(name)
        assert [(w.wrap_object, w.method, w.point_range) for w in mine.wraps] == [
            (w.wrap_object, w.method, w.point_range) for w in theirs.wraps
        ], name
        assert len(mine.points) == len(theirs.points), name
        for k, (a, b) in enumerate(zip(mine.points, theirs.points, strict=True), start=1):
            where = f"{name} point {k}"
            assert a.body == b.body, where
            np.testing.assert_allclose(a.frame.rotation, b.frame.rotation, rtol=0, atol=1e-15, err_msg=where)
            np.testing.assert_array_equal(a.frame.translation_m, b.frame.translation_m, err_msg=where)
            assert (a.moving is None) == (b.moving is None), where
            if b.moving is None:
                np.testing.assert_array_equal(a.location_m, b.location_m, err_msg=where)
            else:  # x-values in degrees in the .msl: the functions agree to round-off
                for axis, (fa, fb) in enumerate(zip(a.moving, b.moving, strict=True)):
                    assert fa.coordinate == fb.coordinate, where
                    np.testing.assert_allclose(
                        fa.function.value(q), fb.function.value(q), rtol=0, atol=1e-15, err_msg=f"{where} {'xyz'[axis]}"
                    )
            assert (a.active_range is None) == (b.active_range is None), where
            if b.active_range is not None:
                assert a.active_range.coordinate == b.active_range.coordinate, where
                np.testing.assert_allclose(
                    (a.active_range.lo, a.active_range.hi),
                    (b.active_range.lo, b.active_range.hi),
                    rtol=1e-15,
                    atol=0,
                    err_msg=where,
                )


# --- MuJoCo -------------------------------------------------------------------------------------------


def test_body_frames_equal_osim_forms_within_1e_9_m(osim_mj, simm_mj, poses):
    (_, m_o, info_o), (_, m_s, info_s) = osim_mj, simm_mj
    d_o, d_s = mujoco.MjData(m_o), mujoco.MjData(m_s)
    worst_pos = {b: 0.0 for b in BODIES}
    worst_rot = {b: 0.0 for b in BODIES}
    for pose in poses:
        _set_pose(m_o, d_o, info_o, pose)
        _set_pose(m_s, d_s, info_s, pose)
        for body in BODIES:
            a, b = d_o.site(body), d_s.site(body)
            worst_pos[body] = max(worst_pos[body], float(np.max(np.abs(a.xpos - b.xpos))))
            relative = a.xmat.reshape(3, 3).T @ b.xmat.reshape(3, 3)
            # |R - I|_F / sqrt(2) = 2 |sin(angle / 2)|: the angle, without arccos's 1e-8 floor near 0
            worst_rot[body] = max(worst_rot[body], float(np.linalg.norm(relative - np.eye(3)) / np.sqrt(2.0)))
    print(f"body frames: position {max(worst_pos.values()):.2e} m, orientation {max(worst_rot.values()):.2e} rad")
    assert max(worst_pos.values()) <= POSITION_ATOL_M, worst_pos
    assert max(worst_rot.values()) <= ORIENTATION_ATOL_RAD, worst_rot


@pytest.fixture(scope="module")
def tendons(osim_mj, simm_mj, poses):
    (_, m_o, info_o), (_, m_s, info_s) = osim_mj, simm_mj
    coordinates = list(info_o.independent)
    return (
        mujoco_paths.sample_tendons(m_o, info_o, poses, MUSCLES, coordinates),
        mujoco_paths.sample_tendons(m_s, info_s, poses, MUSCLES, coordinates),
    )


def test_tendon_lengths_equal_osim_forms_within_1e_9_m(tendons):
    theirs, mine = tendons
    difference = np.abs(mine.length_m - theirs.length_m)
    worst = dict(zip(MUSCLES, difference.max(axis=0), strict=True))
    print("tendon lengths: " + ", ".join(f"{n} {d:.2e} m" for n, d in worst.items()))
    assert difference.max() <= LENGTH_ATOL_M, worst
    # not vacuous: the wrapped tendons do wrap somewhere (longer than their straight polyline)
    wrapped = (theirs.length_m - theirs.straight_m) > 1e-6
    for name in ("DEM_TRI", "DEM_DELT", "DEM_PEC", "DEM_ECR"):
        assert wrapped[:, MUSCLES.index(name)].any(), f"{name} never wraps over the {N_POSES} poses"


def test_tendon_moment_arms_equal_osim_forms_within_1e_9_m(tendons):
    theirs, mine = tendons
    difference = np.abs(mine.moment_arm_m - theirs.moment_arm_m)
    print(f"moment arms: {difference.max():.2e} m")
    assert difference.max() <= MOMENT_ARM_ATOL_M


def test_joint_file_alone_finds_its_muscle_file(simm_model):
    """``read_simm(jnt)`` and ``read_model(jnt)`` load demo_arm.msl (the .jnt's ``muscle_file``, of the same stem)."""
    from converters.readers import read_model

    assert converters.simm.read_simm(SIMM_JNT).muscles == simm_model.muscles
    assert read_model(SIMM_JNT).muscles == simm_model.muscles
