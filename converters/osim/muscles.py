"""Muscle parameters of an ``.osim`` file (formats 20200 to 40000).

Reads ``Millard2012EquilibriumMuscle`` and ``Schutte1993Muscle_Deprecated``
(3.x files may also write ``Schutte1993Muscle``) out of the ForceSet; every
other force is left to the caller. A property absent from the file takes
OpenSim 4.6's default (:mod:`converters.muscles`) and is named in
``Muscle.defaulted``. The path of a muscle is read by
:mod:`converters.osim.paths`.

Schutte curves are SIMM splines: directly under the muscle with the property
as their ``name`` (3.x), or inside ``<tendon_force_length_curve>`` etc. (4.x).
OpenSim accepts repeated knots (x not strictly increasing, as in the MoBL-ARMS
passive curves); so does this reader, evaluating them as OpenSim does.

Control bounds are what OpenSim 4.6 holds after loading. Files before format
30513 drop a ``min_control`` of 0 and a ``max_control`` of 1, so the class
defaults apply (Muscle::updateFromXMLNode: 3.x wrote 0 whatever the minimum
activation; for a Millard muscle the default is 0.01). A Millard muscle whose
``min_control`` is still below its minimum activation is refused, as OpenSim
refuses it (Millard2012EquilibriumMuscle::extendFinalizeFromProperties throws
"Minimum control cannot be less than minimum activation"; it does not raise it).
"""

from __future__ import annotations

from lxml import etree

from converters import functions as fn
from converters.errors import ModelError
from converters.muscles import (
    CURVE_DEFAULTS,
    MILLARD_DEFAULTS,
    MUSCLE_DEFAULTS,
    SCHUTTE_DEFAULTS,
    ActiveForceLengthCurve,
    FiberForceLengthCurve,
    ForceVelocityCurve,
    MillardCurves,
    Muscle,
    SchutteCurves,
    TendonForceLengthCurve,
    schutte_default_curve,
)
from converters.osim.functions import FUNCTION_TAGS, read_function
from converters.osim.xml import Source, element_path

__all__ = ["MUSCLE_TAGS", "read_muscle"]

_Element = etree._Element

MILLARD = "Millard2012EquilibriumMuscle"
SCHUTTE = "Schutte1993Muscle_Deprecated"
MUSCLE_TAGS = (MILLARD, SCHUTTE, "Schutte1993Muscle")
_SCHUTTE_CURVES = ("tendon_force_length_curve", "active_force_length_curve", "passive_force_length_curve")
# Muscle::updateFromXMLNode (OpenSim 4.6): before this format, min_control 0 and max_control 1 are dropped.
_CONTROLS_UPGRADED_BELOW = 30513
_DROPPED_CONTROLS = {"min_control": 0.0, "max_control": 1.0}
_SIGNIFICANT = 2.220446049250313e-16**0.875  # SimTK::SignificantReal, isNumericallyEqual's tolerance
_MIN_DAMPING = 0.001  # MIN_NONZERO_DAMPING_COEFFICIENT of Millard2012EquilibriumMuscle.cpp


class _Reader:
    """Reads properties of one element and remembers which ones took defaults."""

    def __init__(self, src: Source, element: _Element, defaults: dict, prefix: str = "") -> None:
        self.src, self.element, self.defaults, self.prefix = src, element, defaults, prefix
        self.defaulted: list[str] = []

    def _absent(self, tag: str) -> bool:
        found = self.element.find(tag)
        if found is None or found.text is None or not found.text.strip():
            self.defaulted.append(self.prefix + tag)
            return True
        return False

    def number(self, tag: str, default: float | None = None) -> float:
        if self._absent(tag):
            return float(self.defaults[tag] if default is None else default)
        return self.src.number(self.element, tag)

    def flag(self, tag: str) -> bool:
        if self._absent(tag):
            return bool(self.defaults[tag])
        return self.src.flag(self.element, tag, False)

    def control(self, tag: str, version: int) -> float:
        """``min_control`` or ``max_control`` as OpenSim 4.6 holds it after loading a file of ``version``."""
        if self._absent(tag):
            return float(self.defaults[tag])
        value, dropped = self.src.number(self.element, tag), _DROPPED_CONTROLS[tag]
        # SimTK::isNumericallyEqual, as Muscle::updateFromXMLNode compares
        if (
            version < _CONTROLS_UPGRADED_BELOW
            and abs(value - dropped) <= max(abs(value), abs(dropped), 1.0) * _SIGNIFICANT
        ):
            self.defaulted.append(tag)  # OpenSim removed it from the document: the class default applies
            return float(self.defaults[tag])
        return value


