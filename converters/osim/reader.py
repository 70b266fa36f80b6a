"""Read an OpenSim ``.osim`` file (formats 20200 to 40000) into the intermediate model.

Two layouts exist. From 40000 on, joints live in a JointSet and connect
PhysicalOffsetFrames through sockets, and ground is a ``<Ground>``. Before
that (20200, 30000), each Body holds the joint to its parent, with
``location_in_parent``/``orientation_in_parent`` for the parent-side frame and
``location``/``orientation`` for the child-side frame, and ground is a Body
named ``ground``. Everything after the layout (axes, coordinates, functions,
constraints, forces) is read by the same code.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from lxml import etree

from converters import functions as fn
from converters.errors import ModelError, ParseError, UnsupportedElement
from converters.model import (
    Body,
    Coordinate,
    Frame,
    Joint,
    Model,
    MotionType,
    TransformAxis,
)
from converters.osim.forces import read_constraints_and_forces
from converters.osim.functions import find_function
from converters.osim.meshes import mesh_dirs, read_meshes
from converters.osim.paths import read_paths, read_wrap_objects
from converters.osim.xml import Source, element_path, parse_document, set_objects

__all__ = ["read_osim", "SUPPORTED_JOINTS"]

_Element = etree._Element
SUPPORTED_JOINTS = ("CustomJoint", "WeldJoint", "PinJoint", "SliderJoint")
_FORMATS = range(20200, 50000)
_Z = (0.0, 0.0, 1.0)
_X = (1.0, 0.0, 0.0)


@dataclass(frozen=True)
class _JointElements:
    """What a layout hands to the shared joint reader."""

    element: _Element
    parent: Frame
    child: Frame
    coordinates: list[_Element]


def read_osim(path: str | Path) -> Model:
    """Read ``path`` into a :class:`~converters.model.Model`.

    Raises:
        ParseError: The file is not well-formed or a value is unreadable.
        UnsupportedElement: The file uses an element this converter cannot convert.
        ModelError: The elements do not form a consistent model.
    """
    path = Path(path)
    src = Source(path)
    root = parse_document(path)
    if root.tag != "OpenSimDocument":
        raise ParseError(path, element_path(root), "root element must be <OpenSimDocument>")
    version_text = root.get("Version", "")
    if not version_text.isdigit() or int(version_text) not in _FORMATS:
        raise UnsupportedElement(path, element_path(root), f"format Version={version_text!r} is not 20200 to 40000")
    version = int(version_text)
    model_el = src.child(root, "Model")
    layout = _read_layout_40000 if model_el.find("JointSet") is not None else _read_layout_30000
    ground, bodies, joint_elements = layout(src, model_el)
    joints, coordinates = [], []
    for je in joint_elements:
        joint, coords = _read_joint(src, je)
        joints.append(joint)
        coordinates.extend(coords)
    couplers, limit_forces, muscles, unconverted = read_constraints_and_forces(src, model_el, version)
    # Millard and Schutte muscles are read into ``muscles``; other muscles (and ligaments) stay raw.
    body_names = [b.name for b in bodies]
    wrap_objects = read_wrap_objects(src, model_el, body_names, ground)
    paths = read_paths(
        src,
        model_el,
        body_names,
        ground,
        {c.name: c.default_value for c in coordinates},
        [w.name for w in wrap_objects],
    )
    meshes, display_only = read_meshes(src, model_el, ground, set(body_names))
    gravity = src.floats(model_el, "gravity", 3, default=(0.0, -9.80665, 0.0))
    model = Model(
        name=model_el.get("name", path.stem),
        source_file=str(path),
        format_version=version,
        ground=ground,
        gravity_m_s2=(gravity[0], gravity[1], gravity[2]),
        bodies=tuple(bodies),
        joints=tuple(joints),
        coordinates=tuple(coordinates),
        couplers=tuple(couplers),
        limit_forces=tuple(limit_forces),
        wrap_objects=tuple(wrap_objects),
        paths=tuple(paths),
        muscles=tuple(muscles),
        unconverted=tuple(unconverted) + tuple(display_only),
        meshes=tuple(meshes),
        mesh_dirs=mesh_dirs(path),
    )
    _check_references(src, model)
    return model


# --- layouts -----------------------------------------------------------------


def _read_layout_40000(src: Source, model_el: _Element) -> tuple[str, list[Body], list[_JointElements]]:
    ground_el = model_el.find("Ground")
    ground = ground_el.get("name", "ground") if ground_el is not None else "ground"
    body_els = model_el.findall("BodySet/objects/Body")
    bodies = [_read_body(src, b, _inertia_40000) for b in body_els]
    names = {ground} | {b.name for b in bodies}
    joints = []
    for joint_el in set_objects(model_el, "JointSet"):
        frames = {f.get("name"): f for f in joint_el.findall("frames/PhysicalOffsetFrame")}

        def frame(socket: str, joint_el: _Element = joint_el, frames: dict = frames) -> Frame:
            target = _socket(src, joint_el, socket)
            if target in frames:
                return _offset_frame(src, frames[target], names)
            return Frame(_body_of_path(src, joint_el, target, names))

        coordinates = joint_el.findall("coordinates/Coordinate")
        joints.append(_JointElements(joint_el, frame("parent_frame"), frame("child_frame"), coordinates))
    return ground, bodies, joints


def _read_layout_30000(src: Source, model_el: _Element) -> tuple[str, list[Body], list[_JointElements]]:
    ground = "ground"
    body_els = [b for b in model_el.findall("BodySet/objects/Body") if b.get("name") != ground]
    bodies = [_read_body(src, b, _inertia_30000) for b in body_els]
    joints = []
    for body_el in body_els:
        holders = [j for j in body_el.findall("Joint/*") if isinstance(j.tag, str)]
        if not holders:
            raise ModelError(src.file, element_path(body_el), "body has no joint to a parent")
        joint_el = holders[0]
        parent = Frame(
            src.text(joint_el, "parent_body"),
            _vec3(src.floats(joint_el, "location_in_parent", 3, (0.0, 0.0, 0.0))),
            _vec3(src.floats(joint_el, "orientation_in_parent", 3, (0.0, 0.0, 0.0))),
        )
        child = Frame(
            body_el.get("name"),
            _vec3(src.floats(joint_el, "location", 3, (0.0, 0.0, 0.0))),
            _vec3(src.floats(joint_el, "orientation", 3, (0.0, 0.0, 0.0))),
        )
        if src.flag(joint_el, "reverse", False):
            raise src.error(joint_el, "reversed joints are not supported", UnsupportedElement)
        coordinates = joint_el.findall("CoordinateSet/objects/Coordinate")
        joints.append(_JointElements(joint_el, parent, child, coordinates))
    return ground, bodies, joints


def _socket(src: Source, element: _Element, name: str) -> str:
    for tag in (f"socket_{name}", f"socket_{name}_connectee_name", f"connector_{name}_connectee_name"):
        found = element.find(tag)
        if found is not None and found.text and found.text.strip():
            return found.text.strip()
    raise src.error(element, f"missing <socket_{name}>")


def _body_of_path(src: Source, element: _Element, path: str, names: set[str]) -> str:
    name = path.rstrip("/").split("/")[-1]
    if name not in names:
        raise ModelError(
            src.file,
            element_path(element),
            f"frame {path!r} is neither a body nor one of this joint's frames",
            sorted(names),
        )
    return name


def _offset_frame(src: Source, element: _Element, names: set[str]) -> Frame:
    parent = _body_of_path(src, element, _socket(src, element, "parent"), names)
    return Frame(
        parent,
        _vec3(src.floats(element, "translation", 3, (0.0, 0.0, 0.0))),
        _vec3(src.floats(element, "orientation", 3, (0.0, 0.0, 0.0))),
    )


# --- bodies ------------------------------------------------------------------


def _inertia_40000(src: Source, body_el: _Element) -> tuple[float, ...]:
    return src.floats(body_el, "inertia", 6)


_INERTIA_30000 = ("inertia_xx", "inertia_yy", "inertia_zz", "inertia_xy", "inertia_xz", "inertia_yz")


def _inertia_30000(src: Source, body_el: _Element) -> tuple[float, ...]:
    return tuple(src.number(body_el, t) for t in _INERTIA_30000)


def _read_body(src: Source, body_el: _Element, inertia: Callable[[Source, _Element], tuple[float, ...]]) -> Body:
    xx, yy, zz, xy, xz, yz = inertia(src, body_el)
    mass = src.number(body_el, "mass")
    name = body_el.get("name", "")
    if not math.isfinite(mass) or mass < 0:
        raise src.error(body_el.find("mass"), f"mass of body {name!r} must be a finite number >= 0, got {mass}")
    center = src.floats(body_el, "mass_center", 3)
    inertia_tags = ("inertia",) if body_el.find("inertia") is not None else _INERTIA_30000
    for what, tags, values in (
        ("inertia", inertia_tags, (xx, yy, zz, xy, xz, yz)),
        ("mass_center", ("mass_center",), center),
    ):
        if not all(math.isfinite(v) for v in values):
            shown = " ".join(repr(v) for v in values)
            raise src.error(body_el.find(tags[0]), f"{what} of body {name!r} must be finite, got {shown}")
    return Body(
        name=name,
        mass_kg=mass,
        mass_center_m=_vec3(center),
        inertia_kgm2=(xx, yy, zz, xy, xz, yz),
        source=element_path(body_el),
    )


# --- joints and coordinates --------------------------------------------------


def _read_joint(src: Source, je: _JointElements) -> tuple[Joint, list[Coordinate]]:
    joint_el = je.element
    kind = joint_el.tag
    coordinate_names = [c.get("name", "") for c in je.coordinates]
    if kind == "CustomJoint":
        axes = _custom_axes(src, joint_el)
    elif kind == "PinJoint":
        axes = (TransformAxis("rotation", _Z, coordinate_names[0], fn.Linear(1.0), element_path(joint_el)),)
    elif kind == "SliderJoint":
        axes = (TransformAxis("translation", _X, coordinate_names[0], fn.Linear(1.0), element_path(joint_el)),)
    elif kind == "WeldJoint":
        axes = ()
    else:
        raise UnsupportedElement(src.file, element_path(joint_el), f"joint type <{kind}>", SUPPORTED_JOINTS)
    expected = 1 if kind in ("PinJoint", "SliderJoint") else None
    if expected is not None and len(coordinate_names) != expected:
        raise src.error(joint_el, f"{kind} needs exactly one coordinate, got {len(coordinate_names)}")
    joint = Joint(
        name=joint_el.get("name", ""),
        kind=kind,
        parent=je.parent,
        child=je.child,
        axes=axes,
        coordinates=tuple(coordinate_names),
        source=element_path(joint_el),
    )
    coordinates = [_read_coordinate(src, c, joint) for c in je.coordinates]
    return joint, coordinates


def _custom_axes(src: Source, joint_el: _Element) -> tuple[TransformAxis, ...]:
    axes = []
    for axis_el in src.child(joint_el, "SpatialTransform").findall("TransformAxis"):
        name = axis_el.get("name", "")
        kind = "rotation" if name.startswith("rotation") else "translation"
        names = src.text(axis_el, "coordinates", default="").split()
        if len(names) > 1:
            raise src.error(axis_el, "a transform axis of several coordinates is not supported", UnsupportedElement)
        function = _axis_function(src, axis_el)
        axes.append(
            TransformAxis(
                kind,
                _vec3(src.floats(axis_el, "axis", 3)),
                names[0] if names else None,
                function,
                element_path(axis_el),
            )
        )
    if len(axes) != 6:
        raise src.error(joint_el, f"SpatialTransform needs 6 TransformAxis, got {len(axes)}")
    return tuple(axes)


def _axis_function(src: Source, axis_el: _Element) -> fn.Function:
    wrapped = axis_el.find("function")
    has_direct = any(isinstance(c.tag, str) and c.tag not in ("coordinates", "axis") for c in axis_el)
    if wrapped is None and not has_direct:
        # OpenSim treats an axis without a function as a constant zero.
        return fn.Constant(0.0)
    return find_function(src, axis_el, wrapper="function")


def _motion_type(joint: Joint, coordinate: str) -> MotionType:
    """OpenSim 4.6's rule (CustomJoint::constructCoordinates).

    An axis whose function is a LinearFunction of slope +-1 makes the
    coordinate rotational or translational; any other function makes it
    coupled unless another axis already made it pure. Note that a SimmSpline
    through collinear points is still "coupled".
    """
    if joint.kind == "PinJoint":
        return MotionType.ROTATIONAL
    if joint.kind == "SliderJoint":
        return MotionType.TRANSLATIONAL
    motion: MotionType | None = None
    for axis in joint.axes:
        if axis.coordinate != coordinate:
            continue
        f = axis.function
        if isinstance(f, fn.Linear) and abs(f.slope) == 1.0:
            motion = MotionType.ROTATIONAL if axis.kind == "rotation" else MotionType.TRANSLATIONAL
        elif motion is None:
            motion = MotionType.COUPLED
    return motion or MotionType.COUPLED


def _read_coordinate(src: Source, element: _Element, joint: Joint) -> Coordinate:
    lo, hi = src.floats(element, "range", 2, default=(-1e5, 1e5))
    return Coordinate(
        name=element.get("name", ""),
        joint=joint.name,
        motion_type=_motion_type(joint, element.get("name", "")),
        default_value=src.number(element, "default_value", default=0.0),
        range=(lo, hi),
        locked=src.flag(element, "locked", False),
        clamped=src.flag(element, "clamped", False),
        default_speed=src.number(element, "default_speed_value", default=0.0),
        source=element_path(element),
    )


def _check_references(src: Source, model: Model) -> None:
    coordinates = {c.name for c in model.coordinates}
    bodies = {model.ground} | {b.name for b in model.bodies}
    for force in model.limit_forces:
        if force.coordinate not in coordinates:
            raise ModelError(src.file, force.source, f"unknown coordinate {force.coordinate!r}", sorted(coordinates))
    for coupler in model.couplers:
        for name in (coupler.dependent, coupler.independent):
            if name not in coordinates:
                raise ModelError(src.file, coupler.source, f"unknown coordinate {name!r}", sorted(coordinates))
    children: dict[str, str] = {}
    for joint in model.joints:
        for frame in (joint.parent, joint.child):
            if frame.body not in bodies:
                raise ModelError(src.file, joint.source, f"unknown body {frame.body!r}", sorted(bodies))
        if joint.child.body in children:
            raise UnsupportedElement(
                src.file,
                joint.source,
                f"body {joint.child.body!r} already has joint {children[joint.child.body]!r}:"
                " closed loops are not supported",
            )
        children[joint.child.body] = joint.name
    for body in model.bodies:
        if body.name not in children:
            raise ModelError(src.file, body.source, "body has no joint to a parent")


def _vec3(values: tuple[float, ...]) -> tuple[float, float, float]:
    return (values[0], values[1], values[2])
