"""The slides of moving path points: degrees of freedom that only MuJoCo's tendons need.

The writer gives each MovingPathPoint, and each ConditionalPathPoint it slides onto a neighbour, a body
of its own named ``<path>/<point>`` holding the point's site, with one slide per moving axis, each held
to its coordinate by a joint equality (:mod:`converters.mjcf.tendons`), so that MuJoCo's spatial tendon
moves with the point. The path engine (:mod:`upexdyn_mj.runtime.opensim_paths`) computes a moving
point from the coordinates itself, on the OpenSim body, and puts its work on the coordinate's own
degree of freedom. With OpenSim's paths the slides therefore move nothing a run reads, yet each is a
degree of freedom in every mass matrix and an equality row in every constraint solve (the ms41 module
6/7 file: 67 of 88 and 67 of 80). Their armature (1e-3 kg, which OpenSim does not have) is all they add
to the motion. :func:`drop_moving_slides` folds them into their bodies' pose and says so in the model
(:data:`DROPPED`), so that nothing runs its tendons on points that no longer move.
"""

from __future__ import annotations

from collections.abc import Mapping

import mujoco
import numpy as np

from converters.mjcf import schema
from converters.mjcf.opensim_paths import decode
from converters.mjcf.transforms import matrix_from_quat
from upexdyn_mj.errors import ModelError
from upexdyn_mj.runtime.deletion import TreeElement, delete_together

__all__ = [
    "DROPPED",
    "moving_point_bodies",
    "drop_moving_slides",
    "fold_moving_slides",
    "mark_dropped",
    "slides_dropped",
]

DROPPED = schema.name_of(schema.PATHS, "moving_slides")
"""the ``<text>`` a model without its moving-point slides carries (data ``dropped``): its MuJoCo tendons
keep their moving points where they were folded, so it runs with OpenSim's paths only"""


def moving_point_bodies(spec: mujoco.MjSpec) -> dict[str, tuple[str, ...]]:
    """The bodies of ``spec``'s moving path points, by name, each with the coordinates its location
    follows (OpenSim's names, from the ``opensim_path:`` texts: none there, none here)."""
    out = {}
    for path, text in schema.texts(spec, schema.OPENSIM_PATH).items():
        for point in decode(text)["points"]:
            following = [m["coordinate"] for m in point.get("moving", [])]
            if point.get("active"):  # a conditional point the writer slides onto its neighbour
                following.append(point["active"]["coordinate"])
            name = f"{path}/{point['name']}"
            if following and spec.body(name) is not None:
                out[name] = tuple(following)
    return out


def drop_moving_slides(spec: mujoco.MjSpec, qpos: Mapping[str, float] | None = None) -> list[str]:
    """Fold every slide of :func:`moving_point_bodies` at ``qpos[slide]`` [m] (default: where its equality
    holds it with every joint at 0, MuJoCo's ``qpos0``) and delete it with its equality
    (:func:`fold_moving_slides`), and mark ``spec`` (:func:`mark_dropped`).

    Returns the names of the slides dropped (none: ``spec`` is left as it was).
    """
    names, doomed = fold_moving_slides(spec, qpos)
    delete_together(spec, doomed)
    if names:
        mark_dropped(spec)
    return names


def fold_moving_slides(
    spec: mujoco.MjSpec, qpos: Mapping[str, float] | None = None
) -> tuple[list[str], list[TreeElement]]:
    """:func:`drop_moving_slides` but for the deletion and the mark: returns the slides' names and what to
    delete (the caller may delete it with other elements, :func:`~upexdyn_mj.runtime.deletion.delete_together`).

    Each moving point's body takes its slides' motion at ``qpos`` into its position. A body as the writer
    makes it (its point's site alone, of its own name) then goes altogether, its slides and their equalities
    with it, and the site moves onto the parent body, to the pose the body gave it: the tendon finds its
    point there by name, and the model has a body fewer to place at every step besides the degrees of
    freedom (and the body's 1e-12 kg, which only MuJoCo's need of a mass for a moving body gave it).
    Any other body keeps its site and loses its slides only.
    """
    qpos = qpos or {}
    couplings = {eq.name1: eq for eq in spec.equalities if eq.type == mujoco.mjtEq.mjEQ_JOINT}
    names: list[str] = []
    doomed: list[TreeElement] = []
    for name in moving_point_bodies(spec):
        body = spec.body(name)
        slides = list(body.joints)
        for joint in slides:
            if joint.type != mujoco.mjtJoint.mjJNT_SLIDE:
                raise ModelError(f"moving point {name!r} has a joint that is no slide: {joint.name!r}")
            coupling = couplings.get(joint.name)
            # a joint equality at qpos0 = 0: qpos = data[0] + data[1] root + ... with the root at 0
            value = qpos.get(joint.name, coupling.data[0] if coupling is not None else 0.0)
            axis = np.asarray(joint.axis, dtype=float)
            body.pos = np.asarray(body.pos, dtype=float) + matrix_from_quat(body.quat) @ (
                axis / np.linalg.norm(axis) * value
            )
            names.append(joint.name)
        sites = list(body.sites)
        if len(sites) == 1 and sites[0].name == name and not list(body.geoms) and not list(body.bodies):
            _site_onto_parent(body, sites[0])
            doomed.append(body)
        else:
            doomed.extend(slides)
    return names, doomed


def _site_onto_parent(body: mujoco.MjsBody, site: mujoco.MjsSite) -> None:
    """A copy of ``site`` on ``body``'s parent, at the pose ``body`` gives it, under its name (the original
    is renamed, to go with the body)."""
    quat = np.empty(4)
    mujoco.mju_mulQuat(quat, np.asarray(body.quat, dtype=float), np.asarray(site.quat, dtype=float))
    name = site.name
    site.name = f"{name}~slides"
    moved = body.parent.add_site(
        name=name,
        pos=np.asarray(body.pos, dtype=float) + matrix_from_quat(body.quat) @ np.asarray(site.pos, dtype=float),
        quat=quat,
    )
    moved.type, moved.size, moved.rgba, moved.group, moved.info = site.type, site.size, site.rgba, site.group, site.info


def mark_dropped(spec: mujoco.MjSpec) -> None:
    """Say in ``spec`` that its moving-point slides are gone (:data:`DROPPED`): its default paths are
    OpenSim's, and :func:`upexdyn_mj.installed` refuses MuJoCo's tendons."""
    _set_text(spec, DROPPED, "dropped")
    _set_text(spec, schema.PATHS_DEFAULT, "opensim")


def slides_dropped(model: mujoco.MjModel | mujoco.MjSpec) -> bool:
    """Whether ``model`` was made without its moving-point slides (:func:`drop_moving_slides`)."""
    return schema.split(DROPPED)[1] in schema.texts(model, schema.PATHS)


def _set_text(spec: mujoco.MjSpec, name: str, data: str) -> None:
    for text in spec.texts:
        if text.name == name:
            text.data = data
            return
    spec.add_text(name=name, data=data)
