"""How OpenSim's coordinates become MuJoCo joints, and how dependent ones follow.

Every transform axis whose value varies becomes one MuJoCo joint whose qpos is
the axis value itself (the angle in rad or the displacement in m). One axis per
coordinate is its *primary* axis, an affine function of the coordinate,
``qpos = slope * q + offset``; the harness maps coordinates through it. Every
other moving axis, and every axis of a coupler-driven coordinate, follows the
primary joint of its *root* (independent) coordinate through a MuJoCo joint
equality, ``qpos_dependent = sum_i a_i qpos_root**i`` (i <= 4). The polynomial
is exact when the chain of functions is a polynomial of degree <= 4 (every
coupling of MoBL-ARMS but one); otherwise it is a least-squares fit over the
root coordinate's range and is reported as an approximation with its error.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
from numpy.typing import NDArray

from converters.errors import ModelError, UnsupportedElement
from converters.functions import Function, linear_coefficients
from converters.model import Joint, Model, TransformAxis

__all__ = [
    "AxisJoint",
    "CoordinateJoint",
    "JointCoupling",
    "plan_joints",
    "coordinate_chain",
    "follow_root",
    "add_joint_equality",
    "EQUALITY_SOLIMP",
    "EQUALITY_SOLREF",
]

# Joint couplings are holonomic constraints in OpenSim; MuJoCo's are soft, so make them as hard as
# MuJoCo allows: impedance 0.9999 and a time constant at the stability floor (2 timesteps).
EQUALITY_SOLIMP = (0.9999, 0.9999, 0.001, 0.5, 2.0)
EQUALITY_SOLREF = (0.001, 1.0)
_SAMPLES = 401
_EXACT_TOLERANCE = 1e-11
_WIDE_RANGE = 1e3  # coordinates with ranges like +-99999.9 are effectively unbounded


@dataclass(frozen=True)
class AxisJoint:
    """One moving transform axis, written as one MuJoCo joint named ``name``."""

    name: str
    joint: str
    """OpenSim joint it belongs to"""
    axis: TransformAxis


@dataclass(frozen=True)
class CoordinateJoint:
    """``qpos[joint] = slope * coordinate + offset``."""

    coordinate: str
    joint: str
    slope: float
    offset: float


@dataclass(frozen=True)
class JointCoupling:
    """``qpos[joint] = polyval(coefficients[::-1], qpos[root_joint])`` (MuJoCo polycoef order)."""

    joint: str
    root_joint: str
    root_coordinate: str
    coefficients: tuple[float, float, float, float, float]
    max_error: float
    """max |fit - OpenSim| over the root coordinate's range [rad or m]; 0 when exact"""
    source: str


def axis_joint_name(joint: Joint, index: int, axis: TransformAxis) -> str:
    """The primary axis of a coordinate is named after the coordinate; others ``<joint>_<axis>``."""
    return f"{joint.name}_{axis.kind}{index % 3 + 1}"


def sample_range(model: Model, coordinate: str) -> NDArray[np.float64]:
    lo, hi = model.coordinate(coordinate).range
    if hi - lo > _WIDE_RANGE or hi <= lo:
        lo, hi = -np.pi, np.pi
    return np.linspace(lo, hi, _SAMPLES)


def coordinate_chain(model: Model, coordinate: str) -> tuple[str, list]:
    """Root coordinate of ``coordinate`` and the couplers from the root down to it."""
    couplers = model.dependent_coordinates
    chain = []
    seen = {coordinate}
    name = coordinate
    while name in couplers:
        coupler = couplers[name]
        chain.append(coupler)
        name = coupler.independent
        if name in seen:
            raise ModelError(model.source_file, coupler.source, f"coupler constraints form a cycle through {name!r}")
        seen.add(name)
    return name, list(reversed(chain))


def chain_value(chain: list, root_values: NDArray[np.float64]) -> NDArray[np.float64]:
    values = np.asarray(root_values, dtype=float)
    for coupler in chain:
        values = coupler.scale_factor * coupler.function.value(values)
    return values


