"""Models a user would bring, made at test time from the MoBL-ARMS release files with lxml.

Each builder reads a release ``.osim`` in place and writes the edited model to a
path the caller gives (pytest's ``tmp_path``): the MoBL-ARMS data and anything
made from them stay out of the repository. The edits:

- :func:`with_ligaments`: OpenSim ``Ligament`` forces beside the muscles (a
  GeometryPath from the humerus to the scapula, one wrapping the humeral head
  ellipsoid ``LIGhh_s``; a SimmSpline force-length curve, pcsa_force,
  resting_length), as MoBL-ARMS derivatives have them;
- :func:`with_control_bounds`: min_control and max_control of some Millard
  muscles changed (see :data:`CONTROLS_30000` and :data:`CONTROLS_40000`);
- :func:`bimanual`: every body, joint, coordinate, constraint, force and wrap
  object copied with a suffix, the copy hung from ground beside the original;
- :func:`scaled`: the model scaled by OpenSim's own ``Model::scale`` (what the
  ScaleTool does with measured factors), non-uniformly per body: joint frames,
  path points, wrap objects, masses and inertias, fibre and tendon lengths.

The ligament numbers below are made up for the test (plausible, not MoBL-ARMS's).
"""

from __future__ import annotations

import copy
from collections.abc import Iterable
from pathlib import Path

from lxml import etree

__all__ = [
    "LIGAMENTS",
    "CONTROLS_30000",
    "CONTROLS_40000",
    "SCALE_FACTORS",
    "with_ligaments",
    "with_control_bounds",
    "bimanual",
    "scaled",
]

_Element = etree._Element

# name -> (index in the ForceSet, [(body, location)], wrap object or None, resting length [m], pcsa force [N])
LIGAMENTS: dict[str, tuple[int, list[tuple[str, str]], str | None, float, float]] = {
    "s_glenohum": (0, [("humerus", "0.018 0.012 -0.01"), ("scapula", "-0.016 -0.022 -0.016")], "LIGhh_s", 0.045, 550.0),
    "ant_capsule": (
        12,
        [("humerus", "0.012 0.016 0.014"), ("humerus", "0.004 0.024 0.012"), ("scapula", "-0.012 -0.012 0.004")],
        None,
        0.04,
        400.0,
    ),
}
# A ligament force-length curve: slack below the resting length, a toe, then linear (normalized force).
_CURVE_X = "0 0.5 1 1.02 1.05 1.1 1.2 1.5 2"
_CURVE_Y = "0 0 0 0.002 0.0125 0.05 0.15 0.45 0.95"

# (min_control, max_control) written into a 3.x file (format 30000, before 30513), and what OpenSim 4.6
# holds after loading it: a min_control numerically 0 and a max_control numerically 1 are dropped, so the
# Millard defaults (0.01, 1) apply. Muscles not listed keep the release's 0 and 1.
CONTROLS_30000: dict[str, tuple[tuple[str, str], tuple[float, float]]] = {
    "DELT1": (("0", "0.8"), (0.01, 0.8)),
    "DELT2": (("0.2", "0.9"), (0.2, 0.9)),
    "DELT3": (("1e-16", "1.0000000000000002"), (0.01, 1.0)),
    "SUPSP": (("0.05", "0.75"), (0.05, 0.75)),
}
# The same edit in a 4.x file (format 40000): min_control below minimum_activation (0.01), which OpenSim
# 4.6 refuses at initSystem rather than raising it.
CONTROLS_40000: dict[str, tuple[str, str]] = {"DELT1": ("0", "0.8"), "DELT2": ("0.005", "0.9")}


def _write(tree: etree._ElementTree, out: Path) -> Path:
    out.parent.mkdir(parents=True, exist_ok=True)
    tree.write(str(out), xml_declaration=True, encoding="UTF-8")
    return out


def _sub(parent: _Element, tag: str, text: str | None = None, **attrib: str) -> _Element:
    element = etree.SubElement(parent, tag, attrib)
    if text is not None:
        element.text = text
    return element


