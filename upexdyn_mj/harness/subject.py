"""The model a run is about, read from an ``.osim`` file or from an MJCF this project converted.

A run needs a few facts before any simulation: the coordinates (which are
independent, their ranges and units), the muscles (what controls and states may
name) and, for states files, each coordinate's OpenSim joint. An ``.osim`` gives
them through the intermediate model; a converted MJCF through the metadata the
writer stored (:mod:`converters.mjcf.schema`), which has no OpenSim joint names:
its states files use the short column names OpenSim 3 wrote (``<coordinate>``,
``<coordinate>_u``, ``<muscle>.activation``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import mujoco

from converters.mjcf import schema
from converters.model import Model
from converters.readers import MODEL_SUFFIXES, read_model
from upexdyn_mj.errors import InputError
from upexdyn_mj.runtime.model_info import describe

__all__ = ["CoordinateFacts", "Subject", "read_subject", "subject_of"]


@dataclass(frozen=True)
class CoordinateFacts:
    motion_type: str
    """rotational, translational or coupled"""
    range: tuple[float, float]
    """rad or m"""
    dependent: bool
    joint: str
    """the OpenSim joint, "" when the model is an MJCF"""
    default_value: float = 0.0
    """rad or m"""
    locked: bool = False
    """locked in the model file (an MJCF keeps no such flag)"""

    def display(self, value: float) -> float:
        """``value`` [rad or m] in the unit of poses and ``--set``: deg for rotational coordinates."""
        return math.degrees(value) if self.motion_type == "rotational" else value


@dataclass(frozen=True)
class Subject:
    path: Path
    coordinates: dict[str, CoordinateFacts]
    muscles: tuple[str, ...]
    osim: Model | None = None
    """the intermediate model of an ``.osim`` file (None for an MJCF)"""
    spec: mujoco.MjSpec | None = None
    """the MJCF as read (None for an ``.osim`` file)"""

    @property
    def independent(self) -> tuple[str, ...]:
        return tuple(n for n, c in self.coordinates.items() if not c.dependent)

    @property
    def is_mjcf(self) -> bool:
        return self.spec is not None


def subject_of(model: Model, path: Path) -> Subject:
    dependent = model.dependent_coordinates
    coordinates = {
        c.name: CoordinateFacts(
            c.motion_type.value, tuple(c.range), c.name in dependent, c.joint, c.default_value, c.locked
        )
        for c in model.coordinates
    }
    return Subject(Path(path), coordinates, tuple(m.name for m in model.muscles), osim=model)


def read_subject(path: str | Path, *, msl: str | Path | None = None) -> Subject:
    """An ``.osim`` file, a SIMM joint file (``.jnt``, muscle file ``msl`` or the ``.msl`` beside it) or a
    converted MJCF (``.xml``); :class:`InputError` for anything else."""
    path = Path(path)
    if not path.is_file():
        raise InputError(f"{path}: no such model file")
    if path.suffix.lower() in MODEL_SUFFIXES:
        return subject_of(read_model(path, msl=msl), path)
    try:
        spec = mujoco.MjSpec.from_file(str(path))
    except Exception as exc:  # MuJoCo's parser raises ValueError with its own message
        raise InputError(f"{path}: not an .osim file and not MJCF MuJoCo reads: {exc}") from exc
    info = describe(spec)
    if not info.coordinates:
        raise InputError(
            f"{path}: an MJCF without this project's coordinate metadata (coordinate:* numerics); "
            "convert the .osim with upexdyn-run convert"
        )
    coordinates = {
        n: CoordinateFacts(c.motion_type, c.range, c.dependent, "", c.default_value)
        for n, c in info.coordinates.items()
    }
    muscles = tuple(n for n in schema.numerics(spec, schema.MUSCLE) if ":" not in n)  # "<muscle>:<curve>" too
    return Subject(path, coordinates, muscles, spec=spec)
