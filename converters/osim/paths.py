"""Muscle paths and wrap objects of an ``.osim`` file (formats 20200 to 40000).

Wrap objects live in the ``<WrapObjectSet>`` of the body (or, from 40000 on,
the ``<Ground>``) they are fixed to. A path is the ``<GeometryPath>`` child of
a force (a muscle or a ligament): its points are PathPoint, MovingPathPoint or
ConditionalPathPoint, and its PathWraps name wrap objects.

The two layouts differ only in how a point names its frame and coordinates:
before 40000 by bare name (``<body>humerus</body>``, ``<x_coordinate>``,
``<coordinate>``); from 40000 on by component path in a socket
(``<socket_parent_frame>/bodyset/humerus``, ``<socket_x_coordinate>``,
``<socket_coordinate>``). Both are read by the same code.
"""

from __future__ import annotations

from collections.abc import Collection, Iterator, Mapping
from dataclasses import dataclass, replace

from lxml import etree

from converters.errors import ModelError, ParseError, UnsupportedElement
from converters.model import ActiveRange, Frame, GeometryPath, LocationFunction, PathPoint, PathWrap, WrapObject
from converters.osim.functions import find_function
from converters.osim.xml import Source, element_path

__all__ = ["read_wrap_objects", "read_paths", "WRAP_TAGS", "POINT_TAGS"]

_Element = etree._Element

WRAP_TAGS = {"WrapSphere": "sphere", "WrapCylinder": "cylinder", "WrapEllipsoid": "ellipsoid", "WrapTorus": "torus"}
POINT_TAGS = ("PathPoint", "MovingPathPoint", "ConditionalPathPoint")
_METHODS = ("hybrid", "midpoint", "axial")
_QUADRANTS = ("all", "+x", "-x", "+y", "-y", "+z", "-z")
_ZERO3 = (0.0, 0.0, 0.0)


# --- wrap objects ------------------------------------------------------------


def read_wrap_objects(src: Source, model_el: _Element, body_names: Collection[str], ground: str) -> list[WrapObject]:
    """Every wrap object of the model, in file order.

    ``body_names`` are the model's bodies (ground may or may not be among
    them); ``ground`` is the ground's name. Raises UnsupportedElement for a
    wrap type other than sphere, cylinder, ellipsoid or torus, or for wrap
    objects on anything but a body or ground; ModelError for a duplicate name.
    """
    owners = set(body_names) | {ground}
    wraps: list[WrapObject] = []
    first_owner: dict[str, str] = {}
    for set_el in _outside_defaults(model_el.iter("WrapObjectSet")):
        members = _children(set_el, "objects")
        owner = set_el.getparent()
        if not members:
            continue
        if owner.tag not in ("Body", "Ground"):
            # A PhysicalOffsetFrame can hold wrap objects in 4.x, but WrapObject is placed in a body frame only.
            raise UnsupportedElement(
                src.file, element_path(set_el), f"wrap objects on a <{owner.tag}>", ("Body", "Ground")
            )
        body = owner.get("name") or ground
        if body not in owners:
            raise ModelError(src.file, element_path(owner), f"wrap objects on unknown body {body!r}", sorted(owners))
        for el in members:
            wrap = _read_wrap_object(src, el, body)
            if wrap.name in first_owner:
                # PathWraps refer to wrap objects by name alone, so a second one would be ambiguous.
                raise ModelError(
                    src.file,
                    wrap.source,
                    f"wrap object name {wrap.name!r} is already used on body {first_owner[wrap.name]!r}",
                )
            first_owner[wrap.name] = body
            wraps.append(wrap)
    return wraps


def _read_wrap_object(src: Source, el: _Element, body: str) -> WrapObject:
    kind = WRAP_TAGS.get(el.tag)
    if kind is None:
        raise UnsupportedElement(src.file, element_path(el), f"wrap object type <{el.tag}>", WRAP_TAGS)
    name = el.get("name", "")
    if not name:
        raise src.error(el, "a wrap object needs a name: paths refer to it by name")
    if kind == "sphere":
        dimensions: tuple[float, ...] = (src.number(el, "radius"),)
    elif kind == "cylinder":
        dimensions = (src.number(el, "radius"), src.number(el, "length"))
    elif kind == "ellipsoid":
        dimensions = src.floats(el, "dimensions", 3)
    else:
        dimensions = (src.number(el, "inner_radius"), src.number(el, "outer_radius"))
    if any(d <= 0 for d in dimensions):
        raise src.error(el, f"{kind} dimensions must be positive, got {dimensions}")
    return WrapObject(
        name=name,
        kind=kind,
        body=body,
        translation_m=_vec3(src.floats(el, "translation", 3, _ZERO3)),
        orientation_xyz_rad=_vec3(src.floats(el, "xyz_body_rotation", 3, _ZERO3)),
        dimensions_m=dimensions,
        quadrant=_quadrant(src, el),
        active=src.flag(el, "active", True),
        source=element_path(el),
    )


