"""A ConditionalPathPoint as a point that slides onto its neighbour.

OpenSim drops a conditional point outside its coordinate range, so the path
runs straight from the previous to the next point. When a neighbour sits on
the same body, that is the same as moving the conditional point onto the
neighbour (a zero-length segment). So the point becomes a MovingPathPoint:
``location(q) = active + s(q) (anchor - active)`` with ``s`` 0 in the range
and 1 outside it. MuJoCo's joint equalities are polynomials of degree 4, so
``s`` is a quartic: the least-squares fit of OpenSim's step over the
coordinate's range, which the harness then refits to OpenSim's lengths. The
step's sharp edge is what the quartic cannot follow; the path report measures
what that costs.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from converters.functions import Polynomial
from converters.mjcf.coupling import sample_range
from converters.model import GeometryPath, LocationFunction, Model, PathPoint

__all__ = ["anchor_of", "step_fit", "sliding_point"]


def anchor_of(path: GeometryPath, index: int, kept: set[int]) -> PathPoint | None:
    """The nearest kept neighbour on the same body and frame as point ``index`` (previous first)."""
    point = path.points[index]
    for j in (index - 1, index + 1):
        if (
            j in kept
            and 0 <= j < len(path.points)
            and path.points[j].frame == point.frame
            and path.points[j].moving is None
        ):
            return path.points[j]
    return None


def step_fit(model: Model, point: PathPoint) -> tuple[float, ...]:
    """Quartic ``s(q)`` (highest degree first) nearest to 0 inside the active range and 1 outside."""
    assert point.active_range is not None
    r = point.active_range
    q = sample_range(model, r.coordinate)
    step = np.where((q >= r.lo - 1e-5) & (q <= r.hi + 1e-5), 0.0, 1.0)
    return tuple(float(c) for c in np.polyfit(q, step, 4))


def sliding_point(point: PathPoint, anchor: PathPoint, coefficients: tuple[float, ...]) -> PathPoint:
    """``point`` as a MovingPathPoint sliding onto ``anchor`` by ``s(q) = polyval(coefficients, q)``."""
    assert point.active_range is not None
    active: NDArray[np.float64] = np.asarray(point.location_m, dtype=float)
    offset = np.asarray(anchor.location_m, dtype=float) - active
    s = np.asarray(coefficients, dtype=float)
    functions = []
    for k in range(3):
        c = s * offset[k]
        c[-1] += active[k]
        functions.append(LocationFunction(point.active_range.coordinate, Polynomial(tuple(float(v) for v in c))))
    return PathPoint(
        point.name, point.frame, point.location_m, (functions[0], functions[1], functions[2]), None, point.source
    )
