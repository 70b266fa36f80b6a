"""What a SIMM joint or muscle file says, in the file's own units, before any conversion.

These records keep SIMM's conventions (degrees, gencoord units, functions by
number) and the :class:`~converters.simm.preprocess.Origin` of each item, so
that the conversion (:mod:`converters.simm.joints`, :mod:`converters.simm.muscles`)
can state every unit change where it makes it and name the line of any problem.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from converters.simm.functions import SimmFunction
from converters.simm.preprocess import Origin

__all__ = [
    "Dof",
    "SimmSegment",
    "SimmJoint",
    "SimmGencoord",
    "SimmWrapObject",
    "Skipped",
    "JointFile",
    "DOF_NAMES",
    "ROTATIONS",
]

DOF_NAMES = ("tx", "ty", "tz", "r1", "r2", "r3")
ROTATIONS = ("r1", "r2", "r3")


@dataclass(frozen=True)
class Dof:
    """One of a joint's six DOFs: ``constant`` (``value``) or ``function`` of ``gencoord``.

    ``value`` is in degrees for r1..r3 and in length units (m) for tx..tz.
    """

    name: str
    value: float | None
    function: int | None
    gencoord: str | None
    origin: Origin

    @property
    def is_function(self) -> bool:
        return self.function is not None


@dataclass(frozen=True)
class SimmSegment:
    """A segment: mass [kg], mass centre [m] and inertia about it [kg m^2], in the segment frame."""

    name: str
    mass_kg: float
    masscenter_m: tuple[float, float, float]
    inertia_kgm2: tuple[float, ...]
    """9 numbers, row-major 3x3"""
    bones: tuple[str, ...]
    scale: tuple[float, float, float]
    origin: Origin


@dataclass(frozen=True)
class SimmJoint:
    """A joint as written: parent and child segments, the order of t r1 r2 r3, axes in the parent frame."""

    name: str
    parent: str
    child: str
    order: tuple[str, ...]
    """a permutation of ("t", "r1", "r2", "r3"): the sequence from parent to child"""
    axes: dict[str, tuple[float, float, float]]
    """"r1".."r3" -> unit axis, in the frame carried along by the earlier transforms"""
    dofs: dict[str, Dof]
    loop: bool
    origin: Origin


@dataclass(frozen=True)
class SimmGencoord:
    """A gencoord in its file units: degrees if rotational, else m (the file does not say which)."""

    name: str
    range: tuple[float, float]
    default_value: float | None
    clamped: bool
    locked: bool
    restraint: tuple[int, Origin] | None
    min_restraint: tuple[int, Origin] | None
    max_restraint: tuple[int, Origin] | None
    restraint_active: bool
    origin: Origin


@dataclass(frozen=True)
class SimmWrapObject:
    """A wrap object: rotations in degrees (``rotation_angle`` as stored by SIMM), lengths in m."""

    name: str
    kind: str
    method: str
    segment: str
    body_rotation_deg: tuple[float, float, float] | None
    space_rotation_deg: tuple[float, float, float] | None
    rotation_axis: tuple[float, float, float] | None
    rotation_angle: float | None
    translation_m: tuple[float, float, float]
    radius_m: tuple[float, ...]
    height_m: float
    quadrant: str
    active: bool
    origin: Origin


@dataclass(frozen=True)
class Skipped:
    """Something read and not converted: the keyword, the item's name and why it is left out."""

    keyword: str
    name: str
    why: str
    origin: Origin


@dataclass
class JointFile:
    """Everything a joint file holds that the conversion uses, plus what it leaves out."""

    name: str = ""
    gravity: str = "-Y"
    bone_path: str = ""
    muscle_file: str = ""
    segments: dict[str, SimmSegment] = field(default_factory=dict)
    joints: list[SimmJoint] = field(default_factory=list)
    gencoords: dict[str, SimmGencoord] = field(default_factory=dict)
    functions: dict[int, SimmFunction] = field(default_factory=dict)
    wrap_objects: dict[str, SimmWrapObject] = field(default_factory=dict)
    skipped: list[Skipped] = field(default_factory=list)
