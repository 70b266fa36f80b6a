"""Muscle paths as MuJoCo spatial tendons.

- A PathPoint is a site on its body.
- A MovingPathPoint is a site on a child body ``<path>/<point>`` that slides
  along the axes of the point's frame, one slide per moving coordinate of the
  location. Each slide follows its coordinate's root joint through a joint
  equality, so the point's motion is in MuJoCo's tendon Jacobian and hence in
  the moment arm (OpenSim's -dL/dq includes it). Slides carry a small armature
  instead of mass, so gravity and the mass report are unaffected.
- A ConditionalPathPoint is built by the strategy :mod:`converters.mjcf.wraps`
  chooses (see :class:`ConditionalChoice`); whatever it is, it is reported.
- A PathWrap becomes a wrap geom, private to the tendon, between the two sites
  of the segment it applies to (see :mod:`converters.mjcf.wraps`).

Names: tendon = path (muscle) name; site ``<path>/<point>``; wrap geom
``<path>/<wrap object>``, its side site ``<path>/<wrap object>/side``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np
from numpy.typing import NDArray

from converters.functions import Function
from converters.mjcf.coupling import (
    CoordinateJoint,
    add_joint_equality,
    chain_value,
    coordinate_chain,
    follow_root,
    sample_range,
)
from converters.mjcf.transforms import quat_from_matrix
from converters.model import Frame, GeometryPath, Model, PathPoint

__all__ = ["MovingAxis", "TendonPlan", "add_point_sites", "frame_in_body", "MOVING_ARMATURE"]

# The slide of a moving point has no mass (OpenSim's point has none); the armature gives its
# degree of freedom the inertia MuJoCo's solver needs. The joint equality then holds the point to
# within (1 - d)/d * F/(armature * k) = 4e-7 m per newton of muscle force.
MOVING_ARMATURE = 1e-3
_TINY_MASS = 1e-12
_TINY_INERTIA = 1e-14
_CONSTANT_TOLERANCE_M = 1e-12
AXES = ("x", "y", "z")


@dataclass(frozen=True)
class MovingAxis:
    """Slide ``joint`` of a moving point: ``qpos = function(coordinate) - shift`` [m]."""

    joint: str
    coordinate: str
    function: Function
    shift_m: float
    max_error_m: float
    source: str


@dataclass
class TendonPlan:
    """How one path became a tendon: its point sites in order and the wraps placed between them."""

    tendon: str
    points: list[str]
    """OpenSim names of the points that have a site, in path order"""
    sites: list[str]
    wraps: list[dict] = field(default_factory=list)
    """per placed wrap: wrap_object, geom, sidesite, segment, construction"""
    notes: list[str] = field(default_factory=list)


def frame_in_body(body_frames: dict[str, NDArray[np.float64]], frame: Frame) -> NDArray[np.float64]:
    """4x4 pose of ``frame`` in the MuJoCo body of ``frame.body``."""
    return body_frames[frame.body] @ frame.matrix


def _is_constant(model: Model, coordinate: str, function: Function) -> bool:
    root, chain = coordinate_chain(model, coordinate)
    values = function.value(chain_value(chain, sample_range(model, root)))
    return bool(np.ptp(values) <= _CONSTANT_TOLERANCE_M)


def _root_reference(model: Model, coordinate: str, primaries: dict[str, CoordinateJoint]) -> float:
    """Value of ``coordinate`` when its root joint is at qpos 0 (MuJoCo's qpos0)."""
    root, chain = coordinate_chain(model, coordinate)
    primary = primaries[root]
    return float(chain_value(chain, np.array((0.0 - primary.offset) / primary.slope)))


def add_point_sites(
    model: Model,
    spec: mujoco.MjSpec,
    path: GeometryPath,
    points: list[PathPoint],
    body_frames: dict[str, NDArray[np.float64]],
    primaries: dict[str, CoordinateJoint],
    moving_axes: list[MovingAxis],
) -> list[str]:
    """Sites of ``points`` (fixed or moving) of ``path``; moving slides are appended to ``moving_axes``."""
    names = []
    for point in points:
        name = f"{path.name}/{point.name}"
        pose = frame_in_body(body_frames, point.frame)
        parent = spec.body(point.frame.body) if point.frame.body != model.ground else spec.worldbody
        if point.moving is None or all(_is_constant(model, f.coordinate, f.function) for f in point.moving):
            location = pose[:3, :3] @ np.asarray(point.location_m) + pose[:3, 3]
            site = parent.add_site(name=name, pos=location)
        else:
            site = _add_moving_point(model, spec, parent, name, point, pose, primaries, moving_axes)
        site.info = point.source
        site.group = 4
        names.append(name)
    return names


def _add_moving_point(
    model: Model,
    spec: mujoco.MjSpec,
    parent: mujoco.MjsBody,
    name: str,
    point: PathPoint,
    pose: NDArray[np.float64],
    primaries: dict[str, CoordinateJoint],
    moving_axes: list[MovingAxis],
) -> mujoco.MjsSite:
    assert point.moving is not None
    reference = np.zeros(3)
    moving = []
    for k, location in enumerate(point.moving):
        q_ref = _root_reference(model, location.coordinate, primaries)
        reference[k] = float(location.function.value(np.array(q_ref)))
        if not _is_constant(model, location.coordinate, location.function):
            moving.append((k, location, reference[k]))
    body = parent.add_body(name=name, pos=pose[:3, :3] @ reference + pose[:3, 3], quat=quat_from_matrix(pose[:3, :3]))
    body.explicitinertial = True
    body.mass = _TINY_MASS
    body.ipos = [0.0, 0.0, 0.0]  # without it MjSpec.to_xml drops the <inertial>
    body.inertia = [_TINY_INERTIA] * 3
    body.info = point.source
    for k, location, shift in moving:
        joint_name = f"{name}/{AXES[k]}"
        axis = np.zeros(3)
        axis[k] = 1.0
        joint = body.add_joint(name=joint_name, type=mujoco.mjtJoint.mjJNT_SLIDE, axis=axis)
        joint.armature = MOVING_ARMATURE
        joint.limited = mujoco.mjtLimited.mjLIMITED_FALSE
        joint.info = point.source
        root_joint, coefficients, max_error = follow_root(
            model, location.coordinate, location.function, primaries, point.source, shift
        )
        add_joint_equality(spec, joint_name, root_joint, coefficients, point.source)
        moving_axes.append(
            MovingAxis(joint_name, location.coordinate, location.function, shift, max_error, point.source)
        )
    return body.add_site(name=name, pos=[0.0, 0.0, 0.0])


def constant_location(point: PathPoint) -> PathPoint:
    """``point`` as a fixed point at its stored location (for strategies that pin a moving point)."""
    if point.moving is None:
        return point
    return PathPoint(point.name, point.frame, point.location_m, None, point.active_range, point.source)