def _quadrant(src: Source, el: _Element) -> str:
    """OpenSim's quadrant, lower-case with an explicit sign ("x" means "+x")."""
    word = src.text(el, "quadrant", default="all").lower()
    if word in ("x", "y", "z"):
        word = "+" + word
    if word not in _QUADRANTS:
        # OpenSim would warn and wrap over all quadrants; a typo should not silently change the sidedness.
        raise ParseError(src.file, element_path(el) + "/quadrant", f"unknown quadrant {word!r}", _QUADRANTS)
    return word


# --- paths -------------------------------------------------------------------


@dataclass(frozen=True)
class _Names:
    """What the points and wraps of every path are checked against."""

    src: Source
    bodies: frozenset[str]
    offset_frames: dict[str, _Element]  # component path -> PhysicalOffsetFrame
    coordinate_defaults: Mapping[str, float]
    wraps: frozenset[str]


def _unique_names(points: list[PathPoint]) -> tuple[PathPoint, ...]:
    """Points named as OpenSim 4.6 names them: a repeated name gets ``_0``, ``_1``, ... (3.x files repeat
    ``default``), so MuJoCo site names are unique and match OpenSim's."""
    seen: set[str] = set()
    out = []
    for point in points:
        name, k = point.name, 0
        while name in seen:
            name, k = f"{point.name}_{k}", k + 1
        seen.add(name)
        out.append(point if name == point.name else replace(point, name=name))
    return tuple(out)


def read_paths(
    src: Source,
    model_el: _Element,
    body_names: Collection[str],
    ground: str,
    coordinate_defaults: Mapping[str, float],
    wrap_names: Collection[str],
) -> list[GeometryPath]:
    """The GeometryPath of every force in the ForceSet that has one, in file order.

    ``coordinate_defaults`` maps each coordinate to its default value (rad or
    m): a MovingPathPoint's ``location_m`` is its location there.
    ``wrap_names`` are the names of the model's wrap objects.

    Raises:
        UnsupportedElement: a path point type other than PathPoint, MovingPathPoint, ConditionalPathPoint.
        ModelError: a point on an unknown frame or coordinate, a wrap of an unknown wrap object,
            or a path of fewer than 2 points.
    """
    names = _Names(
        src, frozenset(body_names) | {ground}, _offset_frames(model_el), coordinate_defaults, frozenset(wrap_names)
    )
    paths = []
    for force in _children(model_el, "ForceSet/objects"):
        path_el = force.find("GeometryPath")
        if path_el is None:
            continue
        points = _unique_names([_read_point(names, el) for el in _children(path_el, "PathPointSet/objects")])
        if len(points) < 2:
            raise ModelError(src.file, element_path(path_el), f"a path needs at least 2 points, got {len(points)}")
        wraps = tuple(_read_path_wrap(names, el) for el in _children(path_el, "PathWrapSet/objects"))
        paths.append(GeometryPath(force.get("name", ""), force.tag, points, wraps, element_path(path_el)))
    return paths


def _read_point(names: _Names, el: _Element) -> PathPoint:
    src = names.src
    if el.tag not in POINT_TAGS:
        raise UnsupportedElement(src.file, element_path(el), f"path point type <{el.tag}>", POINT_TAGS)
    frame = _point_frame(names, el)
    if el.tag == "MovingPathPoint":
        moving = tuple(
            LocationFunction(
                _coordinate(names, el, f"{axis}_coordinate"), find_function(src, src.child(el, f"{axis}_location"))
            )
            for axis in "xyz"
        )
        # A 3.x file also stores a <location>, but it is only a cache of the functions; recompute it.
        location = _vec3(tuple(float(f.function.value(names.coordinate_defaults[f.coordinate])) for f in moving))
        return PathPoint(
            el.get("name", ""), frame, location, moving=(moving[0], moving[1], moving[2]), source=element_path(el)
        )
    location = _vec3(src.floats(el, "location", 3))
    active_range = None
    if el.tag == "ConditionalPathPoint":
        lo, hi = src.floats(el, "range", 2)
        active_range = ActiveRange(_coordinate(names, el, "coordinate"), lo, hi)
    return PathPoint(el.get("name", ""), frame, location, active_range=active_range, source=element_path(el))


