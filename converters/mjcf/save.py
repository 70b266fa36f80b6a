"""Save an MjSpec as MJCF without losing precision.

``MjSpec.to_xml`` prints numbers with 6 significant digits, which moves a
MoBL-ARMS joint axis by ~1e-6 rad and an inertia by ~1e-10 kg m^2. This
rewrites every number the converter sets (body poses, inertials, joint axes,
sites, numerics, equalities, keyframes) with 17 significant digits.
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
from lxml import etree

__all__ = ["save_mjcf", "precise_xml"]


def _fmt(values) -> str:  # type: ignore[no-untyped-def]
    return " ".join(repr(float(v)) for v in np.atleast_1d(np.asarray(values, dtype=float)))


def precise_xml(spec: mujoco.MjSpec) -> str:
    root = etree.fromstring(spec.to_xml().encode())
    by_name = {}
    for el in root.iter():
        if isinstance(el.tag, str) and el.get("name") is not None:
            by_name[(el.tag, el.get("name"))] = el
    for body in spec.bodies[1:]:
        el = by_name[("body", body.name)]
        el.set("pos", _fmt(body.pos))
        el.set("quat", _fmt(body.quat))
        inertial = el.find("inertial")
        if inertial is not None:
            inertial.set("pos", _fmt(body.ipos))
            inertial.set("mass", _fmt(body.mass))
            full = np.asarray(body.fullinertia, dtype=float)
            if np.all(np.isfinite(full)) and np.any(full != 0):
                for attribute in ("diaginertia", "quat"):
                    inertial.attrib.pop(attribute, None)
                inertial.set("fullinertia", _fmt(full))
            else:
                inertial.set("quat", _fmt(body.iquat))
                inertial.set("diaginertia", _fmt(body.inertia))
    for joint in spec.joints:
        by_name[("joint", joint.name)].set("axis", _fmt(joint.axis))
    for site in spec.sites:
        el = by_name[("site", site.name)]
        el.set("pos", _fmt(site.pos))
        el.set("quat", _fmt(site.quat))
    for numeric in spec.numerics:
        by_name[("numeric", numeric.name)].set("data", _fmt(numeric.data))
    for eq in spec.equalities:
        by_name[("joint", eq.name)].set("polycoef", _fmt(eq.data[:5]))
    for key in spec.keys:
        by_name[("key", key.name)].set("qpos", _fmt(key.qpos))
    option = root.find("option")
    if option is not None:
        option.set("gravity", _fmt(spec.option.gravity))
    return etree.tostring(root, pretty_print=True, encoding="unicode")


def save_mjcf(spec: mujoco.MjSpec, path: str | Path) -> Path:
    """``spec`` written to ``path`` whole or not at all: a reader (a cache look-up) never sees half a file."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    partial = path.with_name(f".{path.name}.partial")
    partial.write_text(precise_xml(spec))
    partial.replace(path)
    return path
