"""Run one benchmark experiment in MuJoCo (or OpenSim) and score it against every reference."""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path

import numpy as np

from converters.readers import is_simm
from upexdyn_mj.errors import InputError
from upexdyn_mj.harness import reference_runs
from upexdyn_mj.harness.duration import check_duration
from upexdyn_mj.harness.engine_runs import KEEP_MOVING_SLIDES, MUSCLE_TIMESTEP_S, EngineRun, in_mujoco, in_opensim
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

__all__ = ["Request", "Outcome", "run", "check_request", "MUSCLE_TIMESTEP_S", "KEEP_MOVING_SLIDES"]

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
    spec = _spec(request, model, announce)
    info = describe(spec)
    free = list(request.free if request.free is not None else request.experiment.free)
    duration = request.duration_s if request.duration_s is not None else request.experiment.duration_s
    start = _start(request, model, info, free, duration)
    if request.engine == "mujoco":
        simulated = in_mujoco(request, spec, free, start, duration, meanwhile)
    else:
        simulated = in_opensim(request, model_path, free, start, duration)
    trajectory = {c: info.coordinates[c].to_degrees(simulated.coordinates[c]) for c in free}
    without = simulated.without
    without_deg = {c: info.coordinates[c].to_degrees(without[c]) for c in free} if without else {}
    sources, opensim_note = _references(request, info, model_path, free, start, duration)
    metrics = _metrics(request, model_path, free, start, duration, simulated, opensim_note, made.as_dict())
    references = {}
    for c in free:
        metrics["scores"][c] = _scores(simulated.time_s, trajectory[c], without_deg.get(c), sources, c)
        metrics["opensim_scores"][c] = _opensim_scores(dict(sources), c)
        references[c] = {k: (r[0], r[1][c]) if r is not None and c in r[1] else None for k, r in sources}
    columns = _states_columns(model, free, simulated.coordinates, simulated.speeds, simulated.muscle_states)
    coordinates = {c: np.asarray(simulated.coordinates[c]) for c in free}
    motion = Motion(
        Path(model_path), dict(start.values), np.asarray(simulated.time_s), coordinates, request.muscle_file
    )
    return Outcome(metrics, simulated.time_s, trajectory, references, without_deg, columns, motion)


def _spec(request: Request, model: Subject, announce: Callable[[str], None] | None):  # type: ignore[no-untyped-def]
    """The MjSpec a run starts from: a converted MJCF as it is, the fitted conversion for MuJoCo's tendons, else
    the writer's (OpenSim runs need only its coordinate map, the path engine OpenSim's own paths; its unfitted
    tendons are drawn and decide which muscles span a free joint)."""
    if model.spec is not None:
        return model.spec.copy()
    if request.experiment.muscles != "none" and request.engine == "mujoco" and request.paths == "mujoco":
        return fitted_spec(request.model_path(), request.cache, announce, msl=request.muscle_file)
    return writer_spec(model.osim)


def _start(request: Request, model: Subject, info, free: list[str], duration_s: float) -> Start:  # type: ignore[no-untyped-def]
    """The run's initial state: pose, states file, activation (:func:`~upexdyn_mj.harness.inputs.resolve_start`)."""
    experiment = request.experiment
    if request.start_s is not None:
        start_s = request.start_s
    else:
        start_s = None if request.states_file is not None else experiment.start_s
    return resolve_start(
        experiment=experiment,
        muscles=model.muscles,
        info=info,
        free=free,
        set_values=request.set_values,
        controls_path=request.input_path("controls"),
        states_path=request.input_path("states"),
        start_s=start_s,
        duration_s=duration_s,
    )


def _metrics(
    request: Request,
    model_path: Path,
    free: list[str],
    start: Start,
    duration_s: float,
    simulated: EngineRun,
    opensim_note: str,
    made: dict,
) -> dict:
    """``metrics.json`` of a run, its scores still to fill in (keys in the file's order)."""
    experiment = request.experiment
    return {
        "experiment": experiment.name,
        "family": request.family.name,
        "engine": request.engine,
        "model": str(model_path),
        "stock": request.stock,
        "coordinates": list(free),
        "pose": {**experiment.pose, **request.set_values},
        "start_s": start.time_s,
        "sim_time_s": duration_s,
        "wall_s": simulated.wall_s,
        "machine_load": simulated.load.as_dict() if simulated.load else None,
        **simulated.detail,
        "muscles": experiment.muscles,
        "inputs": start.notes,
        "opensim_reference": opensim_note,
        "opensim_without": list(experiment.opensim_without),
        "scores": {},
        "opensim_scores": {},
        "provenance": made,
    }


def _scores(time_s, trajectory_deg, without_deg, sources: list, coordinate: str) -> dict:  # type: ignore[no-untyped-def]
    """MuJoCo's score of ``coordinate`` against each reference; against ``opensim``, like for like (without the
    experiment's ``opensim_without`` muscles) where that run was made."""
    entry: dict = {}
    for key, ref in sources:
        if ref is None or coordinate not in ref[1]:
            entry[key] = None
            continue
        ours = without_deg if key == "opensim" and without_deg is not None else trajectory_deg
        entry[key] = score(time_s, ours, ref[0], ref[1][coordinate]).as_dict()
    return entry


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
