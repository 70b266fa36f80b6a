"""The muscles of a converted model as the compiled muscle callbacks read them: a row per actuator and one buffer.

Read from the MJCF's ``muscle:<name>`` numerics (:mod:`converters.mjcf.actuators`); a Millard2012 muscle's
curves are built from its parameters as OpenSim builds them (:func:`upexdyn_mj.runtime.millard2012.pack_muscle`),
once per process and muscle.
"""

from __future__ import annotations

import threading

import mujoco
import numpy as np

from converters.mjcf import schema
from converters.mjcf.schema import MILLARD_CURVE_FIELDS, MILLARD_FIELDS, SCHUTTE_CURVES
from converters.muscles import (
    ActiveForceLengthCurve,
    FiberForceLengthCurve,
    ForceVelocityCurve,
    MillardCurves,
    Muscle,
    TendonForceLengthCurve,
)
from upexdyn_mj.runtime import millard_packing

__all__ = ["MuscleTable", "muscle_table", "COLUMNS"]

COLUMNS = 9  # kind, actadr, offsets of the parameters and of up to five curves in the buffer, relaxation step
_SCHUTTE = schema.SCHUTTE
_PACKED: dict[tuple[str, bytes], tuple[Muscle, tuple[np.ndarray, ...]]] = {}
"""per Millard muscle (name and numerics), its rebuilt Muscle and packed arrays: made once per process"""
_PACKED_LOCK = threading.Lock()  # two runs register at once, in threads: the second finds the first's


class MuscleTable:
    """Per actuator id a row of :data:`COLUMNS` (kind 0: not a muscle), and one buffer holding every
    array as ``[length, values...]``; ``muscles`` keeps the rebuilt Millard muscles by actuator id."""

    def __init__(self, rows: np.ndarray, buffer: np.ndarray, muscles: dict[int, Muscle]) -> None:
        self.rows = np.ascontiguousarray(rows, dtype=np.float64)
        self.buffer = np.ascontiguousarray(buffer, dtype=np.float64)
        self.muscles = muscles


def _millard_muscle(name: str, data: np.ndarray) -> Muscle:
    fields = dict(zip(MILLARD_FIELDS, data[1 : 1 + len(MILLARD_FIELDS)], strict=True))
    k = 1 + len(MILLARD_FIELDS)
    curves = {}
    for curve, names in MILLARD_CURVE_FIELDS.items():
        curves[curve] = dict(zip(names, data[k : k + len(names)], strict=True))
        k += len(names)
    flags = ("ignore_tendon_compliance", "ignore_activation_dynamics")
    return Muscle(
        name=name,
        kind="Millard2012EquilibriumMuscle",
        applies_force=True,
        curves=MillardCurves(
            ActiveForceLengthCurve(**curves["active_force_length"]),
            ForceVelocityCurve(**curves["force_velocity"]),
            FiberForceLengthCurve(**curves["fiber_force_length"]),
            TendonForceLengthCurve(**curves["tendon_force_length"]),
        ),
        **{f: (bool(v) if f in flags else float(v)) for f, v in fields.items()},
    )


def _packed_millard(name: str, data: np.ndarray) -> tuple[Muscle, tuple[np.ndarray, ...]]:
    """The Millard muscle of ``name``'s numerics and its packed curves, rebuilt once per process (the curves
    are built in Python, 2-5 ms a muscle; a muscle run's two models, and each equilibration, read them again)."""
    key = (name, np.asarray(data, dtype=np.float64).tobytes())
    with _PACKED_LOCK:
        if key not in _PACKED:
            muscle = _millard_muscle(name, data)
            _PACKED[key] = muscle, tuple(millard_packing.pack_muscle(muscle))
        return _PACKED[key]


def muscle_table(model: mujoco.MjModel) -> MuscleTable:
    """Read the muscles of a converted model from its ``muscle:<name>`` numerics."""
    numerics = schema.numerics(model, schema.MUSCLE)
    rows = np.zeros((model.nu, COLUMNS))
    buffer: list[float] = [0.0]  # offset 0: an empty array
    muscles = {}

    def put(array: np.ndarray) -> int:
        buffer.append(float(len(array)))
        buffer.extend(np.asarray(array, dtype=float))
        return len(buffer) - len(array) - 1

    for i in range(model.nu):
        name = model.actuator(i).name
        data = numerics.get(name)
        if data is None:
            continue
        rows[i, 0], rows[i, 1] = data[0], model.actuator_actadr[i]
        if int(data[0]) == _SCHUTTE:
            arrays = [data[1:9]] + [numerics[f"{name}:{curve}"] for curve in SCHUTTE_CURVES]
        else:
            muscles[i], packed = _packed_millard(name, data)
            arrays = list(packed)
        for k, array in enumerate(arrays):
            rows[i, 2 + k] = put(array)
    return MuscleTable(rows, np.array(buffer), muscles)
