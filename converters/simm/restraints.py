"""SIMM's joint restraint torques as OpenSim CoordinateLimitForces, fitted, with the error measured.

The Dynamics Pipeline (FORMAT_NOTES.md section 2.3) pushes a gencoord back into its range: below it with
``+f_min(range_start - q)``, above it with ``-f_max(q - range_end)``, ``q`` in the gencoord's file units
(degrees if rotational, else m) and the torque in N m (or N). The runtime applies restraints as OpenSim's
CoordinateLimitForce, ``k (q - limit)`` blended in over ``transition`` by a quintic step, so each
gencoord's pair of functions becomes one such force: limits at the range ends, no damping (SIMM's have
none), and the two stiffnesses and the one transition fitted to the functions by least squares over
their own x span. Outside that span both are straight lines; the fit's error is measured on the span.

The fit is separable (:func:`fit_limit_force`): for a given transition each stiffness is a one-parameter
linear least-squares problem with a closed form, so only the transition is searched, on a geometric grid
and then by Brent's method. Every sum is :func:`math.fsum` and nothing goes through BLAS, so the fit
gives the same bits on any machine (scipy's ``least_squares`` stopped at its tolerances wherever the
BLAS kernel's rounding led it: one function on both sides got stiffnesses 1.7e-10 apart, and other
kernels (``OPENBLAS_CORETYPE=Prescott``) wrote other bits, enough to flip a run on the edge of stability).

A whole-range ``restraint fN`` (a torque for every q, not only past the range) has no such form, nor has a
restraint on one side only (a CoordinateLimitForce needs both stiffnesses): those stay unconverted.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize_scalar

from converters.errors import ModelError
from converters.model import Approximation, Coordinate, CoordinateLimitForce, MotionType
from converters.simm.functions import SimmFunction, resolve, to_model_function
from converters.simm.records import SimmGencoord, Skipped

__all__ = ["RestraintFit", "convert_restraints", "fit_limit_force"]

_SAMPLES = 200
_GRID_RATIO = 0.875  # transitions tried: span * 0.875**j (exact in binary) down to 1e-6 span, 104 of them
_SMALLEST_TRANSITION = 1e-6  # of the span (the former least-squares bound)
_SMALLEST_STIFFNESS = 1e-9  # [N m/deg or N/m]: a CoordinateLimitForce needs both stiffnesses positive
_WHOLE_RANGE = "a torque f(q) over the whole range has no CoordinateLimitForce form; not applied"
_REPARAMETRIZED = "its coordinate is carried by one of its DOFs' angles, which its range does not bound; not applied"
_ONE_SIDED = (
    "a restraint on one side only: a CoordinateLimitForce needs a stiffness on both sides "
    "(OpenSim divides by each in its damping term); not applied"
)


@dataclass(frozen=True)
class RestraintFit:
    force: CoordinateLimitForce
    approximation: Approximation


def convert_restraints(
    gencoords: dict[str, SimmGencoord],
    coordinates: dict[str, Coordinate],
    functions: dict[int, SimmFunction],
    reparametrized: frozenset[str] = frozenset(),
) -> tuple[list[RestraintFit], list[Skipped]]:
    """A fitted CoordinateLimitForce per gencoord with both restraint functions; what cannot be one, skipped.

    ``reparametrized``: gencoords whose coordinate carries another value (one of their DOFs' angles,
    :mod:`converters.simm.reparametrize`), so that their range ends are no limits of it.
    """
    fits, skipped = [], []
    for name, gc in gencoords.items():
        if name not in coordinates:
            continue
        restraints = [r for r in (gc.restraint, gc.min_restraint, gc.max_restraint) if r is not None]
        if name in reparametrized and restraints:
            skipped.append(Skipped("restraint", f"{name} (f{restraints[0][0]})", _REPARAMETRIZED, restraints[0][1]))
            continue
        if gc.restraint is not None and gc.restraint_active:
            skipped.append(Skipped("restraint", f"{name} (f{gc.restraint[0]})", _WHOLE_RANGE, gc.restraint[1]))
            continue
        given = [
            (label, r)
            for label, r in (("minrestraint", gc.min_restraint), ("maxrestraint", gc.max_restraint))
            if r is not None
        ]
        if len(given) == 1:
            label, (number, origin) = given[0]
            skipped.append(Skipped(label, f"{name} (f{number})", _ONE_SIDED, origin))
        elif given:
            fits.append(_fit(gc, coordinates[name], functions))
    return fits, skipped


def _fit(gc: SimmGencoord, coordinate: Coordinate, functions: dict[int, SimmFunction]) -> RestraintFit:
    assert gc.min_restraint is not None and gc.max_restraint is not None
    low = resolve(functions, *gc.min_restraint)
    high = resolve(functions, *gc.max_restraint)
    # The force's numbers are in the file's units, as an .osim's: degrees for a rotational coordinate.
    rotational = coordinate.motion_type is MotionType.ROTATIONAL
    unit, per = ("N m", "deg") if rotational else ("N", "m")
    x_low, f_low = _samples(low)
    x_high, f_high = _samples(high)
    span = max(x_low[-1], x_high[-1])
    if span <= 0.0:
        raise ModelError(
            gc.origin.file,
            gc.origin.element,
            f"gencoord {gc.name}: its restraint functions "
            f"f{low.number} and f{high.number} end at x <= 0, so they give no torque past its range",
        )
    k_low, k_high, transition, error = fit_limit_force(x_low, f_low, x_high, f_high)
    lo, hi = gc.range
    source = f"{gc.origin.file}: {gc.origin.element} (gencoord {gc.name}: f{low.number}, f{high.number})"
    force = CoordinateLimitForce(
        f"{gc.name}_restraint",
        gc.name,
        upper_stiffness=k_high,
        upper_limit=hi,
        lower_stiffness=k_low,
        lower_limit=lo,
        damping=0.0,
        transition=transition,
        source=source,
    )
    what = (
        f"SIMM restraint functions of {gc.name} (f{low.number} below its range, f{high.number} above) as a "
        f"CoordinateLimitForce: stiffness {k_low:.4g} / {k_high:.4g} {unit}/{per}, transition "
        f"{transition:.4g} {per}; error over the functions' span, 0-{span:g} {per} past the range"
    )
    return RestraintFit(force, Approximation(what, source, error, unit))


def fit_limit_force(
    x_low: np.ndarray, f_low: np.ndarray, x_high: np.ndarray, f_high: np.ndarray
) -> tuple[float, float, float, float]:
    """``(k_low, k_high, transition, max error)`` of the CoordinateLimitForce closest to the torques
    ``f_low`` [N m or N] at excursions ``x_low`` [deg or m] past the lower limit, and ``f_high`` at
    ``x_high`` past the upper, in the least-squares sense.

    Stiffnesses in torque per excursion unit, transition and error in the excursion's and torque's units.
    The same inputs give the same bits on any IEEE machine; equal sides give equal stiffnesses.
    """
    span = max(float(x_low[-1]), float(x_high[-1]))
    if span <= 0.0:
        raise ValueError("restraint functions need samples past the range end (x > 0)")

    def cost(transition: float) -> float:
        return _side(x_low, f_low, transition)[1] + _side(x_high, f_high, transition)[1]

    # a geometric grid by exact products (no exp or log: libm may round them differently per CPU)
    grid = [span]
    while grid[-1] * _GRID_RATIO >= _SMALLEST_TRANSITION * span:
        grid.append(grid[-1] * _GRID_RATIO)
    costs = [cost(w) for w in grid]
    best = int(np.argmin(costs))  # the first of equal costs: the largest, smoothest transition
    bracket = (grid[min(best + 1, len(grid) - 1)], grid[max(best - 1, 0)])
    # Brent's method (pure arithmetic); it stops at about sqrt(machine eps) relative to the transition
    found = minimize_scalar(cost, bounds=bracket, method="bounded", options={"xatol": 1e-12 * grid[best]})
    # Brent's point only where it is better: transitions below the samples' spacing all cost the same
    transition = float(found.x) if found.fun < costs[best] else grid[best]
    k_low = _side(x_low, f_low, transition)[0]
    k_high = _side(x_high, f_high, transition)[0]
    error = max(
        float(np.abs(_limit_force(x, k, transition) - f).max())
        for x, f, k in ((x_low, f_low, k_low), (x_high, f_high, k_high))
    )
    return k_low, k_high, transition, error


def _side(excursion: np.ndarray, torque: np.ndarray, transition: float) -> tuple[float, float]:
    """``(stiffness, squared error)``: the closed-form least-squares stiffness of one side at ``transition``
    (the force is linear in its stiffness) and its sum of squared residuals, exactly rounded sums."""
    shape = _limit_force(excursion, 1.0, transition)
    norm = math.fsum(shape * shape)
    stiffness = math.fsum(shape * torque) / norm if norm > 0.0 else 0.0
    stiffness = max(stiffness, _SMALLEST_STIFFNESS)
    residual = _limit_force(excursion, stiffness, transition) - torque
    return stiffness, math.fsum(residual * residual)


def _samples(function: SimmFunction) -> tuple[np.ndarray, np.ndarray]:
    """The function on its own span from 0 (the range end): excursion past the range and torque."""
    model_function = to_model_function(function)
    x = np.linspace(0.0, max(function.x[-1], 0.0), _SAMPLES)
    return x, np.array([model_function.value(v) for v in x])


def _limit_force(excursion: np.ndarray, stiffness: float, transition: float) -> np.ndarray:
    """CoordinateLimitForce's restoring force magnitude ``excursion`` past a limit (OpenSim 4.6, quintic step)."""
    t = np.clip(excursion / transition, 0.0, 1.0)
    # t * t * t, not t ** 3: products are exactly rounded everywhere, a vectorised pow need not be
    return stiffness * (t * t * t) * (10.0 + t * (6.0 * t - 15.0)) * excursion
