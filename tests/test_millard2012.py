"""upexdyn_mj.runtime.millard2012 against OpenSim 4.6's Millard2012EquilibriumMuscle, on the MoBL-ARMS 4.1 muscles.

For random states (pose and speeds, activation, excitation, fibre length around optimal), OpenSim's
state derivatives and tendon force must equal ours; ``equilibrium_fiber_length`` must give the fibre
length of OpenSim's ``equilibrateMuscles``. The file's muscles are damped (fiber_damping 0.1); a copy
with fiber_damping 0 tests the undamped ("classic Hill") branch and its load-time curve changes.
"""

from __future__ import annotations

import re

import numpy as np
import pytest
from conftest import MS41, realize_muscle_state
from lxml import etree

from converters.osim.reader import read_osim
from upexdyn_mj.runtime import millard2012 as mm
from upexdyn_mj.runtime.millard_curves import curve_value_derivative
from upexdyn_mj.runtime.millard_packing import pack_muscle

MS41_CMC = MS41 / "MOBL_ARMS_module6_7_CMC.osim"
ELASTIC = ("DELT1", "BIClong", "TRIlat", "ECRL", "FDPI", "SUPSP")
RIGID = "PECM1"  # ignore_tendon_compliance in this file
RTOL = 1e-8


def _load(osim, path):
    level = osim.Logger.getLevelString()
    osim.Logger.setLevelString("warn")  # the undamped copy logs every load-time curve change
    try:
        model = osim.Model(str(path))
        state = model.initSystem()
    finally:
        osim.Logger.setLevelString(level)
    ours = {m.name: pack_muscle(m) for m in read_osim(path).muscles}
    return osim, model, state, ours, path


@pytest.fixture(scope="module", params=["damped", "undamped"])
def ms41(request, release_dir, tmp_path_factory):
    osim = pytest.importorskip("opensim")
    if not MS41_CMC.is_file():
        pytest.skip(f"{MS41_CMC} not found")
    path = MS41_CMC
    if request.param == "undamped":
        path = tmp_path_factory.mktemp("undamped") / MS41_CMC.name
        # the file leaves fiber_damping out (OpenSim's default 0.1): add 0 to every Millard muscle
        text, n = re.subn(
            r'(<Millard2012EquilibriumMuscle name="[^"]*">)',
            r"\1<fiber_damping>0</fiber_damping>",
            MS41_CMC.read_text(),
        )
        assert n == 50
        path.write_text(text)
    return _load(osim, path)


def _random_pose(osim, model, state, rng):
    for coordinate in model.getCoordinateSet():
        if coordinate.getLocked(state):
            continue
        lo, hi = coordinate.getRangeMin(), coordinate.getRangeMax()
        coordinate.setValue(state, float(rng.uniform(lo, hi)), False)
        coordinate.setSpeedValue(state, float(rng.uniform(-2.0, 2.0)))


def _only(osim, model, state, name):
    """The muscle ``name``, every other one disabled: their (random, earlier) states could make OpenSim throw."""
    for m in model.getMuscles():
        m.setAppliesForce(state, m.getName() == name)
    return osim.Millard2012EquilibriumMuscle.safeDownCast(model.getMuscles().get(name))


def test_load_time_adjustments_equal_opensims(ms41):
    osim, model, state, ours, _ = ms41
    for name in ELASTIC + (RIGID,):
        m = osim.Millard2012EquilibriumMuscle.safeDownCast(model.getMuscles().get(name))
        p = ours[name][0]
        assert p[mm.BETA] == m.getFiberDamping()
        assert p[mm.DAMPED] == float(m.getUseFiberDamping())
        assert p[mm.AMIN] == m.getMinimumActivation()
        assert p[mm.LMIN] == pytest.approx(m.getMinimumFiberLength(), rel=1e-14)
        pen = m.getPennationModel()
        assert p[mm.PEN_LMIN] == pytest.approx(pen.getMinimumFiberLength(), rel=1e-14, abs=1e-300)
        assert p[mm.HEIGHT] == pytest.approx(pen.getParallelogramHeight(), rel=1e-14, abs=1e-300)
        afl, fv = m.getActiveForceLengthCurve(), m.getForceVelocityCurve()
        x = np.linspace(-0.2, 2.2, 61)
        for packed, curve in (
            (ours[name][1], afl),
            (ours[name][2], fv),
            (ours[name][4], m.getFiberForceLengthCurve()),
            (ours[name][5], m.getTendonForceLengthCurve()),
        ):
            got = np.array([curve_value_derivative(packed, float(t)) for t in x])
            ref = np.array([(curve.calcValue(float(t)), curve.calcDerivative(float(t), 1)) for t in x])
            np.testing.assert_allclose(got, ref, rtol=0, atol=1e-9)
        # the inverse force-velocity curve (a private member of the muscle): OpenSim's own class
        v = m.getForceVelocityCurve()
        near_c, near_e = v.getConcentricSlopeNearVmax(), v.getEccentricSlopeNearVmax()
        ref_inv = osim.ForceVelocityInverseCurve(
            0.5 * near_c,
            near_c,
            v.getIsometricSlope(),
            0.5 * near_e,
            near_e,
            v.getMaxEccentricVelocityForceMultiplier(),
            v.getConcentricCurviness(),
            v.getEccentricCurviness(),
        )
        got = np.array([curve_value_derivative(ours[name][3], float(t)) for t in x])
        ref = np.array([(ref_inv.calcValue(float(t)), ref_inv.calcDerivative(float(t), 1)) for t in x])
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-9)


