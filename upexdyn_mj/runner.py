"""Run one benchmark experiment in MuJoCo (or OpenSim) and score it against both references."""

from __future__ import annotations

import hashlib
import json
import time
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np

from converters.mjcf import write_mjcf
from converters.osim import read_osim
from upexdyn_mj import opensim_runner
from upexdyn_mj.converted import CoordinateInfo, describe
from upexdyn_mj.experiment import Experiment, Family
from upexdyn_mj.mjcf_file import save_mjcf
from upexdyn_mj.path_conversion import convert_with_reference
from upexdyn_mj.scoring import score
from upexdyn_mj.simulation import prepare, simulate
from upexdyn_mj.storage import read_storage, write_storage

__all__ = ["Request", "Outcome", "run", "reference_path", "to_internal", "to_degrees"]

REFERENCES = Path(__file__).resolve().parent.parent / "reference_results" / "opensim46"
MUSCLE_TIMESTEP_S = 5e-4


@dataclass(frozen=True)
class Request:
    """An experiment as the user asked for it; overrides make it non-stock."""

    experiment: Experiment
    family: Family
    engine: str = "mujoco"
    set_values: dict[str, float] = field(default_factory=dict)
    """display units: deg for rotational coordinates, else rad or m"""
    free: tuple[str, ...] | None = None
    duration_s: float | None = None
    model_file: Path | None = None
    release: str | None = None
    tutorial33: str | None = None
    timestep_s: float | None = None
    as_is: bool = False
    """engine opensim: keep the forces the experiment's [opensim_reference] leaves out"""

    @property
    def stock(self) -> bool:
        return not self.set_values and self.free is None and self.duration_s is None and self.model_file is None

    @property
    def label(self) -> str:
        suffix = "" if self.engine == "mujoco" else f"_{self.engine}"
        return f"{self.experiment.name}_{self.family.name}{suffix}"

    def model_path(self) -> Path:
        if self.model_file is not None:
            return self.model_file
        return self.family.model_path(self.experiment.model, release=self.release, tutorial33=self.tutorial33)


@dataclass
class Outcome:
    metrics: dict
    time_s: np.ndarray
    trajectory_deg: dict[str, np.ndarray]
    references: dict[str, tuple[np.ndarray, np.ndarray] | None]
    """name -> (time_s, values_deg) per free coordinate"""
    without_deg: dict[str, np.ndarray] = field(default_factory=dict)
    """MuJoCo without the experiment's ``opensim_without`` muscles (scored against "opensim"), if run"""


def to_internal(info: CoordinateInfo, value: float) -> float:
    return float(np.deg2rad(value)) if info.motion_type == "rotational" else value


def to_degrees(info: CoordinateInfo, values: np.ndarray) -> np.ndarray:
    """Angles in degrees (rotational and coupled coordinates alike); translations stay in m."""
    return np.rad2deg(values) if info.motion_type != "translational" else np.asarray(values)


def reference_path(family: str, experiment: str, *, as_is: bool = False) -> Path:
    """The committed OpenSim 4.6 run; ``as_is``: with every force, where the experiment leaves some out."""
    return REFERENCES / family / f"{experiment}{'_as_is' if as_is else ''}.sto"


CONVERSIONS = Path(__file__).resolve().parent.parent / "results" / "cache" / "mjcf"


def converted_with_paths(model_path: Path, cache: Path = CONVERSIONS) -> mujoco.MjSpec:
    """The model converted with its paths fitted against OpenSim 4.6, cached by the file's sha256.

    Muscle runs need the fitted paths: the writer's own stand-ins can jump in
    length where OpenSim's paths do not (PECM1 and PECM2 reached 10^5 N at
    such a jump), and a stiff tendon turns a jump into a force spike.
    """
    digest = hashlib.sha256(Path(model_path).read_bytes()).hexdigest()[:32]
    path = cache / f"{Path(model_path).stem}_{digest}.xml"
    if not path.exists():
        conversion, _ = convert_with_reference(Path(model_path), cache_dir=cache.parent / "opensim_paths")
        save_mjcf(conversion.spec, path)
    return mujoco.MjSpec.from_file(str(path))


