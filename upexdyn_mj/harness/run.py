"""Run one benchmark experiment in MuJoCo (or OpenSim) and score it against every reference."""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path

import numpy as np

from converters.readers import is_simm
from upexdyn_mj.errors import InputError, SimulationFailed
from upexdyn_mj.harness import machine_load, reference_runs
from upexdyn_mj.harness.duration import check_duration
from upexdyn_mj.harness.inputs import Start, resolve_start
from upexdyn_mj.harness.models import fitted_spec, writer_spec
from upexdyn_mj.harness.outcome import Motion, Outcome
from upexdyn_mj.harness.provenance import provenance
from upexdyn_mj.harness.request import Request
from upexdyn_mj.harness.scoring import score
from upexdyn_mj.harness.states import read_states
from upexdyn_mj.harness.storage import read_storage
from upexdyn_mj.harness.subject import Subject, read_subject
from upexdyn_mj.runtime.model_info import describe

__all__ = ["Request", "Outcome", "run", "check_request", "MUSCLE_TIMESTEP_S"]

MUSCLE_TIMESTEP_S = 5e-4
KEEP_MOVING_SLIDES = True
"""runs keep the moving path points' slides even on OpenSim's paths: leaving them out moved schutte2014's module 2
wrist like for like from 0.0411 to 0.0575 deg RMSE (its first step's acceleration by 0.05 rad/s^2, not the slides'
armature, not the solver's tolerance; cause not found yet), past issue 20's 0.005 deg (ms41's runs moved <= 0.0006)"""
_RANGE_TOL = 1e-9  # rad or m: a value on the bound, written in degrees, may round past it


def _positive(name: str, value: float | None) -> None:
    if value is not None and not (math.isfinite(value) and value > 0):
        raise InputError(f"{name} must be a positive number of seconds, got {value}")


def _span_s(request: Request) -> tuple[float, float]:
    """(start, duration) of ``request`` [s]: the start as :func:`run` takes it (the given one, else a given
    states file's first row, else the experiment's), the given or the experiment's duration."""
    experiment = request.experiment
    duration = request.duration_s if request.duration_s is not None else experiment.duration_s
    if request.start_s is not None:
        return float(request.start_s), float(duration)
    if request.states_file is not None:
        rows = read_storage(request.states_file).time_s
        return (float(rows[0]) if len(rows) else experiment.start_s), float(duration)
    return float(experiment.start_s), float(duration)


def _check_span(request: Request, model: Subject) -> None:
    """The start, the states row there and the duration (:func:`upexdyn_mj.harness.duration.check_duration`)."""
    start_s, duration_s = _span_s(request)
    if request.states_file is not None:  # its row read now, so that a NaN in it is refused before any work
        read_states(request.states_file, at_s=start_s, coordinates=list(model.coordinates))
    if request.start_s is not None and not (math.isfinite(request.start_s) and request.start_s >= 0):
        raise InputError(f"--start must be a time >= 0 s, got {request.start_s}")
    given = (
        f"--duration {duration_s:g}"
        if request.duration_s is not None
        else f"{request.experiment.source}: duration_s = {duration_s:g}"
    )
    check_duration(
        start_s,
        duration_s,
        given=given,
        controls=request.input_path("controls"),
        step_s=request.timestep_s or request.experiment.timestep_s,
        mujoco=request.engine == "mujoco",
        long=request.long,
    )


