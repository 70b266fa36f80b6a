"""Leaving muscles out of an experiment's model, with the path sites and wrap geoms only they used.

MuJoCo places every site and geom at every evaluation (``mj_local2GlobalQuat``,
the largest single cost of the module 2 shoulder's kinematics): the converter
gives each path its own sites (``<path>/<point>``, side sites) and wrap geoms,
so once a muscle that spans no free coordinate is left out, its path's
objects are dead weight (in the module 2 shoulder 297 of 397 sites and 72 of
97 geoms). Nothing of the motion depends on them: a site has no mass, and a
geom's mass counts only in a body without an explicit inertial, which
:func:`drop_muscles` leaves alone.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import mujoco

from upexdyn_mj.runtime.deletion import TreeElement, delete_together

__all__ = ["drop_muscles", "LeftOut", "left_out", "delete_muscles"]


@dataclass(frozen=True)
class LeftOut:
    """Muscles to leave out of a spec, with the path sites and wrap geoms only they use, by name."""

    muscles: tuple[str, ...] = ()
    """actuators and their tendons (of the same name)"""
    sites: tuple[str, ...] = ()
    geoms: tuple[str, ...] = ()


def left_out(spec: mujoco.MjSpec, model: mujoco.MjModel, names: Iterable[str]) -> LeftOut:
    """The muscles ``names`` with the sites and geoms only their tendons' paths use; ``model`` is ``spec``
    compiled (locked or not: the same objects serve the same tendons).

    A site or geom stays when anything else refers to it: a kept tendon, a sensor, an
    actuator or an equality, or (a geom) when its body's inertia comes from its geoms.
    """
    names = tuple(names)
    dropped = {model.tendon(name).id for name in names}
    sites: dict[int, bool] = {}  # object id -> used by a kept tendon
    geoms: dict[int, bool] = {}
    for t in range(model.ntendon):
        for w in range(model.tendon_adr[t], model.tendon_adr[t] + model.tendon_num[t]):
            kept = t not in dropped
            kind, obj = int(model.wrap_type[w]), int(model.wrap_objid[w])  # ints: numpy's and pybind's
            if kind == mujoco.mjtWrap.mjWRAP_SITE:  # enums compare only one way
                sites[obj] = sites.get(obj, False) or kept
            elif kind in (mujoco.mjtWrap.mjWRAP_SPHERE.value, mujoco.mjtWrap.mjWRAP_CYLINDER.value):
                geoms[obj] = geoms.get(obj, False) or kept
                side = int(model.wrap_prm[w])
                if side >= 0:
                    sites[side] = sites.get(side, False) or kept
    for referred in _other_references(model, mujoco.mjtObj.mjOBJ_SITE):
        sites[referred] = True
    for referred in _other_references(model, mujoco.mjtObj.mjOBJ_GEOM):
        geoms[referred] = True
    geom_names = [model.geom(i).name for i, used in geoms.items() if not used]
    return LeftOut(
        names,
        tuple(model.site(i).name for i, used in sites.items() if not used),
        tuple(name for name in geom_names if not _counts_in_inertia(spec, spec.geom(name))),
    )


def delete_muscles(spec: mujoco.MjSpec, cut: LeftOut, also: Iterable[TreeElement] = ()) -> None:
    """Delete ``cut`` from ``spec``, and the tree elements ``also`` in the same pass (:func:`delete_together`:
    the tendons go with their sites, the actuators with their tendons)."""
    delete_together(spec, [*also, *(spec.site(n) for n in cut.sites), *(spec.geom(n) for n in cut.geoms)])
    for name in cut.muscles:  # any the sites did not take
        if (actuator := spec.actuator(name)) is not None:
            spec.delete(actuator)
        if (tendon := spec.tendon(name)) is not None:
            spec.delete(tendon)


def drop_muscles(spec: mujoco.MjSpec, model: mujoco.MjModel, names: Iterable[str]) -> None:
    """Delete the actuators ``names`` and their tendons (of the same name) from ``spec``, and the sites and
    geoms that only those tendons' paths used (:func:`left_out`); ``model`` is ``spec`` compiled before."""
    delete_muscles(spec, left_out(spec, model, names))


def _counts_in_inertia(spec: mujoco.MjSpec, geom: mujoco.MjsGeom) -> bool:
    """Whether the compiler takes ``geom``'s body's inertia from its geoms (compiler ``inertiafromgeom``)."""
    rule = spec.compiler.inertiafromgeom
    if rule == mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_AUTO:
        return not geom.parent.explicitinertial
    return rule == mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_TRUE


def _other_references(model: mujoco.MjModel, kind: mujoco.mjtObj) -> set[int]:
    """Ids of the objects of ``kind`` that sensors, actuators or equalities refer to."""
    kind = int(kind)
    out = {int(model.sensor_objid[i]) for i in range(model.nsensor) if model.sensor_objtype[i] == kind}
    out |= {int(model.sensor_refid[i]) for i in range(model.nsensor) if model.sensor_reftype[i] == kind}
    if kind == mujoco.mjtObj.mjOBJ_SITE.value:
        site_transmissions = (mujoco.mjtTrn.mjTRN_SITE.value, mujoco.mjtTrn.mjTRN_SLIDERCRANK.value)
        out |= {
            int(model.actuator_trnid[i, k])
            for i in range(model.nu)
            for k in range(2)
            if int(model.actuator_trntype[i]) in site_transmissions
        }
    out |= {int(model.eq_obj1id[i]) for i in range(model.neq) if model.eq_objtype[i] == kind}
    out |= {int(model.eq_obj2id[i]) for i in range(model.neq) if model.eq_objtype[i] == kind}
    return out
