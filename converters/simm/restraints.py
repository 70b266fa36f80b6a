"""SIMM's joint restraint torques as OpenSim CoordinateLimitForces, fitted, with the error measured.

The Dynamics Pipeline (FORMAT_NOTES.md section 2.3) pushes a gencoord back into its range: below it with
``+f_min(range_start - q)``, above it with ``-f_max(q - range_end)``, ``q`` in the gencoord's file units
(degrees if rotational, else m) and the torque in N m (or N). The runtime applies restraints as OpenSim's
CoordinateLimitForce, ``k (q - limit)`` blended in over ``transition`` by a quintic step, so each
gencoord's pair of functions becomes one such force: limits at the range ends, no damping (SIMM's have
none), and the two stiffnesses and the one transition fitted to the functions by least squares over
their own x span. Outside that span both are straight lines; the fit's error is measured on the span.

A whole-range ``restraint fN`` (a torque for every q, not only past the range) has no such form, nor has a
restraint on one side only (a CoordinateLimitForce needs both stiffnesses): those stay unconverted.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from converters.model import Approximation, Coordinate, CoordinateLimitForce, MotionType
from converters.simm.functions import SimmFunction, resolve, to_model_function
from converters.simm.records import SimmGencoord, Skipped

__all__ = ["RestraintFit", "convert_restraints"]

_SAMPLES = 200
_WHOLE_RANGE = "a torque f(q) over the whole range has no CoordinateLimitForce form; not applied"
_REPARAMETRIZED = "its coordinate is carried by one of its DOFs' angles, which its range does not bound; not applied"
_ONE_SIDED = ("a restraint on one side only: a CoordinateLimitForce needs a stiffness on both sides "
              "(OpenSim divides by each in its damping term); not applied")


@dataclass(frozen=True)
class RestraintFit:
    force: CoordinateLimitForce
    approximation: Approximation


def convert_restraints(gencoords: dict[str, SimmGencoord], coordinates: dict[str, Coordinate],
                       functions: dict[int, SimmFunction],
                       reparametrized: frozenset[str] = frozenset()) -> tuple[list[RestraintFit], list[Skipped]]:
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
        given = [(label, r) for label, r in (("minrestraint", gc.min_restraint), ("maxrestraint", gc.max_restraint))
                 if r is not None]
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

    def residuals(p: np.ndarray) -> np.ndarray:
        k_low, k_high, transition = p
        return np.concatenate([_limit_force(x_low, k_low, transition) - f_low,
                               _limit_force(x_high, k_high, transition) - f_high])

    start = np.array([_end_slope(low), _end_slope(high), 0.1 * span])
    fit = least_squares(residuals, start, bounds=([1e-9, 1e-9, 1e-6 * span], [np.inf, np.inf, span]))
    k_low, k_high, transition = (float(v) for v in fit.x)
    error = float(np.abs(residuals(fit.x)).max())
    lo, hi = gc.range
    source = f"{gc.origin.file}: {gc.origin.element} (gencoord {gc.name}: f{low.number}, f{high.number})"
    force = CoordinateLimitForce(f"{gc.name}_restraint", gc.name, upper_stiffness=k_high, upper_limit=hi,
                                 lower_stiffness=k_low, lower_limit=lo, damping=0.0, transition=transition,
                                 source=source)
    what = (f"SIMM restraint functions of {gc.name} (f{low.number} below its range, f{high.number} above) as a "
            f"CoordinateLimitForce: stiffness {k_low:.4g} / {k_high:.4g} {unit}/{per}, transition "
            f"{transition:.4g} {per}; error over the functions' span, 0-{span:g} {per} past the range")
    return RestraintFit(force, Approximation(what, source, error, unit))


def _samples(function: SimmFunction) -> tuple[np.ndarray, np.ndarray]:
    """The function on its own span from 0 (the range end): excursion past the range and torque."""
    model_function = to_model_function(function)
    x = np.linspace(0.0, max(function.x[-1], 0.0), _SAMPLES)
    return x, np.array([model_function.value(v) for v in x])


def _end_slope(function: SimmFunction) -> float:
    dx = function.x[-1] - function.x[0]
    return max((function.y[-1] - function.y[0]) / dx, 1e-6) if dx > 0 else 1.0


def _limit_force(excursion: np.ndarray, stiffness: float, transition: float) -> np.ndarray:
    """CoordinateLimitForce's restoring force magnitude ``excursion`` past a limit (OpenSim 4.6, quintic step)."""
    t = np.clip(excursion / transition, 0.0, 1.0)
    return stiffness * t ** 3 * (10.0 + t * (6.0 * t - 15.0)) * excursion