def check_request(request: Request, model: Subject) -> None:
    """Every option of ``request`` valid for ``model``, before any work; :class:`InputError` names the first bad one.

    ``--set`` values must lie within the coordinate's range (OpenSim refuses a
    pose outside it); values are in the coordinate's display unit (deg for
    rotational coordinates).
    """
    _positive("--duration", request.duration_s)
    for option, path in (
        ("--controls", request.controls_file),
        ("--states", request.states_file),
        ("--msl", request.muscle_file),
    ):
        if path is not None and not Path(path).is_file():
            raise InputError(f"{option} {path}: no such file")
    if request.muscle_file is not None and not is_simm(model.path):
        raise InputError(
            f"--msl {request.muscle_file}: a muscle file goes with a SIMM joint file (.jnt), not {model.path.name}"
        )
    _positive("--timestep", request.timestep_s)
    _check_span(request, model)
    if request.engine not in ("mujoco", "opensim"):
        raise InputError(f"unknown engine {request.engine!r}; choose mujoco or opensim")
    if model.osim is not None and model.osim.total_mass_kg == 0.0:
        raise InputError(
            f"{model.path.name}: every body has mass 0 (a kinematic model, for motion capture or "
            "scaling): it has no forward dynamics to simulate"
        )
    if request.engine == "opensim" and request.timestep_s is not None:
        raise InputError(
            f"--timestep {request.timestep_s:g}: sets MuJoCo's RK4 step; --engine opensim integrates "
            f"with OpenSim's own error-controlled RungeKuttaMerson (accuracy "
            f"{reference_runs.OPENSIM_ACCURACY:g}), which takes no fixed step"
        )
    if request.engine == "opensim" and is_simm(model.path):
        raise InputError(f"--engine opensim cannot run a SIMM model ({model.path.name}): OpenSim reads no .jnt")
    if request.engine == "opensim" and model.is_mjcf:
        raise InputError(
            f"--engine opensim runs the .osim file, not an MJCF ({model.path.name}); "
            "give the .osim it was converted from"
        )
    where = model.path.name
    independent = model.independent
    free = request.free if request.free is not None else request.experiment.free
    display = {**request.experiment.pose, **request.set_values}
    for name in list(free) + list(display):
        if name not in independent:
            raise InputError(f"{where}: {name!r} is not an independent coordinate; choose from {sorted(independent)}")
    for name, value in request.set_values.items():
        coordinate = model.coordinates[name]
        rotational = coordinate.motion_type == "rotational"
        internal = math.radians(value) if rotational else value
        lo, hi = coordinate.range
        if not math.isfinite(value) or not lo - _RANGE_TOL <= internal <= hi + _RANGE_TOL:
            unit = "deg" if rotational else ("m" if coordinate.motion_type == "translational" else "rad")
            shown = (math.degrees(lo), math.degrees(hi)) if rotational else (lo, hi)
            raise InputError(
                f"--set {name}={value:g}: outside the range of {name} in {where}, "
                f"[{shown[0]:.6g}, {shown[1]:.6g}] {unit}"
            )


