"""The path engine's tables: each path of a converted model as flat arrays the compiled code reads.

Built once per model at registration from the ``opensim_path:``/``opensim_wrap:`` texts the writer
stored (:mod:`converters.mjcf.opensim_paths`) and the coordinate map; nothing here runs in the step.

Layouts (float64 rows; ids are MuJoCo body ids, coordinates are rows of ``coordinates``):

- ``points`` (:data:`POINT_COLUMNS`): body id, rotation (9, row-major) and translation (3) of the
  point's frame in its MuJoCo body, location (3) [m], kind (:data:`FIXED`, :data:`MOVING`,
  :data:`CONDITIONAL`), for a moving point the coordinate and function offset of x, y, z, for a
  conditional point its coordinate and range [rad or m];
- ``functions``: ``[kind, n, ...]`` records: cubic ``[0, n, x(n), y(n), b(n), c(n), d(n)]``,
  polynomial ``[1, n, coefficients(n)]`` (highest degree first);
- ``coordinates`` (:data:`COORDINATE_COLUMNS`): qpos address (-1 for a coordinate without a joint),
  dof address, slope, offset, and the value [rad or m] it keeps when it has no joint (locked);
- ``wraps`` (:data:`WRAP_COLUMNS`): per path wrap the wrap object row, method, 1-based point range;
- ``objects`` (:data:`OBJECT_COLUMNS`): kind (sphere 0, cylinder 1, ellipsoid 2, torus 3), body id,
  rotation (9) and translation (3) in the body, dimensions (3), wrap axis, wrap sign, active;
- ``paths`` (int64, :data:`PATH_COLUMNS`): first point, number of points, first wrap, number of wraps.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from converters.mjcf import schema
from converters.mjcf.opensim_paths import decode
from upexdyn_mj.errors import ModelError
from upexdyn_mj.runtime.wraps.common import AXIAL, HYBRID, MIDPOINT

__all__ = [
    "PathTables",
    "path_tables",
    "has_opensim_paths",
    "FIXED",
    "MOVING",
    "CONDITIONAL",
    "POINT_COLUMNS",
    "COORDINATE_COLUMNS",
    "WRAP_COLUMNS",
    "OBJECT_COLUMNS",
    "PATH_COLUMNS",
    "WRAP_KINDS",
]

FIXED, MOVING, CONDITIONAL = 0, 1, 2
POINT_COLUMNS = 26  # body, R(9), t(3), location(3), kind, 3 x (coordinate, function), coordinate, lo, hi
COORDINATE_COLUMNS = 5
WRAP_COLUMNS = 4
OBJECT_COLUMNS = 21  # kind, body, R(9), t(3), dims(3), axis, sign, active, spare
PATH_COLUMNS = 4
WRAP_KINDS = {"sphere": 0, "cylinder": 1, "ellipsoid": 2, "torus": 3}
_METHODS = {"hybrid": HYBRID, "midpoint": MIDPOINT, "axial": AXIAL}
# WrapObject::extendFinalizeFromProperties: quadrant name -> (wrap axis, wrap sign)
_QUADRANTS = {
    "-x": (0, -1),
    "x": (0, 1),
    "+x": (0, 1),
    "-y": (1, -1),
    "y": (1, 1),
    "+y": (1, 1),
    "-z": (2, -1),
    "z": (2, 1),
    "+z": (2, 1),
    "all": (0, 0),
    "unassigned": (0, 0),
}


@dataclass(frozen=True)
class PathTables:
    names: tuple[str, ...]
    """the path of each row of ``paths`` (a muscle's, by its name)"""
    paths: np.ndarray
    points: np.ndarray
    functions: np.ndarray
    coordinates: np.ndarray
    wraps: np.ndarray
    objects: np.ndarray
    coordinate_names: tuple[str, ...]

    def index(self, name: str) -> int:
        return self.names.index(name)


def has_opensim_paths(model: mujoco.MjModel | mujoco.MjSpec) -> bool:
    return bool(schema.texts(model, schema.OPENSIM_PATH))


def _function(record: dict, functions: list[float]) -> int:  # type: ignore[type-arg]
    start = len(functions)
    if record["kind"] == "cubic":
        n = len(record["x"])
        functions += [0.0, float(n)]
        for key in ("x", "y", "b", "c", "d"):
            functions += [float(v) for v in record[key]]
    elif record["kind"] == "polynomial":
        coefficients = [float(v) for v in record["coefficients"]]
        functions += [1.0, float(len(coefficients)), *coefficients]
    else:
        raise ModelError(f"unknown path function kind {record['kind']!r}")
    return start


def _coordinate_rows(model: mujoco.MjModel) -> tuple[tuple[str, ...], np.ndarray]:
    coordinates = schema.numerics(model, schema.COORDINATE)
    locked = schema.numerics(model, schema.LOCKED)
    names = tuple(coordinates)
    rows = np.zeros((len(names), COORDINATE_COLUMNS))
    for k, name in enumerate(names):
        slope, offset = coordinates[name][:2]
        default = coordinates[name][schema.COORDINATE_FIELDS.index("default_value")]
        joint_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
        if joint_id >= 0:
            rows[k] = [model.jnt_qposadr[joint_id], model.jnt_dofadr[joint_id], slope, offset, 0.0]
        else:  # folded away by locking: the value it was locked at (else its default)
            rows[k] = [-1, -1, slope, offset, locked[name][0] if name in locked else default]
    return names, rows


def path_tables(model: mujoco.MjModel, names: list[str] | None = None) -> PathTables:
    """The tables of the paths ``names`` (default: every ``opensim_path:`` text) of ``model``."""
    texts = schema.texts(model, schema.OPENSIM_PATH)
    wrap_texts = schema.texts(model, schema.OPENSIM_WRAP)
    names = list(texts) if names is None else names
    coordinate_names, coordinates = _coordinate_rows(model)
    coordinate_row = {n: k for k, n in enumerate(coordinate_names)}
    functions: list[float] = [0.0]
    paths, points, wraps, objects = [], [], [], []
    object_row: dict[str, int] = {}

    def body_id(name: str) -> int:
        if name == "ground":  # OpenSim's ground is MuJoCo's world
            return 0
        found = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)
        if found < 0:
            raise ModelError(f"path engine: body {name!r} is not in the model")
        return found

    for name in names:
        record = decode(texts[name])
        paths.append([len(points), len(record["points"]), len(wraps), len(record["wraps"])])
        for point in record["points"]:
            row = np.zeros(POINT_COLUMNS)
            row[0] = body_id(point["body"])
            row[1:10], row[10:13], row[13:16] = point["rotation"], point["translation"], point["location"]
            row[16] = FIXED
            if point.get("moving"):
                row[16] = MOVING
                for axis, entry in enumerate(point["moving"]):
                    row[17 + 2 * axis] = coordinate_row[entry["coordinate"]]
                    row[18 + 2 * axis] = _function(entry["function"], functions)
            if point.get("active"):
                row[16] = CONDITIONAL
                active = point["active"]
                row[23:26] = coordinate_row[active["coordinate"]], active["lo"], active["hi"]
            points.append(row)
        for wrap in record["wraps"]:
            obj = wrap["object"]
            if obj not in object_row:
                entry = decode(wrap_texts[obj])
                row = np.zeros(OBJECT_COLUMNS)
                row[0], row[1] = WRAP_KINDS[entry["kind"]], body_id(entry["body"])
                row[2:11], row[11:14] = entry["rotation"], entry["translation"]
                dims = list(entry["dimensions"]) + [0.0] * (3 - len(entry["dimensions"]))
                row[14:17] = dims
                row[17:19] = _QUADRANTS[entry["quadrant"].strip().lower()]
                row[19] = 1.0 if entry["active"] else 0.0
                object_row[obj] = len(objects)
                objects.append(row)
            start, end = wrap["range"]
            wraps.append([object_row[obj], _METHODS[wrap["method"].strip().lower()], start, end])
    return PathTables(
        tuple(names),
        np.array(paths, dtype=np.int64).reshape(-1, PATH_COLUMNS),
        np.array(points, dtype=float).reshape(-1, POINT_COLUMNS),
        np.array(functions),
        coordinates,
        np.array(wraps, dtype=float).reshape(-1, WRAP_COLUMNS),
        np.array(objects, dtype=float).reshape(-1, OBJECT_COLUMNS),
        coordinate_names,
    )
