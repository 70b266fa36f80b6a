"""A converted model's bone meshes, found and added in place of the writer's capsules (:func:`add_found_meshes`)."""

from __future__ import annotations

from pathlib import Path

import mujoco

from converters.model import Model
from upexdyn_mj.config import cache_dir, geometry_dirs
from upexdyn_mj.pictures.scene import mesh_files

__all__ = ["add_found_meshes"]


def add_found_meshes(
    spec: mujoco.MjSpec, model: Model, geometry: str | Path | None = None, cache: Path | None = None
) -> tuple[int, list[tuple[str, str, str]]]:
    """``model``'s bone meshes that are found, converted into ``cache``'s ``meshes/``, added to ``spec`` (a
    conversion of ``model``); returns how many files were found and the omissions of those that were not."""
    from converters.mjcf.visuals import add_meshes

    unreadable: dict[str, str] = {}
    files = mesh_files(model, cache_dir(cache) / "meshes", geometry_dirs(geometry), unreadable)
    missing = add_meshes(spec, model.meshes, files, model.ground)
    # a file found but not readable is not missing: say why it is drawn as capsules
    missing = [
        (f"bone mesh ({unreadable[name]}; the body is drawn as capsules)", name, source)
        if name in unreadable
        else (kind, name, source)
        for kind, name, source in missing
    ]
    return len(files), missing
