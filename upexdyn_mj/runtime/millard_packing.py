"""A Millard2012EquilibriumMuscle packed for the compiled callbacks (:func:`pack_muscle`), after OpenSim's
load-time changes (``Millard2012EquilibriumMuscle::extendFinalizeFromProperties``) and with its errors."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from converters.muscles import Muscle
from upexdyn_mj.errors import ModelError
from upexdyn_mj.runtime import millard_curves as mc
from upexdyn_mj.runtime.millard2012 import (
    ALPHA0,
    AMIN,
    BETA,
    DAMPED,
    FISO,
    HEIGHT,
    LMIN,
    LOPT,
    LSLACK,
    MIN_DAMPING,
    NO_ACT,
    PARAMETERS,
    PEN_LMIN,
    PEN_LMIN_AT,
    PHI_MAX,
    RIGID,
    SIGNIFICANT_REAL,
    SIN_MAX,
    SQRT_EPS,
    TAU_A,
    TAU_D,
    VMAX,
    force_velocity_inverse,
)
from upexdyn_mj.runtime.quintic import GUESS_NODES

__all__ = ["pack_muscle"]


def pack_muscle(muscle: Muscle) -> tuple[NDArray[np.float64], ...]:
    """``(params, afl, fv, fv_inverse, fpe, tfl)``: packed parameters and curves after OpenSim's load-time changes.

    ``params`` follows :data:`PARAMETERS`; the curves are :meth:`QuinticCurve.packed` arrays with a guess
    table (:mod:`upexdyn_mj.runtime.quintic`).
    Raises ModelError where OpenSim's ``extendFinalizeFromProperties`` throws.
    """
    if muscle.kind != "Millard2012EquilibriumMuscle":
        raise ModelError(f"{muscle.name}: not a Millard2012EquilibriumMuscle ({muscle.kind})")
    limits = _finalized(muscle)
    curves = _curves(muscle, limits)
    return tuple([_parameters(muscle, limits)] + [curve.packed(GUESS_NODES) for curve in curves])


@dataclass(frozen=True)
class _Finalized:
    """What ``extendFinalizeFromProperties`` makes of the file's damping, activation and curve limits."""

    beta: float
    damped: bool
    a_min: float
    concentric_slope_at_vmax: float
    eccentric_slope_at_vmax: float
    fal_min: float


def _finalized(muscle: Muscle) -> _Finalized:
    """OpenSim's load-time changes (``Millard2012EquilibriumMuscle::extendFinalizeFromProperties``), its errors."""
    v, al = muscle.curves.force_velocity, muscle.curves.active_force_length
    beta = float(muscle.fiber_damping)
    damped = beta >= MIN_DAMPING
    if not damped:
        beta = 0.0
    a_min = float(muscle.minimum_activation)
    if v.concentric_slope_near_vmax < SQRT_EPS or v.eccentric_slope_near_vmax < SQRT_EPS:
        raise ModelError(f"{muscle.name}: force-velocity slopes near vmax must be >= SqrtEps")
    con_at, ecc_at, fal_min = v.concentric_slope_at_vmax, v.eccentric_slope_at_vmax, al.minimum_value
    if not muscle.ignore_tendon_compliance and not damped:  # classic Hill model with an elastic tendon
        if a_min < 0.01:
            raise ModelError(f"{muscle.name}: minimum_activation < 0.01 with the undamped elastic-tendon model")
        fal_min = max(fal_min, 0.1)
        con_at = max(con_at, 0.5 * v.concentric_slope_near_vmax)
        ecc_at = max(ecc_at, 0.5 * v.eccentric_slope_near_vmax)
    else:
        a_min = min(max(a_min, 0.0), 1.0)
        fal_min = min(fal_min, 0.0)
        con_at, ecc_at = min(con_at, 0.0), min(ecc_at, 0.0)
        if a_min < 0.0:
            raise ModelError(f"{muscle.name}: minimum_activation < 0")
    if muscle.min_control < a_min:
        raise ModelError(f"{muscle.name}: min_control < minimum_activation")
    if not 0.0 <= a_min <= 1.0 - SIGNIFICANT_REAL:
        raise ModelError(f"{muscle.name}: minimum_activation must be in [0, 1)")
    return _Finalized(beta, damped, a_min, con_at, ecc_at, fal_min)


