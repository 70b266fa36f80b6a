"""converters.osim.muscles: muscle parameters, checked against the files and against OpenSim 4.6."""

from __future__ import annotations

import re
from dataclasses import fields
from pathlib import Path

import numpy as np
import pytest
from conftest import DEMO_OSIM

from converters.errors import ParseError
from converters.mjcf.writer import write_mjcf
from converters.muscles import MillardCurves, Muscle, SchutteCurves
from converters.osim import read_osim

CMC = "MOBL_ARMS_module6_7_CMC.osim"
TUTORIAL_CMC = "ModelFiles/MoBL_ARMS_module6_7_CMC.osim"
TUTORIAL_MODULE3 = "ModelFiles/MoBL_ARMS_module3_samemuscles.osim"
_COMMON = (
    "max_isometric_force",
    "optimal_fiber_length",
    "tendon_slack_length",
    "pennation_angle_at_optimal",
    "max_contraction_velocity",
    "ignore_tendon_compliance",
    "ignore_activation_dynamics",
    "min_control",
    "max_control",
)
_MILLARD = (
    "default_activation",
    "minimum_activation",
    "activation_time_constant",
    "deactivation_time_constant",
    "fiber_damping",
    "default_fiber_length",
    "maximum_pennation_angle",
)
_SCHUTTE = ("time_scale", "activation1", "activation2", "damping")


@pytest.fixture(scope="module")
def ms41_model(ms41_dir: Path):
    return read_osim(ms41_dir / CMC)


@pytest.fixture(scope="module")
def schutte_model(tutorial33_dir: Path):
    return read_osim(tutorial33_dir / TUTORIAL_CMC)


def test_counts(ms41_model, schutte_model, tutorial33_dir: Path):
    assert len(ms41_model.muscles) == 50
    assert {m.kind for m in ms41_model.muscles} == {"Millard2012EquilibriumMuscle"}
    assert len(schutte_model.muscles) == 50
    assert {m.kind for m in schutte_model.muscles} == {"Schutte1993Muscle_Deprecated"}
    assert len(read_osim(tutorial33_dir / TUTORIAL_MODULE3).muscles) == 47
    # muscles read here leave ``unconverted``; each one has its path
    for model in (ms41_model, schutte_model):
        assert not model.unconverted
        assert [m.name for m in model.muscles] == [p.name for p in model.paths]


def test_ligaments_stay_raw(release_dir: Path):
    model = read_osim(release_dir / "Model" / "4.1" / "MOBL_ARMS_41.osim")
    assert len(model.muscles) == 50
    assert [r.kind for r in model.unconverted] == ["Ligament"] * 4


def test_defaults_recorded(ms41_model, schutte_model):
    delt1 = ms41_model.muscle("DELT1")
    assert delt1.activation_time_constant == 0.01 and delt1.deactivation_time_constant == 0.04
    assert delt1.fiber_damping == 0.1
    assert delt1.curves.force_velocity.concentric_curviness == 0.6
    assert delt1.curves.force_velocity.eccentric_curviness == 0.9
    assert {"activation_time_constant", "fiber_damping", "ForceVelocityCurve.eccentric_curviness"} <= set(
        delt1.defaulted
    )
    assert "max_isometric_force" not in delt1.defaulted
    defaulted = {m.name for m in schutte_model.muscles if "time_scale" in m.defaulted}
    assert len(defaulted) == 2
    for m in schutte_model.muscles:
        assert m.default_activation is None and m.curves.force_velocity_curve is None


def _getter(obj, name: str) -> float:
    return getattr(obj, f"get_{name}")()


def test_every_millard_parameter_equals_opensim(ms41_model, ms41_dir: Path, osim):
    model = osim.Model(str(ms41_dir / CMC))
    muscles = model.getMuscles()
    assert muscles.getSize() == len(ms41_model.muscles)
    for i in range(muscles.getSize()):
        theirs = osim.Millard2012EquilibriumMuscle.safeDownCast(muscles.get(i))
        ours: Muscle = ms41_model.muscle(theirs.getName())
        for name in _COMMON + _MILLARD:
            assert getattr(ours, name) == _getter(theirs, name), (ours.name, name)
        assert ours.applies_force == theirs.get_appliesForce()
        curves: MillardCurves = ours.curves
        pairs = (
            (curves.active_force_length, theirs.getActiveForceLengthCurve()),
            (curves.force_velocity, theirs.getForceVelocityCurve()),
            (curves.fiber_force_length, theirs.getFiberForceLengthCurve()),
            (curves.tendon_force_length, theirs.getTendonForceLengthCurve()),
        )
        for mine, curve in pairs:
            for f in fields(mine):
                assert getattr(mine, f.name) == _getter(curve, f.name), (ours.name, type(mine).__name__, f.name)


