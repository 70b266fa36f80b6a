"""A run's results folder: ``trajectory.csv``, ``metrics.json`` and ``plot.png``."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from upexdyn_mj.harness.outcome import OUTPUT_FILES, Outcome, refuse_overwrite
from upexdyn_mj.harness.plotting import plot_run

__all__ = ["write_outputs"]


def write_outputs(outcome: Outcome, directory: Path, *, overwrite: bool = False) -> Path:
    """``trajectory.csv``, ``metrics.json`` and ``plot.png`` under ``directory``."""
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
