"""The intermediate model: what every reader produces and the writer consumes.

Plain frozen dataclasses, in OpenSim's terms and SI units (lengths in m,
angles in rad, masses in kg) except where a field says otherwise. Nothing
here knows about MuJoCo or about any file format; ``source`` fields keep the
element path a value came from so later errors can point back at the file.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

import numpy as np
from numpy.typing import NDArray

from converters.functions import Function
from converters.muscles import Muscle
from converters.rotations import rotation_xyz

__all__ = [
    "MotionType",
    "Frame",
    "Body",
    "TransformAxis",
    "Coordinate",
    "Joint",
    "CoordinateCoupler",
    "CoordinateLimitForce",
    "RawComponent",
    "LocationFunction",
    "ActiveRange",
    "PathPoint",
    "WrapObject",
    "PathWrap",
    "GeometryPath",
    "Mesh",
    "Approximation",
    "Model",
]


class MotionType(str, Enum):
    """OpenSim's Coordinate::MotionType; it decides the units of limit forces."""

    ROTATIONAL = "rotational"
    TRANSLATIONAL = "translational"
    COUPLED = "coupled"


@dataclass(frozen=True)
class Frame:
    """A frame fixed to a body: OpenSim's PhysicalOffsetFrame.

    ``translation_m`` and ``orientation_xyz_rad`` place the frame in ``body``'s
    frame; an identity offset is the body frame itself.
    """

    body: str
    translation_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    orientation_xyz_rad: tuple[float, float, float] = (0.0, 0.0, 0.0)

    @property
    def rotation(self) -> NDArray[np.float64]:
        """Orientation in ``body``'s frame, shape (3, 3)."""
        return rotation_xyz(self.orientation_xyz_rad)

    @property
    def matrix(self) -> NDArray[np.float64]:
        """Pose in ``body``'s frame as a homogeneous transform, shape (4, 4)."""
        out = np.eye(4)
        out[:3, :3] = self.rotation
        out[:3, 3] = self.translation_m
        return out


@dataclass(frozen=True)
class Body:
    """A rigid body. Inertia is about the mass centre, in the body frame."""

    name: str
    mass_kg: float
    mass_center_m: tuple[float, float, float]
    inertia_kgm2: tuple[float, float, float, float, float, float]
    """``(Ixx, Iyy, Izz, Ixy, Ixz, Iyz)`` about the mass centre [kg m^2]."""
    source: str = ""

    @property
    def inertia_matrix(self) -> NDArray[np.float64]:
        """The inertia tensor about the mass centre, shape (3, 3) [kg m^2]."""
        xx, yy, zz, xy, xz, yz = self.inertia_kgm2
        return np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])


@dataclass(frozen=True)
class TransformAxis:
    """One of a CustomJoint's six axes.

    A rotation turns the child by ``function(coordinate)`` rad about ``axis``;
    a translation moves it by ``function(coordinate)`` m along ``axis``, in the
    parent-side joint frame. ``coordinate`` is None for a constant axis.
    """

    kind: str  # "rotation" or "translation"
    axis: tuple[float, float, float]
    coordinate: str | None
    function: Function
    source: str = ""


@dataclass(frozen=True)
class Coordinate:
    """A generalized coordinate, as declared in its joint."""

    name: str
    joint: str
    motion_type: MotionType
    default_value: float
    """rad or m"""
    range: tuple[float, float]
    """rad or m"""
    locked: bool = False
    clamped: bool = False
    default_speed: float = 0.0
    source: str = ""


@dataclass(frozen=True)
class Joint:
    """A joint between two frames; every joint type is stored as transform axes.

    The child frame sits at the parent frame moved by the translations, then
    turned by the rotations in order (body-fixed), as Simbody's function-based
    mobilizer does. A WeldJoint has no axes; a PinJoint one rotation about z.
    """

    name: str
    kind: str  # OpenSim class name, e.g. "CustomJoint"
    parent: Frame
    child: Frame
    axes: tuple[TransformAxis, ...]
    coordinates: tuple[str, ...]
    source: str = ""


