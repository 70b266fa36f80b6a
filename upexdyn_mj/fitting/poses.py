"""Poses for fitting and checking paths: sweeps and random draws within the coordinates' ranges.

Ranges come from the intermediate model (the ``.osim`` file as read), so
drawing poses needs no OpenSim; they equal OpenSim 4.6's ``getRangeMin/Max``
(``tests/test_opensim_paths.py`` checks it).
"""

from __future__ import annotations

import os
from collections.abc import Mapping

import numpy as np

from converters.model import Model

__all__ = ["Ranges", "coordinate_ranges", "sweep_poses", "random_poses"]

Ranges = Mapping[str, tuple[float, float]]
Source = Model | str | os.PathLike[str] | Ranges


def coordinate_ranges(
    model: Model | str | os.PathLike[str], *, include_locked: bool = False
) -> dict[str, tuple[float, float]]:
    """Independent coordinate -> (min, max), rad or m, clipped to +-pi; the coordinates the file locks
    (MoBL-ARMS: r_z) are left out unless asked for. Order: the file's coordinate order."""
    if not isinstance(model, Model):
        from converters.readers import read_model

        model = read_model(model)
    independent = set(model.independent_coordinates)
    return {
        c.name: (max(c.range[0], -np.pi), min(c.range[1], np.pi))
        for c in model.coordinates
        if c.name in independent and (include_locked or not c.locked)
    }


def _ranges(source: Source) -> dict[str, tuple[float, float]]:
    if isinstance(source, Mapping):
        return {n: (float(lo), float(hi)) for n, (lo, hi) in source.items()}
    return coordinate_ranges(source)


def sweep_poses(source: Source, base_pose: Mapping[str, float], points: int = 30) -> list[tuple[str, dict[str, float]]]:
    """1-D sweeps: for each coordinate of ``source`` (a model or its file, through
    :func:`coordinate_ranges`, or name -> (min, max)), ``points`` evenly spaced
    values over its range, the others at ``base_pose``."""
    return [
        (name, {**base_pose, name: float(v)})
        for name, (lo, hi) in _ranges(source).items()
        for v in np.linspace(lo, hi, points)
    ]


def random_poses(source: Source, n: int, seed: int) -> list[dict[str, float]]:
    """``n`` poses drawn uniformly within the ranges (as in :func:`sweep_poses`)."""
    ranges, rng = _ranges(source), np.random.default_rng(seed)
    return [{name: float(rng.uniform(lo, hi)) for name, (lo, hi) in ranges.items()} for _ in range(n)]
