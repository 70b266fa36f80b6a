"""Per-experiment copies of a converted model: locked coordinates removed exactly.

A locked coordinate of OpenSim holds its value; here its joint, and every
joint that follows it, is folded into the body's fixed pose and deleted, so
the experiment's model has only the degrees of freedom that move. Folding is
exact: a hinge turned by a constant C after free joints J1..Jk satisfies
``J1..Jk C = C J1'..Jk'`` with each earlier axis rotated by ``C^T``.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

import mujoco
import numpy as np

from converters.mjcf import schema
from converters.mjcf.transforms import matrix_from_quat, quat_from_matrix
from converters.rotations import axis_angle
from upexdyn_mj.runtime.model_info import ModelInfo, describe

__all__ = ["lock_coordinates", "fold_joint"]


def fold_joint(spec: mujoco.MjSpec, joint: mujoco.MjsJoint, qpos: float) -> None:
    """Replace ``joint`` by the fixed transform it has at ``qpos``, then delete it."""
    body = joint.parent
    earlier = []
    for j in body.joints:
        if j.name == joint.name:
            break
        earlier.append(j)
    rotation = matrix_from_quat(body.quat)
    axis = np.asarray(joint.axis, dtype=float)
    axis = axis / np.linalg.norm(axis)
    if joint.type == mujoco.mjtJoint.mjJNT_HINGE:
        turn = axis_angle(axis, qpos)
        for j in earlier:
            j.axis = turn.T @ np.asarray(j.axis, dtype=float)
        body.quat = quat_from_matrix(rotation @ turn)
    elif joint.type == mujoco.mjtJoint.mjJNT_SLIDE:
        if any(j.type != mujoco.mjtJoint.mjJNT_SLIDE for j in earlier):
            raise ValueError(f"cannot fold slide {joint.name!r}: a hinge precedes it in body {body.name!r}")
        body.pos = np.asarray(body.pos, dtype=float) + rotation @ (axis * qpos)
    else:
        raise ValueError(f"cannot fold joint {joint.name!r} of type {joint.type}")
    spec.delete(joint)


def lock_coordinates(
    spec: mujoco.MjSpec, *, free: Iterable[str], values: Mapping[str, float]
) -> tuple[mujoco.MjSpec, ModelInfo, dict[str, float]]:
    """A copy of ``spec`` with every independent coordinate not in ``free`` locked.

    Args:
        spec: A converted model (left unchanged).
        free: Independent coordinates that stay free.
        values: Values of independent coordinates [rad or m]; others are 0.

    Returns:
        The edited copy, the info of the *original* model, and the initial
        qpos of every joint that remains, by joint name.
    """
    info = describe(spec)
    free = set(free)
    unknown = free - set(info.independent)
    if unknown:
        raise KeyError(f"not independent coordinates of this model: {sorted(unknown)}; "
                       f"choose from {list(info.independent)}")
    edited = spec.copy()
    qpos = info.joint_values(dict(values))
    for joint in list(edited.joints):
        if info.root_coordinate(joint.name) not in free:
            fold_joint(edited, joint, qpos[joint.name])
    remaining = {j.name for j in edited.joints}
    for eq in list(edited.equalities):
        if eq.name1 not in remaining or eq.name2 not in remaining:
            edited.delete(eq)
    acts_on = schema.texts(edited, schema.RESTRAINT)
    for numeric in list(edited.numerics):
        kind, name = schema.split(numeric.name)
        if kind == schema.RESTRAINT and info.coordinates[_acting_on(acts_on, name)].joint not in remaining:
            edited.delete(numeric)
    for key in list(edited.keys):
        edited.delete(key)
    return edited, info, {name: value for name, value in qpos.items() if name in remaining}


def _acting_on(acts_on: Mapping[str, str], restraint: str) -> str:
    if restraint not in acts_on:
        raise KeyError(f"restraint {restraint!r} has no <text> naming its coordinate")
    return acts_on[restraint]
