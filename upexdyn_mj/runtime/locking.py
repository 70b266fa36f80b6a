"""Per-experiment copies of a converted model: locked coordinates removed exactly.

A locked coordinate of OpenSim holds its value; here its joint, and every
joint that follows it, is folded into the body's fixed pose and deleted, so
the experiment's model has only the degrees of freedom that move. Folding is
exact: a hinge turned by a constant C after free joints J1..Jk satisfies
``J1..Jk C = C J1'..Jk'`` with each earlier axis rotated by ``C^T``.

A moving path point whose slides all follow the one free coordinate linearly
moves on a straight line, so its slides become one (:func:`merge_slides`):
fewer degrees of freedom and equalities for MuJoCo's constraint solver. Where MuJoCo's tendons do not
pull (OpenSim's paths, or no muscles), the moving points' slides go altogether
(:mod:`upexdyn_mj.runtime.moving_slides`).

Everything locking leaves out goes in one deletion per body (:mod:`upexdyn_mj.runtime.deletion`), the
equalities of the folded joints with them, and so may the muscles an experiment leaves out
(:func:`~upexdyn_mj.runtime.pruning.left_out`): one element at a time, the module 2 elbow took 500
deletions of about 2 ms each.
"""

from __future__ import annotations

from collections.abc import Collection, Iterable, Mapping
from dataclasses import replace

import mujoco
import numpy as np

from converters.mjcf import schema
from converters.mjcf.transforms import matrix_from_quat, quat_from_matrix
from converters.rotations import axis_angle
from upexdyn_mj.errors import InputError, ModelError
from upexdyn_mj.runtime.model_info import CouplingInfo, ModelInfo, describe
from upexdyn_mj.runtime.moving_slides import fold_moving_slides, mark_dropped
from upexdyn_mj.runtime.pruning import LeftOut, delete_muscles

__all__ = ["lock_coordinates", "fold_joint", "merge_slides"]


def fold_joint(spec: mujoco.MjSpec, joint: mujoco.MjsJoint, qpos: float) -> None:
    """Replace ``joint`` by the fixed transform it has at ``qpos``, then delete it."""
    _fold(joint, qpos)
    spec.delete(joint)


def _fold(joint: mujoco.MjsJoint, qpos: float, folded: Collection[str] = ()) -> None:
    """Put the fixed transform ``joint`` has at ``qpos`` into its body's pose (the joint is left to delete);
    ``folded``: joints of the body folded already, whose deletion is pending."""
    body = joint.parent
    earlier = []
    for j in body.joints:
        if j.name == joint.name:
            break
        if j.name not in folded:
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
            raise ModelError(f"cannot fold slide {joint.name!r}: a hinge precedes it in body {body.name!r}")
        body.pos = np.asarray(body.pos, dtype=float) + rotation @ (axis * qpos)
    else:
        raise ModelError(f"cannot fold joint {joint.name!r} of type {joint.type}")


