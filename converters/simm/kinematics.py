"""SIMM's own joint transform, evaluated from the file's records: a reference for the conversion.

This follows [CV] ``calc_joint_transform`` step by step, independently of how
:mod:`converters.simm.joints` maps a joint to CustomJoints: start from the
parent's x, y, z axes and the three rotation axes as written; for each entry
of ``order``, a rotation turns every carried axis about its own (carried)
axis, and ``t`` places the origin at ``tx x' + ty y' + tz z'`` along the axes
as carried so far. DOF values are evaluated in file units (degrees for
rotations and rotational gencoords, metres otherwise) and converted to rad
only when building the rotation.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
from numpy.typing import NDArray

from converters.model import MotionType
from converters.rotations import axis_angle
from converters.simm.functions import resolve, to_model_function
from converters.simm.joints import GROUND, convert_skeleton, coordinate_scale, gencoord_motion
from converters.simm.musclefile import SimmMuscle
from converters.simm.records import JointFile, SimmJoint

__all__ = ["joint_transform", "segment_poses", "path_lengths_m"]


def _dof_value(jf: JointFile, joint: SimmJoint, name: str, values_file_units: Mapping[str, float]) -> float:
    dof = joint.dofs[name]
    if dof.function is None:
        assert dof.value is not None
        return dof.value
    assert dof.gencoord is not None
    function = to_model_function(resolve(jf.functions, dof.function, dof.origin))  # file units in and out
    return float(function.value(values_file_units[dof.gencoord]))


def joint_transform(jf: JointFile, joint: SimmJoint, values_file_units: Mapping[str, float]) -> NDArray[np.float64]:
    """4x4 pose of ``joint.child`` in ``joint.parent`` at gencoord values in file units."""
    carried = {"x": np.array([1.0, 0.0, 0.0]), "y": np.array([0.0, 1.0, 0.0]), "z": np.array([0.0, 0.0, 1.0])}
    carried.update({name: np.asarray(axis, dtype=float) for name, axis in joint.axes.items()})
    origin = np.zeros(3)
    for step in joint.order:
        if step == "t":
            tx, ty, tz = (_dof_value(jf, joint, n, values_file_units) for n in ("tx", "ty", "tz"))
            origin = tx * carried["x"] + ty * carried["y"] + tz * carried["z"]
            continue
        turn = axis_angle(carried[step], math.radians(_dof_value(jf, joint, step, values_file_units)))
        carried = {name: turn @ vector for name, vector in carried.items()}
    out = np.eye(4)
    out[:3, :3] = np.column_stack([carried["x"], carried["y"], carried["z"]])
    out[:3, 3] = origin
    return out


def _file_values(jf: JointFile, values_si: Mapping[str, float]) -> dict[str, float]:
    """Gencoord values in file units (degrees for rotational ones) from the model's coordinate values."""
    motion = gencoord_motion(jf)
    remaps = convert_skeleton(jf).reparametrized
    values: dict[str, float] = {}
    for name, gc in jf.gencoords.items():
        values[name] = gc.default_value if gc.default_value is not None else 0.0
        if name in values_si:
            value = remaps[name].from_u(values_si[name]) if name in remaps else values_si[name]
            values[name] = value / coordinate_scale(motion.get(name, MotionType.TRANSLATIONAL))
    return values


def path_lengths_m(jf: JointFile, muscles: Sequence[SimmMuscle], values_si: Mapping[str, float]) -> dict[str, float]:
    """Each muscle's path length [m] as SIMM draws it: straight lines through its active points.

    A conditional point takes part while its gencoord (file units) lies within its range. Moving points and
    wrapping are not evaluated here (no staged file has either): such a muscle is left out.
    """
    values = _file_values(jf, values_si)
    poses = segment_poses(jf, values_si)
    out = {}
    for muscle in muscles:
        if muscle.wraps or any(not isinstance(c, float) for p in muscle.points for c in p.coordinates):
            continue
        points = []
        for point in muscle.points:
            if point.active_range is not None:
                gencoord, lo, hi = point.active_range
                if not lo <= values[gencoord] <= hi:
                    continue
            pose = poses[point.segment]
            points.append(pose[:3, :3] @ np.asarray(point.coordinates, dtype=float) + pose[:3, 3])
        out[muscle.name] = float(sum(np.linalg.norm(b - a) for a, b in zip(points, points[1:], strict=False)))
    return out


def segment_poses(jf: JointFile, values_si: Mapping[str, float]) -> dict[str, NDArray[np.float64]]:
    """4x4 pose in ground of every segment the tree from ground reaches.

    ``values_si`` are the model's coordinate values (rad for rotational gencoords, m otherwise; for a
    gencoord re-expressed by one of its DOFs, that DOF's value, mapped back here); gencoords not given take
    their file default. Loop-closing joints are not followed.
    """
    values = _file_values(jf, values_si)
    poses = {GROUND: np.eye(4)}
    pending = list(jf.joints)
    progress = True
    while progress:
        progress = False
        for joint in list(pending):
            if joint.parent in poses and joint.child not in poses:
                poses[joint.child] = poses[joint.parent] @ joint_transform(jf, joint, values)
                pending.remove(joint)
                progress = True
    return poses
