"""Still images of poses, rendered off-screen."""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from pathlib import Path

import mujoco
import numpy as np
from numpy.typing import NDArray

from upexdyn_mj.pictures.scene import RenderModel

__all__ = ["render_poses", "frames", "save_png", "WIDTH", "HEIGHT"]

WIDTH, HEIGHT = 480, 480


def frames(
    scene: RenderModel,
    poses: Sequence[NDArray[np.float64]] | NDArray[np.float64],
    width: int = WIDTH,
    height: int = HEIGHT,
) -> Iterator[NDArray[np.uint8]]:
    """One RGB image (height, width, 3) per qpos row of ``poses``, drawn lazily (a run's video is long)."""
    model = scene.model
    renderer = scene.renderer(width, height)
    data = mujoco.MjData(model)
    for qpos in poses:
        data.qpos[:] = qpos
        mujoco.mj_fwdPosition(model, data)  # kinematics and tendon paths: what is drawn
        renderer.update_scene(data, camera=scene.camera)
        yield renderer.render().copy()


def render_poses(
    scene: RenderModel, poses: Sequence[NDArray[np.float64]], width: int = WIDTH, height: int = HEIGHT
) -> list[NDArray[np.uint8]]:
    return list(frames(scene, poses, width, height))


def save_png(image: NDArray[np.uint8], path: str | Path) -> Path:
    """``image`` (height, width, 3) as a PNG, written by Pillow, as ``matplotlib.image.imsave`` writes it, without
    importing matplotlib (0.3-0.5 s), which a run whose figure is drawn in a process of its own never needs."""
    from PIL import Image

    Image.fromarray(np.ascontiguousarray(image, dtype=np.uint8)).save(str(path), format="PNG")
    return Path(path)
