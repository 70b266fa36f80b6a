"""Schutte1993Muscle_Deprecated as OpenSim 4.6 computes it, compiled with numba.

The reference for the MuJoCo actuator callbacks of the next step: plain
functions of packed float arrays, so a ``cfunc`` can call them per muscle per
step. Everything is OpenSim's ``Schutte1993Muscle_Deprecated``
(``computeActuation``, ``calcTendonForce``, ``calcNonzeroPassiveForce``,
``calcFiberVelocity``, ``computeIsometricForce``) and
``ActivationFiberLengthMuscle_Deprecated::calcPennation``:

- activation: ``da/dt = (u - a)(a1 u + a2) / time_scale`` when ``u >= a``,
  else ``(u - a) a2 / time_scale``;
- compliant tendon: force from the tendon force-strain spline, zero below
  slack; passive fibre force from its spline (or, when the file gives none,
  ``exp(8 (l - 1)) / exp(4)``) plus ``damping * v``;
- fibre velocity from the damped, inverted Hill law with OpenSim's constants
  (kv 0.15, slope 0.13, fmax 1.4); the file's ``force_velocity_curve`` is not
  used by OpenSim 4.6 and is not used here;
- initial fibre length from OpenSim's isometric iteration (error 0.01 N).

Units: SI, with OpenSim's normalisation inside (lengths by the optimal fibre
length, forces by the maximum isometric force, time by ``time_scale``).
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numpy.typing import NDArray

from converters.mjcf.actuators import pack_spline
from converters.mjcf.schema import SCHUTTE_PARAMETERS
from upexdyn_mj.runtime.registry import CACHE  # numba caches the compiled code, stamped by every runtime source

__all__ = ["PARAMETERS", "pack_parameters", "pack_spline", "spline_value", "derivatives", "isometric", "NO_SPLINE"]

PARAMETERS = SCHUTTE_PARAMETERS
"""order of the packed parameter array (the MJCF's, :mod:`converters.mjcf.actuators`)"""
NO_SPLINE = np.zeros(1)
"""packed 'no spline': the passive force then is OpenSim's exponential default"""
_ROUNDOFF = 1e-7  # OpenSim's ROUNDOFF_ERROR
_EQUAL = 1e-8  # EQUAL_WITHIN_ERROR's tolerance


def pack_parameters(values: dict[str, float]) -> NDArray[np.float64]:
    return np.array([float(values[name]) for name in PARAMETERS])


@numba.njit(cache=CACHE)
def spline_value(packed: NDArray[np.float64], x: float) -> float:
    """SimmSpline value, linear beyond the end knots (as converters.functions.CubicSpline)."""
    n = int(packed[0])
    xs = packed[1 : 1 + n]
    ys = packed[1 + n : 1 + 2 * n]
    b = packed[1 + 2 * n : 1 + 3 * n]
    c = packed[1 + 3 * n : 1 + 4 * n]
    d = packed[1 + 4 * n : 1 + 5 * n]
    if x < xs[0]:
        return ys[0] + (x - xs[0]) * b[0]
    if x > xs[n - 1]:
        return ys[n - 1] + (x - xs[n - 1]) * b[n - 1]
    # np.searchsorted(xs, x) (side left) by hand: numba's lives in numba.np.arraymath, whose import (it
    # brings scipy.linalg, 0.4 s) a process loading this code from the cache would otherwise pay
    lo, hi = 0, n
    while lo < hi:
        mid = (lo + hi) // 2
        if xs[mid] < x:
            lo = mid + 1
        else:
            hi = mid
    k = lo - 1
    if k < 0:
        k = 0
    if k > n - 2:
        k = n - 2
    dx = x - xs[k]
    return ys[k] + dx * (b[k] + dx * (c[k] + dx * d[k]))


@numba.njit(cache=CACHE)
def _pennation(fiber_length: float, optimal_length: float, pennation_at_optimal: float) -> float:
    if fiber_length < 2.220446049250313e-16:
        return 0.0
    value = optimal_length * math.sin(pennation_at_optimal) / fiber_length
    if math.isnan(value) or value <= 0.0:
        return 0.0
    if value >= 1.0:
        return math.pi / 2.0
    return math.asin(value)


@numba.njit(cache=CACHE)
def _passive(passive: NDArray[np.float64], norm_fiber_length: float, damping: float, norm_velocity: float) -> float:
    if passive.shape[0] == 1:
        force = math.exp(8.0 * (norm_fiber_length - 1.0)) / math.exp(4.0)
    else:
        force = spline_value(passive, norm_fiber_length)
    return force + damping * norm_velocity


@numba.njit(cache=CACHE)
def _fiber_velocity(activation: float, active: float, velocity_force: float, damping: float) -> float:
    kv, slope_k, fmax = 0.15, 0.13, 1.4
    if velocity_force < -damping:
        return velocity_force / damping
    if velocity_force < activation * active:
        c = kv * (velocity_force - activation * active) / damping
        b = -kv * (velocity_force / kv + activation * active + damping) / damping
        return (-b - math.sqrt(b * b - 4.0 * c)) / 2.0
    c = -(slope_k * kv / (damping * (kv + 1.0))) * (velocity_force - activation * active)
    b = -(velocity_force / damping - fmax * activation * active / damping - slope_k * kv / (kv + 1.0))
    return (-b + math.sqrt(b * b - 4.0 * c)) / 2.0


@numba.njit(cache=CACHE)
def derivatives(
    p: NDArray[np.float64],
    tendon: NDArray[np.float64],
    active_fl: NDArray[np.float64],
    passive: NDArray[np.float64],
    length: float,
    lengthening_speed: float,
    excitation: float,
    activation: float,
    fiber_length: float,
) -> tuple[float, float, float, float]:
    """``(d activation/dt [1/s], d fibre length/dt [m/s], tendon force [N], passive force [N])``."""
    f_max, l_opt, l_slack, alpha_opt, time_scale, a1, a2, damping = p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7]
    if excitation >= activation:
        activation_dot = (excitation - activation) * (a1 * excitation + a2)
    else:
        activation_dot = (excitation - activation) * a2
    norm_fiber = fiber_length / l_opt
    ca = math.cos(_pennation(norm_fiber, 1.0, alpha_opt))
    norm_mtu = length / l_opt
    norm_tendon = norm_mtu - norm_fiber * ca
    rest = l_slack / l_opt
    strain = (norm_tendon - rest) / rest
    tendon_force = 0.0 if strain < 0.0 else spline_value(tendon, strain)
    passive_force = _passive(passive, norm_fiber, damping, 0.0)
    active = spline_value(active_fl, norm_fiber)
    if active < 0.0:
        active = 0.0
    if abs(ca) <= _EQUAL:
        if abs(tendon_force) <= _EQUAL:
            fiber_dot = 0.0
        else:
            h = norm_mtu - l_slack
            w = l_opt * math.sin(alpha_opt)
            new_length = math.sqrt(h * h + w * w) / l_opt
            new_ca = math.cos(_pennation(new_length, 1.0, alpha_opt))
            fiber_dot = lengthening_speed * time_scale / l_opt * new_ca
    else:
        velocity_force = tendon_force / ca - passive_force
        if velocity_force < 0.0:
            velocity_force = 0.0
        fiber_dot = _fiber_velocity(activation, active, velocity_force, damping)
    return (activation_dot / time_scale, fiber_dot * l_opt / time_scale, tendon_force * f_max, passive_force * f_max)


