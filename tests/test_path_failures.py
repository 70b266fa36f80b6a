"""OpenSim's path samples sorted into failures and choices (:mod:`upexdyn_mj.checks.path_failures`)."""

from __future__ import annotations

import numpy as np

from upexdyn_mj.checks.path_failures import CHOICES, FAILURES, classify, counts, failed
from upexdyn_mj.opensim_engine.paths import PathSamples


def _samples(length_m, chord_m, arms_m, suspect) -> PathSamples:
    n = len(length_m)
    return PathSamples(
        ["M"],
        ["q"],
        np.zeros((n, 1)),
        np.array(length_m, float)[:, None],
        np.array(arms_m, float)[:, None, None],
        None,
        "4.6",
        0.0,
        np.array(suspect, bool)[:, None],
        np.array(chord_m, float)[:, None],
    )


def test_each_sample_gets_the_first_kind_that_applies():
    # straight path 0.30 m; samples: sound, NaN, 1 mm short of its own points, a 12 cm moment arm,
    # 97 m long (flagged by the reference), an 85 mm detour (EDCM's torus), a 5 cm detour
    reference = _samples(
        length_m=[0.31, np.nan, 0.299, 0.31, 97.0, 0.385, 0.35],
        chord_m=[0.30, 0.30, 0.300, 0.30, 0.30, 0.30, 0.30],
        arms_m=[0.02, np.nan, 0.02, 0.12, 0.02, 0.02, 0.02],
        suspect=[False, True, True, True, True, False, False],
    )
    kinds = classify(reference, np.full((7, 1), 0.30))
    assert set(kinds) == set(FAILURES) | set(CHOICES)
    assert counts(kinds, 0) == {
        "nan": 1,
        "shorter_than_its_points": 1,
        "moment_arm_over_100_mm": 1,
        "beyond_the_muscle_or_moment_arm_nan": 1,
        "detour_over_70_mm": 1,
    }
    assert failed(kinds)[:, 0].tolist() == [False, True, True, True, True, False, False]
    assert sum(k[:, 0].astype(int) for k in kinds.values()).max() == 1  # one kind per sample at most
