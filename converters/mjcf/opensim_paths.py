"""Muscle paths as OpenSim defines them, stored in the MJCF for the runtime's path engine.

MuJoCo's spatial tendons cannot hold an ellipsoid or torus, a constrained cylinder or several wraps on
a segment, so the writer also stores each path exactly, as OpenSim's GeometryPath has it, for the
compiled engine of :mod:`upexdyn_mj.runtime.opensim_paths`:

- ``opensim_path:<path>`` (text, JSON, base64): its points in order, each with its MuJoCo body, its pose
  in that body (``rotation`` row-major 3x3 and ``translation`` [m] of the point's frame), its location
  [m] or, for a MovingPathPoint, a function of a coordinate per axis, and for a ConditionalPathPoint
  the coordinate range it is active in; then its wraps in order (object, method, 1-based point range);
- ``opensim_wrap:<wrap object>`` (text, JSON, base64): kind, MuJoCo body, pose in it, dimensions [m],
  quadrant and whether it is active.

The JSON is stored base64-encoded: MuJoCo 4.0 writes a text with quotes as CDATA, which its own
parser then reads as empty.

Functions are written as ``{"kind": "cubic", "x", "y", "b", "c", "d"}`` (piecewise cubic, continued
linearly with the end slopes outside the knots: Constant, Linear, PiecewiseLinear, SimmSpline and
NaturalCubicSpline, scaled for a MultiplierFunction) or ``{"kind": "polynomial", "coefficients"}``
(highest degree first). JSON keeps every float exactly (``repr`` round-trips).
"""

from __future__ import annotations

import base64
import json

import mujoco
import numpy as np
from numpy.typing import NDArray

from converters.functions import Constant, CubicSpline, Function, Linear, Multiplier, PiecewiseLinear, Polynomial
from converters.mjcf import schema
from converters.mjcf.tendons import frame_in_body
from converters.model import Frame, GeometryPath, Model, PathPoint, WrapObject

__all__ = ["add_opensim_paths", "function_record", "encode", "decode"]


def encode(record: dict) -> str:  # type: ignore[type-arg]
    return base64.b64encode(json.dumps(record, separators=(",", ":")).encode()).decode()


def decode(text: str) -> dict:  # type: ignore[type-arg]
    return json.loads(base64.b64decode(text))


def function_record(function: Function, scale: float = 1.0) -> dict:  # type: ignore[type-arg]
    """A function of one coordinate as the engine evaluates it."""
    if isinstance(function, Multiplier):
        return function_record(function.inner, scale * function.scale)
    if isinstance(function, Polynomial):
        return {"kind": "polynomial", "coefficients": [scale * c for c in function.coefficients]}
    if isinstance(function, Constant):
        x, y, b = np.zeros(1), np.array([function.c]), np.zeros(1)
        c = d = np.zeros(1)
    elif isinstance(function, Linear):
        x, y, b = np.zeros(1), np.array([function.intercept]), np.array([function.slope])
        c = d = np.zeros(1)
    elif isinstance(function, PiecewiseLinear):
        x, y = np.asarray(function.x, dtype=float), np.asarray(function.y, dtype=float)
        slopes = function._slopes()
        b = np.append(slopes, slopes[-1])  # the last knot carries the slope continued beyond it
        c = d = np.zeros(len(x))
    elif isinstance(function, CubicSpline):
        x, y = np.asarray(function.x, dtype=float), np.asarray(function.y, dtype=float)
        b, c, d = (np.asarray(v, dtype=float) for v in function._coefficients)
    else:
        raise TypeError(f"no path-engine form for {type(function).__name__}")
    return {
        "kind": "cubic",
        "x": list(map(float, x)),
        "y": [scale * v for v in map(float, y)],
        "b": [scale * v for v in map(float, b)],
        "c": [scale * v for v in map(float, c)],
        "d": [scale * v for v in map(float, d)],
    }


def _pose(body_frames: dict[str, NDArray[np.float64]], frame: Frame) -> dict:  # type: ignore[type-arg]
    pose = frame_in_body(body_frames, frame)
    return {
        "body": frame.body,
        "rotation": [float(v) for v in pose[:3, :3].ravel()],
        "translation": [float(v) for v in pose[:3, 3]],
    }


def _point(body_frames: dict[str, NDArray[np.float64]], point: PathPoint) -> dict:  # type: ignore[type-arg]
    record = {"name": point.name, **_pose(body_frames, point.frame), "location": list(point.location_m)}
    if point.moving is not None:
        record["moving"] = [{"coordinate": f.coordinate, "function": function_record(f.function)} for f in point.moving]
    if point.active_range is not None:
        r = point.active_range
        record["active"] = {"coordinate": r.coordinate, "lo": r.lo, "hi": r.hi}
    return record


def _path(body_frames: dict[str, NDArray[np.float64]], path: GeometryPath) -> dict:  # type: ignore[type-arg]
    return {
        "points": [_point(body_frames, p) for p in path.points],
        "wraps": [{"object": w.wrap_object, "method": w.method, "range": list(w.point_range)} for w in path.wraps],
    }


def _wrap_object(body_frames: dict[str, NDArray[np.float64]], wrap: WrapObject) -> dict:  # type: ignore[type-arg]
    frame = Frame(wrap.body, wrap.translation_m, wrap.orientation_xyz_rad)
    return {
        "kind": wrap.kind,
        **_pose(body_frames, frame),
        "dimensions": list(wrap.dimensions_m),
        "quadrant": wrap.quadrant,
        "active": wrap.active,
    }


def add_opensim_paths(
    model: Model, spec: mujoco.MjSpec, body_frames: dict[str, NDArray[np.float64]], paths: list[GeometryPath]
) -> None:
    """``opensim_path:`` and ``opensim_wrap:`` texts for ``paths`` and the wrap objects they use."""
    used = set()
    for path in paths:
        spec.add_text(name=schema.name_of(schema.OPENSIM_PATH, path.name), data=encode(_path(body_frames, path)))
        used.update(w.wrap_object for w in path.wraps)
    for name in sorted(used):
        spec.add_text(
            name=schema.name_of(schema.OPENSIM_WRAP, name),
            data=encode(_wrap_object(body_frames, model.wrap_object(name))),
        )
