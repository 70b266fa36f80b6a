"""What a converted MJCF says about its OpenSim origin, read back from the spec.

The writer stores the coordinate map, the restraints and the couplings in the
MJCF itself (see :mod:`converters.mjcf.writer`), so everything here works
from an MJCF file alone, without the ``.osim`` it came from.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from converters.mjcf import schema
from upexdyn_mj.errors import InputError

__all__ = ["CoordinateInfo", "RestraintInfo", "CouplingInfo", "ModelInfo", "describe"]


@dataclass(frozen=True)
class CoordinateInfo:
    """``qpos[joint] = slope * value + offset``; value in rad or m."""

    name: str
    joint: str
    slope: float
    offset: float
    motion_type: str
    range: tuple[float, float]
    default_value: float
    dependent: bool

    def to_qpos(self, value: float) -> float:
        return self.slope * value + self.offset

    def from_qpos(self, qpos: np.ndarray) -> np.ndarray:
        return (np.asarray(qpos) - self.offset) / self.slope

    @property
    def unit(self) -> str:
        """How values of this coordinate appear in files: deg for rotational, else rad or m."""
        return {"rotational": "deg", "translational": "m", "coupled": "rad"}[self.motion_type]

    def to_internal(self, value: float) -> float:
        """A value in :attr:`unit` (deg for rotational coordinates) in rad or m."""
        return float(np.deg2rad(value)) if self.motion_type == "rotational" else value

    def to_degrees(self, values: np.ndarray) -> np.ndarray:
        """Angles in degrees (rotational and coupled coordinates alike); translations stay in m."""
        return np.rad2deg(values) if self.motion_type != "translational" else np.asarray(values)


@dataclass(frozen=True)
class RestraintInfo:
    """A CoordinateLimitForce in SI units: (q_up, q_low, k_up, k_low, damping, transition)."""

    name: str
    coordinate: str
    parameters: tuple[float, float, float, float, float, float]


@dataclass(frozen=True)
class CouplingInfo:
    """``qpos[joint] = sum_i coefficients[i] * qpos[root_joint] ** i``."""

    equality: str
    joint: str
    root_joint: str
    coefficients: tuple[float, ...]

    def value(self, root_qpos: float) -> float:
        return float(np.polynomial.polynomial.polyval(root_qpos, self.coefficients))


@dataclass(frozen=True)
class ModelInfo:
    coordinates: dict[str, CoordinateInfo]
    restraints: tuple[RestraintInfo, ...]
    couplings: tuple[CouplingInfo, ...]

    @property
    def independent(self) -> tuple[str, ...]:
        return tuple(n for n, c in self.coordinates.items() if not c.dependent)

    def coordinate_of_joint(self, joint: str) -> str | None:
        for c in self.coordinates.values():
            if c.joint == joint:
                return c.name
        return None

    def root_coordinate(self, joint: str) -> str:
        """The independent coordinate that moves ``joint``."""
        for coupling in self.couplings:
            if coupling.joint == joint:
                joint = coupling.root_joint
                break
        name = self.coordinate_of_joint(joint)
        if name is None:
            raise InputError(f"joint {joint!r} carries no coordinate and follows none")
        return name

    def joint_values(self, values: dict[str, float]) -> dict[str, float]:
        """qpos of every joint for independent coordinate ``values`` (others at 0)."""
        qpos = {c.joint: c.to_qpos(values.get(n, 0.0)) for n, c in self.coordinates.items() if not c.dependent}
        for coupling in self.couplings:
            qpos[coupling.joint] = coupling.value(qpos[coupling.root_joint])
        return qpos


def describe(spec: mujoco.MjSpec) -> ModelInfo:
    """Read the coordinate map, restraints and couplings the writer stored in ``spec``
    (:mod:`converters.mjcf.schema`)."""
    coordinates = {}
    for name, data in schema.numerics(spec, schema.COORDINATE).items():
        slope, offset, motion, lo, hi, default, dependent = (float(v) for v in data[: len(schema.COORDINATE_FIELDS)])
        coordinates[name] = CoordinateInfo(
            name, name, slope, offset, schema.MOTION_NAMES[int(motion)], (lo, hi), default, bool(dependent)
        )
    acts_on = schema.texts(spec, schema.RESTRAINT)
    restraints = [
        RestraintInfo(name, acts_on[name], tuple(float(v) for v in data[: len(schema.RESTRAINT_FIELDS)]))
        for name, data in schema.numerics(spec, schema.RESTRAINT).items()
    ]  # type: ignore[misc]
    couplings = [
        CouplingInfo(eq.name, eq.name1, eq.name2, tuple(eq.data[:5]))
        for eq in spec.equalities
        if eq.type == mujoco.mjtEq.mjEQ_JOINT
    ]
    return ModelInfo(coordinates, tuple(restraints), tuple(couplings))