def _double(muscle, name: str, osim) -> float:
    return osim.PropertyHelper.getValueDouble(muscle.getPropertyByName(name))


def _bool(muscle, name: str, osim) -> bool:
    return osim.PropertyHelper.getValueBool(muscle.getPropertyByName(name))


def test_every_schutte_parameter_equals_opensim(schutte_model, tutorial33_dir: Path, osim):
    model = osim.Model(str(tutorial33_dir / TUTORIAL_CMC))
    muscles = model.getMuscles()
    assert muscles.getSize() == len(schutte_model.muscles)
    for i in range(muscles.getSize()):
        theirs = muscles.get(i)
        assert theirs.getConcreteClassName() == "Schutte1993Muscle_Deprecated"
        ours: Muscle = schutte_model.muscle(theirs.getName())
        for name in _COMMON + _SCHUTTE:
            read = _bool if name.startswith("ignore") else _double
            assert getattr(ours, name) == read(theirs, name, osim), (ours.name, name)
        assert ours.applies_force == theirs.get_appliesForce()
        curves: SchutteCurves = ours.curves
        for name in ("tendon_force_length_curve", "active_force_length_curve", "passive_force_length_curve"):
            spline = osim.SimmSpline.safeDownCast(theirs.getPropertyByName(name).getValueAsObject())
            knots = np.array([spline.getX(k) for k in range(spline.getSize())])
            assert tuple(knots) == getattr(curves, name).x, (ours.name, name)
            xs = np.concatenate([knots, (knots[:-1] + knots[1:]) / 2, [knots[0] - 1, knots[-1] + 1]])
            xs = np.concatenate([xs, np.linspace(-0.1, 2.0, 43)])
            expected = [spline.calcValue(osim.Vector(1, float(x))) for x in xs]
            np.testing.assert_allclose(
                getattr(curves, name).value(xs), expected, rtol=1e-12, atol=1e-12, err_msg=f"{ours.name} {name}"
            )


# --- hand-made files ---------------------------------------------------------

_MUSCLE_RE = re.compile(r'<Millard2012EquilibriumMuscle name="([^"]+)".*?</Millard2012EquilibriumMuscle>', re.S)


@pytest.mark.parametrize(
    ("tag", "value"), [("max_isometric_force", "-1"), ("optimal_fiber_length", "0"), ("optimal_fiber_length", "-0.1")]
)
def test_bad_values_raise_parse_error_naming_file_and_element(tmp_path: Path, tag: str, value: str):
    text = DEMO_OSIM.read_text()
    match = _MUSCLE_RE.search(text)
    muscle, count = re.subn(f"<{tag}>[^<]*</{tag}>", f"<{tag}>{value}</{tag}>", match.group(0))
    assert count == 1
    path = tmp_path / "bad.osim"
    path.write_text(text[: match.start()] + muscle + text[match.end() :])
    with pytest.raises(ParseError) as info:
        read_osim(path)
    assert str(path) in str(info.value)
    assert info.value.element.endswith(f"Millard2012EquilibriumMuscle[@name='{match.group(1)}']/{tag}")
    assert tag in info.value.reason


def test_unknown_muscle_class_stays_raw(tmp_path: Path):
    text = DEMO_OSIM.read_text().replace("Millard2012EquilibriumMuscle", "Thelen2003Muscle")
    path = tmp_path / "thelen.osim"
    path.write_text(text)
    model = read_osim(path)
    assert not model.muscles
    assert "Thelen2003Muscle" in {r.kind for r in model.unconverted}


def test_writer_omits_the_demo_muscles_that_apply_no_force(demo_osim: Path):
    """The demo's six muscles have appliesForce false in OpenSim: no actuators, each listed as omitted."""
    model = read_osim(demo_osim)
    conversion = write_mjcf(model)
    assert len(model.muscles) == 6 and not any(m.applies_force for m in model.muscles)
    assert not conversion.spec.actuators
    kind = "Millard2012EquilibriumMuscle with appliesForce false (OpenSim applies no force)"
    assert [(k, n) for k, n, _ in conversion.omitted if k == kind] == [(kind, m.name) for m in model.muscles]
