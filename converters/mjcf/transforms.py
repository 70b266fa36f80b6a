"""Quaternion helpers in MuJoCo's ``(w, x, y, z)`` convention."""

from __future__ import annotations

import mujoco
import numpy as np
from numpy.typing import NDArray

__all__ = ["quat_from_matrix", "matrix_from_quat"]


def quat_from_matrix(rotation: NDArray[np.float64]) -> NDArray[np.float64]:
    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, np.ascontiguousarray(rotation, dtype=float).ravel())
    return quat


def matrix_from_quat(quat: NDArray[np.float64]) -> NDArray[np.float64]:
    q = np.asarray(quat, dtype=float)
    mat = np.empty(9)
    mujoco.mju_quat2Mat(mat, q / np.linalg.norm(q))
    return mat.reshape(3, 3)
