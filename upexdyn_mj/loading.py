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


def load(path: str | os.PathLike[str], *, moving_slides: bool = True) -> mujoco.MjModel:
    """A converted MJCF compiled into an ``MjModel`` with OpenSim's exact inertias.

    MuJoCo's compiler refuses inertias that break the triangle inequality, which
    OpenSim accepts (MoBL-ARMS's clavicle and scapula); the converter stores the
    exact tensors in the file and this writes them back after compiling
    (:func:`converters.mjcf.compile_spec`). Everything the callbacks need
    (restraints, muscle parameters and curves) is in the model's ``<custom>``
    data, so the ``MjModel`` is complete: pass it to :func:`upexdyn_mj.installed`.

    ``moving_slides=False`` leaves out the slides that move the moving path points of
    MuJoCo's tendons, and their equalities (ms41 module 6/7: 88 degrees of freedom
    become 21, 80 equalities 13): OpenSim's paths, which the path engine computes from
    the coordinates, do not need them. The model then runs with ``paths="opensim"``
    only (its default; :func:`upexdyn_mj.installed` refuses ``"mujoco"``), and its
    drawn tendons keep their moving points at ``qpos0``.

    Raises:
        InputError: no such file, MuJoCo cannot read it, or ``moving_slides=False`` for a
            model with muscles but no OpenSim paths (converted before they were stored).
    """
    spec = load_spec(path)
    if not moving_slides:
        from converters.mjcf import schema
        from upexdyn_mj.runtime.moving_slides import drop_moving_slides

        if schema.numerics(spec, schema.MUSCLE) and not schema.texts(spec, schema.OPENSIM_PATH):
            raise InputError(
                f"{path}: moving_slides=False needs OpenSim's paths, and this conversion holds none "
                "(converted before they were stored): its muscles run on MuJoCo's tendons"
            )
        drop_moving_slides(spec)
    return compile_spec(spec)
