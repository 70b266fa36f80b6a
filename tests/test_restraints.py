"""CoordinateLimitForce: runtime.restraints.limit_force vs OpenSim 4.6, and the compiled callback in MuJoCo."""

from __future__ import annotations

import itertools

import mujoco
import numpy as np
import pytest

from converters.mjcf import write_mjcf
from converters.mjcf.writer import restraint_si
from converters.model import CoordinateLimitForce, MotionType
from converters.osim import read_osim
from upexdyn_mj.harness.mujoco_engine import prepare
from upexdyn_mj.runtime.install import installed
from upexdyn_mj.runtime.model_info import describe
from upexdyn_mj.runtime.restraints import limit_force

# (upper_stiffness, upper_limit, lower_stiffness, lower_limit, damping, transition) as written in a file
ROTATIONAL_CASES = {
    "elbow_ligaments": (1.2, 135.0, 1.2, 15.0, 0.012, 6.0),
    "asymmetric": (3.0, 40.0, 0.5, -60.0, 0.05, 10.0),
    "damping_only": (1e-8, 200.0, 1e-8, 200.0, 0.0022, 1.0),
}
TRANSLATIONAL_CASES = {
    "slider": (500.0, 0.05, 800.0, -0.02, 4.0, 0.01),
}
SPEEDS = (-3.0, -0.4, 0.0, 0.5, 2.5)  # rad/s or m/s


def _grid(lower: float, upper: float, transition: float) -> np.ndarray:
    """Coordinate values (file units): beyond, in the transition zones of, on, and between the limits."""
    return np.array(
        [
            lower - 3 * transition,
            lower - transition,
            lower - 0.5 * transition,
            lower - 0.1 * transition,
            lower,
            lower + 0.5 * transition,
            0.5 * (lower + upper),
            upper - 0.5 * transition,
            upper,
            upper + 0.1 * transition,
            upper + 0.5 * transition,
            upper + transition,
            upper + 3 * transition,
        ]
    )


def _opensim_model(osim, joint_kind: str, props):
    k_up, q_up, k_low, q_low, damping, transition = props
    model = osim.Model()
    body = osim.Body("link", 1.0, osim.Vec3(0.0), osim.Inertia(0.1, 0.1, 0.1))
    joint = getattr(osim, joint_kind)("joint", model.getGround(), body)
    model.addBody(body)
    model.addJoint(joint)
    coordinate = joint.updCoordinate()
    coordinate.setName("q")
    coordinate.setRangeMin(-100.0)
    coordinate.setRangeMax(100.0)
    force = osim.CoordinateLimitForce("q", q_up, k_up, q_low, k_low, damping, transition)
    force.setName("limit")
    model.addForce(force)
    state = model.initSystem()
    return model, state, model.getCoordinateSet().get("q"), force


def _compare(osim, joint_kind: str, motion: MotionType, props, to_si: float) -> None:
    k_up, q_up, k_low, q_low, damping, transition = props
    model, state, coordinate, force = _opensim_model(osim, joint_kind, props)
    ours = CoordinateLimitForce("limit", "q", k_up, q_up, k_low, q_low, damping, transition)
    parameters = restraint_si(ours, motion)
    expected, got = [], []
    for q_file, u in itertools.product(_grid(q_low, q_up, transition), SPEEDS):
        q = q_file * to_si
        coordinate.setValue(state, q, False)
        coordinate.setSpeedValue(state, u)
        model.realizeVelocity(state)
        expected.append(force.calcLimitForce(state))
        got.append(limit_force(q, u, *parameters))
    expected, got = np.array(expected), np.array(got)
    scale = max(1.0, float(np.max(np.abs(expected))))
    assert np.max(np.abs(expected)) > 0.0
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-9 * scale)


@pytest.mark.parametrize("name", list(ROTATIONAL_CASES))
def test_limit_force_on_a_pin_joint_matches_opensim_calcLimitForce_within_1e_9_of_max(osim, name):
    _compare(osim, "PinJoint", MotionType.ROTATIONAL, ROTATIONAL_CASES[name], np.pi / 180.0)


@pytest.mark.parametrize("name", list(TRANSLATIONAL_CASES))
def test_limit_force_on_a_slider_joint_matches_opensim_calcLimitForce_within_1e_9_of_max(osim, name):
    _compare(osim, "SliderJoint", MotionType.TRANSLATIONAL, TRANSLATIONAL_CASES[name], 1.0)


def test_restraint_si_converts_degrees_only_for_rotational_coordinates():
    force = CoordinateLimitForce("f", "c", 2.0, 90.0, 4.0, -30.0, 0.5, 5.0)
    w = np.pi / 180.0
    np.testing.assert_allclose(
        restraint_si(force, MotionType.ROTATIONAL), (90 * w, -30 * w, 2 / w, 4 / w, 0.5 / w, 5 * w), rtol=1e-15, atol=0
    )
    for motion in (MotionType.COUPLED, MotionType.TRANSLATIONAL):
        assert restraint_si(force, motion) == (90.0, -30.0, 2.0, 4.0, 0.5, 5.0)


def test_limit_force_is_zero_between_limits_at_rest_and_restoring_beyond_them():
    p = restraint_si(CoordinateLimitForce("f", "c", 1.2, 135.0, 1.2, 15.0, 0.012, 6.0), MotionType.ROTATIONAL)
    assert limit_force(np.radians(70.0), 0.0, *p) == 0.0
    assert limit_force(np.radians(150.0), 0.0, *p) < 0.0
    assert limit_force(np.radians(0.0), 0.0, *p) > 0.0


# coordinate -> start value (rad) beyond or inside the limit zone, and a speed
END_TO_END = {
    "elbow_flexion": (np.radians(139.0), 0.7),
    "shoulder_elv": (np.radians(5.0), -0.4),
    "wrist_dev": (0.38, 0.3),
}


@pytest.mark.parametrize("coordinate", list(END_TO_END))
def test_compiled_passive_callback_applies_limit_forces_divided_by_joint_slope(demo_osim, coordinate):
    value, speed = END_TO_END[coordinate]
    spec = write_mjcf(read_osim(demo_osim)).spec
    info = describe(spec)
    if coordinate not in info.independent:
        pytest.skip(f"{coordinate} is not independent in the demo arm")
    ex = prepare(spec, free=[coordinate], values={coordinate: value})
    model = ex.model
    data = mujoco.MjData(model)
    data.qpos[:] = ex.initial_qpos
    c = ex.info.coordinates[coordinate]
    dof = model.joint(c.joint).dofadr[0]
    data.qvel[dof] = speed * c.slope
    mujoco.mj_forward(model, data)
    without = data.qfrc_passive.copy()
    with installed(model, data):
        mujoco.mj_forward(model, data)
        with_callback = data.qfrc_passive.copy()
    restraints = [r for r in ex.info.restraints if r.coordinate == coordinate]
    assert restraints, f"the demo arm restrains {coordinate}"
    q = c.from_qpos(data.qpos[model.joint(c.joint).qposadr[0]])
    assert q == pytest.approx(value, abs=1e-12)
    expected = sum(limit_force(float(q), speed, *r.parameters) for r in restraints) / c.slope
    assert abs(expected) > 1e-6
    added = with_callback - without
    assert added[dof] == pytest.approx(expected, rel=1e-9, abs=1e-12)
    others = np.delete(added, dof)
    np.testing.assert_allclose(others, 0.0, rtol=0, atol=1e-12)
