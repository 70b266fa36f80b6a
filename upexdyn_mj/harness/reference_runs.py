"""The references a run is scored against: the published CompareResults, committed and live OpenSim 4.6 runs."""

from __future__ import annotations

import json
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from upexdyn_mj.config import project_root, references_dir
from upexdyn_mj.errors import OpenSimFailed, OpenSimUnavailable, SimulationFailed, UpexdynError
from upexdyn_mj.harness.experiments import Experiment, Family
from upexdyn_mj.harness.inputs import Start
from upexdyn_mj.harness.storage import read_storage, write_storage
from upexdyn_mj.runtime.model_info import ModelInfo

if TYPE_CHECKING:
    from upexdyn_mj.opensim_engine import OpenSimRun

__all__ = [
    "Trajectories",
    "reference_path",
    "failure_path",
    "recorded_failure",
    "reference_wall_s",
    "stored_run",
    "published_run",
    "kinematics_run",
    "opensim_forward",
    "live_opensim_run",
    "write_reference",
    "OPENSIM_ACCURACY",
]

OPENSIM_ACCURACY = 1e-5
"""RungeKuttaMerson accuracy of every OpenSim run: the release's ForwardTool setups"""

Trajectories = tuple[np.ndarray, dict[str, np.ndarray]]
"""(time_s, coordinate -> values in deg, or m for translations)"""


def reference_path(family: str, experiment: str, *, as_is: bool = False) -> Path:
    """The committed OpenSim 4.6 run; ``as_is``: with every force, where the experiment leaves some out."""
    return references_dir() / family / f"{experiment}{'_as_is' if as_is else ''}.sto"


def reference_wall_s(family: str, experiment: str) -> float | None:
    """OpenSim 4.6's wall time [s] for the committed run, as ``provenance.json`` beside it records it
    (None: no record, as for references made before provenance was kept)."""
    path = reference_path(family, experiment)
    book = path.parent / "provenance.json"
    if not book.exists():
        return None
    return json.loads(book.read_text()).get(path.name, {}).get("wall_s")


def failure_path(family: str, experiment: str, *, as_is: bool = False) -> Path:
    """Where ``make references`` records that OpenSim 4.6 failed on an experiment, or did not finish it."""
    return reference_path(family, experiment, as_is=as_is).with_suffix(".failed.txt")


def recorded_failure(family: str, experiment: str, *, as_is: bool = False) -> str | None:
    """The committed note that OpenSim 4.6 cannot run this experiment, if there is one."""
    path = failure_path(family, experiment, as_is=as_is)
    return f"no OpenSim 4.6 run, as recorded in {_shown(path)}: {path.read_text().strip()}" if path.exists() else None


def _shown(path: Path) -> Path:
    """``path`` from the project's top where it is inside it (messages and README tables, on any machine)."""
    return path.relative_to(project_root()) if path.is_relative_to(project_root()) else path


def with_recorded_failure(failure: SimulationFailed, family: str, experiment: str) -> SimulationFailed:
    """A run MuJoCo reset, with what ``make references`` recorded of OpenSim 4.6 on the same experiment where
    it failed too (the module 4 wrist: PL's fibre velocity at 1.50 s), so that the message, and the report's
    row built from it, say what is known."""
    path = failure_path(family, experiment)
    if not path.exists():
        return failure
    note = " ".join(path.read_text().split())  # one line, as every error upexdyn-run prints
    known = f"OpenSim 4.6 has no run of it either, as recorded in {_shown(path)}: {note}"
    return SimulationFailed(f"{failure}. {known}", f"{failure.summary}. {known}")


def stored_run(path: Path, free: Sequence[str]) -> Trajectories:
    table = read_storage(path)
    return table.time_s, {c: np.asarray(table.coordinate(c)) for c in free}


