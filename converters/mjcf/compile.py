"""Compile a converted MjSpec into an MjModel that is exact where MJCF cannot be."""

from __future__ import annotations

import mujoco
import numpy as np

from converters.mjcf import schema
from converters.mjcf.transforms import quat_from_matrix

__all__ = ["compile_spec"]


def compile_spec(spec: mujoco.MjSpec) -> mujoco.MjModel:
    """``spec.compile()``, then the exact inertias stored in ``inertia:<body>`` numerics.

    MuJoCo uses ``body_inertia`` and ``body_iquat`` directly in its dynamics
    (mj_comPos), so rewriting them after compiling gives OpenSim's tensor even
    where the compiler would refuse it.
    """
    model = spec.compile()
    for name, data in schema.numerics(model, schema.INERTIA).items():
        body = model.body(name)
        xx, yy, zz, xy, xz, yz = data
        tensor = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
        moments, axes = np.linalg.eigh(tensor)
        if np.linalg.det(axes) < 0:
            axes[:, 0] = -axes[:, 0]
        model.body_inertia[body.id] = moments
        model.body_iquat[body.id] = quat_from_matrix(axes)
    return model