def _ligament(name: str, points: list[tuple[str, str]], wrap: str | None, resting: float, pcsa: float) -> _Element:
    lig = etree.Element("Ligament", name=name)
    _sub(lig, "appliesForce", "true")
    path = _sub(lig, "GeometryPath", name="geometrypath")
    objects = _sub(_sub(path, "PathPointSet"), "objects")
    for k, (body, location) in enumerate(points, start=1):
        point = _sub(objects, "PathPoint", name=f"{name}-P{k}")
        _sub(point, "socket_parent_frame", f"/bodyset/{body}")
        _sub(point, "location", location)
    wraps = _sub(_sub(path, "PathWrapSet"), "objects")
    if wrap is not None:
        pathwrap = _sub(wraps, "PathWrap", name="pathwrap")
        _sub(pathwrap, "wrap_object", wrap)
        _sub(pathwrap, "method", "midpoint")
        _sub(pathwrap, "range", "-1 -1")
    _sub(lig, "resting_length", repr(resting))
    _sub(lig, "pcsa_force", repr(pcsa))
    curve = _sub(lig, "SimmSpline", name="force_length_curve")
    _sub(curve, "x", _CURVE_X)
    _sub(curve, "y", _CURVE_Y)
    return lig


def with_ligaments(source: Path, out: Path) -> Path:
    """``source`` (a 4.x MoBL-ARMS model with muscles) with :data:`LIGAMENTS` inserted into its ForceSet."""
    tree = etree.parse(str(source))
    forces = tree.find("Model/ForceSet/objects")
    for name, (index, points, wrap, resting, pcsa) in LIGAMENTS.items():
        forces.insert(index, _ligament(name, points, wrap, resting, pcsa))
    return _write(tree, out)


def _set_child(parent: _Element, tag: str, text: str) -> None:
    child = parent.find(tag)
    if child is None:  # OpenSim reads properties in any order
        child = etree.SubElement(parent, tag)
    child.text = text


def with_control_bounds(source: Path, out: Path, bounds: dict[str, tuple[str, str]]) -> Path:
    """``source`` with ``(min_control, max_control)`` of the Millard muscles in ``bounds`` set as given."""
    tree = etree.parse(str(source))
    for name, (low, high) in bounds.items():
        muscle = tree.find(f"Model/ForceSet/objects/Millard2012EquilibriumMuscle[@name='{name}']")
        if muscle is None:
            raise KeyError(f"{source}: no Millard2012EquilibriumMuscle {name!r}")
        _set_child(muscle, "min_control", low)
        _set_child(muscle, "max_control", high)
    return _write(tree, out)


# --- two arms ----------------------------------------------------------------

# Elements whose text names coordinates or wrap objects, separated by blanks (format 40000).
_NAME_LISTS = ("coordinates", "independent_coordinate_names", "dependent_coordinate_name", "coordinate", "wrap_object")


def _objects(parent: _Element | None) -> list[_Element]:
    return [] if parent is None else [e for e in parent if isinstance(e.tag, str)]


def _names(model: _Element) -> set[str]:
    """Every name the copy renames: bodies, joints, coordinates, constraints, forces and wrap objects."""
    names = set()
    for set_tag in ("BodySet", "JointSet", "ConstraintSet", "ForceSet"):
        names |= {e.get("name") for e in _objects(model.find(f"{set_tag}/objects"))}
    names |= {c.get("name") for c in model.iterfind("JointSet/objects/*/coordinates/Coordinate")}
    names |= {w.get("name") for w in model.iterfind(".//WrapObjectSet/objects/*")}
    frames = {f.get("name") for f in model.iterfind("JointSet/objects/*/frames/PhysicalOffsetFrame")}
    if clash := frames & names:
        # Socket paths are renamed segment by segment; a joint frame named like a body would be renamed too.
        raise ValueError(f"joint frames named like other components: {sorted(clash)}")
    return names - {None}


