"""Two trajectory files compared: RMSE, maximum and final-posture difference per common coordinate.

Either file may be an OpenSim storage (``.sto``/``.mot``: coordinates by name or as OpenSim 4 state
paths ``/jointset/<joint>/<coordinate>/value``; ``inDegrees`` honoured) or a run's ``trajectory.csv``
(``time_s`` and ``<coordinate>_deg`` columns; further columns such as ``..._without_EDCM`` are left
out). Values are compared in degrees: a storage without ``inDegrees=yes`` is in radians for rotational
coordinates, and without a model to say which coordinates are translational, every one is taken as
rotational unless ``translational`` names it (compared in its own unit, m).

The second file is the reference: the first is interpolated onto its samples within the common span
(:func:`upexdyn_mj.harness.scoring.score`).
"""

from __future__ import annotations

import csv
from collections.abc import Collection
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from upexdyn_mj.errors import InputError
from upexdyn_mj.harness.scoring import Score, score
from upexdyn_mj.harness.states import column_kind
from upexdyn_mj.harness.storage import read_storage, refuse_non_finite

__all__ = ["Trajectory", "read_trajectory", "compare", "Comparison"]

_CSV_SUFFIX = "_deg"


@dataclass(frozen=True)
class Trajectory:
    source: Path
    time_s: np.ndarray
    coordinates: dict[str, np.ndarray]
    """coordinate -> values [deg, or m for translational ones]"""


@dataclass(frozen=True)
class Comparison:
    span_s: tuple[float, float]
    scores: dict[str, Score]
    only_in_first: list[str]
    only_in_second: list[str]


def read_trajectory(path: Path, translational: Collection[str] = ()) -> Trajectory:
    """The coordinates of a storage file or a run's ``trajectory.csv`` (module docstring); :class:`InputError`
    for a file without rows or with a NaN or infinity in its time or a coordinate (a score would be NaN)."""
    trajectory = _read_trajectory(Path(path), translational)
    if not len(trajectory.time_s):
        raise InputError(f"{path}: no rows")
    refuse_non_finite(path, trajectory.time_s, {"time": trajectory.time_s, **trajectory.coordinates})
    return trajectory


def _read_trajectory(path: Path, translational: Collection[str]) -> Trajectory:
    if not path.is_file():
        raise InputError(f"{path}: no such file")
    if path.suffix.lower() == ".csv":
        return _read_csv(path)
    try:
        table = read_storage(path)
    except ValueError as error:
        raise InputError(str(error)) from None
    # without a model every short name may be a coordinate, save 3.x speeds (<name>_u) and muscle states
    # (<muscle>.activation, .excitation, ...) and paths
    short = {label for label in table.columns if not any(c in label for c in "/.") and not label.endswith("_u")}
    coordinates = {}
    for label, values in table.columns.items():
        kind = column_kind(label, short)
        if kind is None or kind[0] != "value":
            continue  # speeds, activations, fibre lengths, other states
        name = kind[1]
        in_degrees = bool(table.in_degrees) or name in translational
        coordinates[name] = np.asarray(values, float) if in_degrees else np.degrees(values)
    return Trajectory(path, table.time_s, coordinates)


def _read_csv(path: Path) -> Trajectory:
    with open(path, newline="", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    if not rows or not rows[0] or rows[0][0] != "time_s":
        raise InputError(f"{path}: line 1: expected a header starting with 'time_s' (a run's trajectory.csv)")
    try:
        data = np.array([[float(v) for v in row] for row in rows[1:] if row], dtype=float)
    except ValueError as error:
        raise InputError(f"{path}: non-numeric value ({error})") from None
    if data.ndim != 2 or data.shape[1] != len(rows[0]):
        raise InputError(f"{path}: rows do not match the {len(rows[0])} header columns")
    coordinates = {
        label[: -len(_CSV_SUFFIX)]: data[:, j] for j, label in enumerate(rows[0]) if j and label.endswith(_CSV_SUFFIX)
    }
    return Trajectory(path, data[:, 0], coordinates)


def compare(first: Trajectory, second: Trajectory) -> Comparison:
    """``first`` against ``second`` (the reference) over their common coordinates and time span.

    Raises:
        InputError: no coordinate in common, or time spans that do not overlap.
    """
    common = [c for c in second.coordinates if c in first.coordinates]
    if not common:
        raise InputError(
            f"{first.source} and {second.source} have no coordinate in common "
            f"({sorted(first.coordinates)} vs {sorted(second.coordinates)})"
        )
    start = max(first.time_s[0], second.time_s[0])
    end = min(first.time_s[-1], second.time_s[-1])
    if not end > start:
        raise InputError(
            f"{first.source} ({first.time_s[0]:g}-{first.time_s[-1]:g} s) and {second.source} "
            f"({second.time_s[0]:g}-{second.time_s[-1]:g} s) share no time span"
        )
    keep = (second.time_s >= start - 1e-9) & (second.time_s <= end + 1e-9)
    scores = {
        c: score(first.time_s, first.coordinates[c], second.time_s[keep], second.coordinates[c][keep]) for c in common
    }
    return Comparison(
        (float(start), float(end)),
        scores,
        sorted(set(first.coordinates) - set(common)),
        sorted(set(second.coordinates) - set(common)),
    )
