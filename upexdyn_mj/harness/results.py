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
    from upexdyn_mj.harness.plot_process import PlotProcess

__all__ = ["write_outputs", "output_files", "RUN_FILES"]

RUN_FILES = OUTPUT_FILES + PICTURE_FILES + (VIDEO_FILE,)
"""every file a results folder can hold: an ``overwrite`` replaces each of them, so none of an earlier
set stays beside the new one"""


def output_files(directory: Path, *, pictures: bool = False, video: bool = False) -> list[Path]:
    """Every file :func:`write_outputs` writes into ``directory`` with these options."""
    names = OUTPUT_FILES + (PICTURE_FILES if pictures else ()) + ((VIDEO_FILE,) if video else ())
    return [directory / name for name in names]


def write_outputs(
    outcome: Outcome,
    directory: Path,
    *,
    overwrite: bool = False,
    painter: Painter | None = None,
    pictures: bool = True,
    video: bool = False,
    plotter: PlotProcess | None = None,
) -> Path:
    """``trajectory.csv``, ``metrics.json``, ``plot.png`` and ``states.sto`` under ``directory``; with a
    ``painter`` also ``start.png`` and ``end.png`` (the model at the run's first and last pose) unless
    ``pictures`` is False, and with ``video`` ``run.mp4`` (drawn by ``painter`` if given).

    ``states.sto`` holds the free coordinates' values and speeds and every muscle's activation and
    fibre length with OpenSim 4's state names, in rad and m (``inDegrees=no``), so OpenSim reads it
    as states (a ForwardTool ``states_file``, ``TimeSeriesTable``) and our ``--states`` takes a row.

    ``plotter``: ``plot.png`` is drawn there, in a process of its own, while the other files are written.

    The set is written beside ``directory`` and moved into place complete (:mod:`upexdyn_mj.staging`);
    ``overwrite`` replaces every file of an earlier set (:data:`RUN_FILES`), also those this one lacks.
    """
    with staged_folder(directory, RUN_FILES, overwrite=overwrite) as work:
        _write(outcome, work, painter if pictures else None, video, painter, plotter)
    return directory


def _write(
    outcome: Outcome,
    directory: Path,
    painter: Painter | None,
    video: bool,
    video_painter: Painter | None,
    plotter: PlotProcess | None,
) -> None:
    targets = output_files(directory)
    if plotter is not None:
        plotter.draw(outcome, targets[2])
    without = "_".join(outcome.metrics.get("opensim_without", []))
    header = "time_s," + ",".join(f"{c}_deg" for c in outcome.trajectory_deg)
    header += "".join(f",{c}_deg_without_{without}" for c in outcome.without_deg)
    table = np.column_stack([outcome.time_s, *outcome.trajectory_deg.values(), *outcome.without_deg.values()])
    np.savetxt(targets[0], table, delimiter=",", header=header, comments="", fmt="%.10g")
    targets[1].write_text(json.dumps(outcome.metrics, indent=2) + "\n")
    if plotter is None:
        plot_run(outcome, targets[2])
    write_storage(
        targets[3],
        outcome.time_s,
        outcome.states_columns,
        in_degrees=False,
        name=f"{outcome.metrics['experiment']}_states",
        overwrite=True,
    )
    if painter is not None and outcome.motion is not None:
        painter.stills(outcome.motion, directory)
    if video and outcome.motion is not None:
        from upexdyn_mj.harness.pictures import Painter

        (video_painter or Painter()).video(outcome.motion, directory)
    if plotter is not None:
        plotter.finish()  # the set is complete only with its figure