def _curves(muscle: Muscle, limits: _Finalized) -> tuple:  # type: ignore[type-arg]
    """(active force-length, force-velocity, its inverse, fibre force-length, tendon force-length) as OpenSim
    builds them from the file's curve parameters and the finalized limits."""
    c = muscle.curves
    al, v, fp, t = c.active_force_length, c.force_velocity, c.fiber_force_length, c.tendon_force_length
    afl = mc.active_force_length(
        al.min_norm_active_fiber_length,
        al.transition_norm_fiber_length,
        al.max_norm_active_fiber_length,
        al.shallow_ascending_slope,
        limits.fal_min,
    )
    fv = mc.force_velocity(
        limits.concentric_slope_at_vmax,
        v.concentric_slope_near_vmax,
        v.isometric_slope,
        limits.eccentric_slope_at_vmax,
        v.eccentric_slope_near_vmax,
        v.max_eccentric_velocity_force_multiplier,
        v.concentric_curviness,
        v.eccentric_curviness,
    )
    fv_inv = force_velocity_inverse(
        0.5 * v.concentric_slope_near_vmax,
        v.concentric_slope_near_vmax,
        v.isometric_slope,
        0.5 * v.eccentric_slope_near_vmax,
        v.eccentric_slope_near_vmax,
        v.max_eccentric_velocity_force_multiplier,
        v.concentric_curviness,
        v.eccentric_curviness,
    )
    fpe = mc.fiber_force_length(
        fp.strain_at_zero_force,
        fp.strain_at_one_norm_force,
        fp.stiffness_at_low_force,
        fp.stiffness_at_one_norm_force,
        fp.curviness,
    )
    tfl = mc.tendon_force_length(
        t.strain_at_one_norm_force, t.stiffness_at_one_norm_force, t.norm_force_at_toe_end, t.curviness
    )
    return afl, fv, fv_inv, fpe, tfl


def _parameters(muscle: Muscle, limits: _Finalized) -> NDArray[np.float64]:
    """The packed parameters (:data:`PARAMETERS`), the pennation model's bounds derived as OpenSim derives them."""
    l_opt, alpha0, phi_max = (
        muscle.optimal_fiber_length,
        muscle.pennation_angle_at_optimal,
        float(muscle.maximum_pennation_angle),
    )
    if l_opt <= 0 or not 0 <= alpha0 <= math.pi / 2 - SIGNIFICANT_REAL or not 0 <= phi_max <= math.pi / 2:
        raise ModelError(f"{muscle.name}: invalid optimal fiber length or pennation angles")
    height = l_opt * math.sin(alpha0)
    sin_max = math.sin(phi_max)
    pen_lmin = height / sin_max if phi_max > SIGNIFICANT_REAL else 0.01 * l_opt
    lmin = max(SIGNIFICANT_REAL, max(muscle.curves.active_force_length.min_norm_active_fiber_length * l_opt, pen_lmin))
    p = np.zeros(len(PARAMETERS))
    p[[FISO, LOPT, LSLACK, ALPHA0, VMAX, BETA]] = (
        muscle.max_isometric_force,
        l_opt,
        muscle.tendon_slack_length,
        alpha0,
        muscle.max_contraction_velocity,
        limits.beta,
    )
    p[[TAU_A, TAU_D, AMIN]] = (muscle.activation_time_constant, muscle.deactivation_time_constant, limits.a_min)
    p[[HEIGHT, PEN_LMIN, PEN_LMIN_AT, PHI_MAX, SIN_MAX, LMIN]] = (
        height,
        pen_lmin,
        pen_lmin * math.cos(phi_max),
        phi_max,
        sin_max,
        lmin,
    )
    p[[RIGID, DAMPED, NO_ACT]] = (
        float(muscle.ignore_tendon_compliance),
        float(limits.damped),
        float(muscle.ignore_activation_dynamics),
    )
    return p