def _read_path_wrap(names: _Names, el: _Element) -> PathWrap:
    src = names.src
    if el.tag != "PathWrap":
        raise UnsupportedElement(src.file, element_path(el), f"path wrap type <{el.tag}>", ("PathWrap",))
    wrap_object = src.text(el, "wrap_object")
    if wrap_object not in names.wraps:
        raise ModelError(src.file, element_path(el), f"unknown wrap object {wrap_object!r}", sorted(names.wraps))
    method = src.text(el, "method", default="hybrid").lower()
    if method not in _METHODS:
        raise ParseError(src.file, element_path(el) + "/method", f"unknown wrap method {method!r}", _METHODS)
    # OpenSim's default range (-1, -1) means the whole path; two real files omit <range>.
    lo, hi = src.floats(el, "range", 2, default=(-1.0, -1.0))
    if lo != int(lo) or hi != int(hi):
        raise src.error(el.find("range"), f"range must be two whole point indices, got {lo} {hi}")
    return PathWrap(wrap_object, method, (int(lo), int(hi)), element_path(el))


# --- references to frames and coordinates ------------------------------------


def _reference(el: _Element, name: str) -> str | None:
    """A reference by 3.x tag ``<name>`` or by 4.x socket, stripped; None when absent."""
    for tag in (name, f"socket_{name}", f"socket_{name}_connectee_name", f"connector_{name}_connectee_name"):
        found = el.find(tag)
        if found is not None and found.text and found.text.strip():
            return found.text.strip()
    return None


def _coordinate(names: _Names, el: _Element, name: str) -> str:
    target = _reference(el, name)
    if target is None:
        raise names.src.error(el, f"missing <{name}> or <socket_{name}>")
    # A 4.x socket holds a path such as /jointset/shoulder2/shoulder_rot; coordinate names are unique in a model.
    coordinate = target.rstrip("/").split("/")[-1]
    if coordinate not in names.coordinate_defaults:
        raise ModelError(
            names.src.file, element_path(el), f"unknown coordinate {target!r}", sorted(names.coordinate_defaults)
        )
    return coordinate


def _point_frame(names: _Names, el: _Element) -> Frame:
    src = names.src
    target = _reference(el, "body") or _reference(el, "parent_frame")
    if target is None:
        raise src.error(el, "missing <socket_parent_frame> (or <body> before format 40000)")
    offset = names.offset_frames.get(target)
    name = target.rstrip("/").split("/")[-1]
    if offset is None and name not in names.bodies:
        # A relative socket path: accept it when its last part names exactly one offset frame.
        matches = [e for p, e in names.offset_frames.items() if p.rsplit("/", 1)[-1] == name]
        offset = matches[0] if len(matches) == 1 else None
    if offset is None:
        if name in names.bodies:
            return Frame(name)
        raise ModelError(
            src.file, element_path(el), f"frame {target!r} is neither a body nor an offset frame", sorted(names.bodies)
        )
    parent = _reference(offset, "parent") or ""
    parent_name = parent.rstrip("/").split("/")[-1]
    if parent_name not in names.bodies:
        # Frame holds one offset from a body; a chain of offset frames would need composing.
        raise UnsupportedElement(src.file, element_path(offset), f"offset frame on {parent!r}, which is not a body")
    return Frame(
        parent_name,
        _vec3(src.floats(offset, "translation", 3, _ZERO3)),
        _vec3(src.floats(offset, "orientation", 3, _ZERO3)),
    )


def _offset_frames(model_el: _Element) -> dict[str, _Element]:
    """Every PhysicalOffsetFrame by its absolute component path, e.g. ``/jointset/elbow/upper_arm_offset``."""
    frames = {}
    for el in _outside_defaults(model_el.iter("PhysicalOffsetFrame")):
        parts = []
        for node in [el, *el.iterancestors()]:
            if node is model_el:
                break
            if node.tag.endswith("Set"):
                parts.append(node.tag.lower())  # BodySet -> bodyset, JointSet -> jointset
            elif node.tag not in ("objects", "frames", "components"):
                parts.append(node.get("name", ""))
        frames["/" + "/".join(reversed(parts))] = el
    return frames


# --- helpers -----------------------------------------------------------------


def _children(el: _Element, path: str) -> list[_Element]:
    """Element children of ``el/path`` (comments skipped); empty when the path is absent."""
    holder = el.find(path)
    return [] if holder is None else [c for c in holder if isinstance(c.tag, str)]


def _outside_defaults(elements: Iterator[_Element]) -> Iterator[_Element]:
    """Skip the templates in a 3.x ``<defaults>`` block: they are not part of the model."""
    return (e for e in elements if not any(a.tag == "defaults" for a in e.iterancestors()))


def _vec3(values: tuple[float, ...]) -> tuple[float, float, float]:
    return (values[0], values[1], values[2])