def _rename_references(element: _Element, names: set[str], suffix: str) -> None:
    """Rename, in the subtree, every object name, socket path segment and name list entry in ``names``."""
    for node in element.iter():
        if not isinstance(node.tag, str):
            continue
        if node.get("name") in names:
            node.set("name", node.get("name") + suffix)
        text = (node.text or "").strip()
        if not text or len(node):
            continue
        if node.tag.startswith("socket_"):
            node.text = "/".join(s + suffix if s in names else s for s in text.split("/"))
        elif node.tag in _NAME_LISTS:
            node.text = " ".join(s + suffix if s in names else s for s in text.split())


def _shift_root(joint: _Element, offset: Iterable[float]) -> None:
    """Move the ground-side frame of ``joint`` (a joint to ground) by ``offset`` [m] in ground."""
    parent = joint.findtext("socket_parent_frame", "").strip()
    frame = joint.find(f"frames/PhysicalOffsetFrame[@name='{parent}']")
    if frame is None or frame.findtext("socket_parent", "").strip() != "/ground":
        return
    translation = frame.find("translation")
    values = [float(v) for v in translation.text.split()] if translation is not None else [0.0, 0.0, 0.0]
    if translation is None:
        translation = etree.SubElement(frame, "translation")
    translation.text = " ".join(repr(v + d) for v, d in zip(values, offset, strict=True))


def bimanual(
    source: Path, out: Path, suffix: str = "_l", offset: tuple[float, float, float] = (0.0, 0.0, -0.4)
) -> Path:
    """``source`` (format 40000) with a second copy of everything but ground, names ending in ``suffix``.

    The copy's joints to ground are moved by ``offset`` (m, ground frame: MoBL-ARMS's z points right), so
    it hangs beside the original. Markers, controllers and the like stay with the original.
    """
    tree = etree.parse(str(source))
    model = tree.find("Model")
    if int(tree.getroot().get("Version", "0")) < 40000:
        raise ValueError(f"{source}: bimanual() edits the 4.x layout only")
    names = _names(model)
    for set_tag in ("BodySet", "JointSet", "ConstraintSet", "ForceSet"):
        holder = model.find(f"{set_tag}/objects")
        for element in _objects(holder):
            twin = copy.deepcopy(element)
            _rename_references(twin, names, suffix)
            if set_tag == "JointSet":
                _shift_root(twin, offset)
            holder.append(twin)
    ground_wraps = model.find("Ground/WrapObjectSet/objects")
    for wrap in _objects(ground_wraps):
        twin = copy.deepcopy(wrap)
        _rename_references(twin, names, suffix)
        ground_wraps.append(twin)
    model.set("name", model.get("name", "model") + "_bimanual")
    return _write(tree, out)


SCALE_FACTORS: dict[str, tuple[float, float, float]] = {
    "humerus": (1.08, 1.12, 1.05),
    "ulna": (0.93, 0.9, 0.95),
    "radius": (0.93, 0.9, 0.95),
    "thorax": (1.1, 1.05, 1.1),
    "scapula": (1.05, 1.1, 1.0),
    "clavicle": (1.05, 1.0, 1.1),
}
"""per body (x, y, z): a taller subject's upper arm on a shorter forearm (made up for the test)"""


def scaled(
    source: Path,
    out: Path,
    factors: dict[str, tuple[float, float, float]] = SCALE_FACTORS,
    default: tuple[float, float, float] = (0.97, 0.97, 0.97),
) -> Path:
    """``source`` scaled by OpenSim 4.6's ``Model::scale`` (mass distribution preserved), bodies not in
    ``factors`` by ``default``, written to ``out``."""
    import opensim

    model = opensim.Model(str(source))
    state = model.initSystem()
    scale_set = opensim.ScaleSet()
    bodies = model.getBodySet()
    for i in range(bodies.getSize()):
        name = bodies.get(i).getName()
        scale = opensim.Scale()
        scale.setSegmentName(name)
        scale.setScaleFactors(opensim.Vec3(*factors.get(name, default)))
        scale.setApply(True)
        scale_set.cloneAndAppend(scale)
    if not model.scale(state, scale_set, True):
        raise RuntimeError(f"OpenSim could not scale {source}")
    model.printToXML(str(out))
    return out
