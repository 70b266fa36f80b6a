"""The table of a model's restraints that the compiled restraint callback reads, built without numba.

Kept apart from :mod:`upexdyn_mj.runtime.restraints` (the callback) so that code which only reads the
table, such as the harness's step bound, does not wait for numba to load the callback.
"""

from __future__ import annotations

import mujoco
import numpy as np

from converters.mjcf import schema

__all__ = ["restraint_table", "RESTRAINT_COLUMNS"]

RESTRAINT_COLUMNS = 10  # qposadr, dofadr, slope, offset, q_up, q_low, k_up, k_low, damping, transition


def restraint_table(model: mujoco.MjModel) -> np.ndarray:
    """Rows of :data:`RESTRAINT_COLUMNS` for every restraint left in ``model`` (a locked coordinate's are gone)."""
    coordinates = schema.numerics(model, schema.COORDINATE)
    acts_on = schema.texts(model, schema.RESTRAINT)
    rows = []
    for name, parameters in schema.numerics(model, schema.RESTRAINT).items():
        coordinate = acts_on[name]
        slope, offset = coordinates[coordinate][:2]
        joint = model.joint(coordinate)  # the writer names a coordinate's primary joint after it
        rows.append([joint.qposadr[0], joint.dofadr[0], slope, offset, *parameters[: len(schema.RESTRAINT_FIELDS)]])
    return np.array(rows, dtype=float).reshape(-1, RESTRAINT_COLUMNS)
