"""Bone surfaces: find a model's mesh files and turn them into files MuJoCo reads.

MuJoCo reads STL, OBJ and its own MSH; OpenSim's bones are mostly VTK XML
PolyData (``.vtp``). A ``.vtp`` is read here (points and polygons, ASCII
arrays as OpenSim writes them), its polygons split into triangles, and
written as a binary STL into a cache folder named by the caller, keyed by the
source file's content so that an edited bone is converted again. Nothing here
knows about MJCF or about any model format.
"""

from __future__ import annotations

import hashlib
import struct
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from lxml import etree
from numpy.typing import NDArray

from converters.errors import ParseError
from converters.stamps import code_stamp

__all__ = ["Surface", "read_vtp", "write_stl", "find_mesh", "mujoco_mesh_file", "MUJOCO_MESH_SUFFIXES"]

MUJOCO_MESH_SUFFIXES = (".stl", ".obj", ".msh")
_VTK_TYPES = {
    "Float32": "<f4",
    "Float64": "<f8",
    "Int8": "<i1",
    "UInt8": "<u1",
    "Int16": "<i2",
    "UInt16": "<u2",
    "Int32": "<i4",
    "UInt32": "<u4",
    "Int64": "<i8",
    "UInt64": "<u8",
}


@dataclass(frozen=True)
class Surface:
    """A triangle mesh: ``vertices`` (n, 3) in the file's units, ``triangles`` (m, 3) vertex indices."""

    vertices: NDArray[np.float64]
    triangles: NDArray[np.int64]


def find_mesh(name: str, folders: Iterable[str | Path]) -> Path | None:
    """The first ``folder / name`` that exists (``name`` may be absolute), else None."""
    if Path(name).is_absolute():
        return Path(name) if Path(name).is_file() else None
    for folder in folders:
        candidate = Path(folder) / name
        if candidate.is_file():
            return candidate
    return None


def mujoco_mesh_file(source: Path, cache: Path) -> Path:
    """``source`` itself if MuJoCo reads its format, else its STL conversion in ``cache`` (made once); an
    absolute path either way, since MuJoCo resolves a relative one against the MJCF's own folder."""
    source = Path(source).resolve()
    suffix = source.suffix.lower()
    if suffix in MUJOCO_MESH_SUFFIXES:
        return source
    if suffix != ".vtp":
        raise ParseError(
            source,
            "/",
            f"mesh format {suffix!r} is neither VTK PolyData (.vtp) nor one MuJoCo reads "
            f"({', '.join(MUJOCO_MESH_SUFFIXES)})",
        )
    # keyed by this module's code too: a fix to the reader or the STL writer converts every bone again
    digest = hashlib.sha256(source.read_bytes() + code_stamp(Path(__file__).resolve()).encode()).hexdigest()[:16]
    target = Path(cache).resolve() / f"{source.stem}_{digest}.stl"
    if not target.is_file():
        target.parent.mkdir(parents=True, exist_ok=True)
        partial = target.with_suffix(".stl.partial")
        write_stl(read_vtp(source), partial)
        partial.replace(target)  # a reader never sees half a file
    return target


def read_vtp(path: Path) -> Surface:
    """The points and polygons of a VTK XML PolyData file, polygons fanned into triangles."""
    try:
        root = etree.parse(str(path)).getroot()
    except (OSError, etree.XMLSyntaxError) as exc:
        raise ParseError(path, "/", f"not a readable VTK XML file: {exc}") from exc
    if root.tag != "VTKFile" or root.get("type") != "PolyData":
        raise ParseError(path, "/VTKFile", 'not VTK PolyData (<VTKFile type="PolyData">)')
    points_el = root.find("PolyData/Piece/Points/DataArray")
    polys = root.find("PolyData/Piece/Polys")
    if points_el is None or polys is None:
        raise ParseError(path, "/VTKFile/PolyData/Piece", "needs <Points> and <Polys>")
    vertices = _data_array(path, points_el).astype(np.float64).reshape(-1, 3)
    arrays = {a.get("Name"): a for a in polys.findall("DataArray")}
    if "connectivity" not in arrays or "offsets" not in arrays:
        raise ParseError(path, "/VTKFile/PolyData/Piece/Polys", "needs DataArrays 'connectivity' and 'offsets'")
    connectivity = _data_array(path, arrays["connectivity"]).astype(np.int64)
    offsets = _data_array(path, arrays["offsets"]).astype(np.int64)
    triangles = []
    start = 0
    for end in offsets:
        polygon = connectivity[start:end]
        triangles.extend((polygon[0], polygon[k], polygon[k + 1]) for k in range(1, len(polygon) - 1))
        start = end
    faces = np.array(triangles, dtype=np.int64).reshape(-1, 3)
    if faces.size and (faces.max() >= len(vertices) or faces.min() < 0):
        raise ParseError(path, "/VTKFile/PolyData/Piece/Polys", "a polygon names a point the file does not have")
    return Surface(vertices, faces)


def write_stl(surface: Surface, path: Path) -> None:
    """``surface`` as a binary STL (float32, normals from the winding)."""
    corners = surface.vertices[surface.triangles].astype(np.float32)
    normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    lengths = np.linalg.norm(normals, axis=1, keepdims=True)
    normals = np.divide(normals, lengths, out=np.zeros_like(normals), where=lengths > 0)
    records = np.zeros(len(corners), dtype=[("normal", "<f4", 3), ("corners", "<f4", (3, 3)), ("attr", "<u2")])
    records["normal"], records["corners"] = normals, corners
    with open(path, "wb") as out:
        out.write(b"upexdyn-mj: converted from VTK PolyData".ljust(80, b" "))
        out.write(struct.pack("<I", len(records)))
        out.write(records.tobytes())


def _data_array(path: Path, element: etree._Element) -> NDArray:
    kind = element.get("type", "")
    where = f"DataArray[@Name={element.get('Name')!r}]"
    if kind not in _VTK_TYPES:
        raise ParseError(path, where, f"unknown type {kind!r}", sorted(_VTK_TYPES))
    form = element.get("format", "ascii")
    if form != "ascii":
        # OpenSim and its GUI write ASCII; binary and appended arrays need VTK's framing, not read here.
        raise ParseError(path, where, f"format {form!r} is not read; save the file with ASCII arrays", ("ascii",))
    try:
        return np.array((element.text or "").split(), dtype=np.dtype(_VTK_TYPES[kind]))
    except ValueError as exc:
        raise ParseError(path, where, f"unreadable number: {exc}") from exc
