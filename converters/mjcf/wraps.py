"""OpenSim wrap objects as MuJoCo wrap geoms.

MuJoCo wraps spatial tendons around spheres and (infinite) cylinders only, one
geom between two sites, on the side nearest its side site. So:

- a WrapSphere or WrapCylinder is that geom; a quadrant such as ``+x`` becomes
  a side site on the +x side of the object (``all``: none, the shorter way);
- a WrapEllipsoid becomes a sphere or a cylinder (:func:`ellipsoid_stand_in`):
  a cylinder along the ellipsoid axis most nearly normal to the plane the
  path bends in, with the mean of the other two semi-axes as radius; a sphere
  when no axis stands out. This is an approximation, measured in the path
  report and refined by :mod:`converters.mjcf.path_fit` when references exist;
- a WrapTorus is an eyelet the path threads: OpenSim holds a path that
  would miss the hole against the tube's inner side. MuJoCo's *inside*
  wrapping (side site inside the geom) makes the path pass through a disc, so
  the stand-in is a sphere of the hole's radius (outer - inner) with its side
  site at the centre (:func:`torus_stand_in`).

Each placement is private to its tendon (geom ``<path>/<object>``), so the
fitting can move one muscle's stand-in without disturbing another's.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
from numpy.typing import NDArray

from converters.mjcf.transforms import quat_from_matrix
from converters.model import WrapObject

__all__ = [
    "Construction",
    "SIDE_DISTANCE",
    "quadrant_side",
    "native_construction",
    "ellipsoid_stand_in",
    "torus_stand_in",
    "add_wrap_geom",
]

SIDE_DISTANCE = 2.0
"""side sites sit at this many radii from the centre, outside the geom"""
_ROUND = 1.25  # an ellipsoid whose semi-axes differ less than this is a sphere


@dataclass(frozen=True)
class Construction:
    """A MuJoCo wrap geom in the wrap object's frame: centre, orientation (3x3), radius, side site."""

    kind: str  # "sphere" or "cylinder"
    center_m: tuple[float, float, float]
    rotation: tuple[tuple[float, float, float], ...]
    """columns: geom axes in the wrap object's frame; the cylinder axis is the third"""
    radius_m: float
    half_length_m: float = 0.0
    side_m: tuple[float, float, float] | None = None
    """side site in the wrap object's frame; None: wrap the shorter way"""
    description: str = ""

    @property
    def rotation_matrix(self) -> NDArray[np.float64]:
        return np.array(self.rotation, dtype=float)


def quadrant_side(quadrant: str) -> NDArray[np.float64] | None:
    """Unit vector of OpenSim's quadrant in the wrap frame, or None for ``all``."""
    q = quadrant.strip().lower()
    if q in ("all", ""):
        return None
    sign = -1.0 if q.startswith("-") else 1.0
    axis = "xyz".index(q.lstrip("+-"))
    out = np.zeros(3)
    out[axis] = sign
    return out


def _side(
    direction: NDArray[np.float64] | None, radius: float, cylinder_axis: NDArray[np.float64] | None
) -> tuple[float, float, float] | None:
    if direction is None:
        return None
    if cylinder_axis is not None and abs(float(direction @ cylinder_axis)) > 0.99:
        return None  # a quadrant along the cylinder axis does not pick a side
    side = direction * radius * SIDE_DISTANCE
    return (float(side[0]), float(side[1]), float(side[2]))


def _as_tuple(rotation: NDArray[np.float64]) -> tuple[tuple[float, float, float], ...]:
    return tuple(tuple(float(v) for v in row) for row in rotation)  # type: ignore[return-value]


def native_construction(wrap: WrapObject) -> Construction:
    """The exact MuJoCo counterpart of a WrapSphere or WrapCylinder."""
    side = quadrant_side(wrap.quadrant)
    if wrap.kind == "sphere":
        r = wrap.dimensions_m[0]
        return Construction("sphere", (0.0, 0.0, 0.0), _as_tuple(np.eye(3)), r, 0.0, _side(side, r, None), "sphere")
    if wrap.kind == "cylinder":
        r, length = wrap.dimensions_m[0], wrap.dimensions_m[1]
        return Construction(
            "cylinder",
            (0.0, 0.0, 0.0),
            _as_tuple(np.eye(3)),
            r,
            length / 2.0,
            _side(side, r, np.array([0.0, 0.0, 1.0])),
            "cylinder (MuJoCo's is infinite)",
        )
    raise ValueError(f"{wrap.kind} has no native MuJoCo wrap geom")


