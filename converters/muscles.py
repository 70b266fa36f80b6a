"""Muscle parameters of the intermediate model, for muscle dynamics outside the file format.

Two OpenSim muscle models are read: ``Millard2012EquilibriumMuscle`` (with its
four parametric curves, :class:`MillardCurves`) and
``Schutte1993Muscle_Deprecated`` (with its spline curves,
:class:`SchutteCurves`). Values are in SI units (N, m, s, rad) except where a
field says "normalized". Where the file leaves a property out, the value is
OpenSim 4.6's default (the ``*_DEFAULTS`` mappings below, read off default
constructed objects) and the property's name is listed in ``Muscle.defaulted``.
"""

from __future__ import annotations

from dataclasses import dataclass

from converters.functions import CubicSpline, Function

__all__ = [
    "ActiveForceLengthCurve",
    "ForceVelocityCurve",
    "FiberForceLengthCurve",
    "TendonForceLengthCurve",
    "MillardCurves",
    "SchutteCurves",
    "Muscle",
    "MUSCLE_DEFAULTS",
    "MILLARD_DEFAULTS",
    "SCHUTTE_DEFAULTS",
    "CURVE_DEFAULTS",
    "schutte_default_curve",
    "schutte_muscle",
    "MuscleParameterError",
]


@dataclass(frozen=True)
class ActiveForceLengthCurve:
    """Millard's active-force-length curve; lengths normalized by the optimal fiber length."""

    min_norm_active_fiber_length: float
    transition_norm_fiber_length: float
    max_norm_active_fiber_length: float
    shallow_ascending_slope: float
    minimum_value: float


@dataclass(frozen=True)
class ForceVelocityCurve:
    """Millard's force-velocity curve; velocities normalized by the maximum contraction velocity."""

    concentric_slope_at_vmax: float
    concentric_slope_near_vmax: float
    isometric_slope: float
    eccentric_slope_at_vmax: float
    eccentric_slope_near_vmax: float
    max_eccentric_velocity_force_multiplier: float
    concentric_curviness: float
    eccentric_curviness: float


@dataclass(frozen=True)
class FiberForceLengthCurve:
    """Millard's passive fiber-force-length curve (strains of the normalized fiber length).

    When the file gives none of ``stiffness_at_low_force``,
    ``stiffness_at_one_norm_force`` and ``curviness``, OpenSim fits them
    (FiberForceLengthCurve::ensureCurveUpToDate): 0.2, ``2 / (e1 - e0)`` and 0.75.
    """

    strain_at_zero_force: float
    strain_at_one_norm_force: float
    stiffness_at_low_force: float
    stiffness_at_one_norm_force: float
    curviness: float


@dataclass(frozen=True)
class TendonForceLengthCurve:
    """Millard's tendon-force-length curve (strain of the tendon slack length).

    When the file gives none of the last three, OpenSim fits them
    (TendonForceLengthCurve::ensureCurveUpToDate): ``1.375 / e0``, 2/3 and 0.5.
    """

    strain_at_one_norm_force: float
    stiffness_at_one_norm_force: float
    norm_force_at_toe_end: float
    curviness: float


@dataclass(frozen=True)
class MillardCurves:
    """The four curves of a Millard2012EquilibriumMuscle."""

    active_force_length: ActiveForceLengthCurve
    force_velocity: ForceVelocityCurve
    fiber_force_length: FiberForceLengthCurve
    tendon_force_length: TendonForceLengthCurve


@dataclass(frozen=True)
class SchutteCurves:
    """The curves of a Schutte1993Muscle_Deprecated, each of one normalized argument.

    Tendon force (per max isometric force) of tendon strain; active and
    passive fiber force of normalized fiber length. OpenSim 4.6 has no
    ``force_velocity_curve`` property for this class (its force-velocity
    relation is built in, using ``damping``); a 3.x file may still carry one,
    which is kept here but OpenSim ignores it.
    """

    tendon_force_length_curve: Function
    active_force_length_curve: Function
    passive_force_length_curve: Function
    force_velocity_curve: Function | None = None


