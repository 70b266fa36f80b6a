"""A model to MJCF in one pass (:func:`convert`): read once, write, fit on request, record, save whole.

``upexdyn-run convert`` is this function with a command line around it; the harness's cached conversions
(:func:`upexdyn_mj.harness.models.fitted_spec`) are it with ``fit=True``.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from converters.readers import MODEL_SUFFIXES, is_simm, read_model
from upexdyn_mj.errors import InputError

if TYPE_CHECKING:  # the writer (and MuJoCo) come with a conversion, not with a check of its input file
    from converters.mjcf import Conversion
    from converters.model import Model

__all__ = ["convert", "model_file"]


def convert(
    model_path: str | os.PathLike[str],
    output: str | os.PathLike[str] | None = None,
    *,
    fit: bool | None = None,
    paths: str | None = None,
    msl: str | os.PathLike[str] | None = None,
    meshes: bool = True,
    geometry: str | os.PathLike[str] | None = None,
    cache: Path | None = None,
    overwrite: bool = False,
    announce: Callable[[str], None] | None = None,
    progress: bool = False,
) -> Conversion:
    """Convert an OpenSim ``.osim`` model (or a SIMM ``.jnt`` joint file) to MJCF.

    The file is read once (``Conversion.source``) and written by the MJCF writer in seconds: OpenSim's own
    paths for the runtime's path engine, and MuJoCo tendons placed as the writer can place them.

    Args:
        model_path: the model file.
        output: where to save the MJCF (written aside and moved into place whole); None saves nothing.
        fit: fit the plain-MuJoCo tendons (segments, conditional points, stand-in wraps) against OpenSim 4.6's
            paths (``Conversion.path_fit``): needs ``opensim``, about 3.5 min for 50 muscles. Only plain-MuJoCo
            tools (``paths="mujoco"``, MJX) run those tendons; the default runtime never reads the fit.
            None: only with ``paths="mujoco"``. A SIMM model has no OpenSim counterpart and is never fitted.
        paths: the paths the MJCF runs by default (``opensim`` or ``mujoco``), recorded in it; None: the
            writer's choice (``opensim`` where the model has muscle paths).
        msl: a SIMM joint file's muscle file (default: the ``.msl`` beside it or the one it names).
        meshes: add the bone meshes that are found (converted into ``cache``'s ``meshes/``) in place of the
            writer's capsules; ``geometry`` is a folder to look in first.
        cache: the project cache folder (default: :func:`upexdyn_mj.config.cache_dir`).
        overwrite: replace an existing ``output``.
        announce: hears one line each about slow or partial work (the fit, meshes not found).
        progress: draw the fit's progress bars (tqdm, on stderr).

    Raises:
        InputError: no such file, an unknown file type, a bad ``paths`` for this model.
        OutputExists: ``output`` exists and ``overwrite`` is False.
        ConversionError: the model cannot be converted (the message names the file and element).
    """
    from converters.mjcf import record_default_paths

    source = model_file(Path(model_path))
    if output is not None:
        from upexdyn_mj.harness.outcome import refuse_overwrite

        refuse_overwrite([Path(output)], overwrite)
    model = read_model(source, msl=Path(msl) if msl else None)
    conversion = _written(model, source, paths == "mujoco" if fit is None else fit, cache, announce, progress)
    conversion.source = model
    if paths is not None:
        try:
            record_default_paths(conversion.spec, paths)
        except ValueError as error:
            raise InputError(f"paths={paths!r}: {source}: {error}") from None
    if meshes:
        _add_meshes(conversion, geometry, cache, announce)
    if output is not None:
        from converters.mjcf.save import save_mjcf
        from upexdyn_mj.staging import staged_files

        with staged_files([Path(output)], overwrite=overwrite) as (partial,):
            save_mjcf(conversion.spec, partial)
    return conversion


def model_file(path: Path, suffixes: tuple[str, ...] = MODEL_SUFFIXES) -> Path:
    """``path`` if it is a file of one of ``suffixes`` (what :func:`convert` reads: OpenSim models and SIMM joint
    files), else :class:`InputError` naming it."""
    if not path.is_file():
        raise InputError(f"{path}: no such model file")
    if path.suffix.lower() not in suffixes:
        raise InputError(f"{path}: unknown model file type {path.suffix!r} (valid: {', '.join(suffixes)})")
    return path


def _written(
    model: Model, source: Path, fit: bool, cache: Path | None, announce: Callable[[str], None] | None, progress: bool
) -> Conversion:
    """The writer's conversion of ``model``, its tendons fitted against OpenSim 4.6 when ``fit`` (and it can be)."""
    from converters.mjcf import write_mjcf

    if not fit or not model.paths or is_simm(source):
        return write_mjcf(model)
    from upexdyn_mj.config import cache_dir
    from upexdyn_mj.fitting.fit import fit_model_paths

    if announce is not None:
        announce(f"fitting the MuJoCo tendons of {len(model.paths)} paths against OpenSim 4.6 (about 4 s per path) ...")
    conversion, path_fit = fit_model_paths(
        model, source, cache_dir=cache_dir(cache) / "opensim_paths", show_progress=progress
    )
    conversion.path_fit = path_fit
    return conversion


def _add_meshes(
    conversion: Conversion,
    geometry: str | os.PathLike[str] | None,
    cache: Path | None,
    announce: Callable[[str], None] | None,
) -> None:
    from upexdyn_mj.pictures.bone_meshes import add_found_meshes

    model = conversion.source
    if model is None or not model.meshes:
        return
    found, missing = add_found_meshes(conversion.spec, model, geometry, cache)
    conversion.omitted.extend(missing)
    if announce is not None and missing:
        announce(
            f"bone meshes: {found} of {len({m.file for m in model.meshes})} files found; the rest are drawn "
            "as capsules (give geometry=DIR or --geometry DIR)"
        )
