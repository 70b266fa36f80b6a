"""OpenSim 4.6's path samples sorted into failures and choices, for the path report.

A failure is a length no path through OpenSim's own points can have, or one no muscle has: NaN;
shorter than the polyline through its current path points (two wraps on one segment); with a moment
arm longer than 10 cm; beyond the muscle (longer than the reference's bound of it, optimal fibre plus
tendon slack length: a failed ellipsoid wrap puts TMIN's tangent points metres away) or with a
requested moment arm NaN. The path report leaves
failures out of its figures and counts them per muscle.

A choice is a length OpenSim 4.6 means, however odd: a detour of more than 7 cm beyond the straight
path through the points that is no failure. MoBL-ARMS's EDCM is the case: its WrapTorus wraps it
through the ring at neutral wrist deviation, about 85 mm round (:mod:`upexdyn_mj.runtime.wraps.torus`).
The fitted tendons cannot follow such detours, so their figures leave choices out too; the path
engine computes them as OpenSim does, so its figures keep them.
"""

from __future__ import annotations

import numpy as np

from upexdyn_mj.fitting.mujoco_paths import MAX_DETOUR_M
from upexdyn_mj.opensim_engine.paths import CHORD_TOLERANCE_M, SUSPECT_ARM_M, PathSamples

__all__ = ["FAILURES", "CHOICES", "classify", "counts", "failed"]

FAILURES = ("nan", "shorter_than_its_points", "moment_arm_over_100_mm", "beyond_the_muscle_or_moment_arm_nan")
CHOICES = ("detour_over_70_mm",)


def classify(reference: PathSamples, straight_m: np.ndarray) -> dict[str, np.ndarray]:
    """Masks (n_pose, n_muscle) of each kind in :data:`FAILURES` and :data:`CHOICES`, each sample in one
    kind at most (the first that applies, in that order)."""
    length = reference.length_m
    nan = ~np.isfinite(length)
    shorter = (
        ~nan & (length < reference.chord_m - CHORD_TOLERANCE_M) if reference.chord_m is not None else np.zeros_like(nan)
    )
    arms = reference.moment_arm_m
    long_arm = (np.isfinite(arms) & (np.abs(arms) > SUSPECT_ARM_M)).any(axis=2)
    suspect = reference.suspect if reference.suspect is not None else np.zeros_like(nan)
    arm = ~nan & ~shorter & long_arm
    # what the reference flagged besides: a length past the muscle's, or a requested moment arm NaN
    beyond = suspect & ~nan & ~shorter & ~arm
    failed = nan | shorter | beyond | arm
    detour = ~failed & (length > straight_m + MAX_DETOUR_M)
    return {
        "nan": nan,
        "shorter_than_its_points": shorter,
        "moment_arm_over_100_mm": arm,
        "beyond_the_muscle_or_moment_arm_nan": beyond,
        "detour_over_70_mm": detour,
    }


def counts(kinds: dict[str, np.ndarray], column: int) -> dict[str, int]:
    """The number of samples of each kind for one muscle (kinds without a sample left out)."""
    return {kind: int(mask[:, column].sum()) for kind, mask in kinds.items() if mask[:, column].any()}


def failed(kinds: dict[str, np.ndarray]) -> np.ndarray:
    """Samples of any kind in :data:`FAILURES`."""
    return np.logical_or.reduce([kinds[k] for k in FAILURES])