def run(
    request: Request,
    announce: Callable[[str], None] | None = None,
    model: Subject | None = None,
    meanwhile: Callable[[], None] | None = None,
) -> Outcome:
    """Run ``request`` and score it; ``announce`` hears about slow first-time work (path fitting).

    ``model``: the request's model as read already (:func:`check_request` is run on it again).
    ``meanwhile``: work to do while MuJoCo's simulations run in their threads (e.g. an import).
    """
    model_path = request.model_path()
    model = model or read_subject(model_path, msl=request.muscle_file)
    check_request(request, model)
    if request.engine == "mujoco":  # the compiled callbacks load in a thread while the model is made
        from upexdyn_mj.harness.mujoco_engine import start_loading_callbacks

        start_loading_callbacks(muscles=request.experiment.muscles != "none")
    made = provenance()  # now: its date is the run's
    experiment = request.experiment
    muscles = experiment.muscles
    if model.spec is not None:
        spec = model.spec.copy()  # a converted MJCF runs as it is: its paths were fitted, or not, when converted
    elif muscles != "none" and request.engine == "mujoco" and request.paths == "mujoco":
        spec = fitted_spec(model_path, request.cache, announce, msl=request.muscle_file)
    else:
        # OpenSim runs need only the coordinate map, and the path engine OpenSim's own paths: the writer
        # alone gives both (its tendons, unfitted, are drawn and decide which muscles span a free joint)
        spec = writer_spec(model.osim)
    info = describe(spec)
    free = request.free if request.free is not None else experiment.free
    duration = request.duration_s if request.duration_s is not None else experiment.duration_s
    start = resolve_start(
        experiment=experiment,
        muscles=model.muscles,
        info=info,
        free=free,
        set_values=request.set_values,
        controls_path=request.input_path("controls"),
        states_path=request.input_path("states"),
        start_s=request.start_s
        if request.start_s is not None
        else None
        if request.states_file is not None
        else experiment.start_s,
        duration_s=duration,
    )
    without_coords = None
    if request.engine == "mujoco":
        # muscle runs: RK4 at 0.5 ms unless the experiment says (each step chosen by its figures: experiments/)
        timestep = request.timestep_s or experiment.timestep_s or (MUSCLE_TIMESTEP_S if muscles != "none" else None)
        # imported here, not at the top: an input error found above should not wait for MuJoCo's engine
        from upexdyn_mj.harness.mujoco_engine import prepare, simulate_all, without_actuators
        from upexdyn_mj.harness.step_limit import check_step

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
            result, *like = simulate_all(runs, duration, muscles, start.activation, meanwhile, start)
        except SimulationFailed as failure:
            if request.stock:
                raise reference_runs.with_recorded_failure(
                    failure, request.family.name, request.experiment.name
                ) from None
            raise
        load = result.load
        time_s, coords, wall = result.time_s, result.coordinates, result.wall_s
        speeds, muscle_states = result.speeds, result.muscle_states
        engine_detail = {
            "timestep_s": result.timestep_s,
            "integrator": result.integrator,
            "paths": paths,
            **({"path_evaluation": result.path_evaluation} if result.path_evaluation else {}),
        }
        if notes := [n for r in (result, *like) for n in r.notes]:
            engine_detail["engine_notes"] = notes
        if like:
            without_coords = like[0].coordinates
            engine_detail["like_for_like_wall_s"] = like[0].wall_s
            if like[0].path_evaluation:
                engine_detail["like_for_like_path_evaluation"] = like[0].path_evaluation
        elif experiment.opensim_without and muscles != "none":
            without_coords = coords  # every muscle left out is idle here
    else:
        without = () if request.as_is else experiment.opensim_without
        began = machine_load.sample()  # OpenSim times its integration alone: the interval holds it
        os_run = reference_runs.opensim_forward(
            model_path, experiment, free, start, duration, disable_forces=without, what=experiment.name
        )
        load = machine_load.MachineLoad.between(began, machine_load.sample())
        time_s, coords, wall = os_run.time_s, {c: os_run.coordinates[c] for c in free}, os_run.wall_s
        speeds, muscle_states = {c: os_run.speeds[c] for c in free}, os_run.muscle_states
        engine_detail = {
            "opensim_version": os_run.opensim_version,
            "integrator": "RungeKuttaMerson",
            "accuracy": reference_runs.OPENSIM_ACCURACY,
            "forces_off": list(without),
        }
    trajectory = {c: info.coordinates[c].to_degrees(coords[c]) for c in free}
    sources, opensim_note = _references(request, info, model_path, free, start, duration)
    metrics = {
        "experiment": experiment.name,
        "family": request.family.name,
        "engine": request.engine,
        "model": str(model_path),
        "stock": request.stock,
        "coordinates": list(free),
        "pose": {**experiment.pose, **request.set_values},
        "start_s": start.time_s,
        "sim_time_s": duration,
        "wall_s": wall,
        "machine_load": load.as_dict() if load else None,
        **engine_detail,
        "muscles": muscles,
        "inputs": start.notes,
        "opensim_reference": opensim_note,
        "opensim_without": list(experiment.opensim_without),
        "scores": {},
        "opensim_scores": {},
        "provenance": made.as_dict(),
    }
    without_deg = {c: info.coordinates[c].to_degrees(without_coords[c]) for c in free} if without_coords else {}
    references = {}
    for c in free:
        entry = {}
        for key, ref in sources:
            if ref is None or c not in ref[1]:
                entry[key] = None
                continue
            ours = without_deg[c] if key == "opensim" and without_deg else trajectory[c]
            entry[key] = score(time_s, ours, ref[0], ref[1][c]).as_dict()
        metrics["scores"][c] = entry
        metrics["opensim_scores"][c] = _opensim_scores(dict(sources), c)
        references[c] = {k: (r[0], r[1][c]) if r is not None and c in r[1] else None for k, r in sources}
    columns = _states_columns(model, free, coords, speeds, muscle_states)
    motion = Motion(
        Path(model_path),
        dict(start.values),
        np.asarray(time_s),
        {c: np.asarray(coords[c]) for c in free},
        request.muscle_file,
    )
    return Outcome(metrics, time_s, trajectory, references, without_deg, columns, motion)


def _step_given(request: Request, experiment_model) -> str:  # type: ignore[no-untyped-def]
    """Where a run's step came from, for a message: the option, the experiment's file or the default."""
    if request.timestep_s is not None:
        return f"--timestep {request.timestep_s:g}"
    if request.experiment.timestep_s is not None:
        return f"{request.experiment.source}: timestep_s = {request.experiment.timestep_s:g}"
    return f"the default step, {experiment_model.model.opt.timestep:g} s"


