"""One engine's simulation of a request, MuJoCo's or OpenSim 4.6's, as plain data (:class:`EngineRun`).

:func:`upexdyn_mj.harness.run.run` picks the engine, hands it the model and the start, and scores what comes back.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from upexdyn_mj.errors import InputError, SimulationFailed
from upexdyn_mj.harness import machine_load, reference_runs
from upexdyn_mj.harness.inputs import Start
from upexdyn_mj.harness.request import Request

if TYPE_CHECKING:  # MuJoCo comes with the simulation, after the request's inputs were checked
    import mujoco

__all__ = ["EngineRun", "in_mujoco", "in_opensim", "MUSCLE_TIMESTEP_S", "KEEP_MOVING_SLIDES"]

MUSCLE_TIMESTEP_S = 5e-4
KEEP_MOVING_SLIDES = True
"""runs keep the moving path points' slides even on OpenSim's paths: leaving them out moved schutte2014's module 2
wrist like for like from 0.0411 to 0.0575 deg RMSE (its first step's acceleration by 0.05 rad/s^2, not the slides'
armature, not the solver's tolerance; cause not found yet), past issue 20's 0.005 deg (ms41's runs moved <= 0.0006)"""


@dataclass
class EngineRun:
    """What one engine's simulation gave: the free coordinates over time, in their internal units (rad or m)."""

    time_s: np.ndarray
    coordinates: dict[str, np.ndarray]
    speeds: dict[str, np.ndarray]
    """rad/s or m/s"""
    muscle_states: dict[str, np.ndarray]
    """``<muscle>/activation`` and ``<muscle>/fiber_length`` [m]"""
    wall_s: float
    load: machine_load.MachineLoad | None
    detail: dict = field(default_factory=dict)
    """the engine's own entries of ``metrics.json``: its step, integrator and paths (MuJoCo), or its version,
    integrator, accuracy and the forces it ran without (OpenSim), in that file's keys"""
    without: dict[str, np.ndarray] | None = None
    """the coordinates without the experiment's ``opensim_without`` muscles (MuJoCo's like for like), if run"""


def in_mujoco(
    request: Request,
    spec: mujoco.MjSpec,
    free: list[str],
    start: Start,
    duration_s: float,
    meanwhile: Callable[[], None] | None,
) -> EngineRun:
    """``request`` simulated in MuJoCo from ``start`` for ``duration_s``, once more without the experiment's
    ``opensim_without`` muscles where they act on the motion (like for like with the OpenSim reference)."""
    # imported here: an input error found before should not wait for MuJoCo's engine
    from upexdyn_mj.harness.mujoco_engine import prepare, simulate_all, without_actuators
    from upexdyn_mj.harness.step_limit import check_step

    experiment, muscles = request.experiment, request.experiment.muscles
    # muscle runs: RK4 at 0.5 ms unless the experiment says (each step chosen by its figures: experiments/)
    timestep = request.timestep_s or experiment.timestep_s or (MUSCLE_TIMESTEP_S if muscles != "none" else None)
    paths = _paths(request, spec)
    experiment_model = prepare(
        spec,
        free=free,
        values=start.values,
        timestep_s=timestep,
        integrator=request.integrator,
        moving_slides=KEEP_MOVING_SLIDES or (muscles != "none" and paths == "mujoco"),
    )
    check_step(experiment_model, muscles=muscles != "none", given=_step_given(request, experiment_model))
    experiment_model.paths = paths
    experiment_model.path_evaluation = request.path_evaluation
    runs = [experiment_model]
    active = [m for m in experiment.opensim_without if m not in experiment_model.idle_muscles]
    if active and muscles != "none":
        # like for like with the OpenSim comparison run: the same muscles left out of MuJoCo too (where
        # they are idle, spanning no free coordinate, the run is the same and is not made twice)
        runs.append(without_actuators(experiment_model, experiment.opensim_without))
    try:
        result, *like = simulate_all(runs, duration_s, muscles, start.activation, meanwhile, start)
    except SimulationFailed as failure:
        if request.stock:
            raise reference_runs.with_recorded_failure(failure, request.family.name, experiment.name) from None
        raise
    detail = {
        "timestep_s": result.timestep_s,
        "integrator": result.integrator,
        "paths": paths,
        **({"path_evaluation": result.path_evaluation} if result.path_evaluation else {}),
    }
    if notes := [n for r in (result, *like) for n in r.notes]:
        detail["engine_notes"] = notes
    without = None
    if like:
        without = like[0].coordinates
        detail["like_for_like_wall_s"] = like[0].wall_s
        if like[0].path_evaluation:
            detail["like_for_like_path_evaluation"] = like[0].path_evaluation
    elif experiment.opensim_without and muscles != "none":
        without = result.coordinates  # every muscle left out is idle here
    return EngineRun(
        result.time_s,
        result.coordinates,
        result.speeds,
        result.muscle_states,
        result.wall_s,
        result.load,
        detail,
        without,
    )


def in_opensim(request: Request, model_path: Path, free: list[str], start: Start, duration_s: float) -> EngineRun:
    """``request`` simulated in OpenSim 4.6 (as is with ``request.as_is``, else without the experiment's
    ``opensim_without`` forces), timed over its integration alone."""
    experiment = request.experiment
    without = () if request.as_is else experiment.opensim_without
    began = machine_load.sample()
    run = reference_runs.opensim_forward(
        model_path, experiment, free, start, duration_s, disable_forces=without, what=experiment.name
    )
    load = machine_load.MachineLoad.between(began, machine_load.sample())
    detail = {
        "opensim_version": run.opensim_version,
        "integrator": "RungeKuttaMerson",
        "accuracy": reference_runs.OPENSIM_ACCURACY,
        "forces_off": list(without),
    }
    return EngineRun(
        run.time_s,
        {c: run.coordinates[c] for c in free},
        {c: run.speeds[c] for c in free},
        run.muscle_states,
        run.wall_s,
        load,
        detail,
    )


def _step_given(request: Request, experiment_model) -> str:  # type: ignore[no-untyped-def]
    """Where a run's step came from, for a message: the option, the experiment's file or the default."""
    if request.timestep_s is not None:
        return f"--timestep {request.timestep_s:g}"
    if request.experiment.timestep_s is not None:
        return f"{request.experiment.source}: timestep_s = {request.experiment.timestep_s:g}"
    return f"the default step, {experiment_model.model.opt.timestep:g} s"


def _paths(request: Request, spec: mujoco.MjSpec) -> str:
    from upexdyn_mj.runtime.install import PATHS, default_paths
    from upexdyn_mj.runtime.opensim_paths.tables import has_opensim_paths

    if request.paths is None:
        try:
            return default_paths(spec)
        except ValueError as error:
            raise InputError(f"{request.model_path()}: {error}") from None
    if request.paths not in PATHS:
        raise InputError(f"--paths must be one of {', '.join(PATHS)}, got {request.paths!r}")
    if request.paths == "opensim" and not has_opensim_paths(spec):
        raise InputError(
            f"{request.model_path()}: this conversion holds no OpenSim paths (converted before they "
            "were stored); convert it again, or run with --paths mujoco"
        )
    return request.paths
