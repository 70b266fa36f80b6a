"""Pictures of runs: the model at a run's first and last pose, and an MP4 of the whole run.

Runs lock coordinates, so each has its own compiled model; pictures use the
whole model instead, converted once per file with its bone meshes (or
capsules), and pose it from the run's coordinate values: a picture costs
milliseconds, not a compile.
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
from numpy.typing import NDArray

from upexdyn_mj.config import geometry_dirs
from upexdyn_mj.harness.outcome import PICTURE_FILES, VIDEO_FILE, Motion
from upexdyn_mj.harness.subject import read_subject
from upexdyn_mj.pictures.bone_meshes import add_found_meshes
from upexdyn_mj.pictures.scene import RenderModel, place_camera, render_model
from upexdyn_mj.runtime.model_info import ModelInfo, describe

__all__ = ["Painter", "viewable_model", "dressed_spec"]


def viewable_model(
    path: Path,
    geometry: str | Path | None = None,
    cache: Path | None = None,  # type: ignore[no-untyped-def]
    msl: Path | None = None,
):
    """``path`` compiled to look at (:func:`dressed_spec`)."""
    from converters.mjcf import compile_spec

    return compile_spec(dressed_spec(path, geometry, cache, msl))


def dressed_spec(
    path: Path, geometry: str | Path | None = None, cache: Path | None = None, msl: Path | None = None
) -> mujoco.MjSpec:
    """An MJCF as it was converted; an ``.osim`` through the writer, with the bone meshes that are found
    (the model's folders, then :func:`upexdyn_mj.config.geometry_dirs`) converted into ``cache``'s ``meshes/``."""
    from upexdyn_mj.harness.models import writer_spec

    subject = read_subject(path, msl=msl)
    if subject.spec is not None:
        return subject.spec
    spec = writer_spec(subject.osim)
    add_found_meshes(spec, subject.osim, geometry, cache)
    return spec


class Painter:
    """Draws runs of any number of models, each model made ready once.

    ``geometry``: a folder to look for bone meshes in before the usual ones
    (:func:`upexdyn_mj.config.geometry_dirs`); ``cache``: where converted
    meshes are kept (default: the project cache's ``meshes/``).
    """

    def __init__(self, geometry: str | Path | None = None, cache: Path | None = None) -> None:
        geometry_dirs(geometry)  # a bad --geometry is refused now, not after the runs
        self._geometry, self._cache = geometry, cache
        self._models: dict[Path, tuple[RenderModel, ModelInfo]] = {}

    def prepare(self, model_path: Path, muscle_file: Path | None = None) -> None:
        """Make ``model_path`` ready to draw now, its off-screen GL context too (together 0.3-0.6 s), e.g.
        while a simulation runs; the pictures are then drawn in the same thread (a GL context is current
        in the thread that made it)."""
        from upexdyn_mj.pictures.images import HEIGHT, WIDTH

        scene, _ = self._scene(model_path, muscle_file)
        scene.renderer(WIDTH, HEIGHT)

    def stills(self, motion: Motion, directory: Path) -> list[Path]:
        """``start.png`` and ``end.png`` of ``motion`` in ``directory``, framed alike."""
        from upexdyn_mj.pictures.images import render_poses, save_png

        scene, info = self._scene(motion.model_path, motion.muscle_file)
        poses = [self._qpos(scene, info, motion.values_at(k)) for k in (0, len(motion.time_s) - 1)]
        place_camera(scene.model, poses)
        return [
            save_png(image, directory / name)
            for image, name in zip(render_poses(scene, poses), PICTURE_FILES, strict=True)
        ]

    def video(self, motion: Motion, directory: Path, fps: int | None = None) -> Path:
        """``run.mp4``: ``motion`` in real time, framed to hold every pose it passes."""
        from upexdyn_mj.pictures.images import frames
        from upexdyn_mj.pictures.video import FPS, frame_times, write_mp4

        scene, info = self._scene(motion.model_path, motion.muscle_file)
        poses = np.array(
            [self._qpos(scene, info, motion.values_at(int(k))) for k in frame_times(motion.time_s, fps or FPS)]
        )
        place_camera(scene.model, poses[:: max(1, len(poses) // 20)])
        return write_mp4(frames(scene, poses), directory / VIDEO_FILE, fps or FPS)

    def _scene(self, model_path: Path, motion_msl: Path | None = None) -> tuple[RenderModel, ModelInfo]:
        key = Path(model_path).resolve()
        if key not in self._models:
            spec = dressed_spec(key, self._geometry, self._cache, msl=motion_msl)
            self._models[key] = (render_model(spec), describe(spec))
        return self._models[key]

    @staticmethod
    def _qpos(scene: RenderModel, info: ModelInfo, values: dict[str, float]) -> NDArray[np.float64]:
        qpos = scene.model.qpos0.copy()
        for joint, value in info.joint_values(values).items():
            qpos[scene.model.joint(joint).qposadr[0]] = value
        return qpos