@dataclass(frozen=True)
class Muscle:
    """One muscle: parameters common to OpenSim muscles plus those of its model ``kind``.

    ``max_contraction_velocity`` is in optimal fiber lengths per second.
    Millard muscles have ``activation_time_constant``, ``deactivation_time_constant``,
    ``fiber_damping``, ``default_fiber_length`` and ``MillardCurves``; Schutte
    muscles have ``time_scale``, ``activation1``, ``activation2``, ``damping`` and
    ``SchutteCurves``; the other model's fields are None. The path is
    ``Model.path(name)``.
    """

    name: str
    kind: str
    """OpenSim class, e.g. ``Millard2012EquilibriumMuscle``"""
    max_isometric_force: float
    """N"""
    optimal_fiber_length: float
    """m"""
    tendon_slack_length: float
    """m"""
    pennation_angle_at_optimal: float
    """rad"""
    max_contraction_velocity: float
    ignore_tendon_compliance: bool
    ignore_activation_dynamics: bool
    applies_force: bool
    curves: MillardCurves | SchutteCurves
    min_control: float = 0.0
    max_control: float = 1.0
    default_activation: float | None = None
    """Millard; Schutte1993Muscle_Deprecated has no such property"""
    minimum_activation: float | None = None
    """Millard; Schutte1993Muscle_Deprecated has no such property"""
    activation_time_constant: float | None = None
    """s (Millard)"""
    deactivation_time_constant: float | None = None
    """s (Millard)"""
    fiber_damping: float | None = None
    """normalized (Millard)"""
    default_fiber_length: float | None = None
    """m (Millard)"""
    maximum_pennation_angle: float | None = None
    """rad (Millard)"""
    time_scale: float | None = None
    """s (Schutte)"""
    activation1: float | None = None
    activation2: float | None = None
    damping: float | None = None
    """normalized (Schutte)"""
    defaulted: tuple[str, ...] = ()
    """properties absent from the file, filled with OpenSim 4.6 defaults"""
    source: str = ""


# OpenSim 4.6 defaults, from default-constructed objects (see the module docstring).
MUSCLE_DEFAULTS: dict[str, float | bool] = {
    "max_isometric_force": 1000.0,
    "optimal_fiber_length": 0.1,
    "tendon_slack_length": 0.2,
    "pennation_angle_at_optimal": 0.0,
    "max_contraction_velocity": 10.0,
    "ignore_tendon_compliance": False,
    "ignore_activation_dynamics": False,
    "appliesForce": True,
    "max_control": 1.0,
}
MILLARD_DEFAULTS: dict[str, float] = {
    "min_control": 0.01,
    "default_activation": 0.05,
    "minimum_activation": 0.01,
    "fiber_damping": 0.1,
    "default_fiber_length": 0.1,
    "activation_time_constant": 0.01,
    "deactivation_time_constant": 0.04,
    "maximum_pennation_angle": 1.4706289056333368,  # acos(0.1)
}
SCHUTTE_DEFAULTS: dict[str, float] = {
    "min_control": 0.0,
    "time_scale": 0.1,
    "activation1": 7.667,
    "activation2": 1.459854,
    "damping": 0.1,
}
CURVE_DEFAULTS: dict[str, dict[str, float]] = {
    "ActiveForceLengthCurve": {
        "min_norm_active_fiber_length": 0.4441,
        "transition_norm_fiber_length": 0.73,
        "max_norm_active_fiber_length": 1.8123,
        "shallow_ascending_slope": 0.8616,
        "minimum_value": 0.1,
    },
    "ForceVelocityCurve": {
        "concentric_slope_at_vmax": 0.0,
        "concentric_slope_near_vmax": 0.25,
        "isometric_slope": 5.0,
        "eccentric_slope_at_vmax": 0.0,
        "eccentric_slope_near_vmax": 0.15,
        "max_eccentric_velocity_force_multiplier": 1.4,
        "concentric_curviness": 0.6,
        "eccentric_curviness": 0.9,
    },
    "FiberForceLengthCurve": {"strain_at_zero_force": 0.0, "strain_at_one_norm_force": 0.7},
    "TendonForceLengthCurve": {"strain_at_one_norm_force": 0.049},
}
_SCHUTTE_SPLINES: dict[str, tuple[tuple[float, ...], tuple[float, ...]]] = {
    "tendon_force_length_curve": (
        (
            -10.0,
            -0.002,
            -0.001,
            0.0,
            0.00131,
            0.00281,
            0.00431,
            0.00581,
            0.00731,
            0.00881,
            0.0103,
            0.0118,
            0.0123,
            9.2,
            9.201,
            9.202,
            20.0,
        ),
        (
            0.0,
            0.0,
            0.0,
            0.0,
            0.0108,
            0.0257,
            0.0435,
            0.0652,
            0.0915,
            0.123,
            0.161,
            0.208,
            0.227,
            345.0,
            345.0,
            345.0,
            345.0,
        ),
    ),
    "active_force_length_curve": (
        (
            -5.307692,
            -4.307692,
            -1.923077,
            -0.884615,
            -0.269231,
            0.230769,
            0.461538,
            0.52725,
            0.62875,
            0.71875,
            0.86125,
            1.045,
            1.2175,
            1.43875,
            1.5,
            1.615385,
            2.0,
            2.961538,
            3.692308,
            5.461538,
            9.901902,
        ),
        (
            0.012188,
            0.021899,
            0.036466,
            0.052493,
            0.075312,
            0.114158,
            0.157859,
            0.226667,
            0.636667,
            0.856667,
            0.95,
            0.993333,
            0.77,
            0.246667,
            0.193821,
            0.133252,
            0.072683,
            0.044417,
            0.036341,
            0.021899,
            0.007332,
        ),
    ),
    "passive_force_length_curve": (
        (-5.0, 0.998, 0.999, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.601, 1.602, 5.0),
        (0.0, 0.0, 0.0, 0.0, 0.035, 0.12, 0.26, 0.55, 1.17, 2.0, 2.0, 2.0, 2.0),
    ),
}