@dataclass(frozen=True)
class CoordinateCoupler:
    """``dependent = scale_factor * function(independent)`` (CoordinateCouplerConstraint)."""

    name: str
    dependent: str
    independent: str
    function: Function
    scale_factor: float = 1.0
    source: str = ""


@dataclass(frozen=True)
class CoordinateLimitForce:
    """OpenSim's CoordinateLimitForce, with its properties as written in the file.

    For a rotational coordinate the limits and transition are in degrees and
    the stiffness and damping per degree; otherwise in the coordinate's own
    units (rad or m), including a coupled coordinate whose values are radians.
    """

    name: str
    coordinate: str
    upper_stiffness: float
    upper_limit: float
    lower_stiffness: float
    lower_limit: float
    damping: float
    transition: float
    source: str = ""


@dataclass(frozen=True)
class RawComponent:
    """A component kept verbatim for a later stage (muscles, wrap objects, ...)."""

    kind: str
    name: str
    xml: str
    source: str = ""


@dataclass(frozen=True)
class LocationFunction:
    """One coordinate of a MovingPathPoint's location: ``function(coordinate)`` [m]."""

    coordinate: str
    function: Function


@dataclass(frozen=True)
class ActiveRange:
    """A ConditionalPathPoint takes part in the path while ``lo <= coordinate <= hi`` (rad or m)."""

    coordinate: str
    lo: float
    hi: float


@dataclass(frozen=True)
class PathPoint:
    """A point of a muscle path, fixed to ``frame`` (a body or an offset frame on one).

    A plain PathPoint sits at ``location_m`` in ``frame``. A MovingPathPoint has
    ``moving`` set: its x, y and z in ``frame`` are functions of coordinates
    (``location_m`` is then its location at the default pose, for display). A
    ConditionalPathPoint has ``active_range`` set.
    """

    name: str
    frame: Frame
    location_m: tuple[float, float, float]
    moving: tuple[LocationFunction, LocationFunction, LocationFunction] | None = None
    active_range: ActiveRange | None = None
    source: str = ""

    @property
    def body(self) -> str:
        return self.frame.body


WRAP_KINDS = ("sphere", "cylinder", "ellipsoid", "torus")


@dataclass(frozen=True)
class WrapObject:
    """An OpenSim wrap object fixed to ``body``.

    ``dimensions_m`` by kind: sphere ``(radius,)``; cylinder ``(radius, length)``;
    ellipsoid ``(a, b, c)`` semi-axes along its x, y, z; torus
    ``(inner_radius, outer_radius)``. ``quadrant`` is OpenSim's string:
    ``"all"`` or a signed axis such as ``"+x"``, ``"-y"`` (``"x"`` means ``"+x"``).
    """

    name: str
    kind: str
    body: str
    translation_m: tuple[float, float, float]
    orientation_xyz_rad: tuple[float, float, float]
    dimensions_m: tuple[float, ...]
    quadrant: str = "all"
    active: bool = True
    source: str = ""

    @property
    def rotation(self) -> NDArray[np.float64]:
        """Orientation in ``body``'s frame (OpenSim's xyz_body_rotation), shape (3, 3)."""
        return rotation_xyz(self.orientation_xyz_rad)


@dataclass(frozen=True)
class PathWrap:
    """Use of a wrap object by a path.

    ``point_range`` is OpenSim's ``range``: 1-based indices of the first and
    last path point between which the object may wrap; ``(-1, -1)`` is the
    whole path.
    """

    wrap_object: str
    method: str = "hybrid"
    point_range: tuple[int, int] = (-1, -1)
    source: str = ""


