"""upexdyn_mj.runtime.schutte1993 against OpenSim 4.6's Schutte1993Muscle_Deprecated, on the 2014 tutorial muscles.

For random states (muscle-tendon length from random poses, activation,
excitation, fibre length around optimal), OpenSim's state derivatives and
tendon force must equal ours; ``isometric`` must give OpenSim's equilibrium.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import realize_muscle_state

from converters.functions import CubicSpline
from upexdyn_mj.runtime import schutte1993

MUSCLES = ("BIClong", "TRIlat", "DELT1", "ECRL", "FDPI", "SUP")


def _spline(osim, muscle, name: str) -> CubicSpline:
    spline = osim.SimmSpline.safeDownCast(muscle.getPropertyByName(name).getValueAsObject())
    n = spline.getSize()
    return CubicSpline(tuple(spline.getX(i) for i in range(n)), tuple(spline.getY(i) for i in range(n)))


@pytest.fixture(scope="module")
def tutorial_model(tutorial33_dir):
    osim = pytest.importorskip("opensim")
    path = tutorial33_dir / "ModelFiles" / "MoBL_ARMS_module6_7_CMC.osim"
    model = osim.Model(str(path))
    state = model.initSystem()
    return osim, model, state


def _packed(osim, muscle):
    # full precision: Property.toString() rounds to 6 digits
    values = {
        name: osim.PropertyHelper.getValueDouble(muscle.getPropertyByName(name)) for name in schutte1993.PARAMETERS
    }
    passive = muscle.getPropertyByName("passive_force_length_curve")
    packed_passive = (
        schutte1993.NO_SPLINE
        if passive.getValueIsDefault()
        else schutte1993.pack_spline(_spline(osim, muscle, "passive_force_length_curve"))
    )
    return (
        schutte1993.pack_parameters(values),
        schutte1993.pack_spline(_spline(osim, muscle, "tendon_force_length_curve")),
        schutte1993.pack_spline(_spline(osim, muscle, "active_force_length_curve")),
        packed_passive,
    )


@pytest.mark.parametrize("name", MUSCLES)
def test_state_derivatives_and_tendon_force_equal_opensims(tutorial_model, name):
    osim, model, state = tutorial_model
    muscle = model.getMuscles().get(name)
    assert muscle.getConcreteClassName() == "Schutte1993Muscle_Deprecated"
    p, tendon, active, passive = _packed(osim, muscle)
    rng = np.random.default_rng(3)
    for _ in range(40):
        activation, excitation = rng.uniform(0.01, 1.0, 2)
        fiber = muscle.getOptimalFiberLength() * rng.uniform(0.6, 1.4)
        realize_muscle_state(osim, model, state, muscle, activation, fiber, excitation)
        ours = schutte1993.derivatives(
            p,
            tendon,
            active,
            passive,
            muscle.getLength(state),
            muscle.getLengtheningSpeed(state),
            excitation,
            activation,
            fiber,
        )
        reference = (
            muscle.getStateVariableDerivativeValue(state, "activation"),
            muscle.getStateVariableDerivativeValue(state, "fiber_length"),
            muscle.getTendonForce(state),
        )
        np.testing.assert_allclose(ours[:3], reference, rtol=1e-7, atol=1e-9)


@pytest.mark.parametrize("name", MUSCLES)
def test_isometric_fibre_length_equals_opensims_equilibrium(tutorial_model, name):
    osim, model, state = tutorial_model
    muscle = model.getMuscles().get(name)
    p, tendon, active, passive = _packed(osim, muscle)
    for activation in (0.01, 0.5, 1.0):
        muscle.setStateVariableValue(state, "activation", activation)
        state.invalidateAll(osim.Stage(osim.Stage.Velocity))  # see above: else a cached activation is used
        model.realizeVelocity(state)
        model.equilibrateMuscles(state)
        fiber, force = schutte1993.isometric(p, tendon, active, passive, muscle.getLength(state), activation)
        assert fiber == pytest.approx(muscle.getFiberLength(state), rel=0, abs=1e-9)
        model.realizeDynamics(state)
        # measured within 1.2e-11 N over these muscles: both solve the same equilibrium to round-off
        assert force == pytest.approx(muscle.getTendonForce(state), rel=0, abs=1e-8)


def _spline_value_reference(packed: np.ndarray, x: float) -> float:
    """The SimmSpline value as ``spline_value`` computed it with ``np.searchsorted`` (side left)."""
    n = int(packed[0])
    xs, ys, b, c, d = (packed[1 + k * n : 1 + (k + 1) * n] for k in range(5))
    if x < xs[0]:
        return ys[0] + (x - xs[0]) * b[0]
    if x > xs[n - 1]:
        return ys[n - 1] + (x - xs[n - 1]) * b[n - 1]
    k = min(max(int(np.searchsorted(xs, x)) - 1, 0), n - 2)
    dx = x - xs[k]
    return ys[k] + dx * (b[k] + dx * (c[k] + dx * d[k]))


def test_spline_value_picks_the_knot_interval_of_numpys_searchsorted_bit_for_bit():
    # the active force-length knots of the tutorial's Schutte muscles (SimmSpline), unevenly spaced
    knots = (
        -5.0,
        0.0,
        0.401,
        0.402,
        0.4035,
        0.52725,
        0.62875,
        0.71875,
        0.86125,
        1.045,
        1.2175,
        1.43875,
        1.61875,
        1.62,
        1.621,
        2.2,
        5.0,
    )
    values = (0.0, 0.0, 0.0, 0.0, 0.5328, 0.7272, 0.8165, 0.9615, 1.0, 0.9255, 0.7377, 0.6054, 0.5, 0.0, 0.0, 0.0, 0.0)
    packed = schutte1993.pack_spline(CubicSpline(knots, values))
    rng = np.random.default_rng(5)
    points = [*knots, *np.nextafter(knots, -np.inf), *np.nextafter(knots, np.inf), *rng.uniform(-6.0, 6.0, 400)]
    ours = [schutte1993.spline_value(packed, float(x)) for x in points]
    np.testing.assert_array_equal(ours, [_spline_value_reference(packed, float(x)) for x in points])
    assert np.isnan(schutte1993.spline_value(packed, float("nan")))