def run(request: Request) -> Outcome:
    model_path = request.model_path()
    experiment_muscles = request.experiment.muscles
    spec = converted_with_paths(model_path) if experiment_muscles != "none" else write_mjcf(read_osim(model_path)).spec
    info = describe(spec)
    experiment = request.experiment
    free = request.free if request.free is not None else experiment.free
    duration = request.duration_s if request.duration_s is not None else experiment.duration_s
    display = {**experiment.pose, **request.set_values}
    _check_coordinates(info, free, display, model_path)
    values = {name: to_internal(info.coordinates[name], v) for name, v in display.items()}
    muscles = experiment.muscles
    without_coords = None
    if request.engine == "mujoco":
        # muscle runs: RK4 at 0.5 ms unless the experiment says (elbow and wrist: 1 ms); at 1 ms the ms41
        # shoulder drifts 0.13 deg after a bounce on its restraint
        timestep = request.timestep_s or experiment.timestep_s or (MUSCLE_TIMESTEP_S if muscles != "none" else None)
        ex = prepare(spec, free=free, values=values, timestep_s=timestep)
        result = simulate(ex, duration_s=duration, muscles=muscles, activation=experiment.initial_activation)
        time_s, coords, wall = result.time_s, result.coordinates, result.wall_s
        engine_detail = {"timestep_s": result.timestep_s, "integrator": result.integrator}
        if experiment.opensim_without and muscles != "none":
            # like for like with the OpenSim comparison run: the same muscles left out of MuJoCo too
            like = simulate(prepare(_without_actuators(spec, experiment.opensim_without), free=free, values=values,
                                    timestep_s=timestep), duration_s=duration, muscles=muscles,
                            activation=experiment.initial_activation)
            without_coords = like.coordinates
            engine_detail["like_for_like_wall_s"] = like.wall_s
    elif request.engine == "opensim":
        without = () if request.as_is else experiment.opensim_without
        os_run = opensim_runner.run_forward(model_path, free=free, pose=values, duration_s=duration, muscles=muscles,
                                            disable_forces=without, initial_activation=experiment.initial_activation)
        time_s, coords, wall = os_run.time_s, {c: os_run.coordinates[c] for c in free}, os_run.wall_s
        engine_detail = {"opensim_version": os_run.opensim_version, "accuracy": 1e-5, "forces_off": list(without)}
    else:
        raise ValueError(f"unknown engine {request.engine!r}; choose mujoco or opensim")
    trajectory = {c: to_degrees(info.coordinates[c], coords[c]) for c in free}
    published = _published(request, info, free)
    opensim_ref, opensim_note = _opensim_reference(request, info, model_path, free, values, duration)
    sources = [("published", published), ("opensim", opensim_ref)]
    if experiment.opensim_without:
        stored = reference_path(request.family.name, experiment.name, as_is=True)
        as_is = _stored(stored, free) if request.stock and stored.exists() else None
        sources.append(("opensim_as_is", as_is))
        opensim_note += (f"; without {', '.join(experiment.opensim_without)}: {experiment.opensim_without_why} "
                         f"As is: {f'committed {stored}' if as_is else 'not run (stock runs only; make references)'}")
    metrics = {
        "experiment": experiment.name,
        "family": request.family.name,
        "engine": request.engine,
        "model": str(model_path),
        "stock": request.stock,
        "coordinates": list(free),
        "pose": display,
        "sim_time_s": duration,
        "wall_s": wall,
        **engine_detail,
        "opensim_reference": opensim_note,
        "opensim_without": list(experiment.opensim_without),
        "scores": {},
    }
    references = {}
    without_deg = {c: to_degrees(info.coordinates[c], without_coords[c]) for c in free} if without_coords else {}
    for c in free:
        entry = {}
        for key, ref in sources:
            if ref is None or c not in ref[1]:
                entry[key] = None
                continue
            ours = without_deg[c] if key == "opensim" and without_deg else trajectory[c]
            entry[key] = score(time_s, ours, ref[0], ref[1][c]).as_dict()
        metrics["scores"][c] = entry
        references[c] = {k: (r[0], r[1][c]) if r is not None and c in r[1] else None for k, r in sources}
    return Outcome(metrics, time_s, trajectory, references, without_deg)