def schutte_default_curve(name: str) -> Function:
    """OpenSim 4.6's default SimmSpline for the Schutte curve property ``name``."""
    x, y = _SCHUTTE_SPLINES[name]
    return CubicSpline(x, y)


class MuscleParameterError(ValueError):
    """A muscle parameter out of its physical range; ``parameter`` names it for the reader's message."""

    def __init__(self, parameter: str, message: str) -> None:
        self.parameter = parameter
        super().__init__(message)


def schutte_muscle(
    name: str,
    *,
    max_isometric_force: float,
    optimal_fiber_length: float,
    tendon_slack_length: float,
    pennation_angle_at_optimal: float,
    max_contraction_velocity: float | None = None,
    time_scale: float | None = None,
    activation1: float | None = None,
    activation2: float | None = None,
    damping: float | None = None,
    tendon_force_length_curve: Function | None = None,
    active_force_length_curve: Function | None = None,
    passive_force_length_curve: Function | None = None,
    force_velocity_curve: Function | None = None,
    source: str = "",
) -> Muscle:
    """A Schutte1993Muscle_Deprecated from its parameters in SI units (pennation in rad).

    A parameter given as None takes OpenSim 4.6's default (:data:`SCHUTTE_DEFAULTS`,
    :data:`MUSCLE_DEFAULTS`, :func:`schutte_default_curve`) and is listed in
    ``Muscle.defaulted``; ``force_velocity_curve`` stays None then (OpenSim's is built in).

    Raises:
        MuscleParameterError: a negative force, velocity or tendon slack length, or a non-positive fiber length.
    """
    defaulted: list[str] = []

    def pick(key: str, value: float | None) -> float:
        if value is None:
            defaulted.append(key)
            return float({**MUSCLE_DEFAULTS, **SCHUTTE_DEFAULTS}[key])
        return float(value)

    def curve(key: str, value: Function | None) -> Function:
        if value is None:
            defaulted.append(key)
            return schutte_default_curve(key)
        return value

    rules = (
        (max_isometric_force, "max_isometric_force", lambda v: v >= 0, "must not be negative"),
        (optimal_fiber_length, "optimal_fiber_length", lambda v: v > 0, "must be positive"),
        (tendon_slack_length, "tendon_slack_length", lambda v: v >= 0, "must not be negative"),
        (max_contraction_velocity, "max_contraction_velocity", lambda v: v is None or v >= 0, "must not be negative"),
    )
    for value, key, ok, words in rules:
        if not ok(value):
            raise MuscleParameterError(key, f"{key} of muscle {name!r} {words}, got {value}")
    curves = SchutteCurves(
        curve("tendon_force_length_curve", tendon_force_length_curve),
        curve("active_force_length_curve", active_force_length_curve),
        curve("passive_force_length_curve", passive_force_length_curve),
        force_velocity_curve,
    )
    return Muscle(
        name=name,
        kind="Schutte1993Muscle_Deprecated",
        max_isometric_force=float(max_isometric_force),
        optimal_fiber_length=float(optimal_fiber_length),
        tendon_slack_length=float(tendon_slack_length),
        pennation_angle_at_optimal=float(pennation_angle_at_optimal),
        max_contraction_velocity=pick("max_contraction_velocity", max_contraction_velocity),
        ignore_tendon_compliance=False,
        ignore_activation_dynamics=False,
        applies_force=True,
        curves=curves,
        min_control=float(SCHUTTE_DEFAULTS["min_control"]),
        max_control=float(MUSCLE_DEFAULTS["max_control"]),
        time_scale=pick("time_scale", time_scale),
        activation1=pick("activation1", activation1),
        activation2=pick("activation2", activation2),
        damping=pick("damping", damping),
        defaulted=tuple(defaulted),
        source=source,
    )
