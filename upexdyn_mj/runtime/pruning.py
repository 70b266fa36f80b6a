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

import mujoco

__all__ = ["drop_muscles"]


def drop_muscles(spec: mujoco.MjSpec, model: mujoco.MjModel, names: Iterable[str]) -> None:
    """Delete the actuators ``names`` and their tendons (of the same name) from ``spec``, and the sites and
    geoms that only those tendons' paths used; ``model`` is ``spec`` compiled before.

    A site or geom stays when anything else refers to it: a kept tendon, a sensor, an
    actuator or an equality, or (a geom) when its body's inertia comes from its geoms.
    """
    names = set(names)
    dropped = {model.tendon(name).id for name in names}
    sites: dict[int, bool] = {}  # object id -> used by a kept tendon
    geoms: dict[int, bool] = {}
    for t in range(model.ntendon):
        for w in range(model.tendon_adr[t], model.tendon_adr[t] + model.tendon_num[t]):
            kept = t not in dropped
            kind, obj = int(model.wrap_type[w]), int(model.wrap_objid[w])  # ints: numpy's and pybind's
            if kind == mujoco.mjtWrap.mjWRAP_SITE:                          # enums compare only one way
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
    site_names = [model.site(i).name for i, used in sites.items() if not used]
    geom_names = [model.geom(i).name for i, used in geoms.items() if not used]
    for name in names:
        spec.delete(spec.actuator(name))
        spec.delete(spec.tendon(name))
    for name in site_names:
        spec.delete(spec.site(name))
    for name in geom_names:
        geom = spec.geom(name)
        if not _counts_in_inertia(spec, geom):
            spec.delete(geom)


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
        out |= {int(model.actuator_trnid[i, k]) for i in range(model.nu) for k in range(2)
                if int(model.actuator_trntype[i]) in site_transmissions}
    out |= {int(model.eq_obj1id[i]) for i in range(model.neq) if model.eq_objtype[i] == kind}
    out |= {int(model.eq_obj2id[i]) for i in range(model.neq) if model.eq_objtype[i] == kind}
    return out
