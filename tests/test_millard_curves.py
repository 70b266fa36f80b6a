"""upexdyn_mj.runtime.millard_curves against OpenSim 4.6's own Millard2012 curve objects."""

from __future__ import annotations

import inspect
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from conftest import MS41

from upexdyn_mj.runtime import millard_curves as mc

ATOL = 1e-9
MS41_CMC = MS41 / "MOBL_ARMS_module6_7_CMC.osim"

# Builder name -> OpenSim class, and property names in builder-argument order.
CURVES = {
    "active_force_length": (
        "ActiveForceLengthCurve",
        [
            "min_norm_active_fiber_length",
            "transition_norm_fiber_length",
            "max_norm_active_fiber_length",
            "shallow_ascending_slope",
            "minimum_value",
        ],
    ),
    "force_velocity": (
        "ForceVelocityCurve",
        [
            "concentric_slope_at_vmax",
            "concentric_slope_near_vmax",
            "isometric_slope",
            "eccentric_slope_at_vmax",
            "eccentric_slope_near_vmax",
            "max_eccentric_velocity_force_multiplier",
            "concentric_curviness",
            "eccentric_curviness",
        ],
    ),
    "fiber_force_length": (
        "FiberForceLengthCurve",
        [
            "strain_at_zero_force",
            "strain_at_one_norm_force",
            "stiffness_at_low_force",
            "stiffness_at_one_norm_force",
            "curviness",
        ],
    ),
    "tendon_force_length": (
        "TendonForceLengthCurve",
        ["strain_at_one_norm_force", "stiffness_at_one_norm_force", "norm_force_at_toe_end", "curviness"],
    ),
}

# Non-default parameter sets (keyword arguments of the builders).
CASES = [
    ("active_force_length", {}),
    (
        "active_force_length",
        dict(
            min_norm_active_fiber_length=0.5,
            transition_norm_fiber_length=0.75,
            max_norm_active_fiber_length=1.6,
            shallow_ascending_slope=0.5,
            minimum_value=0.0,
        ),
    ),
    (
        "active_force_length",
        dict(
            min_norm_active_fiber_length=0.4,
            transition_norm_fiber_length=0.7,
            max_norm_active_fiber_length=2.0,
            shallow_ascending_slope=0.9,
            minimum_value=0.2,
        ),
    ),
    (
        "active_force_length",
        dict(
            min_norm_active_fiber_length=0.45,
            transition_norm_fiber_length=0.8,
            max_norm_active_fiber_length=1.7,
            shallow_ascending_slope=0.2,
            minimum_value=0.05,
        ),
    ),
    ("force_velocity", {}),
    (
        "force_velocity",
        dict(
            concentric_slope_at_vmax=0.05,
            concentric_slope_near_vmax=0.3,
            isometric_slope=4.0,
            eccentric_slope_at_vmax=0.02,
            eccentric_slope_near_vmax=0.2,
            max_eccentric_velocity_force_multiplier=1.6,
            concentric_curviness=0.5,
            eccentric_curviness=0.7,
        ),
    ),
    (
        "force_velocity",
        dict(
            concentric_slope_at_vmax=0.0,
            concentric_slope_near_vmax=0.15,
            isometric_slope=6.0,
            eccentric_slope_at_vmax=0.0,
            eccentric_slope_near_vmax=0.1,
            max_eccentric_velocity_force_multiplier=1.8,
            concentric_curviness=0.9,
            eccentric_curviness=0.3,
        ),
    ),
    (
        "force_velocity",
        dict(
            concentric_slope_at_vmax=0.1,
            concentric_slope_near_vmax=0.5,
            isometric_slope=3.0,
            eccentric_slope_at_vmax=0.05,
            eccentric_slope_near_vmax=0.3,
            max_eccentric_velocity_force_multiplier=1.5,
            concentric_curviness=0.2,
            eccentric_curviness=0.5,
        ),
    ),
    ("fiber_force_length", {}),
    ("fiber_force_length", dict(strain_at_zero_force=0.0, strain_at_one_norm_force=0.5)),
    (
        "fiber_force_length",
        dict(
            strain_at_zero_force=0.1,
            strain_at_one_norm_force=0.6,
            stiffness_at_low_force=0.2,
            stiffness_at_one_norm_force=4.0,
            curviness=0.5,
        ),
    ),
    (
        "fiber_force_length",
        dict(
            strain_at_zero_force=-0.05,
            strain_at_one_norm_force=0.8,
            stiffness_at_low_force=0.1,
            stiffness_at_one_norm_force=3.0,
            curviness=0.9,
        ),
    ),
    ("tendon_force_length", {}),
    ("tendon_force_length", dict(strain_at_one_norm_force=0.04)),
    (
        "tendon_force_length",
        dict(strain_at_one_norm_force=0.06, stiffness_at_one_norm_force=30.0, norm_force_at_toe_end=0.5, curviness=0.7),
    ),
    (
        "tendon_force_length",
        dict(strain_at_one_norm_force=0.1, stiffness_at_one_norm_force=15.0, norm_force_at_toe_end=0.8, curviness=0.2),
    ),
]