def read_muscle(src: Source, el: _Element, version: int = 40000) -> Muscle:
    """The muscle of element ``el`` (one of :data:`MUSCLE_TAGS`) in a file of format ``version``.

    Raises ParseError for an unreadable value, a negative force, a
    non-positive optimal fiber length or a negative tendon slack length;
    ModelError for a Millard muscle OpenSim 4.6 refuses for its activation
    floor (min_control below minimum_activation, see the module docstring).
    """
    millard = el.tag == MILLARD
    r = _Reader(src, el, {**MUSCLE_DEFAULTS, **(MILLARD_DEFAULTS if millard else SCHUTTE_DEFAULTS)})
    common = {
        "max_isometric_force": r.number("max_isometric_force"),
        "optimal_fiber_length": r.number("optimal_fiber_length"),
        "tendon_slack_length": r.number("tendon_slack_length"),
        "pennation_angle_at_optimal": r.number("pennation_angle_at_optimal"),
        "max_contraction_velocity": r.number("max_contraction_velocity"),
        "ignore_tendon_compliance": r.flag("ignore_tendon_compliance"),
        "ignore_activation_dynamics": r.flag("ignore_activation_dynamics"),
        "min_control": r.control("min_control", version),
        "max_control": r.control("max_control", version),
        "applies_force": _applies_force(src, el, r),
    }
    _check(src, el, common)
    if millard:
        specific = {
            "default_activation": r.number("default_activation"),
            "minimum_activation": r.number("minimum_activation"),
            "activation_time_constant": r.number("activation_time_constant"),
            "deactivation_time_constant": r.number("deactivation_time_constant"),
            "fiber_damping": r.number("fiber_damping"),
            "default_fiber_length": r.number("default_fiber_length"),
            "maximum_pennation_angle": r.number("maximum_pennation_angle"),
            "curves": _millard_curves(src, el, r.defaulted),
        }
        _check_activation_floor(src, el, common, specific)
    else:
        specific = {
            "time_scale": r.number("time_scale"),
            "activation1": r.number("activation1"),
            "activation2": r.number("activation2"),
            "damping": r.number("damping"),
            "curves": _schutte_curves(src, el, r.defaulted),
        }
    return Muscle(
        name=el.get("name", ""),
        kind=SCHUTTE if not millard else MILLARD,
        **common,
        **specific,
        defaulted=tuple(r.defaulted),
        source=element_path(el),
    )


def _applies_force(src: Source, el: _Element, r: _Reader) -> bool:
    if el.find("isDisabled") is not None:  # before 40000
        return not src.flag(el, "isDisabled", False)
    return r.flag("appliesForce")


def _check(src: Source, el: _Element, values: dict) -> None:
    rules = (
        ("max_isometric_force", lambda v: v >= 0, "must not be negative"),
        ("optimal_fiber_length", lambda v: v > 0, "must be positive"),
        ("tendon_slack_length", lambda v: v >= 0, "must not be negative"),
        ("max_contraction_velocity", lambda v: v >= 0, "must not be negative"),
    )
    for tag, ok, words in rules:
        if not ok(values[tag]):
            where = el.find(tag) if el.find(tag) is not None else el
            raise src.error(where, f"{tag} {words}, got {values[tag]}")


# --- Millard -----------------------------------------------------------------


def _check_activation_floor(src: Source, el: _Element, common: dict, millard: dict) -> None:
    """Refuse what Millard2012EquilibriumMuscle::extendFinalizeFromProperties (OpenSim 4.6) refuses.

    The classic Hill model (elastic tendon, no fibre damping) needs
    minimum_activation >= 0.01; the damped or rigid-tendon model clamps it to
    [0, 1] and needs it >= 0. Both need min_control >= minimum_activation.
    """
    name, floor = el.get("name", ""), millard["minimum_activation"]
    classic = not common["ignore_tendon_compliance"] and millard["fiber_damping"] < _MIN_DAMPING
    where = el.find("minimum_activation") if el.find("minimum_activation") is not None else el
    if classic and floor < 0.01:
        raise ModelError(
            src.file,
            element_path(where),
            f"minimum_activation {floor} of {name} is below 0.01, which OpenSim 4.6 refuses for the "
            "classic Hill model (elastic tendon, fiber_damping below 0.001)",
        )
    if not classic:
        floor = min(floor, 1.0)
        if floor < 0.0:
            raise ModelError(src.file, element_path(where), f"minimum_activation {floor} of {name} is negative")
    if common["min_control"] < floor:
        where = el.find("min_control") if el.find("min_control") is not None else el
        raise ModelError(
            src.file,
            element_path(where),
            f"min_control {common['min_control']} of {name} is below its minimum_activation {floor}: "
            "OpenSim 4.6 refuses the model ('Minimum control cannot be less than minimum activation', "
            "Millard2012EquilibriumMuscle::extendFinalizeFromProperties) rather than raising it; "
            f"set min_control to at least {floor}",
        )