def published_run(
    family: Family,
    experiment: Experiment,
    info: ModelInfo,
    free: Sequence[str],
    *,
    release: str | None,
    tutorial33: str | None,
) -> Trajectories | None:
    """The release's CompareResults of a stock experiment, in degrees (None where the family has none)."""
    path = family.published_path(experiment.published, release=release, tutorial33=tutorial33)
    if path is None or not path.exists():
        return None
    table = read_storage(path)
    values = {}
    for c in free:
        column = table.coordinate(c)
        coupled_in_rad = info.coordinates[c].motion_type == "coupled" and not family.coupled_in_degrees
        values[c] = np.rad2deg(column) if coupled_in_rad else np.asarray(column)
    return table.time_s, values


def kinematics_run(path: Path, info: ModelInfo, free: Sequence[str]) -> Trajectories:
    """A kinematics file (module 7's ``ikfiltered.sto``) in degrees: rotational coordinates as the file's
    ``inDegrees`` says, coupled ones in radians in OpenSim 4 files (as :mod:`~upexdyn_mj.harness.states`)."""
    table = read_storage(path)
    values = {}
    for c in free:
        column = np.asarray(table.coordinate(c))
        motion = info.coordinates[c].motion_type
        in_degrees = bool(table.in_degrees) and motion == "rotational"
        values[c] = column if in_degrees or motion == "translational" else np.rad2deg(column)
    return table.time_s, values


def opensim_forward(
    model_path: Path,
    experiment: Experiment,
    free: Sequence[str],
    start: Start,
    duration_s: float,
    *,
    disable_forces: Sequence[str],
    what: str,
) -> OpenSimRun:
    """``experiment`` in OpenSim 4.6 from ``start``; an OpenSim exception becomes
    :class:`OpenSimFailed` naming ``what`` ran, so it reaches the user as one line."""
    from upexdyn_mj import interrupts, opensim_engine

    try:
        # OpenSim keeps the GIL through the whole integration: in a child process a signal still ends it
        return interrupts.in_child(
            opensim_engine.run_forward,
            model_path,
            free=free,
            pose=start.values,
            duration_s=duration_s,
            muscles=experiment.muscles,
            disable_forces=disable_forces,
            initial_activation=start.activation,
            accuracy=OPENSIM_ACCURACY,
            controls=start.controls.curves if start.controls is not None else None,
            start_s=start.time_s,
            speeds=start.speeds,
            activations=start.activations,
            fiber_lengths_m=start.fiber_lengths_m,
            equilibrate=start.equilibrate,
        )
    except UpexdynError:
        raise
    except Exception as exc:  # OpenSim's own exceptions are RuntimeErrors of its SWIG layer
        raise OpenSimFailed(f"OpenSim 4.6 failed on {what} with {model_path}: {exc}") from exc


def live_opensim_run(
    model_path: Path, experiment: Experiment, info: ModelInfo, free: Sequence[str], start: Start, duration_s: float
) -> tuple[Trajectories | None, str]:
    """The same experiment run now in OpenSim 4.6, and a note saying what it was.

    Without the ``opensim`` package there is no live reference and the note says
    why; an OpenSim failure is raised as :class:`OpenSimFailed`, never
    reported as a missing reference.
    """
    began = time.perf_counter()
    try:
        run = opensim_forward(
            model_path,
            experiment,
            free,
            start,
            duration_s,
            disable_forces=experiment.opensim_without,
            what=f"the reference run of {experiment.name}",
        )
    except OpenSimUnavailable as exc:
        return None, f"not run: {exc}"
    trajectories = {c: info.coordinates[c].to_degrees(run.coordinates[c]) for c in free}
    note = f"live OpenSim {run.opensim_version} run ({time.perf_counter() - began:.1f} s)"
    return (run.time_s, trajectories), note


def write_reference(
    time_s: np.ndarray,
    trajectory_deg: Mapping[str, np.ndarray],
    family: str,
    experiment: str,
    *,
    overwrite: bool,
    as_is: bool = False,
) -> Path:
    from upexdyn_mj.staging import staged_files

    path = reference_path(family, experiment, as_is=as_is)
    path.parent.mkdir(parents=True, exist_ok=True)
    with staged_files([path], overwrite=overwrite) as (partial,):  # a committed reference is never half a run
        write_storage(
            partial, time_s, dict(trajectory_deg), in_degrees=True, name=f"{experiment}_{family}", overwrite=True
        )
    return path