@dataclass(frozen=True)
class GeometryPath:
    """The path of one path actuator (a muscle, usually): points in order and wraps in order."""

    name: str
    """name of the force that owns the path (the muscle's name)"""
    owner_kind: str
    """OpenSim class of the owner, e.g. ``Millard2012EquilibriumMuscle``"""
    points: tuple[PathPoint, ...]
    wraps: tuple[PathWrap, ...] = ()
    source: str = ""


@dataclass(frozen=True)
class Mesh:
    """A bone surface drawn on a body; display only (no mass, no contact).

    ``file`` is the name as the model writes it (``humerus.vtp``, ``femur.asc``);
    the model's ``mesh_dirs`` say where its format looks for it. ``frame``
    places the surface on its body and ``scale`` stretches it along the
    frame's axes before placing.
    """

    file: str
    frame: Frame
    scale: tuple[float, float, float] = (1.0, 1.0, 1.0)
    source: str = ""

    @property
    def body(self) -> str:
        return self.frame.body


@dataclass(frozen=True)
class Approximation:
    """Something a reader or the writer does not reproduce exactly, with its measured error."""

    what: str
    source: str
    max_error: float
    unit: str


@dataclass(frozen=True)
class Model:
    """A musculoskeletal model, independent of file format and engine."""

    name: str
    source_file: str
    format_version: int
    """the file format's version (an .osim Version such as 40000); 0 for formats without one (SIMM)"""
    ground: str
    gravity_m_s2: tuple[float, float, float]
    bodies: tuple[Body, ...]
    joints: tuple[Joint, ...]
    coordinates: tuple[Coordinate, ...]
    couplers: tuple[CoordinateCoupler, ...] = ()
    limit_forces: tuple[CoordinateLimitForce, ...] = ()
    wrap_objects: tuple[WrapObject, ...] = ()
    paths: tuple[GeometryPath, ...] = ()
    muscles: tuple[Muscle, ...] = ()
    """Millard2012EquilibriumMuscle and Schutte1993Muscle_Deprecated parameters, in file order"""
    unconverted: tuple[RawComponent, ...] = ()
    """Components read but not converted yet (other muscle kinds, ligaments, other forces)."""
    meshes: tuple[Mesh, ...] = ()
    """Bone surfaces for drawing, in file order."""
    mesh_dirs: tuple[str, ...] = ()
    """Folders the source format searches for mesh files, first match wins (absolute paths)."""
    approximations: tuple[Approximation, ...] = ()
    """What the reader had to approximate to fit the model into these terms, each measured (a SIMM
    restraint function as a CoordinateLimitForce)."""

    def body(self, name: str) -> Body:
        return _find(self.bodies, name, "body")

    def joint(self, name: str) -> Joint:
        return _find(self.joints, name, "joint")

    def coordinate(self, name: str) -> Coordinate:
        return _find(self.coordinates, name, "coordinate")

    def wrap_object(self, name: str) -> WrapObject:
        return _find(self.wrap_objects, name, "wrap object")

    def path(self, name: str) -> GeometryPath:
        return _find(self.paths, name, "path")

    def muscle(self, name: str) -> Muscle:
        return _find(self.muscles, name, "muscle")

    @property
    def dependent_coordinates(self) -> dict[str, CoordinateCoupler]:
        """Coupler of each coordinate that a coupler constraint drives."""
        return {c.dependent: c for c in self.couplers}

    @property
    def independent_coordinates(self) -> tuple[str, ...]:
        """Coordinates no coupler drives, in file order."""
        dependent = self.dependent_coordinates
        return tuple(c.name for c in self.coordinates if c.name not in dependent)

    @property
    def total_mass_kg(self) -> float:
        return float(sum(b.mass_kg for b in self.bodies))


def _find(items: tuple, name: str, what: str):  # type: ignore[no-untyped-def]
    for item in items:
        if item.name == name:
            return item
    names = ", ".join(i.name for i in items)
    raise KeyError(f"no {what} named {name!r}; the model has: {names}")
