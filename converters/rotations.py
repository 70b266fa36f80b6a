"""Rotation matrices in OpenSim's conventions (no engine involved)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

__all__ = ["axis_angle", "rotation_xyz", "xyz_from_matrix"]


def axis_angle(axis: Sequence[float] | NDArray[np.float64], angle_rad: float) -> NDArray[np.float64]:
    """Rotation of ``angle_rad`` about ``axis`` (normalised here), shape (3, 3)."""
    x, y, z = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    t = 1.0 - c
    return np.array(
        [
            [t * x * x + c, t * x * y - s * z, t * x * z + s * y],
            [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
            [t * x * z - s * y, t * y * z + s * x, t * z * z + c],
        ]
    )


def rotation_xyz(angles_rad: Sequence[float]) -> NDArray[np.float64]:
    """OpenSim's body-fixed X-Y-Z sequence (a frame's ``orientation``), shape (3, 3)."""
    out = np.eye(3)
    for axis, angle in zip(np.eye(3), angles_rad, strict=True):
        out = out @ axis_angle(axis, float(angle))
    return out


def xyz_from_matrix(rotation: NDArray[np.float64]) -> tuple[float, float, float]:
    """The body-fixed X-Y-Z angles [rad] of ``rotation`` (3, 3): the inverse of :func:`rotation_xyz`.

    At gimbal lock (Y at +-90 deg) the X angle takes the whole of the X+Z turn.
    """
    r = np.asarray(rotation, dtype=float)
    y = float(np.arcsin(np.clip(r[0, 2], -1.0, 1.0)))
    if abs(r[0, 2]) < 1.0 - 1e-12:
        return float(np.arctan2(-r[1, 2], r[2, 2])), y, float(np.arctan2(-r[0, 1], r[0, 0]))
    return float(np.arctan2(r[2, 1], r[1, 1])), y, 0.0
