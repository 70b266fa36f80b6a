"""What the model looks like: its bone meshes, or capsules where it has none.

Every geom added here is drawn and nothing else: no contact (``contype`` and
``conaffinity`` 0) and no mass (the writer compiles with
``inertiafromgeom="false"``, so body inertias stay OpenSim's). Meshes are in
geom group 1 and capsules in group 2, so a viewer can hide either.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from pathlib import Path

import mujoco
import numpy as np
from numpy.typing import NDArray

from converters.mjcf.transforms import matrix_from_quat, quat_from_matrix
from converters.model import Joint, Mesh, Model

__all__ = ["add_visuals", "add_meshes", "MESH_GROUP", "CAPSULE_GROUP", "BONE_RGBA"]

MESH_GROUP = 1
CAPSULE_GROUP = 2
BONE_RGBA = (0.89, 0.86, 0.79, 1.0)
_CAPSULE_RGBA = (0.75, 0.72, 0.66, 1.0)
# A capsule's radius is this share of its length, within these bounds (MoBL-ARMS: 1.2 cm humerus, 4 mm phalanx).
_RADIUS_SHARE = 0.04
_RADIUS_M = (0.004, 0.015)
_MIN_SEGMENT_M = 1e-3


def add_visuals(
    model: Model,
    spec: mujoco.MjSpec,
    body_frames: Mapping[str, NDArray[np.float64]],
    mesh_files: Mapping[str, str | Path] | None,
) -> list[tuple[str, str, str]]:
    """A capsule skeleton, then the meshes ``mesh_files`` has (by ``Mesh.file``) in place of a body's capsules.

    ``body_frames`` is the writer's pose of each model body frame in its MuJoCo
    body. Returns ``(kind, name, source)`` of the meshes asked for and not
    found, for the conversion's omissions.
    """
    for body in model.bodies:
        _add_capsules(model, body.name, spec.body(body.name), body_frames[body.name])
    if mesh_files is None:
        return []
    return add_meshes(spec, model.meshes, mesh_files, model.ground)


def add_meshes(
    spec: mujoco.MjSpec, meshes: Iterable[Mesh], mesh_files: Mapping[str, str | Path], ground: str
) -> list[tuple[str, str, str]]:
    """Add each of ``meshes`` that ``mesh_files`` has to the MuJoCo body of its model body; returns the rest.

    A mesh is placed through the site the writer puts at each model body's
    frame, so this works on any spec the writer made, also after the
    runtime has locked coordinates or dropped muscles; a body that gets a mesh
    loses its capsules.
    """
    missing: list[tuple[str, str, str]] = []
    assets: dict[tuple[str, tuple[float, float, float]], str] = {}
    for k, mesh in enumerate(meshes):
        found = mesh_files.get(mesh.file)
        if found is None:
            missing.append(("bone mesh (file not found; the body is drawn as capsules)", mesh.file, mesh.source))
            continue
        key = (str(found), mesh.scale)
        if key not in assets:
            assets[key] = f"mesh:{Path(mesh.file).stem}:{len(assets)}"
            asset = spec.add_mesh(name=assets[key], file=str(found), scale=np.array(mesh.scale))
            asset.inertia = mujoco.mjtMeshInertia.mjMESH_INERTIA_SHELL  # bones need not be closed surfaces
            if hasattr(asset, "needhull"):  # MuJoCo 4.1 and later: no convex hull, nothing collides with them
                asset.needhull = False
        if mesh.body == ground:
            holder, frame = spec.worldbody, np.eye(4)
        else:
            site = spec.site(mesh.body)
            holder, frame = site.parent, np.eye(4)
            frame[:3, :3], frame[:3, 3] = matrix_from_quat(site.quat), site.pos
        for geom in list(holder.geoms):
            if geom.name.startswith(f"visual:{mesh.body}:capsule:"):
                spec.delete(geom)
        pose = frame @ mesh.frame.matrix
        geom = holder.add_geom(
            name=f"visual:{mesh.body}:{k}",
            type=mujoco.mjtGeom.mjGEOM_MESH,
            meshname=assets[key],
            pos=pose[:3, 3],
            quat=quat_from_matrix(pose[:3, :3]),
        )
        _display_only(geom, MESH_GROUP, BONE_RGBA)
        geom.info = mesh.source
    return missing


def _add_capsules(model: Model, name: str, mj_body: mujoco.MjsBody, body_frame: NDArray[np.float64]) -> None:
    """Capsules from the body's origin to each child joint, or to twice its mass centre at the end of a chain."""
    ends = [_child_origin(model, j) for j in model.joints if j.parent.body == name]
    if not ends:
        ends = [tuple(2.0 * np.asarray(model.body(name).mass_center_m))]
    for k, end in enumerate(ends):
        start_mj = body_frame[:3, 3]
        end_mj = body_frame[:3, :3] @ np.asarray(end) + body_frame[:3, 3]
        length = float(np.linalg.norm(end_mj - start_mj))
        if length < _MIN_SEGMENT_M:
            continue
        radius = float(np.clip(_RADIUS_SHARE * length, *_RADIUS_M))
        geom = mj_body.add_geom(
            name=f"visual:{name}:capsule:{k}",
            type=mujoco.mjtGeom.mjGEOM_CAPSULE,
            fromto=np.concatenate([start_mj, end_mj]),
            size=[radius, 0, 0],
        )
        _display_only(geom, CAPSULE_GROUP, _CAPSULE_RGBA)


def _child_origin(model: Model, joint: Joint) -> NDArray[np.float64]:
    """Where ``joint``'s child sits in its parent body at the default pose: the parent-side frame moved by
    the joint's translations (SIMM joints and OpenSim's knees put the whole offset there)."""
    shift = np.zeros(3)
    for axis in joint.axes:
        if axis.kind == "translation":
            value = 0.0 if axis.coordinate is None else model.coordinate(axis.coordinate).default_value
            direction = np.asarray(axis.axis, dtype=float)
            shift += direction / np.linalg.norm(direction) * float(axis.function.value(value))
    return np.asarray(joint.parent.translation_m) + joint.parent.rotation @ shift


def _display_only(geom: mujoco.MjsGeom, group: int, rgba: tuple[float, ...]) -> None:
    geom.contype = 0
    geom.conaffinity = 0
    geom.group = group
    geom.rgba = np.array(rgba)