@numba.njit(cache=CACHE)
def isometric(
    p: NDArray[np.float64],
    tendon: NDArray[np.float64],
    active_fl: NDArray[np.float64],
    passive: NDArray[np.float64],
    length: float,
    activation: float,
) -> tuple[float, float]:
    """OpenSim's computeIsometricForce: ``(fibre length [m], tendon force [N])`` at equilibrium."""
    f_max, l_opt, l_slack, alpha_opt, damping = p[0], p[1], p[2], p[3], p[7]
    if l_opt < _ROUNDOFF:
        return 0.0, 0.0
    width = l_opt * math.sin(alpha_opt)
    if l_slack < _ROUNDOFF:
        cos_factor = math.cos(math.atan(width / length))
        fiber = length / cos_factor
        active = max(spline_value(active_fl, fiber / l_opt), 0.0) * activation * f_max
        passive_force = _passive(passive, fiber / l_opt, damping, 0.0) * f_max
        return fiber, (active + passive_force) * cos_factor
    if length < l_slack:
        return width, 0.0
    fiber, cos_factor, tendon_length = _lengths(l_opt, length, l_opt, l_slack, alpha_opt, width)
    if tendon_length == l_slack and fiber < width:
        fiber = width
    error = 0.0
    old_fiber = np.nan
    tendon_force = 0.0
    for i in range(100):
        active = max(spline_value(active_fl, fiber / l_opt), 0.0) * activation
        passive_force = max(_passive(passive, fiber / l_opt, damping, 0.0), 0.0)
        fiber_force = (active + passive_force) * f_max * cos_factor
        strain = tendon_length / l_slack - 1.0
        tendon_force = 0.0 if strain < 0.0 else spline_value(tendon, strain) * f_max
        old_error = error
        error = tendon_force - fiber_force
        if abs(error) <= 0.01:
            break
        if i == 0:
            old_error = error
        if (error >= 0.0) != (old_error >= 0.0):
            percent = abs(error) / (abs(error) + abs(old_error))
            previous = old_fiber
            old_fiber = fiber
            fiber += percent * (previous - fiber)
        else:
            tendon_stiffness = spline_value(tendon, strain) * f_max / l_slack  # OpenSim's "stiffness" is a force
            min_stiffness = (active + passive_force) * 1200.0 * f_max / (32.0 * l_slack)
            if tendon_stiffness < min_stiffness:
                tendon_stiffness = min_stiffness
            fiber_stiffness = (
                f_max
                / l_opt
                * (spline_value(active_fl, fiber / l_opt) + _passive(passive, fiber / l_opt, damping, 0.0))
            )
            change = abs(error / (fiber_stiffness / cos_factor + tendon_stiffness))
            if abs(change / l_opt) > 0.5:
                change = 0.5 * l_opt
            old_fiber = fiber
            fiber = fiber + change if error > 0.0 else fiber - change
        fiber, cos_factor, tendon_length = _lengths(fiber, length, l_opt, l_slack, alpha_opt, width)
    return fiber, tendon_force


@numba.njit(cache=CACHE)
def _lengths(
    fiber: float, length: float, l_opt: float, l_slack: float, alpha_opt: float, width: float
) -> tuple[float, float, float]:
    """``(fibre length, cos pennation, tendon length)`` for a fibre-length guess; a tendon shorter than
    slack is held at slack and the fibre takes the rest of the length (computeIsometricForce)."""
    cos_factor = math.cos(_pennation(fiber, l_opt, alpha_opt))
    tendon_length = length - fiber * cos_factor
    if tendon_length < l_slack:
        tendon_length = l_slack
        cos_factor = math.cos(math.atan(width / (length - tendon_length)))
        fiber = (length - tendon_length) / cos_factor
    return fiber, cos_factor, tendon_length
