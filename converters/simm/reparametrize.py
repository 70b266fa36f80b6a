"""Gencoords that no DOF follows affinely: re-expressed by the angle (or length) of one of their DOFs.

The writer needs, per coordinate, one DOF that is an affine function of it:
that DOF's MuJoCo joint carries the coordinate, and every other DOF follows
it through a joint equality. SIMM allows every DOF of a gencoord to be a
spline of it (mocap.jnt's ``wrist_dev_r``: a 3-point natural cubic on each
carpal row). For such a gencoord ``g`` the coordinate becomes ``u = f*(g)``,
the value of its first DOF whose function is strictly monotonic over the range
(so the map is invertible), and every DOF of ``g`` is rewritten as a function
of ``u``: ``f*`` itself becomes the identity, the others ``f(f*^-1(u))``,
resampled as natural cubic splines on :data:`SAMPLES` points. The kinematics
stay SIMM's to the resampling error, which is measured and reported; the
coordinate's values (range, default) are ``u``'s, not ``g``'s.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from converters import functions as fn
from converters.errors import UnsupportedElement
from converters.model import Joint, TransformAxis

__all__ = ["Reparametrization", "reparametrize", "SAMPLES"]

SAMPLES = 61
_CHECK = 2001


@dataclass(frozen=True)
class Reparametrization:
    """Gencoord ``gencoord`` [model units] is carried as ``u = carrier(gencoord)``, the value of one DOF."""

    gencoord: str
    joint: str
    axis_kind: str
    carrier: fn.Function
    max_error: float
    """largest error of the resampled DOFs over the range [rad or m]"""

    range: tuple[float, float]
    """the gencoord's range [model units]"""
    file_scale: float = 1.0
    """the gencoord's file units to model units (deg to rad for a rotational gencoord)"""

    def to_u(self, value: float) -> float:
        """The coordinate value of gencoord ``value`` (both in model units)."""
        return float(self.carrier.value(value))

    def from_u(self, u: float) -> float:
        """The gencoord value of coordinate value ``u`` (the carrier is monotonic over the range)."""
        q = np.linspace(*self.range, _CHECK)
        values = self.carrier.value(q)
        order = np.argsort(values)
        return float(np.interp(u, values[order], q[order]))


def _affine(function: fn.Function, lo: float, hi: float) -> bool:
    found = fn.linear_coefficients(function, lo, hi)
    return found is not None and found[0] != 0.0


def _monotonic(function: fn.Function, lo: float, hi: float) -> bool:
    values = function.value(np.linspace(lo, hi, _CHECK))
    steps = np.diff(values)
    return bool(np.all(steps > 0) or np.all(steps < 0))


def reparametrize(
    joints: list[Joint], ranges: dict[str, tuple[float, float]], source_file: str
) -> tuple[list[Joint], dict[str, Reparametrization]]:
    """``joints`` with every gencoord that drives no affine DOF re-expressed (module docstring).

    ``ranges`` are the gencoords' ranges in model units (rad or m).

    Raises:
        UnsupportedElement: such a gencoord has no DOF strictly monotonic over its range.
    """
    used: dict[str, list[TransformAxis]] = {}
    for joint in joints:
        for axis in joint.axes:
            if axis.coordinate is not None:
                used.setdefault(axis.coordinate, []).append(axis)
    out: dict[str, Reparametrization] = {}
    replacements: dict[int, TransformAxis] = {}
    for name, axes in used.items():
        lo, hi = ranges[name]
        if any(_affine(a.function, lo, hi) for a in axes):
            continue
        carriers = sorted((a for a in axes if _monotonic(a.function, lo, hi)), key=lambda a: a.kind != "rotation")
        if not carriers:
            raise UnsupportedElement(
                source_file,
                axes[0].source,
                f"gencoord {name!r}: no DOF is an affine or a "
                "strictly monotonic function of it, so no MuJoCo joint can carry it",
            )
        carrier = carriers[0]
        q = np.linspace(lo, hi, SAMPLES)
        u = carrier.function.value(q)
        order = np.argsort(u)
        q_check = np.linspace(lo, hi, _CHECK)
        u_check = carrier.function.value(q_check)
        worst = 0.0
        for axis in axes:
            if axis is carrier:
                function: fn.Function = fn.Linear(1.0)
            else:
                function = fn.CubicSpline(
                    tuple(u[order]), tuple(axis.function.value(q)[order]), kind="NaturalCubicSpline"
                )
                worst = max(worst, float(np.max(np.abs(function.value(u_check) - axis.function.value(q_check)))))
            replacements[id(axis)] = replace(axis, function=function)
        joint_name = next(j.name for j in joints if any(a is carrier for a in j.axes))
        out[name] = Reparametrization(name, joint_name, carrier.kind, carrier.function, worst, (lo, hi))
    if not out:
        return joints, out
    rewritten = [replace(j, axes=tuple(replacements.get(id(a), a) for a in j.axes)) for j in joints]
    return rewritten, out
