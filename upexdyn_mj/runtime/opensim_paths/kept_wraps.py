"""Wraps kept between path computations: a segment back at its ends reuses its wrap (compiled).

A slot holds a wrap's inputs (both ends in the wrap frame, the previous wrap), its code and result, in the
layout of the engine's per-computation memo, then the computation it was last used in.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from upexdyn_mj.runtime.registry import CACHE
from upexdyn_mj.runtime.wraps.common import RESULT_SIZE

__all__ = ["recall_kept", "keep_wrap", "NEAR_SLOTS", "NEAR_COLUMNS", "NEAR_M", "ELLIPSOID"]

_KEY = 6 + RESULT_SIZE  # both ends in the wrap frame, the previous wrap
MEMO_COLUMNS = _KEY + 1 + RESULT_SIZE  # ... then its code and its result
ELLIPSOID = 2  # tables.WRAP_KINDS["ellipsoid"]
NEAR_SLOTS = 4
"""wrap results kept per path wrap between computations (:func:`compute_path`'s ``near``)"""
NEAR_COLUMNS = MEMO_COLUMNS + 1  # a remembered wrap, then the computation it was last used in
NEAR_M = 1e-13
"""ends of a segment closer than this to a kept wrap's [m] reuse its result: a segment between bodies that do
not move relative to each other (the wrist and hand wraps of an elbow experiment) comes back at the same
ends up to round-off, 1e-16 m, and the tangent points and length move less than the ends do"""


@njit(cache=CACHE, error_model="numpy")
def recall_kept(
    near: np.ndarray,
    w: int,
    ends: np.ndarray,
    previous_bits: np.ndarray,
    result: np.ndarray,
    clock: float,
    with_previous: bool,
) -> int:
    """The code of a wrap kept for path wrap ``w`` whose ends are within :data:`NEAR_M` of ``ends`` (and,
    ``with_previous``, whose previous wrap is this one, bit for bit), its result into ``result``; or -1.

    Only the ellipsoid reads the previous wrap (its c1, where its 3-d closest-point search fails); the
    sphere, cylinder and torus read it only through a factor that is always NaN, so their results do
    not depend on it (the wrap ports' tests), and a kept one serves whatever the previous wrap was."""
    bits = near.view(np.uint64)
    for s in range(NEAR_SLOTS):
        if near[w, s, MEMO_COLUMNS] <= 0.0:
            continue
        same = True
        for k in range(6):
            if not abs(near[w, s, k] - ends[k]) <= NEAR_M:  # NaN ends never match
                same = False
                break
        if same and with_previous:
            for k in range(RESULT_SIZE):
                if bits[w, s, 6 + k] != previous_bits[k]:
                    same = False
                    break
        if same:
            for k in range(RESULT_SIZE):
                result[k] = near[w, s, _KEY + 1 + k]
            near[w, s, MEMO_COLUMNS] = clock
            return int(near[w, s, _KEY])
    return -1


@njit(cache=CACHE, error_model="numpy")
def keep_wrap(
    near: np.ndarray, w: int, ends: np.ndarray, previous: np.ndarray, code: int, result: np.ndarray, clock: float
) -> None:
    """Keep a computed wrap in path wrap ``w``'s least recently used slot."""
    slot, oldest = 0, np.inf
    for s in range(NEAR_SLOTS):
        if near[w, s, MEMO_COLUMNS] < oldest:
            slot, oldest = s, near[w, s, MEMO_COLUMNS]
    for k in range(6):
        near[w, slot, k] = ends[k]
    for k in range(RESULT_SIZE):
        near[w, slot, 6 + k] = previous[k]
        near[w, slot, _KEY + 1 + k] = result[k]
    near[w, slot, _KEY] = code
    near[w, slot, MEMO_COLUMNS] = clock