def lock_coordinates(
    spec: mujoco.MjSpec,
    *,
    free: Iterable[str],
    values: Mapping[str, float],
    moving_slides: bool = True,
    leave_out: LeftOut | None = None,
) -> tuple[mujoco.MjSpec, ModelInfo, dict[str, float]]:
    """A copy of ``spec`` with every independent coordinate not in ``free`` locked.

    Args:
        spec: A converted model (left unchanged).
        free: Independent coordinates that stay free.
        values: Values of independent coordinates [rad or m]; others are 0.
        moving_slides: False: the slides of moving path points are folded away too, free coordinate or
            not (:func:`~upexdyn_mj.runtime.moving_slides.drop_moving_slides`, at their values here): for
            runs whose MuJoCo tendons pull nothing (OpenSim's paths, or no muscles).
        leave_out: Muscles to leave out too, with their path objects, in the same deletions
            (:func:`~upexdyn_mj.runtime.pruning.left_out`).

    Returns:
        The edited copy, the info of the *original* model (with the couplings of
        the slides :func:`merge_slides` made), and the initial qpos of every
        joint that remains, by joint name.
    """
    info = describe(spec)
    free = set(free)
    unknown = free - set(info.independent)
    if unknown:
        raise InputError(
            f"not independent coordinates of this model: {sorted(unknown)}; choose from {list(info.independent)}"
        )
    edited = spec.copy()
    qpos = info.joint_values(dict(values))
    slides, folded = ([], []) if moving_slides else fold_moving_slides(edited, qpos)
    names = set(slides)
    for joint in list(edited.joints):
        if joint.name not in names and info.root_coordinate(joint.name) not in free:
            _fold(joint, qpos[joint.name], names)
            folded.append(joint)
            names.add(joint.name)
    if slides:
        mark_dropped(edited)
    # with their equalities, and the muscles left out with their tendons: one deletion per body, not per element
    delete_muscles(edited, leave_out or LeftOut(), also=folded)
    remaining = {j.name for j in edited.joints}
    for name, coordinate in info.coordinates.items():
        if coordinate.joint not in remaining and coordinate.joint in qpos:
            # the path engine's moving and conditional points still read the value it is locked at
            edited.add_numeric(
                name=schema.name_of(schema.LOCKED, name), data=[float(coordinate.from_qpos(qpos[coordinate.joint]))]
            )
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
    # A moving point on a body fixed to the world (PECM1-3 on the thorax) is a "simple" body whose inverse
    # weight MuJoCo takes from its 1e-12 kg mass without the slide's armature: its equality then barely
    # holds, the point drifts 2 cm off its path, and once zero excitations reach the muscles (min_control
    # not applied, as in OpenSim) PECM2's force blew the module 4 shoulder up at 3.5 s. The exact diagonal
    # weights it by the armature too (module 2 shoulder: 0.063 deg of change).
    edited.option.enableflags |= int(mujoco.mjtEnableBit.mjENBL_DIAGEXACT)
    merged = merge_slides(edited)
    if _equalities_only(edited):
        # Newton's one step solves equalities alone exactly from any start, and they all meet at the free
        # coordinate (one island): the warm start's extra cost evaluation and the island search buy nothing
        edited.option.disableflags |= mujoco.mjtDisableBit.mjDSBL_WARMSTART | mujoco.mjtDisableBit.mjDSBL_ISLAND
    info = replace(info, couplings=info.couplings + tuple(merged))
    qpos.update({c.joint: c.value(qpos[c.root_joint]) for c in merged})
    remaining = {j.name for j in edited.joints}
    return edited, info, {name: value for name, value in qpos.items() if name in remaining}


