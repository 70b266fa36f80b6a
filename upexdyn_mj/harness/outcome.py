"""What a run produced, and the files it goes to."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from upexdyn_mj.errors import OutputExists

if TYPE_CHECKING:  # in annotations only: the CLI imports this module to check its outputs, before numpy is needed
    import numpy as np

__all__ = ["Outcome", "Motion", "OUTPUT_FILES", "PICTURE_FILES", "VIDEO_FILE", "refuse_overwrite"]

OUTPUT_FILES = ("trajectory.csv", "metrics.json", "plot.png", "states.sto")
PICTURE_FILES = ("start.png", "end.png")
VIDEO_FILE = "run.mp4"


@dataclass(frozen=True)
class Motion:
    """What a picture of the run needs: the pose it started from and how its free coordinates moved."""

    model_path: Path
    start_values: dict[str, float]
    """every independent coordinate at the start [rad or m]"""
    time_s: np.ndarray
    free_values: dict[str, np.ndarray]
    """each free coordinate over ``time_s`` [rad or m]"""
    muscle_file: Path | None = None
    """a SIMM model's muscle file, where the run was given one"""

    def values_at(self, k: int) -> dict[str, float]:
        return {**self.start_values, **{c: float(v[k]) for c, v in self.free_values.items()}}


@dataclass
class Outcome:
    metrics: dict
    time_s: np.ndarray
    trajectory_deg: dict[str, np.ndarray]
    references: dict[str, dict[str, tuple[np.ndarray, np.ndarray] | None]]
    """per free coordinate: reference name -> (time_s, values_deg), None where there is none"""
    without_deg: dict[str, np.ndarray] = field(default_factory=dict)
    """MuJoCo without the experiment's ``opensim_without`` muscles (scored against "opensim"), if run"""
    states_columns: dict[str, np.ndarray] = field(default_factory=dict)
    """the run as OpenSim names its states (rad, m), for ``states.sto``"""
    motion: Motion | None = None


def refuse_overwrite(targets: list[Path], overwrite: bool) -> None:
    """Raise :class:`OutputExists` for the first of ``targets`` that exists, unless ``overwrite``."""
    if overwrite:
        return
    for target in targets:
        if target.exists():
            raise OutputExists(f"{target} exists; pass --overwrite to replace it")