def plan_joints(model: Model) -> tuple[list[AxisJoint], dict[str, CoordinateJoint], list[JointCoupling]]:
    """Decide the MuJoCo joints, the coordinate map and the joint equalities of ``model``."""
    axis_joints: list[AxisJoint] = []
    primaries: dict[str, CoordinateJoint] = {}
    for joint in model.joints:
        for index, axis in enumerate(joint.axes):
            if axis.coordinate is None:
                continue
            coordinate = axis.coordinate
            affine = linear_coefficients(axis.function, *_ends(sample_range(model, coordinate)))
            if coordinate not in primaries and affine is not None and affine[0] != 0.0:
                name = coordinate
                primaries[coordinate] = CoordinateJoint(coordinate, name, affine[0], affine[1])
            else:
                name = axis_joint_name(joint, index, axis)
            axis_joints.append(AxisJoint(name, joint.name, axis))
    for joint in model.joints:
        for axis in joint.axes:
            if axis.coordinate is not None and axis.coordinate not in primaries:
                raise UnsupportedElement(
                    model.source_file,
                    axis.source,
                    f"coordinate {axis.coordinate!r} drives no axis through an affine function",
                )
    couplings = []
    independent = set(model.independent_coordinates)
    for aj in axis_joints:
        coordinate = aj.axis.coordinate
        assert coordinate is not None
        if coordinate in independent and primaries[coordinate].joint == aj.name:
            continue
        couplings.append(_couple(model, aj, primaries))
    return axis_joints, primaries, couplings


def _ends(xs: NDArray[np.float64]) -> tuple[float, float]:
    return float(xs[0]), float(xs[-1])


def _couple(model: Model, aj: AxisJoint, primaries: dict[str, CoordinateJoint]) -> JointCoupling:
    assert aj.axis.coordinate is not None
    root, chain = coordinate_chain(model, aj.axis.coordinate)
    root_joint, coefficients, max_error = follow_root(
        model, aj.axis.coordinate, aj.axis.function, primaries, aj.axis.source
    )
    source = chain[-1].source if chain else aj.axis.source
    return JointCoupling(aj.name, root_joint, root, coefficients, max_error, source)


def follow_root(
    model: Model,
    coordinate: str,
    function: Function,
    primaries: dict[str, CoordinateJoint],
    source: str = "",
    shift: float = 0.0,
) -> tuple[str, tuple[float, float, float, float, float], float]:
    """``function(coordinate) - shift`` as a polynomial of its root coordinate's joint qpos.

    Returns the root joint, MuJoCo polycoef coefficients and the largest fit
    error over the root coordinate's range (0 when exact).
    """
    root, chain = coordinate_chain(model, coordinate)
    if root not in primaries:
        raise ModelError(model.source_file, source, f"root coordinate {root!r} has no joint")
    q_root = sample_range(model, root)
    root_joint = primaries[root]
    x = root_joint.slope * q_root + root_joint.offset
    y = function.value(chain_value(chain, q_root)) - shift
    coefficients, max_error = _lowest_exact_polynomial(x, y)
    return root_joint.joint, coefficients, max_error


def _lowest_exact_polynomial(
    x: NDArray[np.float64], y: NDArray[np.float64]
) -> tuple[tuple[float, float, float, float, float], float]:
    scale = max(1.0, float(np.max(np.abs(y))))
    best: tuple[NDArray[np.float64], float] | None = None
    for degree in range(0, 5):
        fit = np.polynomial.polynomial.Polynomial.fit(x, y, degree).convert().coef
        error = float(np.max(np.abs(np.polynomial.polynomial.polyval(x, fit) - y)))
        best = (fit, error)
        if error <= _EXACT_TOLERANCE * scale:
            break
    assert best is not None
    fit, error = best
    padded = np.zeros(5)
    padded[: len(fit)] = np.where(np.abs(fit) < 1e-14 * scale, 0.0, fit)  # drop round-off terms
    exact = error <= _EXACT_TOLERANCE * scale
    return tuple(float(c) for c in padded), 0.0 if exact else error  # type: ignore[return-value]


def add_joint_equality(
    spec: mujoco.MjSpec, joint: str, root_joint: str, coefficients: tuple[float, ...], source: str
) -> mujoco.MjsEquality:
    """Equality ``couple:<joint>``: ``qpos[joint] = sum_i coefficients[i] qpos[root_joint]**i``."""
    eq = spec.add_equality(name=f"couple:{joint}", type=mujoco.mjtEq.mjEQ_JOINT, name1=joint, name2=root_joint)
    eq.objtype = mujoco.mjtObj.mjOBJ_JOINT
    data = np.array(eq.data, dtype=float)
    data[:5] = coefficients
    eq.data = data
    eq.solref = EQUALITY_SOLREF
    eq.solimp = EQUALITY_SOLIMP
    eq.info = source
    return eq
