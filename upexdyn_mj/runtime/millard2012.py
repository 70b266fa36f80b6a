"""Millard2012EquilibriumMuscle as OpenSim 4.6 computes it, compiled with numba.

The reference for the MuJoCo actuator callbacks: plain functions of packed
float arrays (:func:`upexdyn_mj.runtime.millard_packing.pack_muscle`), so a ``cfunc`` can call them per muscle per
step. Everything follows OpenSim's ``Millard2012EquilibriumMuscle``
(``extendFinalizeFromProperties``, ``calcMuscleLengthInfo``,
``calcFiberVelocityInfo``, ``calcMuscleDynamicsInfo``,
``estimateMuscleFiberState``), ``MuscleFirstOrderActivationDynamicModel`` and
``MuscleFixedWidthPennationModel``:

- load time (:func:`upexdyn_mj.runtime.millard_packing.pack_muscle`): a damping coefficient below 0.001 means
  the undamped ("classic Hill") model, beta = 0. Elastic tendon without
  damping: the active-force-length minimum is raised to 0.1 and the
  force-velocity end slopes to at least half the near-vmax slopes. Damped or
  rigid tendon: the active-force-length minimum becomes 0, both end slopes 0,
  the minimum activation is clamped to [0, 1]. Either way the inverse
  force-velocity curve has end slopes half the near-vmax slopes. Minimum
  fibre length: ``max(SignificantReal, min_norm_active_fiber_length * l_opt,
  h / sin(maximum_pennation_angle))`` with ``h = l_opt sin(alpha_opt)`` (the
  pennation model's own minimum is ``0.01 l_opt`` when the maximum angle is 0);
- activation: activation clamped to [minimum_activation, 1] (excitation is not
  clamped), tau = tau_a (0.5 + 1.5 a) if u > a else tau_d / (0.5 + 1.5 a);
- fibre velocity: the fibre-length state is clamped to the minimum fibre
  length; undamped: inverse force-velocity curve of (f_se / cos - f_pe) /
  (a f_al); damped: Newton (tol 1e-10 F_iso, 20 iterations) on
  ``F_iso (a f_al f_v(v) + f_pe + beta v) cos = f_se F_iso``; a fibre at its
  minimum length and not lengthening is "clamped" (velocity 0, f_v = 1, no
  fibre force); tendon force = f_se(l_t / l_s) F_iso in every case;
- rigid tendon: fibre length from the fixed-width parallelogram, fibre force
  (with damping) saturated at 0, tendon force = fibre force along the tendon;
- equilibrium: OpenSim's damped Newton with step halving, tolerance
  ``max(1e-8 F_iso, 10 SignificantReal)`` N, 200 iterations.

Compiled with ``error_model="numpy"``: a division by zero gives inf / NaN as in C++ (the
equilibrium Newton divides by a zero slope when a slack tendon meets a flat fibre curve at the
minimum length; OpenSim then steps to -inf, clamps to the minimum and ends "at its lower bound").

Units: SI (m, m/s, N, s); ``max_contraction_velocity`` in optimal fibre
lengths per second as in OpenSim.
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numpy.typing import NDArray

from upexdyn_mj.errors import ModelError
from upexdyn_mj.runtime import millard_curves as mc
from upexdyn_mj.runtime.quintic import curve_value_derivative as _cvd
from upexdyn_mj.runtime.registry import CACHE  # numba caches the compiled code, stamped by every runtime source

__all__ = [
    "PARAMETERS",
    "force_velocity_inverse",
    "activation_derivative",
    "fiber_velocity_and_force",
    "rigid_tendon_force",
    "equilibrium_fiber_length",
    "pennation_angle",
    "OK",
    "CLAMPED",
    "FAILED",
]

PARAMETERS = (
    "max_isometric_force",
    "optimal_fiber_length",
    "tendon_slack_length",
    "pennation_angle_at_optimal",
    "max_contraction_velocity",
    "fiber_damping",
    "activation_time_constant",
    "deactivation_time_constant",
    "minimum_activation",
    "parallelogram_height",
    "pennation_min_fiber_length",
    "pennation_min_fiber_length_along_tendon",
    "maximum_pennation_angle",
    "maximum_sin_pennation",
    "min_fiber_length",
    "ignore_tendon_compliance",
    "use_fiber_damping",
    "ignore_activation_dynamics",
)
"""order of the packed parameter array (flags as 0.0 / 1.0; fiber_damping after the 0.001 switch)"""
(
    FISO,
    LOPT,
    LSLACK,
    ALPHA0,
    VMAX,
    BETA,
    TAU_A,
    TAU_D,
    AMIN,
    HEIGHT,
    PEN_LMIN,
    PEN_LMIN_AT,
    PHI_MAX,
    SIN_MAX,
    LMIN,
    RIGID,
    DAMPED,
    NO_ACT,
) = range(len(PARAMETERS))
OK, CLAMPED, FAILED = 0, 1, 2
"""status codes: solved; fibre at its minimum length (clamped / lower bound); no solution (OpenSim throws)"""

_EPS = float(np.finfo(float).eps)
SIGNIFICANT_REAL = _EPS**0.875
"""SimTK::SignificantReal"""
SQRT_EPS = math.sqrt(_EPS)
"""SimTK::SqrtEps"""
MIN_DAMPING = 0.001
"""MIN_NONZERO_DAMPING_COEFFICIENT: a fibre damping below it is none"""
_SIG, _SQRT_EPS = SIGNIFICANT_REAL, SQRT_EPS  # the compiled code's short names


def force_velocity_inverse(
    con_slope_at_vmax: float,
    con_slope_near_vmax: float,
    isometric_slope: float,
    ecc_slope_at_vmax: float,
    ecc_slope_near_vmax: float,
    max_ecc_multiplier: float,
    con_curviness: float,
    ecc_curviness: float,
) -> mc.QuinticCurve:
    """``createFiberForceVelocityInverseCurve``: the force-velocity Bezier points with x and y swapped.

    Argument: force-velocity multiplier (domain [0, fmax]); value: normalised fibre velocity.
    Outside the domain the slopes are 1 / (the end slopes), so these must be > 0.
    """
    if not (con_slope_at_vmax > _SIG and ecc_slope_at_vmax > _SIG):
        raise ModelError("the inverse force-velocity curve needs positive end slopes")
    fv = mc.force_velocity(
        con_slope_at_vmax,
        con_slope_near_vmax,
        isometric_slope,
        ecc_slope_at_vmax,
        ecc_slope_near_vmax,
        max_ecc_multiplier,
        con_curviness,
        ecc_curviness,
    )
    return mc.QuinticCurve(
        fv.points[..., ::-1], fv.y0, fv.y1, fv.x0, fv.x1, 1.0 / fv.dydx0, 1.0 / fv.dydx1, True, "force_velocity_inverse"
    )


@numba.njit(cache=CACHE, error_model="numpy")
def _clamp_activation(p: NDArray[np.float64], activation: float) -> float:
    return min(max(activation, p[AMIN]), 1.0)


@numba.njit(cache=CACHE, error_model="numpy")
def activation_derivative(p: NDArray[np.float64], excitation: float, activation: float) -> float:
    """d activation / dt [1/s]; 0 when activation dynamics are ignored."""
    if p[NO_ACT] != 0.0:
        return 0.0
    a = _clamp_activation(p, activation)
    if excitation > a:
        tau = p[TAU_A] * (0.5 + 1.5 * a)
    else:
        tau = p[TAU_D] / (0.5 + 1.5 * a)
    return (excitation - a) / tau


@numba.njit(cache=CACHE, error_model="numpy")
def pennation_angle(p: NDArray[np.float64], fiber_length: float) -> float:
    """``MuscleFixedWidthPennationModel::calcPennationAngle`` [rad]."""
    if p[ALPHA0] <= _EPS:
        return 0.0
    if fiber_length > p[PEN_LMIN]:
        s = p[HEIGHT] / fiber_length
        return math.asin(s) if s < p[SIN_MAX] else p[PHI_MAX]
    return p[PHI_MAX]


@numba.njit(cache=CACHE, error_model="numpy")
def _pennated_fiber_length(p: NDArray[np.float64], mtu_length: float, tendon_length: float) -> float:
    """``MuscleFixedWidthPennationModel::calcFiberLength``."""
    along = mtu_length - tendon_length
    if along >= p[PEN_LMIN_AT]:
        return math.sqrt(p[HEIGHT] * p[HEIGHT] + along * along)
    return p[PEN_LMIN]


@numba.njit(cache=CACHE, error_model="numpy")
def _damped_velocity(p, fv, fv_inv, a, fal, fpe, fse, cos_phi):
    """``calcDampedNormFiberVelocity``: (normalised velocity, f_v, converged)."""
    fiso, beta = p[FISO], p[BETA]
    tol = max(1.0e-10 * fiso, _SIG * 100.0)
    guess = (fse / max(cos_phi, 0.01) - fpe) / (max(a, 0.01) * max(fal, 0.01))
    v = min(max(_cvd(fv_inv, guess)[0], -1.0), 1.0)
    err, fval = 1.0e10, 0.0
    for _ in range(20):
        if abs(err) <= tol:
            break
        fval, dfv = _cvd(fv, v)
        err = fiso * (a * fal * fval + fpe + beta * v) * cos_phi - fse * fiso
        derr = fiso * (a * fal * dfv + beta) * cos_phi
        if abs(err) > tol and abs(derr) > _SIG:
            v = v - err / derr
        # (OpenSim perturbs v randomly when derr vanishes; impossible with beta > 0)
    return v, fval, abs(err) <= tol


@numba.njit(cache=CACHE, error_model="numpy")
def fiber_velocity_and_force(
    p: NDArray[np.float64],
    afl: NDArray[np.float64],
    fv: NDArray[np.float64],
    fv_inv: NDArray[np.float64],
    fpe: NDArray[np.float64],
    tfl: NDArray[np.float64],
    mtu_length: float,
    mtu_speed: float,
    activation: float,
    fiber_length: float,
) -> tuple[float, float, float, float, int]:
    """Elastic tendon: ``(fibre velocity [m/s], tendon force [N], fibre force [N], pennation [rad], status)``.

    ``fiber_length`` is the state (clamped here to the minimum fibre length as OpenSim does);
    status CLAMPED: fibre at its minimum and shortening (velocity 0, fibre force 0);
    FAILED: OpenSim would throw (undamped singularity, or damped Newton not converged), velocity NaN.
    ``mtu_speed`` is not needed by the equilibrium model (kept for a uniform signature).
    """
    fiso, l_opt, l_slack, beta = p[FISO], p[LOPT], p[LSLACK], p[BETA]
    lce = max(fiber_length, p[LMIN])
    phi = pennation_angle(p, lce)
    cos_phi = math.cos(phi)
    fse = _cvd(tfl, (mtu_length - lce * cos_phi) / l_slack)[0]
    fal = _cvd(afl, lce / l_opt)[0]
    fpas = _cvd(fpe, lce / l_opt)[0]
    a = _clamp_activation(p, activation)
    status = OK
    if p[DAMPED] == 0.0:
        if cos_phi <= _SIG or a <= _SIG or fal <= _SIG:
            return math.nan, fse * fiso, math.nan, phi, FAILED
        fval = (fse / cos_phi - fpas) / (a * fal)
        v = _cvd(fv_inv, fval)[0]
    else:
        v, fval, converged = _damped_velocity(p, fv, fv_inv, a, fal, fpas, fse, cos_phi)
        if not converged:
            return math.nan, fse * fiso, math.nan, phi, FAILED
    dlce = v * p[VMAX] * l_opt
    if (lce <= p[LMIN] and dlce <= 0.0) or lce < p[LMIN]:
        return 0.0, fse * fiso, 0.0, phi, CLAMPED
    return dlce, fse * fiso, fiso * (a * fal * fval + fpas + beta * v), phi, status


@numba.njit(cache=CACHE, error_model="numpy")
def rigid_tendon_force(
    p: NDArray[np.float64],
    afl: NDArray[np.float64],
    fv: NDArray[np.float64],
    fpe: NDArray[np.float64],
    mtu_length: float,
    mtu_speed: float,
    activation: float,
) -> tuple[float, float, float, int]:
    """Rigid tendon: ``(tendon force [N], fibre length [m], fibre velocity [m/s], status)``."""
    fiso, l_opt = p[FISO], p[LOPT]
    lce = max(_pennated_fiber_length(p, mtu_length, p[LSLACK]), p[LMIN])
    phi = pennation_angle(p, lce)
    cos_phi = math.cos(phi)
    if mtu_length - lce * cos_phi < p[LSLACK] - _SIG:  # buckling tendon
        dlce, v, fval = 0.0, 0.0, 1.0
    else:
        dlce = mtu_speed * cos_phi
        v = dlce / (l_opt * p[VMAX])
        fval = _cvd(fv, v)[0]
    if (lce <= p[LMIN] and dlce <= 0.0) or lce < p[LMIN]:
        return 0.0, lce, 0.0, CLAMPED
    a = _clamp_activation(p, activation)
    fm = fiso * (a * _cvd(afl, lce / l_opt)[0] * fval + _cvd(fpe, lce / l_opt)[0] + p[BETA] * v)
    return max(fm, 0.0) * cos_phi, lce, dlce, OK


@numba.njit(cache=CACHE, error_model="numpy")
def _position(p, afl, fpe, tfl, mtu_length, lce):
    """positionFunc + multipliersFunc: (cos, sin, tl_n, fal, dfal, fpe, dfpe, fse, dfse)."""
    phi = pennation_angle(p, lce)
    cph = math.cos(phi)
    tl_n = (mtu_length - lce * cph) / p[LSLACK]
    fal, dfal = _cvd(afl, lce / p[LOPT])
    fp, dfp = _cvd(fpe, lce / p[LOPT])
    fse, dfse = _cvd(tfl, tl_n)
    return cph, math.sin(phi), tl_n, fal, dfal, fp, dfp, fse, dfse


@numba.njit(cache=CACHE, error_model="numpy")
def _partials(p, a, fvv, fm, lce, cph, sph, dfal, dfp, dfse):
    """partialsFunc: (dFmAT/dlce, dFmAT/dlceAT, dFt/dtl, dFt/dlce)."""
    fiso, l_opt = p[FISO], p[LOPT]
    hl = p[HEIGHT] / lce
    dphi = (-hl / lce) / math.sqrt(1.0 - hl * hl)
    dfmat_dlce = fiso * (a * dfal / l_opt * fvv + dfp / l_opt) * cph + fm * (-sph * dphi)
    dft_dtl = dfse * fiso / p[LSLACK]
    return (dfmat_dlce, dfmat_dlce / (cph - lce * sph * dphi), dft_dtl, dft_dtl * (lce * sph * dphi - cph))


@numba.njit(cache=CACHE, error_model="numpy")
def _velocity(p, fv, dml, cph, tl_n, dfmat_dlceat, dft_dtl):
    """velocityFunc (not static): (dlce, dlce_n, fv) from the stiffness-weighted velocity sharing."""
    if abs(dfmat_dlceat + dft_dtl) > _SIG and tl_n > 1.0:
        dtl = dfmat_dlceat / (dfmat_dlceat + dft_dtl) * dml
    else:
        dtl = dml
    dlce = (dml - dtl) * cph
    dlce_n = dlce / (p[VMAX] * p[LOPT])
    return dlce, dlce_n, _cvd(fv, dlce_n)[0]


@numba.njit(cache=CACHE, error_model="numpy")
def equilibrium_fiber_length(
    p: NDArray[np.float64],
    afl: NDArray[np.float64],
    fv: NDArray[np.float64],
    fpe: NDArray[np.float64],
    tfl: NDArray[np.float64],
    activation: float,
    mtu_length: float,
    mtu_speed: float = 0.0,
    static_solution: bool = True,
) -> tuple[float, float, float, int]:
    """``estimateMuscleFiberState`` as ``computeFiberEquilibrium`` calls it: ``(fibre length [m],
    tendon force [N], fibre velocity estimate [m/s], status)``.

    ``static_solution`` and ``mtu_speed`` are those of ``estimateMuscleFiberState`` (static when
    |speed| < SignificantReal). OpenSim 4.6's ``computeFiberEquilibrium(s, solveForVelocity)`` passes
    ``solveForVelocity`` as ``staticSolution`` with speed 0 when it is false, so the solution it sets
    (``equilibrateMuscles``) is always the static one: the default here. Status CLAMPED: fibre at its
    lower bound (OpenSim warns); FAILED: not converged (OpenSim throws). Rigid tendon: the fibre length
    of :func:`rigid_tendon_force` (OpenSim does nothing).
    """
    fiso, beta, lmin = p[FISO], p[BETA], p[LMIN]
    ma = _clamp_activation(p, activation)
    if p[RIGID] != 0.0:
        f, lce, dlce, st = rigid_tendon_force(p, afl, fv, fpe, mtu_length, mtu_speed, activation)
        return lce, f, dlce, OK
    tol = max(1e-8 * fiso, _SIG * 10.0)
    static = static_solution or abs(mtu_speed) < _SIG
    lce = max(_pennated_fiber_length(p, mtu_length, p[LSLACK] * 1.01), lmin)
    fvv, dlce, dlce_n = 1.0, 0.0, 0.0
    cph, sph, tl_n, fal, dfal, fp, dfp, fse, dfse = _position(p, afl, fpe, tfl, mtu_length, lce)
    fm = fiso * (ma * fal * fvv + fp + beta * dlce_n)
    dfmat_dlce, dfmat_dlceat, dft_dtl, dft_dlce = _partials(p, ma, fvv, fm, lce, cph, sph, dfal, dfp, dfse)
    if not static:
        dlce, dlce_n, fvv = _velocity(p, fv, mtu_speed, cph, tl_n, dfmat_dlceat, dft_dtl)
    fm = fiso * (ma * fal * fvv + fp + beta * dlce_n)
    ferr = fm * cph - fse * fiso
    dfmat_dlce, dfmat_dlceat, dft_dtl, dft_dlce = _partials(p, ma, fvv, fm, lce, cph, sph, dfal, dfp, dfse)
    ferr_prev, lce_prev = ferr, lce
    it = 0
    while abs(ferr) > tol and it < 200:
        dferr = dfmat_dlce - dft_dlce
        h = 1.0
        while abs(ferr) >= abs(ferr_prev):
            delta = -h * ferr_prev / dferr
            if abs(delta) > _SIG:
                lce = lce_prev + delta
            else:  # stagnated: approach from the other side
                lce = lce_prev - np.sign(delta) * _SQRT_EPS
                h = 0.0
            lce = max(lce, lmin)
            cph, sph, tl_n, fal, dfal, fp, dfp, fse, dfse = _position(p, afl, fpe, tfl, mtu_length, lce)
            fm = fiso * (ma * fal * fvv + fp + beta * dlce_n)
            ferr = fm * cph - fse * fiso
            if h <= _SQRT_EPS:
                break
            h = 0.5 * h
        ferr_prev, lce_prev = ferr, lce
        dfmat_dlce, dfmat_dlceat, dft_dtl, dft_dlce = _partials(p, ma, fvv, fm, lce, cph, sph, dfal, dfp, dfse)
        if not static:
            dlce, dlce_n, fvv = _velocity(p, fv, mtu_speed, cph, tl_n, dfmat_dlceat, dft_dtl)
        it += 1
    if abs(ferr) < tol:
        return max(lce, lmin), fse * fiso, dlce, OK
    if lce <= lmin:
        cph = math.cos(pennation_angle(p, lmin))
        return lmin, _cvd(tfl, (mtu_length - lmin * cph) / p[LSLACK])[0] * fiso, 0.0, CLAMPED
    return lce, fse * fiso, dlce, FAILED