def _opensim_curve(osim, kind: str, params: dict[str, float | None]):
    """The OpenSim curve object with the given properties (missing = OpenSim's default).

    Built through the full constructors: the ``set_<property>`` mutators do not rebuild
    the curve in OpenSim 4.6 (only the constructors and the class's own setters do).
    """
    cls, names = CURVES[kind]
    default = getattr(osim, cls)()
    values = []
    for name in names:
        value = params.get(name)
        if value is None:
            prop = default.getPropertyByName(name)
            value = getattr(default, f"get_{name}")() if prop.size() else None
        values.append(value)
    if None in values:  # optional properties left empty: OpenSim computes them
        given = [v for v in values if v is not None]
        if kind == "fiber_force_length":
            default.setCurveStrains(*given)
            return default
        return getattr(osim, cls)(*given)
    return getattr(osim, cls)(*values)


def _queries(curve: mc.QuinticCurve) -> np.ndarray:
    """~200 points inside and beyond both ends, on every segment joint and at the ends."""
    w = curve.x1 - curve.x0
    x = np.linspace(curve.x0 - 0.3 * w, curve.x1 + 0.3 * w, 181)
    joints = curve.points[:, 0, 0]
    ends = [curve.x0, curve.x1, curve.x0 - 1e-12, curve.x0 + 1e-12, curve.x1 - 1e-12, curve.x1 + 1e-12]
    return np.sort(np.concatenate([x, joints, ends]))


def _compare(osim, kind: str, params: dict[str, float | None]) -> tuple[float, float]:
    curve = getattr(mc, kind)(**params)
    ref = _opensim_curve(osim, kind, params)
    x = _queries(curve)
    rv = np.array([ref.calcValue(float(t)) for t in x])
    rd = np.array([ref.calcDerivative(float(t), 1) for t in x])
    dv = float(np.max(np.abs(curve.value(x) - rv)))
    dd = float(np.max(np.abs(curve.derivative(x) - rd)))
    assert dv < ATOL and dd < ATOL, f"{kind} {params}: max |dvalue| {dv:.2e}, max |dderivative| {dd:.2e}"
    # The compiled evaluator gives the same as the numpy one.
    packed = curve.packed()
    assert packed.dtype == np.float64 and packed.shape == (mc.HEADER + 12 * curve.n_segments,)
    nb = np.array([mc.curve_value_derivative(packed, float(t)) for t in x])
    np.testing.assert_allclose(nb[:, 0], curve.value(x), rtol=0, atol=1e-10)
    np.testing.assert_allclose(nb[:, 1], curve.derivative(x), rtol=0, atol=1e-10)
    np.testing.assert_allclose(nb[:, 0], rv, rtol=0, atol=ATOL)
    np.testing.assert_allclose(nb[:, 1], rd, rtol=0, atol=ATOL)
    return dv, dd


@pytest.mark.parametrize(("kind", "params"), CASES, ids=[f"{k}-{i % 4}" for i, (k, _) in enumerate(CASES)])
def test_against_opensim(osim, kind: str, params: dict[str, float | None]) -> None:
    _compare(osim, kind, params)


def _ms41_parameter_sets(kind: str) -> list[dict[str, float | None]]:
    cls, names = CURVES[kind]
    sets = []
    for el in ET.parse(MS41_CMC).getroot().iter(cls):
        params = {}
        for name in names:
            text = el.findtext(name)
            if text is not None and text.strip():  # absent or empty: the builder's default applies
                params[name] = float(text)
        if params not in sets:
            sets.append(params)
    return sets


@pytest.mark.requires_release
@pytest.mark.parametrize("kind", list(CURVES))
def test_against_opensim_ms41_parameters(osim, kind: str) -> None:
    """The parameter values the MoBL-ARMS 4.1 Millard-Schutte model actually uses."""
    if not MS41_CMC.is_file():
        pytest.skip(f"{MS41_CMC} not found")
    sets = _ms41_parameter_sets(kind)
    assert sets, f"no {CURVES[kind][0]} in {MS41_CMC.name}"
    for params in sets:
        _compare(osim, kind, params)


@pytest.mark.parametrize("kind", list(CURVES))
def test_defaults_match_opensim(osim, kind: str) -> None:
    """Builder defaults are OpenSim 4.6's property defaults (None = optional property left empty)."""
    cls, names = CURVES[kind]
    c = getattr(osim, cls)()
    sig = inspect.signature(getattr(mc, kind))
    for name in names:
        prop = c.getPropertyByName(name)
        default = sig.parameters[name].default
        if prop.size() == 0:
            assert default is None, name
        else:
            assert default == getattr(c, f"get_{name}")(), name


def test_second_derivative_inside(osim) -> None:
    """order=2 agrees with OpenSim's calcDerivative(x, 2) inside the Bezier part."""
    for kind, params in CASES:
        curve = getattr(mc, kind)(**params)
        ref = _opensim_curve(osim, kind, params)
        x = np.linspace(curve.x0, curve.x1, 50)
        r2 = np.array([ref.calcDerivative(float(t), 2) for t in x])
        np.testing.assert_allclose(curve.derivative(x, 2), r2, rtol=1e-7, atol=1e-6)


def test_optional_all_or_none() -> None:
    with pytest.raises(ValueError):
        mc.fiber_force_length(stiffness_at_low_force=0.2)
    with pytest.raises(ValueError):
        mc.tendon_force_length(curviness=0.5)


def test_scalar_and_shape() -> None:
    curve = mc.active_force_length()
    assert isinstance(curve.value(1.0), float)
    assert curve.value(1.0) == pytest.approx(1.0, abs=1e-12)
    assert curve.value(np.ones((2, 3))).shape == (2, 3)
