"""A model made ready to draw: meshes in place of capsules where files exist, and a camera that frames it."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np
from numpy.typing import NDArray

from converters.errors import ParseError
from converters.meshes import find_mesh, mujoco_mesh_file
from converters.mjcf import compile_spec
from converters.model import Model
from upexdyn_mj.errors import InputError

__all__ = ["RenderModel", "render_model", "mesh_files", "place_camera", "CAMERA"]

CAMERA = "upexdyn:view"
# The camera looks at the model from its front (OpenSim's +x), turned this far about the up axis towards
# its right (+z) and raised this far, so that a right arm is seen from in front and slightly to its side.
_AZIMUTH_DEG = 35.0
_ELEVATION_DEG = 12.0
_FOVY_DEG = 45.0
_MARGIN = 1.1
_MUSCLE_RGBA = (0.72, 0.22, 0.2, 1.0)


@dataclass
class RenderModel:
    """A compiled model to draw, with a camera named :data:`CAMERA` that frames it; ``qpos`` of the
    model it was made from fits it."""

    model: mujoco.MjModel
    _renderers: dict[tuple[int, int], mujoco.Renderer] = field(default_factory=dict)

    @property
    def camera(self) -> int:
        return self.model.camera(CAMERA).id

    def renderer(self, width: int, height: int) -> mujoco.Renderer:
        """An off-screen renderer of this size, made once (its GL context costs 0.2 s)."""
        key = (width, height)
        if key not in self._renderers:
            self.model.vis.global_.offwidth = max(self.model.vis.global_.offwidth, width)
            self.model.vis.global_.offheight = max(self.model.vis.global_.offheight, height)
            try:
                self._renderers[key] = mujoco.Renderer(self.model, height, width)
            except Exception as exc:  # GLFW without a display, or no EGL library: MuJoCo says which
                raise InputError(
                    f"cannot render off-screen ({exc}); on a machine without a display set "
                    "MUJOCO_GL=egl (needs libEGL) or osmesa before Python starts"
                ) from exc
        return self._renderers[key]


def mesh_files(
    model: Model, cache: Path, extra_dirs: Iterable[str | Path] = (), unreadable: dict[str, str] | None = None
) -> dict[str, Path]:
    """The model's meshes that can be found (its format's folders, then ``extra_dirs``), as MuJoCo files.

    A file found in a format neither MuJoCo nor :mod:`converters.meshes` reads (SIMM's ``.asc``) is left
    out, its reason put in ``unreadable`` if given.
    """
    folders = [*model.mesh_dirs, *extra_dirs]
    found = {}
    for mesh in model.meshes:
        source = find_mesh(mesh.file, folders)
        if source is None or mesh.file in found:
            continue
        try:
            found[mesh.file] = mujoco_mesh_file(source, cache)
        except ParseError as error:
            if unreadable is not None:
                unreadable[mesh.file] = str(error)
    return found


def render_model(spec: mujoco.MjSpec, poses: Sequence[NDArray[np.float64]] = ()) -> RenderModel:
    """``spec`` (a converted model, locked or not) compiled to draw, muscles in red.

    Its camera frames every pose of ``poses`` (qpos rows; the spec's default pose if none).
    """
    spec = spec.copy()
    spec.worldbody.add_camera(name=CAMERA, fovy=_FOVY_DEG)
    compiled = compile_spec(spec)
    compiled.tendon_rgba[:] = _MUSCLE_RGBA
    place_camera(compiled, poses if len(poses) else [compiled.qpos0])
    return RenderModel(compiled)


def place_camera(model: mujoco.MjModel, poses: Sequence[NDArray[np.float64]]) -> None:
    """Point camera :data:`CAMERA` at every drawn geom over ``poses``, the model's up (against gravity) up."""
    data = mujoco.MjData(model)
    drawn = np.flatnonzero(model.geom_group < 3)  # 3 and up: wrap objects and path sites, hidden by default
    points = []
    for qpos in poses:
        data.qpos[:] = qpos
        mujoco.mj_kinematics(model, data)
        points.append(data.geom_xpos[drawn] if drawn.size else data.xpos)
    cloud = np.vstack(points)
    # meshes' bounding spheres are loose (a thorax's is 0.2 m): grow by the largest capsule or 2 cm
    capsules = drawn[model.geom_type[drawn] != mujoco.mjtGeom.mjGEOM_MESH]
    radius = float(model.geom_rbound[capsules].max()) if capsules.size else 0.02
    lo, hi = cloud.min(axis=0), cloud.max(axis=0)
    up = -np.asarray(model.opt.gravity, dtype=float)
    up = up / np.linalg.norm(up) if np.linalg.norm(up) > 0 else np.array([0.0, 1.0, 0.0])
    forward = np.array([1.0, 0.0, 0.0]) if abs(up[0]) < 0.9 else np.array([0.0, 0.0, 1.0])
    forward = forward - up * (forward @ up)
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, up)
    az, el = np.radians(_AZIMUTH_DEG), np.radians(_ELEVATION_DEG)
    eye = np.cos(el) * (np.cos(az) * forward + np.sin(az) * right) + np.sin(el) * up
    # a camera looks along its -z with y up in the image
    y_axis = up - eye * (up @ eye)
    y_axis /= np.linalg.norm(y_axis)
    axes = np.column_stack([np.cross(y_axis, eye), y_axis, eye])
    centre = (lo + hi) / 2
    # far enough that the image's wider half-extent of the points (each grown by the largest geom) fits
    across = np.abs((cloud - centre) @ axes[:, :2]).max() + radius
    depth = np.abs((cloud - centre) @ eye).max() + radius
    distance = depth + _MARGIN * across / np.tan(np.radians(_FOVY_DEG / 2))
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, axes.flatten())
    camera = model.camera(CAMERA).id
    model.cam_pos[camera] = centre + distance * eye
    model.cam_quat[camera] = quat
