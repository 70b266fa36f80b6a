"""An MP4 of a run, through the ffmpeg binary that the imageio-ffmpeg wheel carries."""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

__all__ = ["write_mp4", "frame_times", "FPS"]

FPS = 30


def frame_times(time_s: NDArray[np.float64], fps: int = FPS) -> NDArray[np.int64]:
    """Indices of the run's samples nearest to each frame time, at ``fps`` frames per simulated second."""
    wanted = np.arange(time_s[0], time_s[-1] + 0.5 / fps, 1.0 / fps)
    return np.clip(np.searchsorted(time_s, wanted), 0, len(time_s) - 1)


def write_mp4(images: Iterable[NDArray[np.uint8]], path: str | Path, fps: int = FPS) -> Path:
    """``images`` (RGB, all one size, even width and height) as an H.264 MP4 any browser plays."""
    import imageio_ffmpeg

    writer = None
    partial = Path(path).with_suffix(".partial.mp4")
    try:
        for image in images:
            if writer is None:
                height, width = image.shape[:2]
                writer = imageio_ffmpeg.write_frames(
                    str(partial),
                    (width, height),
                    fps=fps,
                    codec="libx264",
                    pix_fmt_out="yuv420p",
                    macro_block_size=2,
                    ffmpeg_log_level="error",
                )
                writer.send(None)
            writer.send(np.ascontiguousarray(image))
    finally:
        if writer is not None:
            writer.close()
    partial.replace(path)
    return Path(path)