def merge_slides(spec: mujoco.MjSpec) -> list[CouplingInfo]:
    """Replace the slides of each moving point that follow one root joint linearly by one slide.

    The slides ``k`` of such a point's body (orthonormal axes ``a_k``, each with
    ``qpos_k = c_k qpos_root``, same armature, no spring, damper or limit) move it by
    ``qpos_root * v`` with ``v = sum_k c_k a_k``; one slide along ``v / |v|`` with
    ``qpos = |v| qpos_root`` moves it the same way with the same armature energy
    (``sum_k c_k^2 = |v|^2``). In module 2's shoulder this leaves 29 of 45 degrees of
    freedom, and each equality left is one the solver factorizes no more.

    Points on a body fixed to the world are left as they are: MuJoCo compiles such a
    body with axis-aligned slides as "simple" and gives its slides the inverse weight
    of the body's mass alone (1e12 for the 1e-12 kg point, the armature left out), so their
    equalities are regularized to almost nothing and the points drift from their
    coordinate's path (2 cm in module 2's shoulder); one oblique slide would not be
    simple and would follow its path, which changes the motion (0.06 deg there).

    Returns the couplings of the new slides (named ``<body>/xyz``, equality ``couple:<body>/xyz``).
    """
    equalities = {eq.name1: eq for eq in spec.equalities if eq.type == mujoco.mjtEq.mjEQ_JOINT}
    merged = []
    for body in list(spec.bodies):
        joints = list(body.joints)
        if len(joints) < 2 or body.parent is None or body.parent.name == spec.worldbody.name:
            continue
        couplings = [equalities.get(j.name) for j in joints]
        if not all(eq is not None and _linear(eq) for eq in couplings) or not _plain_slides(joints):
            continue
        first = couplings[0]
        if any(
            eq.name2 != first.name2
            or list(eq.solref) != list(first.solref)
            or list(eq.solimp) != list(first.solimp)
            or eq.active != first.active
            for eq in couplings
        ):
            continue
        axes = np.array([np.asarray(j.axis, dtype=float) / np.linalg.norm(j.axis) for j in joints])
        if not np.allclose(axes @ axes.T, np.eye(len(joints)), atol=1e-12):
            continue
        v = np.array([eq.data[1] for eq in couplings]) @ axes
        speed = float(np.linalg.norm(v))
        if speed == 0.0:
            continue
        name, armature, root = f"{body.name}/xyz", joints[0].armature, first.name2
        solref, solimp, active = list(first.solref), list(first.solimp), first.active
        for joint, eq in zip(joints, couplings, strict=True):
            spec.delete(eq)
            spec.delete(joint)
        slide = body.add_joint(name=name, type=mujoco.mjtJoint.mjJNT_SLIDE, axis=v / speed)
        slide.armature = armature
        slide.limited = mujoco.mjtLimited.mjLIMITED_FALSE
        eq = spec.add_equality(
            name=f"couple:{name}",
            type=mujoco.mjtEq.mjEQ_JOINT,
            objtype=mujoco.mjtObj.mjOBJ_JOINT,
            name1=name,
            name2=root,
        )
        eq.data[:5] = [0.0, speed, 0.0, 0.0, 0.0]
        eq.solref, eq.solimp, eq.active = solref, solimp, active
        merged.append(CouplingInfo(eq.name, name, root, (0.0, speed, 0.0, 0.0, 0.0)))
    return merged


def _equalities_only(spec: mujoco.MjSpec) -> bool:
    """Whether equalities are the only constraints: no contact, limit or friction loss."""
    if not spec.option.disableflags & mujoco.mjtDisableBit.mjDSBL_CONTACT:
        return False
    for element in (*spec.joints, *spec.tendons):
        unlimited = element.limited == mujoco.mjtLimited.mjLIMITED_FALSE or (
            element.limited == mujoco.mjtLimited.mjLIMITED_AUTO and not element.range[0] < element.range[1]
        )
        if not unlimited or np.any(element.frictionloss):
            return False
    return True


def _linear(eq: mujoco.MjsEquality) -> bool:
    """``qpos_1 - ref_1 = c (qpos_2 - ref_2)``: no constant, no higher power."""
    return eq.data[0] == 0.0 and all(c == 0.0 for c in eq.data[2:5])


def _plain_slides(joints: list[mujoco.MjsJoint]) -> bool:
    """Slides at reference 0 with one armature and nothing else acting on them."""
    return all(
        j.type == mujoco.mjtJoint.mjJNT_SLIDE
        and j.ref == 0.0
        and j.armature == joints[0].armature
        and not np.any(j.stiffness)
        and j.springref == 0.0
        and j.frictionloss == 0.0
        and not np.any(j.damping)
        and j.limited != mujoco.mjtLimited.mjLIMITED_TRUE
        and j.actfrclimited != mujoco.mjtLimited.mjLIMITED_TRUE
        for j in joints
    )


def _acting_on(acts_on: Mapping[str, str], restraint: str) -> str:
    if restraint not in acts_on:
        raise ModelError(f"restraint {restraint!r} has no <text> naming its coordinate")
    return acts_on[restraint]
