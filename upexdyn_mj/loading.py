"""Load a converted MJCF as the runtime needs it."""

from __future__ import annotations

import os

import mujoco

from converters.mjcf import compile_spec
from upexdyn_mj.errors import InputError

__all__ = ["load", "load_spec"]


def load_spec(path: str | os.PathLike[str]) -> mujoco.MjSpec:
    """The MJCF at ``path`` as an ``MjSpec`` (to edit before compiling, e.g. lock coordinates)."""
    if not os.path.isfile(path):
        raise InputError(f"{path}: no such MJCF file")
    try:
        return mujoco.MjSpec.from_file(os.fspath(path))
    except ValueError as exc:  # MuJoCo's parser names the line
        raise InputError(f"{path}: {exc}") from exc


def load(path: str | os.PathLike[str]) -> mujoco.MjModel:
    """A converted MJCF compiled into an ``MjModel`` with OpenSim's exact inertias.

    MuJoCo's compiler refuses inertias that break the triangle inequality, which
    OpenSim accepts (MoBL-ARMS's clavicle and scapula); the converter stores the
    exact tensors in the file and this writes them back after compiling
    (:func:`converters.mjcf.compile_spec`). Everything the callbacks need
    (restraints, muscle parameters and curves) is in the model's ``<custom>``
    data, so the ``MjModel`` is complete: pass it to :func:`upexdyn_mj.installed`.
    """
    return compile_spec(load_spec(path))