def _curve_reader(src: Source, el: _Element, tag: str, defaulted: list[str]) -> _Reader:
    curve_el = el.find(tag)
    if curve_el is None:
        defaulted.append(tag)
        curve_el = etree.Element(tag)
    r = _Reader(src, curve_el, CURVE_DEFAULTS[tag], prefix=f"{tag}.")
    r.defaulted = defaulted
    return r


def _millard_curves(src: Source, el: _Element, defaulted: list[str]) -> MillardCurves:
    a = _curve_reader(src, el, "ActiveForceLengthCurve", defaulted)
    active = ActiveForceLengthCurve(*(a.number(k) for k in CURVE_DEFAULTS["ActiveForceLengthCurve"]))
    v = _curve_reader(src, el, "ForceVelocityCurve", defaulted)
    velocity = ForceVelocityCurve(*(v.number(k) for k in CURVE_DEFAULTS["ForceVelocityCurve"]))
    f = _curve_reader(src, el, "FiberForceLengthCurve", defaulted)
    e0, e1 = f.number("strain_at_zero_force"), f.number("strain_at_one_norm_force")
    if e1 <= e0:
        raise src.error(f.element, f"strain_at_one_norm_force ({e1}) must exceed strain_at_zero_force ({e0})")
    # OpenSim fits the optional properties (stiffness, curviness) when they are left out.
    fiber = FiberForceLengthCurve(
        e0,
        e1,
        f.number("stiffness_at_low_force", 0.2),
        f.number("stiffness_at_one_norm_force", 2.0 / (e1 - e0)),
        f.number("curviness", 0.75),
    )
    t = _curve_reader(src, el, "TendonForceLengthCurve", defaulted)
    et = t.number("strain_at_one_norm_force")
    if et <= 0:
        raise src.error(t.element, f"strain_at_one_norm_force must be positive, got {et}")
    tendon = TendonForceLengthCurve(
        et,
        t.number("stiffness_at_one_norm_force", 1.375 / et),
        t.number("norm_force_at_toe_end", 2.0 / 3.0),
        t.number("curviness", 0.5),
    )
    return MillardCurves(active, velocity, fiber, tendon)


# --- Schutte -----------------------------------------------------------------


def _schutte_curves(src: Source, el: _Element, defaulted: list[str]) -> SchutteCurves:
    curves = []
    for name in (*_SCHUTTE_CURVES, "force_velocity_curve"):
        function_el = _curve_element(el, name)
        if function_el is not None:
            curves.append(_spline(src, function_el))
        elif name == "force_velocity_curve":
            curves.append(None)  # not a property of the class in OpenSim 4.6
        else:
            defaulted.append(name)
            curves.append(schutte_default_curve(name))
    return SchutteCurves(*curves)


def _is_function(element: _Element) -> bool:
    return isinstance(element.tag, str) and (element.tag in FUNCTION_TAGS or element.tag.endswith("Spline"))


def _curve_element(el: _Element, name: str) -> _Element | None:
    holder = el.find(name)
    candidates = [c for c in holder if _is_function(c)] if holder is not None else []
    candidates += [c for c in el if _is_function(c) and c.get("name") == name]
    return candidates[0] if candidates else None


def _spline(src: Source, element: _Element) -> fn.Function:
    if element.tag not in ("SimmSpline", "NaturalCubicSpline"):
        return read_function(src, element)
    x, y = src.floats(element, "x"), src.floats(element, "y")
    if len(x) != len(y) or len(x) < 2:
        raise src.error(element, f"needs at least 2 points and as many x as y, got {len(x)} x and {len(y)} y")
    if any(b < a for a, b in zip(x, x[1:], strict=False)):
        raise src.error(element, "x values must not decrease")
    return fn.CubicSpline(x, y, kind=element.tag)