def _paths(request: Request, spec) -> str:  # type: ignore[no-untyped-def]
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


def _opensim_scores(sources: Mapping, coordinate: str) -> dict:  # type: ignore[type-arg]
    """OpenSim 4.6 (like for like, and as is) against the published and tracked kinematics: the figure
    MuJoCo's own scores stand beside."""
    out = {}
    for ours in ("opensim", "opensim_as_is"):
        for theirs in ("published", "tracked"):
            a, b = sources.get(ours), sources.get(theirs)
            if a is None or b is None or coordinate not in a[1] or coordinate not in b[1]:
                continue
            out[f"{ours}_vs_{theirs}"] = score(a[0], a[1][coordinate], b[0], b[1][coordinate]).as_dict()
    return out


def _states_columns(
    model: Subject,
    free: Sequence[str],
    values: Mapping[str, np.ndarray],
    speeds: Mapping[str, np.ndarray],
    muscle_states: Mapping[str, np.ndarray],
) -> dict[str, np.ndarray]:
    """The run as OpenSim 4 names its states: ``/jointset/<joint>/<coordinate>/value`` and ``speed``
    (rad, m), ``/forceset/<muscle>/activation`` and ``fiber_length`` (m); for an MJCF, which keeps
    no joint names, OpenSim 3's ``<coordinate>``, ``<coordinate>_u`` and ``<muscle>.activation``."""
    columns = {}
    for c in free:
        joint = model.coordinates[c].joint
        columns[f"/jointset/{joint}/{c}/value" if joint else c] = np.asarray(values[c])
        if c in speeds:
            columns[f"/jointset/{joint}/{c}/speed" if joint else f"{c}_u"] = np.asarray(speeds[c])
    for name, column in muscle_states.items():
        muscle, _, state = name.partition("/")
        columns[f"/forceset/{name}" if not model.is_mjcf else f"{muscle}.{state}"] = np.asarray(column)
    return columns


def _references(
    request: Request,
    info,
    model_path: Path,
    free: Sequence[str],  # type: ignore[no-untyped-def]
    start: Start,
    duration: float,
) -> tuple[list, str]:
    """(name, trajectories or None) per reference, and a note on where the OpenSim one came from."""
    experiment = request.experiment
    published = None
    if request.model_file is None and set(free) == set(experiment.free) and not request.set_values:
        # the published results are for the stock experiment only
        published = reference_runs.published_run(
            request.family, experiment, info, free, release=request.release, tutorial33=request.tutorial33
        )
    stored = reference_runs.reference_path(request.family.name, experiment.name)
    failure = reference_runs.recorded_failure(request.family.name, experiment.name) if request.stock else None
    if request.stock and stored.exists():
        opensim_ref, note = reference_runs.stored_run(stored, free), f"committed {stored}"
    elif failure is not None:
        opensim_ref, note = None, f"not run: {failure}"
    elif request.engine == "opensim":
        opensim_ref, note = None, "engine is opensim"
    elif is_simm(model_path):
        opensim_ref, note = None, "not run: a SIMM model has no OpenSim counterpart (OpenSim reads no .jnt)"
    elif Path(model_path).suffix.lower() != ".osim":
        opensim_ref, note = (
            None,
            (
                "not run: OpenSim reads the .osim, not this MJCF; run the .osim it was converted "
                "from with --engine opensim and compare the two with upexdyn-run compare"
            ),
        )
    elif not request.compare:
        opensim_ref, note = None, "not run: add --compare to run the same in OpenSim 4.6 and score against it"
    else:
        opensim_ref, note = reference_runs.live_opensim_run(model_path, experiment, info, free, start, duration)
    sources = [("published", published), ("opensim", opensim_ref)]
    tracked = request.input_path("tracked")
    if tracked is not None:
        sources.insert(1, ("tracked", reference_runs.kinematics_run(tracked, info, free)))
    if experiment.opensim_without:
        as_is_path = reference_runs.reference_path(request.family.name, experiment.name, as_is=True)
        as_is = reference_runs.stored_run(as_is_path, free) if request.stock and as_is_path.exists() else None
        sources.append(("opensim_as_is", as_is))
        note += (
            f"; without {', '.join(experiment.opensim_without)}: {experiment.opensim_without_why} "
            f"As is: {f'committed {as_is_path}' if as_is else 'not run (stock runs only; make references)'}"
        )
    return sources, note
