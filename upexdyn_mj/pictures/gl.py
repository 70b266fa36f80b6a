"""Which OpenGL MuJoCo renders with, decided before MuJoCo is imported."""

from __future__ import annotations

import os
import sys

__all__ = ["prefer_headless", "has_display", "HEADLESS_BACKEND"]

HEADLESS_BACKEND = "egl"
"""GPU or Mesa EGL: needs libEGL (libegl1 on Debian/Ubuntu), which the machines here have."""


def has_display() -> bool:
    """An X or Wayland display to open windows on (always assumed on macOS and Windows)."""
    if not sys.platform.startswith("linux"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def prefer_headless() -> None:
    """Set ``MUJOCO_GL=egl`` on a Linux machine without a display, unless the user chose a backend.

    MuJoCo's Python package reads ``MUJOCO_GL`` once, when it is imported, and
    otherwise tries GLFW, which needs a display; so this must run first.
    """
    if "mujoco" in sys.modules or os.environ.get("MUJOCO_GL"):
        return
    if not has_display():
        os.environ["MUJOCO_GL"] = HEADLESS_BACKEND
