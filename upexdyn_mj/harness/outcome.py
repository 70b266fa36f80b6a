"""What a run produced, and the files it goes to."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from upexdyn_mj.errors import OutputExists

__all__ = ["Outcome", "OUTPUT_FILES", "refuse_overwrite"]

OUTPUT_FILES = ("trajectory.csv", "metrics.json", "plot.png", "states.sto")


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


def refuse_overwrite(targets: list[Path], overwrite: bool) -> None:
    """Raise :class:`OutputExists` for the first of ``targets`` that exists, unless ``overwrite``."""
    if overwrite:
        return
    for target in targets:
        if target.exists():
            raise OutputExists(f"{target} exists; pass --overwrite to replace it")