def ellipsoid_stand_in(wrap: WrapObject, bend_normal: NDArray[np.float64] | None) -> Construction:
    """Sphere or cylinder replacing an ellipsoid.

    A nearly round ellipsoid becomes a sphere of its mean semi-axis. Otherwise
    the path bends round the ellipse in the plane through the segment's ends
    and the centre, so the stand-in is a cylinder along the principal axis
    nearest that plane's normal (the longest axis when the normal is unknown),
    with the mean of the other two semi-axes as radius.

    Args:
        wrap: The WrapEllipsoid.
        bend_normal: That normal in the wrap frame at the default pose, or None.
    """
    dims = np.asarray(wrap.dimensions_m, dtype=float)
    side = quadrant_side(wrap.quadrant)
    if dims.max() < _ROUND * dims.min():
        radius = float(dims.mean())
        return Construction(
            "sphere",
            (0.0, 0.0, 0.0),
            _as_tuple(np.eye(3)),
            radius,
            0.0,
            _side(side, radius, None),
            "sphere of the mean semi-axis for an ellipsoid",
        )
    if bend_normal is not None and np.linalg.norm(bend_normal) > 0:
        axis, why = int(np.argmax(np.abs(bend_normal))), "normal to the path's bend"
    else:
        axis, why = int(np.argmax(dims)), "longest"
    radius = float(np.delete(dims, axis).mean())
    rotation = _axis_frame(axis)
    return Construction(
        "cylinder",
        (0.0, 0.0, 0.0),
        _as_tuple(rotation),
        radius,
        float(dims[axis]),
        _side(side, radius, rotation[:, 2]),
        f"cylinder along ellipsoid axis {'xyz'[axis]} ({why}), radius the mean of the others",
    )


def torus_stand_in(wrap: WrapObject) -> Construction:
    """Sphere of the torus hole's radius with its side site at the centre: the path must pass through it."""
    inner, outer = wrap.dimensions_m[0], wrap.dimensions_m[1]
    radius = max(outer - inner, 0.1 * outer)
    return Construction(
        "sphere",
        (0.0, 0.0, 0.0),
        _as_tuple(np.eye(3)),
        float(radius),
        0.0,
        (0.0, 0.0, 0.0),
        "sphere of the hole's radius (outer - inner) that the path must pass through (inside wrap)",
    )


def _axis_frame(axis: int) -> NDArray[np.float64]:
    """A right-handed frame whose third column is wrap-frame axis ``axis``."""
    eye = np.eye(3)
    return np.column_stack([eye[(axis + 1) % 3], eye[(axis + 2) % 3], eye[axis]])


def add_wrap_geom(
    spec: mujoco.MjSpec,
    body: mujoco.MjsBody,
    wrap_pose: NDArray[np.float64],
    name: str,
    construction: Construction,
    source: str,
    spare_side: bool = False,
) -> tuple[str, str | None]:
    """Add ``construction`` (in the wrap frame, itself at ``wrap_pose`` in ``body``): geom and side site names.

    ``spare_side`` adds the side site even when the construction has none (at
    the centre, unused by the tendon), so a fit can switch a side on in the
    compiled model.
    """
    rotation = wrap_pose[:3, :3]
    center = wrap_pose[:3, :3] @ np.asarray(construction.center_m) + wrap_pose[:3, 3]
    kind = mujoco.mjtGeom.mjGEOM_SPHERE if construction.kind == "sphere" else mujoco.mjtGeom.mjGEOM_CYLINDER
    size = [construction.radius_m, max(construction.half_length_m, construction.radius_m), 0.0]
    geom = body.add_geom(
        name=name, type=kind, size=size, pos=center, quat=quat_from_matrix(rotation @ construction.rotation_matrix)
    )
    geom.contype = 0
    geom.conaffinity = 0
    geom.group = 3
    geom.rgba = [0.3, 0.5, 0.9, 0.3]
    geom.info = f"{construction.description}; {source}"
    side_name = None
    if construction.side_m is not None or spare_side:
        side = np.zeros(3) if construction.side_m is None else np.asarray(construction.side_m)
        side_pos = rotation @ (np.asarray(construction.center_m) + side) + wrap_pose[:3, 3]
        site = body.add_site(name=f"{name}/side", pos=side_pos)
        site.group = 4
        site.info = source
        side_name = site.name if construction.side_m is not None else None
    return name, side_name
