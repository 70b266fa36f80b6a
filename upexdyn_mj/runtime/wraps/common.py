"""What every compiled wrap shares: OpenSim's return codes, wrap methods and the result buffer.

A wrap function is OpenSim 4.6's ``WrapObject::wrapLine`` of its class, in numba::

    code = wrap_<kind>(p1, p2, dims, wrap_axis, wrap_sign, method, single_wrap, previous, result)

- ``p1``, ``p2``: float64[3], the segment's end points in the wrap object's frame [m]
  (``WrapObject::wrapPathSegment`` has already moved them there);
- ``dims``: float64[:], the object's dimensions [m]: sphere ``[radius]``, cylinder
  ``[radius, length]``, ellipsoid ``[rx, ry, rz]``, torus ``[inner_radius, outer_radius]``;
- ``wrap_axis`` (0, 1, 2) and ``wrap_sign`` (-1, 0 for all quadrants, +1): OpenSim's
  ``_wrapAxis``/``_wrapSign`` from the ``quadrant`` property (``WrapObject::extendFinalizeFromProperties``);
- ``method``: :data:`HYBRID`, :data:`MIDPOINT` or :data:`AXIAL` (``PathWrap::WrapMethod``; only the
  ellipsoid reads it);
- ``single_wrap``: ``WrapResult::singleWrap``, true when the path has one wrap (the cylinder reads it);
- ``previous``: float64[RESULT_SIZE], the ``PathWrap``'s previous wrap (``getPreviousWrap``), read only;
  a never-wrapped or reset one is :func:`reset_previous`;
- ``result``: float64[RESULT_SIZE], written: the ``WrapResult`` after ``wrapLine``, in the wrap
  object's frame, un-normalized as ``wrapLine`` leaves it (r1, r2, c1, sv, factor, wrap_path_length)
  and ``aFlag`` at :data:`FLAG` (1.0 or 0.0);
- ``code``: ``WrapObject::WrapAction``, :data:`NO_WRAP` ... :data:`MANDATORY_WRAP`.

The caller (the path engine, as ``GeometryPath::applyWrapObjects``) keeps ``result`` as the next
``previous`` when it picks the wrap (:func:`keep_as_previous`), and resets ``previous`` when the path
does not wrap (:func:`reset_previous`); a new path starts from :func:`fresh_previous`. OpenSim's quirks
are kept: ``WrapResult::operator=`` sets ``factor`` to NaN, so a previous wrap's ``factor`` is always
NaN (and ``previous.r1 * previous.factor`` NaN); ``resetPreviousWrap`` leaves ``c1`` as it was.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "NO_WRAP",
    "INSIDE_RADIUS",
    "WRAPPED",
    "MANDATORY_WRAP",
    "HYBRID",
    "MIDPOINT",
    "AXIAL",
    "R1",
    "R2",
    "C1",
    "SV",
    "FACTOR",
    "LENGTH",
    "FLAG",
    "RESULT_SIZE",
    "fresh_previous",
    "reset_previous",
    "keep_as_previous",
]

NO_WRAP, INSIDE_RADIUS, WRAPPED, MANDATORY_WRAP = 0, 1, 2, 3
"""``WrapObject::WrapAction``"""
HYBRID, MIDPOINT, AXIAL = 0, 1, 2
"""``PathWrap::WrapMethod``"""
R1, R2, C1, SV = 0, 3, 6, 9
"""offsets of the 3-vectors in a result buffer"""
FACTOR, LENGTH, FLAG = 12, 13, 14
"""``factor``, ``wrap_path_length`` [m], ``aFlag``"""
RESULT_SIZE = 16


def fresh_previous(previous: np.ndarray) -> None:
    """A new ``PathWrap``'s previous wrap: a default ``WrapResult`` (all NaN), then ``resetPreviousWrap``."""
    previous[:] = np.nan
    reset_previous(previous)


def reset_previous(previous: np.ndarray) -> None:
    """``PathWrap::resetPreviousWrap``: r1, r2 and sv at -inf, wrap_path_length 0; c1 and factor untouched."""
    previous[R1 : R1 + 3] = -np.inf
    previous[R2 : R2 + 3] = -np.inf
    previous[SV : SV + 3] = -np.inf
    previous[LENGTH] = 0.0


def keep_as_previous(result: np.ndarray, previous: np.ndarray) -> None:
    """``PathWrap::setPreviousWrap(result)``: a copy whose factor is NaN (``WrapResult::operator=``)."""
    previous[:] = result
    previous[FACTOR] = np.nan