@pytest.mark.parametrize("name", ELASTIC)
def test_derivatives_and_tendon_force_equal_opensims(ms41, name):
    osim, model, state, ours, _ = ms41
    muscle = _only(osim, model, state, name)
    p, afl, fv, fvi, fpe, tfl = ours[name]
    rng = np.random.default_rng(7)
    worst = np.zeros(3)
    for k in range(30):
        if k % 10 == 0:
            _random_pose(osim, model, state, rng)
        activation = rng.uniform(0.0, 1.0) if k % 7 else 0.001
        excitation = rng.uniform(-0.1, 1.1)
        fiber = muscle.getOptimalFiberLength() * rng.uniform(0.3, 1.5)
        if k % 5 == 4:  # at or below the minimum fibre length: OpenSim clamps it
            fiber = p[mm.LMIN] * (1.0 if k % 10 == 4 else rng.uniform(0.5, 1.0))
        realize_muscle_state(osim, model, state, muscle, activation, fiber, excitation)
        length, speed = muscle.getLength(state), muscle.getLengtheningSpeed(state)
        adot = mm.activation_derivative(p, excitation, activation)
        v, force, fiber_force, phi, status = mm.fiber_velocity_and_force(
            p, afl, fv, fvi, fpe, tfl, length, speed, activation, fiber
        )
        assert muscle.getExcitation(state) == excitation  # OpenSim clamps neither excitation (nor here)
        try:
            ref_v = muscle.getStateVariableDerivativeValue(state, "fiber_length")
        except RuntimeError:
            assert status == mm.FAILED
            continue
        ref = np.array(
            [
                muscle.getStateVariableDerivativeValue(state, "activation"),
                ref_v,
                muscle.getTendonForce(state),
                muscle.getFiberForce(state),
            ]
        )
        assert muscle.getActivationDerivative(state) == ref[0]
        got = np.array([adot, v, force, fiber_force])
        np.testing.assert_allclose(got, ref, rtol=RTOL, atol=1e-12)
        assert phi == pytest.approx(muscle.getPennationAngle(state), rel=1e-14, abs=1e-300)
        worst = np.maximum(worst, np.abs(got[:3] - ref[:3]) / np.maximum(np.abs(ref[:3]), 1e-300))
    print(name, "max relative error (adot, v, F_t):", worst)


def test_rigid_tendon_force_equals_opensims(ms41):
    osim, model, state, ours, _ = ms41
    muscle = _only(osim, model, state, RIGID)
    assert muscle.get_ignore_tendon_compliance()
    p, afl, fv, fvi, fpe, tfl = ours[RIGID]
    rng = np.random.default_rng(11)
    for k in range(20):
        if k % 4 == 0:
            _random_pose(osim, model, state, rng)
        activation, excitation = rng.uniform(0.0, 1.0), rng.uniform(0.0, 1.0)
        realize_muscle_state(osim, model, state, muscle, activation, None, excitation)
        force, fiber, v, status = mm.rigid_tendon_force(
            p, afl, fv, fpe, muscle.getLength(state), muscle.getLengtheningSpeed(state), activation
        )
        np.testing.assert_allclose(
            [force, fiber, v],
            [muscle.getTendonForce(state), muscle.getFiberLength(state), muscle.getFiberVelocity(state)],
            rtol=RTOL,
            atol=1e-12,
        )
        assert mm.activation_derivative(p, excitation, activation) == pytest.approx(
            muscle.getStateVariableDerivativeValue(state, "activation"), rel=1e-14
        )


