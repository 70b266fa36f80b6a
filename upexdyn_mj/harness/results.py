"""A run's results folder: ``trajectory.csv``, ``metrics.json``, ``plot.png`` and ``states.sto``."""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from upexdyn_mj.harness.outcome import OUTPUT_FILES, PICTURE_FILES, VIDEO_FILE, Outcome
from upexdyn_mj.harness.plotting import plot_run
from upexdyn_mj.harness.storage import write_storage
from upexdyn_mj.staging import staged_folder

if TYPE_CHECKING:
    from upexdyn_mj.harness.pictures import Painter

__all__ = ["write_outputs", "output_files", "RUN_FILES"]

RUN_FILES = OUTPUT_FILES + PICTURE_FILES + (VIDEO_FILE,)
"""every file a results folder can hold: an ``overwrite`` replaces each of them, so none of an earlier
set stays beside the new one"""


def output_files(directory: Path, *, pictures: bool = False, video: bool = False) -> list[Path]:
    """Every file :func:`write_outputs` writes into ``directory`` with these options."""
    names = OUTPUT_FILES + (PICTURE_FILES if pictures else ()) + ((VIDEO_FILE,) if video else ())
    return [directory / name for name in names]


def write_outputs(outcome: Outcome, directory: Path, *, overwrite: bool = False, painter: Painter | None = None,
                  video: bool = False) -> Path:
    """``trajectory.csv``, ``metrics.json``, ``plot.png`` and ``states.sto`` under ``directory``; with a
    ``painter`` also ``start.png`` and ``end.png`` (the model at the run's first and last pose), and with
    ``video`` ``run.mp4``.

    ``states.sto`` holds the free coordinates' values and speeds and every muscle's activation and
    fibre length with OpenSim 4's state names, in rad and m (``inDegrees=no``), so OpenSim reads it
    as states (a ForwardTool ``states_file``, ``TimeSeriesTable``) and our ``--states`` takes a row.

    The set is written beside ``directory`` and moved into place complete (:mod:`upexdyn_mj.staging`);
    ``overwrite`` replaces every file of an earlier set (:data:`RUN_FILES`), also those this one lacks.
    """
    with staged_folder(directory, RUN_FILES, overwrite=overwrite) as work:
        _write(outcome, work, painter, video)
    return directory


def _write(outcome: Outcome, directory: Path, painter: Painter | None, video: bool) -> None:
    targets = output_files(directory)
    without = "_".join(outcome.metrics.get("opensim_without", []))
    header = "time_s," + ",".join(f"{c}_deg" for c in outcome.trajectory_deg)
    header += "".join(f",{c}_deg_without_{without}" for c in outcome.without_deg)
    table = np.column_stack([outcome.time_s, *outcome.trajectory_deg.values(), *outcome.without_deg.values()])
    np.savetxt(targets[0], table, delimiter=",", header=header, comments="", fmt="%.10g")
    targets[1].write_text(json.dumps(outcome.metrics, indent=2) + "\n")
    plot_run(outcome, targets[2])
    write_storage(targets[3], outcome.time_s, outcome.states_columns, in_degrees=False,
                  name=f"{outcome.metrics['experiment']}_states", overwrite=True)
    if painter is not None and outcome.motion is not None:
        painter.stills(outcome.motion, directory)
    if video and outcome.motion is not None:
        from upexdyn_mj.harness.pictures import Painter

        (painter or Painter()).video(outcome.motion, directory)
