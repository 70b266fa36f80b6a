"""converters.functions against OpenSim 4.6's own Function implementations."""

from __future__ import annotations

import numpy as np
import pytest

from converters.functions import (
    Constant,
    CubicSpline,
    Linear,
    Multiplier,
    PiecewiseLinear,
    Polynomial,
    linear_coefficients,
)

ATOL = 1e-12


def _knots(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Unevenly spaced knots with a non-trivial shape (seeded)."""
    rng = np.random.default_rng(100 + n)
    x = np.cumsum(rng.uniform(0.2, 1.0, n)) - 1.0
    y = np.sin(1.7 * x) + 0.3 * rng.standard_normal(n)
    return x, y


def _queries(x: np.ndarray) -> np.ndarray:
    """Inside the knots, on every knot, and beyond both ends (extrapolation)."""
    span = x[-1] - x[0]
    inside = np.linspace(x[0], x[-1], 41)
    outside = np.array([x[0] - span, x[0] - 0.1 * span, x[-1] + 0.1 * span, x[-1] + span])
    return np.concatenate([inside, x, outside])


def _opensim_eval(function, xq: np.ndarray, osim) -> tuple[np.ndarray, np.ndarray]:
    order = osim.StdVectorInt([0])
    values = np.array([function.calcValue(osim.Vector(1, float(v))) for v in xq])
    derivs = np.array([function.calcDerivative(order, osim.Vector(1, float(v))) for v in xq])
    return values, derivs


@pytest.mark.parametrize("n", [2, 3, 5, 7])
@pytest.mark.parametrize("kind", ["SimmSpline", "NaturalCubicSpline"])
def test_cubic_spline_value_and_derivative_match_opensim_inside_and_beyond_knots_within_1e_12(osim, kind, n):
    x, y = _knots(n)
    # OpenSim 4.6 registers NaturalCubicSpline as a renamed SimmSpline (checked below), and the
    # python bindings only expose SimmSpline, so both kinds are compared with SimmSpline.
    reference = osim.SimmSpline()
    for xi, yi in zip(x, y, strict=True):
        reference.addPoint(float(xi), float(yi))
    ours = CubicSpline(tuple(x), tuple(y), kind=kind)
    xq = _queries(x)
    values, derivs = _opensim_eval(reference, xq, osim)
    np.testing.assert_allclose(ours.value(xq), values, rtol=0, atol=ATOL)
    np.testing.assert_allclose(ours.derivative(xq), derivs, rtol=0, atol=ATOL)


def test_opensim_reads_natural_cubic_spline_as_simm_spline(osim):
    made = osim.OpenSimObject.newInstanceOfType("NaturalCubicSpline")
    assert made is not None
    assert made.getConcreteClassName() == "SimmSpline"


@pytest.mark.parametrize("n", [2, 3, 5, 7])
def test_piecewise_linear_value_and_derivative_match_opensim_within_1e_12(osim, n):
    x, y = _knots(n)
    reference = osim.PiecewiseLinearFunction()
    for xi, yi in zip(x, y, strict=True):
        reference.addPoint(float(xi), float(yi))
    ours = PiecewiseLinear(tuple(x), tuple(y))
    # Derivatives exactly on a knot are one-sided by convention; compare away from knots.
    xq = _queries(x)
    values, derivs = _opensim_eval(reference, xq, osim)
    np.testing.assert_allclose(ours.value(xq), values, rtol=0, atol=ATOL)
    off_knot = ~np.isin(xq, x)
    np.testing.assert_allclose(ours.derivative(xq)[off_knot], derivs[off_knot], rtol=0, atol=ATOL)


@pytest.mark.parametrize("slope,intercept", [(2.0, 1.0), (-0.75, 0.0), (0.0, -3.5)])
def test_linear_function_matches_opensim_linear_function_within_1e_12(osim, slope, intercept):
    reference = osim.LinearFunction(slope, intercept)
    ours = Linear(slope, intercept)
    xq = np.linspace(-5.0, 5.0, 23)
    values, derivs = _opensim_eval(reference, xq, osim)
    np.testing.assert_allclose(ours.value(xq), values, rtol=0, atol=ATOL)
    np.testing.assert_allclose(ours.derivative(xq), derivs, rtol=0, atol=ATOL)


def test_constant_has_its_value_everywhere_and_zero_derivative():
    xq = np.array([-10.0, 0.0, 3.3])
    np.testing.assert_array_equal(Constant(1.25).value(xq), [1.25] * 3)
    np.testing.assert_array_equal(Constant(1.25).derivative(xq), [0.0] * 3)


def test_polynomial_uses_highest_degree_first_and_differentiates_exactly():
    p = Polynomial((2.0, -3.0, 0.5))  # 2x^2 - 3x + 0.5
    xq = np.array([-1.0, 0.0, 2.0])
    np.testing.assert_allclose(p.value(xq), 2 * xq**2 - 3 * xq + 0.5, rtol=0, atol=ATOL)
    np.testing.assert_allclose(p.derivative(xq), 4 * xq - 3, rtol=0, atol=ATOL)


def test_multiplier_scales_value_and_derivative_of_its_inner_spline():
    x, y = _knots(5)
    inner = CubicSpline(tuple(x), tuple(y))
    m = Multiplier(inner, -2.5)
    xq = _queries(x)
    np.testing.assert_allclose(m.value(xq), -2.5 * inner.value(xq), rtol=0, atol=ATOL)
    np.testing.assert_allclose(m.derivative(xq), -2.5 * inner.derivative(xq), rtol=0, atol=ATOL)


def test_spline_derivative_agrees_with_central_differences_within_1e_6():
    x, y = _knots(7)
    s = CubicSpline(tuple(x), tuple(y))
    xq = np.linspace(x[0] + 1e-3, x[-1] - 1e-3, 50)
    h = 1e-6
    np.testing.assert_allclose(s.derivative(xq), (s.value(xq + h) - s.value(xq - h)) / (2 * h), rtol=0, atol=1e-6)


def test_spline_with_fewer_than_two_knots_is_rejected():
    with pytest.raises(ValueError, match="at least 2 knots"):
        CubicSpline((0.0,), (1.0,))


def test_linear_coefficients_recognise_a_spline_through_collinear_knots_and_reject_a_curved_one():
    x = (0.0, 0.5, 1.0, 2.0)
    s = CubicSpline(x, tuple(3.0 * np.asarray(x) - 1.0))
    slope, intercept = linear_coefficients(s, 0.0, 2.0)
    assert slope == pytest.approx(3.0, abs=1e-10)
    assert intercept == pytest.approx(-1.0, abs=1e-10)
    xs, ys = _knots(5)
    assert linear_coefficients(CubicSpline(tuple(xs), tuple(ys)), xs[0], xs[-1]) is None
