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
from upexdyn_mj.config import cache_dir

__all__ = ["fitted_spec", "fitted_spec_path", "writer_spec", "CONVERTER_FORMAT"]

CONVERTER_FORMAT = 6
"""Part of the cache key: raise it when the writer or the fit changes what a model converts to
(2: Millard control bounds as OpenSim 4.6 holds them, ligaments' paths fitted; 3: OpenSim's paths stored
for the path engine; 4: the paths a run uses by default recorded; 5: capsules drawn for the bones;
6: SIMM restraints fitted by a separable fit that gives the same bits on any machine, and equal
stiffnesses for equal functions (gait2d's transition 0.305 -> 0.479 deg, its samples cannot tell them apart))."""


def writer_spec(model: Model) -> mujoco.MjSpec:
    """The writer's MJCF alone: enough for runs without muscles (module 1), no OpenSim needed."""
    return write_mjcf(model).spec


def fitted_spec_path(model_path: Path, cache: Path | None = None, msl: Path | None = None) -> Path:
    """Where :func:`fitted_spec` keeps the conversion of ``model_path``: keyed by the file's sha256 and
    :data:`CONVERTER_FORMAT`."""
    hashed = hashlib.sha256(Path(model_path).read_bytes())
    if is_simm(model_path):  # a SIMM model is its joint file and its muscle file
        from converters.simm import default_muscle_file

        if (msl := msl or default_muscle_file(model_path)) is not None:
            hashed.update(msl.read_bytes())
    digest = hashed.hexdigest()[:32]
    return cache_dir(cache) / "mjcf" / f"{Path(model_path).stem}_{digest}_v{CONVERTER_FORMAT}.xml"


def fitted_spec(model_path: Path, cache: Path | None = None,
                announce: Callable[[str], None] | None = None, msl: Path | None = None) -> mujoco.MjSpec:
    """The model converted with its paths fitted against OpenSim 4.6, cached by the file's sha256.

    Muscle runs on MuJoCo's tendons (``--paths mujoco``) need the fitted paths: the writer's own
    stand-ins can jump in length where OpenSim's paths do not (PECM1 and PECM2 reached 10^5 N at
    such a jump), and a stiff tendon turns a jump into a force spike.
    ``announce`` hears one line before a fit that is not cached yet (a minute or two).
    """
    path = fitted_spec_path(model_path, cache, msl)
    if not path.exists():
        from upexdyn_mj.fitting.fit import fit_paths  # the fitting code and OpenSim only when not cached

        if announce and is_simm(model_path):
            announce(f"converting {model_path} (a SIMM model: no OpenSim to fit its paths against); cached as {path}")
        elif announce:
            announce(f"fitting the muscle paths of {model_path} against OpenSim 4.6 once (1-3 min); "
                     f"cached as {path}")
        conversion, _ = fit_paths(Path(model_path), cache_dir=cache_dir(cache) / "opensim_paths",
                                  show_progress=announce is not None, msl=msl)
        save_mjcf(conversion.spec, path)
    return mujoco.MjSpec.from_file(str(path))