@pytest.mark.parametrize("name", ELASTIC)
def test_equilibrium_fiber_length_equals_opensims(ms41, name):
    osim, model, state, ours, _ = ms41
    muscle = _only(osim, model, state, name)
    p, afl, fv, fvi, fpe, tfl = ours[name]
    rng = np.random.default_rng(5)
    worst, n_failed = 0.0, 0
    for k in range(9):
        if k % 3 == 0:
            _random_pose(osim, model, state, rng)
        activation = (0.001, 0.3, 1.0)[k % 3]
        muscle.setStateVariableValue(state, "activation", activation)
        state.invalidateAll(osim.Stage(osim.Stage.Position))
        model.realizeVelocity(state)
        fiber, force, _, status = mm.equilibrium_fiber_length(
            p, afl, fv, fpe, tfl, activation, muscle.getLength(state), muscle.getLengtheningSpeed(state)
        )
        try:
            muscle.computeEquilibrium(state)  # what Model::equilibrateMuscles calls, for this muscle only
        except RuntimeError as error:
            assert status == mm.FAILED, f"{error}\nours: {fiber}, {status}"
            n_failed += 1
            continue
        assert status != mm.FAILED
        assert fiber == pytest.approx(muscle.getFiberLength(state), rel=0, abs=1e-9)
        worst = max(worst, abs(fiber - muscle.getFiberLength(state)))
    print(name, "max |fibre length error| [m]:", worst, "both failed:", n_failed)


@pytest.fixture(scope="module")
def short_tendons(ms41, tmp_path_factory):
    """A copy whose tendons are slack at the default pose when the fibre is at its minimum length."""
    osim, _, _, ours, path = ms41
    model = osim.Model(str(path))
    state = model.initSystem()  # the default pose
    model.realizePosition(state)
    tree = etree.parse(str(path))
    for el in tree.getroot().iter("Millard2012EquilibriumMuscle"):
        name = el.get("name")
        if name in ELASTIC:
            length = model.getMuscles().get(name).getLength(state)
            p = ours[name][0]
            along = p[mm.LMIN] * np.cos(mm.pennation_angle(p, p[mm.LMIN]))
            el.find("tendon_slack_length").text = repr(float(length - 0.8 * along))
    copy = tmp_path_factory.mktemp("short") / path.name
    tree.write(str(copy))
    return _load(osim, copy)


@pytest.mark.parametrize("name", ELASTIC)
def test_fiber_at_minimum_length_is_clamped_as_in_opensim(short_tendons, name):
    osim, model, state, ours, _ = short_tendons
    muscle = _only(osim, model, state, name)
    p, afl, fv, fvi, fpe, tfl = ours[name]
    for fiber in (p[mm.LMIN], 0.7 * p[mm.LMIN], 1.02 * p[mm.LMIN]):
        for activation in (0.005, 0.5):
            realize_muscle_state(osim, model, state, muscle, activation, fiber, 0.2)
            v, force, fiber_force, _, status = mm.fiber_velocity_and_force(
                p, afl, fv, fvi, fpe, tfl, muscle.getLength(state), muscle.getLengtheningSpeed(state), activation, fiber
            )
            assert status == (mm.CLAMPED if fiber <= p[mm.LMIN] else mm.OK)
            np.testing.assert_allclose(
                [v, force, fiber_force],
                [
                    muscle.getStateVariableDerivativeValue(state, "fiber_length"),
                    muscle.getTendonForce(state),
                    muscle.getFiberForce(state),
                ],
                rtol=RTOL,
                atol=1e-12,
            )
        assert muscle.getFiberLength(state) == max(fiber, p[mm.LMIN])
    # equilibrium with a slack tendon: the fibre ends at its lower bound (converged when the damped
    # model's zero active-force-length minimum makes the error vanish there, else OpenSim warns)
    model.realizeVelocity(state)
    muscle.computeEquilibrium(state)
    lce, force, _, status = mm.equilibrium_fiber_length(p, afl, fv, fpe, tfl, 0.5, muscle.getLength(state))
    assert lce == muscle.getFiberLength(state) == p[mm.LMIN]
    assert status == (mm.OK if p[mm.DAMPED] else mm.CLAMPED)
