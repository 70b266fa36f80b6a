"""Initial states from an OpenSim states file: coordinate values and speeds, muscle activations and fibres.

Column names come in two styles, both read:

- OpenSim 4 paths: ``/jointset/<joint>/<coordinate>/value`` and ``.../speed``,
  ``/forceset/<muscle>/activation`` and ``.../fiber_length`` (as in the release's
  ``CMC_Reach8_states_abbrev.sto``);
- the 3.x short names: ``<coordinate>``, ``<coordinate>_u``, ``<muscle>.activation``
  and ``<muscle>.fiber_length``.

With ``inDegrees=yes`` the values and speeds of rotational coordinates are in
degrees, as OpenSim writes them; they are converted to radians here, as OpenSim
converts them (its coupled and translational coordinates are never in degrees).
A short name is a coordinate only if the caller says so (``coordinates``), since
``r_z`` or a muscle's name alone could be anything.
"""

from __future__ import annotations

import math
from collections.abc import Collection, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from upexdyn_mj.errors import InputError
from upexdyn_mj.harness.storage import read_storage, refuse_non_finite

__all__ = ["InitialStates", "read_states", "describe_states", "column_kind"]

_MUSCLE_STATES = ("activation", "fiber_length")


@dataclass(frozen=True)
class InitialStates:
    """One row of a states file, in rad, rad/s, m and m/s."""

    source: Path
    time_s: float
    values: dict[str, float] = field(default_factory=dict)
    """coordinate -> value [rad or m]"""
    speeds: dict[str, float] = field(default_factory=dict)
    """coordinate -> speed [rad/s or m/s]"""
    activations: dict[str, float] = field(default_factory=dict)
    fiber_lengths_m: dict[str, float] = field(default_factory=dict)
    ignored: tuple[str, ...] = ()
    """columns that are no coordinate or muscle state (other auxiliary states), said in the metrics"""

    def not_given(self, coordinates: Collection[str], muscles: Collection[str]) -> dict[str, list[str]]:
        """What the file leaves to the experiment or to equilibration, by kind."""
        return {
            "values": sorted(set(coordinates) - set(self.values)),
            "speeds": sorted(set(coordinates) - set(self.speeds)),
            "activations": sorted(set(muscles) - set(self.activations)),
            "fiber_lengths": sorted(set(muscles) - set(self.fiber_lengths_m)),
        }


def column_kind(label: str, coordinates: Collection[str]) -> tuple[str, str] | None:
    """(kind, name) of a states column: kind is value, speed, activation or fiber_length; None if neither.

    A short name is a coordinate's only if it is in ``coordinates`` (module docstring)."""
    parts = label.strip("/").split("/")
    if label.startswith("/") and len(parts) == 4 and parts[0] == "jointset" and parts[3] in ("value", "speed"):
        return parts[3], parts[2]
    if label.startswith("/") and len(parts) == 3 and parts[0] == "forceset" and parts[2] in _MUSCLE_STATES:
        return parts[2], parts[1]
    name, dot, state = label.rpartition(".")
    if dot and state in _MUSCLE_STATES:
        return state, name
    if label in coordinates:
        return "value", label
    if label.endswith("_u") and label[:-2] in coordinates:
        return "speed", label[:-2]
    return None


def read_states(
    path: str | Path, *, at_s: float | None = None, coordinates: Collection[str] = (), rotational: Collection[str] = ()
) -> InitialStates:
    """The states of ``path`` at ``at_s`` (None: its first row), which must be a row of the file.

    Args:
        coordinates: the model's coordinate names, for the short column style.
        rotational: the model's rotational coordinates, converted from degrees where the
            header says ``inDegrees=yes``.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(f"{path}: no such states file")
    table = read_storage(path)
    if len(table.time_s) == 0:
        raise InputError(f"{path}: no rows")
    refuse_non_finite(path, table.time_s, {"time": table.time_s})
    row = 0 if at_s is None else int(np.argmin(np.abs(table.time_s - at_s)))
    if at_s is not None and not math.isclose(table.time_s[row], at_s, abs_tol=1e-9):
        raise InputError(
            f"{path}: no row at {at_s:g} s (rows {table.time_s[0]:g}-{table.time_s[-1]:g} s); "
            "states are taken from a row, never interpolated"
        )
    degrees = set(rotational) if table.in_degrees else set()
    found: dict[str, dict[str, float]] = {"value": {}, "speed": {}, "activation": {}, "fiber_length": {}}
    ignored = []
    for label, column in table.columns.items():
        kind = column_kind(label, coordinates)
        if kind is None:
            ignored.append(label)
            continue
        state, name = kind
        value = float(column[row])
        if not math.isfinite(value):
            raise InputError(
                f"{path}: column {label!r}, data row {row + 1} (t = {table.time_s[row]:g} s): "
                f"{value} is not a finite number"
            )
        found[state][name] = math.radians(value) if state in ("value", "speed") and name in degrees else value
    return InitialStates(
        path,
        float(table.time_s[row]),
        found["value"],
        found["speed"],
        found["activation"],
        found["fiber_length"],
        tuple(ignored),
    )


def describe_states(states: InitialStates, given: Mapping[str, list[str]]) -> str:
    """A line for the metrics: where the initial states came from and what was left to others."""
    left = ", ".join(f"{len(v)} {k}" for k, v in given.items() if v) or "nothing"
    return (
        f"{states.source} at {states.time_s:g} s: {len(states.values)} values, {len(states.speeds)} speeds, "
        f"{len(states.activations)} activations, {len(states.fiber_lengths_m)} fibre lengths; "
        f"left to the experiment or equilibration: {left}"
    )
