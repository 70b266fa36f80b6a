"""What a run produced, and how it is written to ``results/<run>/``."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from upexdyn_mj.errors import OutputExists

__all__ = ["Outcome", "OUTPUT_FILES", "refuse_overwrite", "write_outputs"]

OUTPUT_FILES = ("trajectory.csv", "metrics.json", "plot.png")


@dataclass
class Outcome:
    metrics: dict
    time_s: np.ndarray
    trajectory_deg: dict[str, np.ndarray]
    references: dict[str, dict[str, tuple[np.ndarray, np.ndarray] | None]]
    """per free coordinate: reference name -> (time_s, values_deg), None where there is none"""
    without_deg: dict[str, np.ndarray] = field(default_factory=dict)
    """MuJoCo without the experiment's ``opensim_without`` muscles (scored against "opensim"), if run"""


def refuse_overwrite(targets: list[Path], overwrite: bool) -> None:
    """Raise :class:`OutputExists` for the first of ``targets`` that exists, unless ``overwrite``."""
    if overwrite:
        return
    for target in targets:
        if target.exists():
            raise OutputExists(f"{target} exists; pass --overwrite to replace it")


def write_outputs(outcome: Outcome, directory: Path, *, overwrite: bool = False) -> Path:
    """``trajectory.csv``, ``metrics.json`` and ``plot.png`` under ``directory``."""
    from upexdyn_mj.harness.plotting import plot_run  # matplotlib only when writing

    targets = [directory / name for name in OUTPUT_FILES]
    refuse_overwrite(targets, overwrite)
    directory.mkdir(parents=True, exist_ok=True)
    without = "_".join(outcome.metrics.get("opensim_without", []))
    header = "time_s," + ",".join(f"{c}_deg" for c in outcome.trajectory_deg)
    header += "".join(f",{c}_deg_without_{without}" for c in outcome.without_deg)
    table = np.column_stack([outcome.time_s, *outcome.trajectory_deg.values(), *outcome.without_deg.values()])
    np.savetxt(targets[0], table, delimiter=",", header=header, comments="", fmt="%.10g")
    targets[1].write_text(json.dumps(outcome.metrics, indent=2) + "\n")
    plot_run(outcome, targets[2])
    return directory
