"""The bone meshes an ``.osim`` draws, and the folders OpenSim looks for them in.

From 40000 on, any frame (a Body, Ground, a PhysicalOffsetFrame) carries
``<attached_geometry>``; before that a Body carries a ``<VisibleObject>`` with
DisplayGeometry elements (30000) or a bare ``<geometry_files>`` list (20200).
Only meshes are read: other display shapes (spheres, bricks, ...) are listed
as unconverted, since nothing of the dynamics depends on them.
"""

from __future__ import annotations

from pathlib import Path

from lxml import etree

from converters.model import Frame, Mesh, RawComponent
from converters.osim.xml import Source, element_path

__all__ = ["read_meshes", "mesh_dirs"]

_Element = etree._Element


def mesh_dirs(model_file: Path) -> tuple[str, ...]:
    """Where a model's mesh files are looked for, in order.

    OpenSim searches the model's folder and its ``Geometry/``; the GUI also
    ``../Geometry`` (where the MoBL-ARMS release keeps its bones, beside the
    folders of the benchmark's models).
    """
    folder = Path(model_file).resolve().parent
    return tuple(str(d) for d in (folder, folder / "Geometry", folder.parent / "Geometry"))


def read_meshes(
    src: Source, model_el: _Element, ground: str, bodies: set[str]
) -> tuple[list[Mesh], list[RawComponent]]:
    """Every mesh of the model placed on its body, and the other display shapes as unconverted."""
    meshes: list[Mesh] = []
    others: list[RawComponent] = []
    frames = {ground} | bodies
    for holder in model_el.iter("attached_geometry"):
        frame = _owner_frame(src, holder.getparent(), frames)
        for shape in (e for e in holder if isinstance(e.tag, str)):
            if shape.tag != "Mesh":
                others.append(
                    RawComponent(
                        f"display geometry <{shape.tag}>",
                        shape.get("name", ""),
                        etree.tostring(shape, encoding="unicode"),
                        element_path(shape),
                    )
                )
                continue
            scale = src.floats(shape, "scale_factors", 3, (1.0, 1.0, 1.0))
            meshes.append(Mesh(src.text(shape, "mesh_file"), frame, _vec3(scale), element_path(shape)))
    for body_el in model_el.findall("BodySet/objects/Body"):
        meshes.extend(_visible_object_meshes(src, body_el))
    return meshes, others


def _owner_frame(src: Source, owner: _Element, frames: set[str]) -> Frame:
    """The body frame, or the offset frame on a body, that holds an ``<attached_geometry>``."""
    if owner.tag != "PhysicalOffsetFrame":
        return Frame(owner.get("name", "ground" if owner.tag == "Ground" else ""))
    parent = ""
    for tag in ("socket_parent", "socket_parent_connectee_name", "connector_parent_connectee_name"):
        found = owner.find(tag)
        if found is not None and found.text and found.text.strip():
            parent = found.text.strip()
    name = parent.rstrip("/").split("/")[-1]
    if name == "..":  # an offset frame among a body's components, on that body
        body_el = owner.getparent().getparent()
        name = body_el.get("name", "ground" if body_el.tag == "Ground" else "")
    if name not in frames:
        raise src.error(
            owner, f"geometry on a frame whose parent {parent!r} is not a body (offsets of offsets are not read)"
        )
    return Frame(
        name,
        _vec3(src.floats(owner, "translation", 3, (0.0, 0.0, 0.0))),
        _vec3(src.floats(owner, "orientation", 3, (0.0, 0.0, 0.0))),
    )


def _visible_object_meshes(src: Source, body_el: _Element) -> list[Mesh]:
    """30000's DisplayGeometry and 20200's geometry_files of one body.

    Each DisplayGeometry's ``transform`` (three body-fixed x-y-z rotations in
    rad, then a translation) places it; the VisibleObject's own transform is
    composed only when it is a pure translation and its scale factors multiply
    the geometry's (every file seen has an identity there).
    """
    visible = body_el.find("VisibleObject")
    if visible is None:
        return []
    body = body_el.get("name", "")
    outer = src.floats(visible, "transform", 6, (0.0,) * 6)
    outer_scale = src.floats(visible, "scale_factors", 3, (1.0, 1.0, 1.0))
    if any(outer[:3]):
        raise src.error(visible.find("transform"), "a rotated VisibleObject transform is not read")
    meshes = []
    for display in visible.findall("GeometrySet/objects/DisplayGeometry"):
        r = src.floats(display, "transform", 6, (0.0,) * 6)
        scale = src.floats(display, "scale_factors", 3, (1.0, 1.0, 1.0))
        frame = Frame(body, (r[3] + outer[3], r[4] + outer[4], r[5] + outer[5]), (r[0], r[1], r[2]))
        meshes.append(
            Mesh(
                src.text(display, "geometry_file"),
                frame,
                _vec3(tuple(a * b for a, b in zip(scale, outer_scale, strict=True))),
                element_path(display),
            )
        )
    files = visible.find("geometry_files")
    if files is not None and files.text:
        frame = Frame(body, (outer[3], outer[4], outer[5]))
        meshes.extend(Mesh(name, frame, _vec3(outer_scale), element_path(files)) for name in files.text.split())
    return meshes


def _vec3(values: tuple[float, ...]) -> tuple[float, float, float]:
    return (values[0], values[1], values[2])