def _without_actuators(spec: mujoco.MjSpec, names: tuple[str, ...]) -> mujoco.MjSpec:
    edited = spec.copy()
    for name in names:
        actuator = edited.actuator(name)
        if actuator is None:
            raise KeyError(f"[opensim_reference] leaves out {name!r}, which is no actuator of the model")
        edited.delete(actuator)
    return edited


def _check_coordinates(info, free, display, model_path) -> None:  # type: ignore[no-untyped-def]
    independent = set(info.independent)
    for name in list(free) + list(display):
        if name not in independent:
            raise KeyError(f"{model_path}: {name!r} is not an independent coordinate; "
                           f"choose from {sorted(independent)}")


def _published(request: Request, info, free) -> tuple[np.ndarray, dict] | None:  # type: ignore[no-untyped-def]
    if request.model_file is not None or set(free) != set(request.experiment.free) or request.set_values:
        return None  # the published results are for the stock experiment only
    path = request.family.published_path(request.experiment.published, release=request.release,
                                         tutorial33=request.tutorial33)
    if path is None or not path.exists():
        return None
    table = read_storage(path)
    values = {}
    for c in free:
        column = table.coordinate(c)
        coordinate = info.coordinates[c]
        coupled_in_rad = coordinate.motion_type == "coupled" and not request.family.coupled_in_degrees
        values[c] = np.rad2deg(column) if coupled_in_rad else np.asarray(column)
    return table.time_s, values


def _opensim_reference(request, info, model_path, free, values, duration):  # type: ignore[no-untyped-def]
    """The committed OpenSim 4.6 run for stock experiments, else a live run when OpenSim is installed."""
    stored = reference_path(request.family.name, request.experiment.name)
    if request.stock and stored.exists():
        return _stored(stored, free), f"committed {stored}"
    if request.engine == "opensim":
        return None, "engine is opensim"
    try:
        start = time.perf_counter()
        os_run = opensim_runner.run_forward(model_path, free=free, pose=values, duration_s=duration,
                                            muscles=request.experiment.muscles,
                                            disable_forces=request.experiment.opensim_without,
                                            initial_activation=request.experiment.initial_activation)
    except RuntimeError as exc:
        return None, f"none: {exc}"
    ref = {c: to_degrees(info.coordinates[c], os_run.coordinates[c]) for c in free}
    return (os_run.time_s, ref), f"live OpenSim {os_run.opensim_version} run ({time.perf_counter() - start:.1f} s)"


def _stored(path: Path, free) -> tuple[np.ndarray, dict]:  # type: ignore[no-untyped-def]
    table = read_storage(path)
    return table.time_s, {c: np.asarray(table.coordinate(c)) for c in free}


def write_outputs(outcome: Outcome, directory: Path, *, overwrite: bool = False) -> Path:
    """``trajectory.csv``, ``metrics.json`` and ``plot.png`` under ``directory``."""
    from upexdyn_mj.plotting import plot_run

    targets = [directory / n for n in ("trajectory.csv", "metrics.json", "plot.png")]
    existing = [t for t in targets if t.exists()]
    if existing and not overwrite:
        raise FileExistsError(f"{existing[0]} exists; pass --overwrite to replace it")
    directory.mkdir(parents=True, exist_ok=True)
    without = "_".join(outcome.metrics.get("opensim_without", []))
    header = "time_s," + ",".join(f"{c}_deg" for c in outcome.trajectory_deg)
    header += "".join(f",{c}_deg_without_{without}" for c in outcome.without_deg)
    table = np.column_stack([outcome.time_s, *outcome.trajectory_deg.values(), *outcome.without_deg.values()])
    np.savetxt(targets[0], table, delimiter=",", header=header, comments="", fmt="%.10g")
    targets[1].write_text(json.dumps(outcome.metrics, indent=2) + "\n")
    plot_run(outcome, targets[2])
    return directory


def write_reference(outcome: Outcome, family: str, experiment: str, *, overwrite: bool, as_is: bool = False) -> Path:
    path = reference_path(family, experiment, as_is=as_is)
    path.parent.mkdir(parents=True, exist_ok=True)
    write_storage(path, outcome.time_s, outcome.trajectory_deg, in_degrees=True, name=f"{experiment}_{family}",
                  overwrite=overwrite)
    return path
