"""Models as the harness runs them: the writer's MJCF, or with paths fitted against OpenSim 4.6 (cached)."""

from __future__ import annotations

import hashlib
from collections.abc import Callable
from pathlib import Path

import mujoco

from converters.mjcf import write_mjcf
from converters.mjcf.save import save_mjcf
from converters.model import Model
from converters.readers import is_simm
from converters.stamps import CONVERTERS, code_stamp, library_stamp
from upexdyn_mj.config import cache_dir
from upexdyn_mj.staging import staged_files

__all__ = ["fitted_spec", "fitted_spec_path", "writer_spec", "conversion_stamp"]

_PACKAGE = Path(__file__).resolve().parent.parent
FITTING_CODE = (
    CONVERTERS,
    _PACKAGE / "converting.py",
    _PACKAGE / "fitting",
    _PACKAGE / "opensim_engine",
    _PACKAGE / "runtime" / "model_info.py",
)
"""what a fitted conversion is made by: the readers, the writer and the pipeline around them, the fit, OpenSim's
samples, the coordinate map"""
FITTING_LIBRARIES = ("mujoco", "opensim", "numpy", "scipy")
"""MuJoCo writes the MJCF, OpenSim samples the paths, numpy and scipy fit them"""


def writer_spec(model: Model) -> mujoco.MjSpec:
    """The writer's MJCF alone: enough for runs without muscles (module 1), no OpenSim needed."""
    return write_mjcf(model).spec


def conversion_stamp() -> str:
    """Everything besides the model file that decides what :func:`fitted_spec` caches (:data:`FITTING_CODE`,
    :data:`FITTING_LIBRARIES`)."""
    return code_stamp(*FITTING_CODE) + library_stamp(*FITTING_LIBRARIES)


def fitted_spec_path(model_path: Path, cache: Path | None = None, msl: Path | None = None) -> Path:
    """Where :func:`fitted_spec` keeps the conversion of ``model_path``: keyed by the sha256 of the file (and a
    SIMM model's muscle file) and of :func:`conversion_stamp`, so that an edit of the code or a new library
    version converts again."""
    hashed = hashlib.sha256(conversion_stamp().encode())
    hashed.update(Path(model_path).read_bytes())
    if is_simm(model_path):  # a SIMM model is its joint file and its muscle file
        from converters.simm import default_muscle_file

        if (msl := msl or default_muscle_file(model_path)) is not None:
            hashed.update(msl.read_bytes())
    digest = hashed.hexdigest()[:32]
    return cache_dir(cache) / "mjcf" / f"{Path(model_path).stem}_{digest}.xml"


def fitted_spec(
    model_path: Path, cache: Path | None = None, announce: Callable[[str], None] | None = None, msl: Path | None = None
) -> mujoco.MjSpec:
    """The model converted with its paths fitted against OpenSim 4.6, cached (:func:`fitted_spec_path`).

    Muscle runs on MuJoCo's tendons (``--paths mujoco``) need the fitted paths: the writer's own
    stand-ins can jump in length where OpenSim's paths do not (PECM1 and PECM2 reached 10^5 N at
    such a jump), and a stiff tendon turns a jump into a force spike.
    ``announce`` hears one line before a fit that is not cached yet (a minute or two).
    """
    path = fitted_spec_path(model_path, cache, msl)
    if not path.exists():
        from upexdyn_mj.converting import convert  # the fitting code and OpenSim only when not cached

        if announce and is_simm(model_path):
            announce(f"converting {model_path} (a SIMM model: no OpenSim to fit its paths against); cached as {path}")
        elif announce:
            announce(f"fitting the muscle paths of {model_path} against OpenSim 4.6 once (1-3 min); cached as {path}")
        conversion = convert(model_path, fit=True, msl=msl, meshes=False, cache=cache, progress=announce is not None)
        with staged_files([path], overwrite=True, result=False) as (partial,):  # never half a model for a run
            save_mjcf(conversion.spec, partial)
    return mujoco.MjSpec.from_file(str(path))
