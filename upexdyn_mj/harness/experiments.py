"""Declarative experiments (``experiments/*.toml``) and model families (``families.toml``), checked on load."""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path

from upexdyn_mj.config import data_root, experiments_dir, read_toml
from upexdyn_mj.errors import DataNotFound, InputError

__all__ = [
    "Family",
    "Experiment",
    "load_family",
    "load_experiment",
    "family_names",
    "JOINT_EXPERIMENTS",
    "MUSCLE_MODULES",
    "MUSCLES",
    "experiment_name",
    "EMG_EXPERIMENTS",
    "REACH_EXPERIMENT",
    "stock_experiments",
]

JOINT_EXPERIMENTS = {"shoulder": "module1_shoulder", "elbow": "module1_elbow", "wrist": "module1_wrist"}
EMG_EXPERIMENTS = {"shoulder": "module4_shoulder", "elbow": "module4_elbow", "wrist": "module4_wrist"}
REACH_EXPERIMENT = "module7_reach"
MUSCLE_MODULES = {"none": 1, "passive": 2, "identical": 3}
"""``--muscles`` of the CLI: module 1 (no muscles), 2 (all passive), 3 (the identical ones passive)"""

# key -> (required, types); bool is excluded from numbers on purpose (true is no duration)
_NUMBER = (int, float)
_EXPERIMENT_KEYS: dict[str, tuple[bool, tuple[type, ...]]] = {
    "name": (True, (str,)),
    "module": (True, (int,)),
    "description": (False, (str,)),
    "model": (True, (str,)),
    "free": (True, (list,)),
    "pose": (False, (dict,)),
    "duration_s": (True, _NUMBER),
    "muscles": (False, (str,)),
    "published": (False, (str,)),
    "opensim_reference": (False, (dict,)),
    "initial_activation": (False, _NUMBER),
    "timestep_s": (False, _NUMBER),
    "controls": (False, (str,)),
    "states": (False, (str,)),
    "start_s": (False, _NUMBER),
    "tracked": (False, (str,)),
    "regression": (False, (dict,)),
}
_REFERENCE_KEYS: dict[str, tuple[bool, tuple[type, ...]]] = {"without": (True, (list,)), "why": (True, (str,))}
_REGRESSION_KEYS: dict[str, tuple[bool, tuple[type, ...]]] = {"rmse_deg": (True, (dict,)), "why": (True, (str,))}
_FAMILY_KEYS: dict[str, tuple[bool, tuple[type, ...]]] = {
    "root": (True, (str,)),
    "folder": (True, (str,)),
    "results": (False, (str,)),
    "coupled_in_degrees": (False, (bool,)),
    "models": (True, (dict,)),
    "aliases": (False, (dict,)),
    "inputs": (False, (str,)),
    "inputs_from": (False, (str,)),
}
MUSCLES = ("none", "passive", "driven")
"""none: no muscle force; passive: excitation 0; driven: excitations from the experiment's controls"""


@dataclass(frozen=True)
class Family:
    name: str
    root: str
    folder: str
    results: str
    coupled_in_degrees: bool
    models: dict[str, str]
    aliases: dict[str, str] = field(default_factory=dict)
    inputs: str = ""
    """the folder of the family's input files (setups, controls, states), relative to ``folder``"""
    inputs_from: str = ""
    """the family whose input file serves where this one has none (the 2014 tutorial has no controls)"""

    def model_path(self, role: str, *, release: str | None = None, tutorial33: str | None = None) -> Path:
        if role not in self.models:
            raise InputError(f"family {self.name} has no {role!r} model; it has {sorted(self.models)}")
        return self._base(release, tutorial33) / self.models[role]

    def published_path(
        self, relative: str, *, release: str | None = None, tutorial33: str | None = None
    ) -> Path | None:
        if not self.results or not relative:
            return None
        return self._base(release, tutorial33) / self.results / relative

    def input_path(self, template: str, *, release: str | None = None, tutorial33: str | None = None) -> Path:
        """An experiment's input file: ``template`` relative to the family's folder, ``{inputs}`` and
        ``{results}`` standing for its inputs and results folders; where the family has no such file,
        :attr:`inputs_from`'s. :class:`DataNotFound` names every place looked in."""
        looked = []
        family: Family | None = self
        while family is not None:
            relative = template.format(inputs=family.inputs or ".", results=family.results or ".")
            path = family._base(release, tutorial33) / relative
            if path.is_file():
                return path
            looked.append(str(path))
            family = load_family(family.inputs_from) if family.inputs_from else None
        raise DataNotFound(
            f"input file {template!r} of family {self.name} not found: looked for {' and '.join(looked)}"
        )

    def _base(self, release: str | None, tutorial33: str | None) -> Path:
        override = {"release": release, "tutorial33": tutorial33}.get(self.root)
        return data_root(self.root, override) / self.folder

    def coordinate(self, name: str) -> str:
        """The family's name for benchmark coordinate ``name`` ("" if it has none)."""
        return self.aliases.get(name, name)


@dataclass(frozen=True)
class Experiment:
    """One benchmark simulation; ``pose`` in deg for rotational coordinates, else rad or m."""

    name: str
    module: int
    description: str
    model: str
    free: tuple[str, ...]
    pose: dict[str, float]
    duration_s: float
    muscles: str
    published: str
    source: Path
    opensim_without: tuple[str, ...] = ()
    """forces switched off in the OpenSim 4.6 comparison run (the as-is run is scored too)"""
    opensim_without_why: str = ""
    initial_activation: float | None = None
    """every muscle's activation at the start, in both engines (None: each file's default_activation)"""
    timestep_s: float | None = None
    """MuJoCo's RK4 step for this experiment (None: the runner's default)"""
    controls: str = ""
    """the excitations of a ``driven`` run: an input file (:meth:`Family.input_path`), or a path"""
    states: str = ""
    """initial states (an input file, or a path); what it leaves out comes from ``pose`` or equilibration"""
    start_s: float = 0.0
    tracked: str = ""
    """the kinematics the controls were made to follow (module 7: CMC's ``ikfiltered.sto``), scored too"""
    regression_rmse_deg: dict[str, float] = field(default_factory=dict)
    """per family, the largest RMSE [deg] of a free coordinate against the committed OpenSim 4.6 run (like
    for like) that CI accepts (:mod:`upexdyn_mj.checks.regression`)"""
    regression_why: str = ""

    def for_family(self, family: Family) -> Experiment:
        """Coordinate names translated to ``family``'s (for the demo arm)."""
        free = tuple(family.coordinate(c) for c in self.free)
        pose = {family.coordinate(k): v for k, v in self.pose.items() if family.coordinate(k)}
        return replace(self, free=free, pose=pose)


def _check_keys(path: Path, where: str, table: dict, schema: dict[str, tuple[bool, tuple[type, ...]]]) -> None:
    prefix = f"{path}: {where}" if where else f"{path}:"
    if unknown := sorted(set(table) - set(schema)):
        raise InputError(f"{prefix} unknown key {unknown[0]!r}; known keys: {', '.join(schema)}")
    for key, (required, types) in schema.items():
        if key not in table:
            if required:
                raise InputError(f"{prefix} missing key {key!r}")
            continue
        value = table[key]
        if not isinstance(value, types) or (isinstance(value, bool) and bool not in types):
            raise InputError(f"{prefix} {key!r} must be {' or '.join(t.__name__ for t in types)}, got {value!r}")


def family_names() -> list[str]:
    return sorted(read_toml(experiments_dir() / "families.toml"))


def load_family(name: str) -> Family:
    path = experiments_dir() / "families.toml"
    families = read_toml(path)
    if name not in families:
        raise InputError(f"unknown family {name!r}; choose from {', '.join(sorted(families))}")
    raw = families[name]
    _check_keys(path, f"[{name}]", raw, _FAMILY_KEYS)
    if raw.get("inputs_from") and raw["inputs_from"] not in families:
        raise InputError(f"{path}: [{name}] inputs_from names no family: {raw['inputs_from']!r}")
    return Family(
        name,
        raw["root"],
        raw["folder"],
        raw.get("results", ""),
        raw.get("coupled_in_degrees", False),
        dict(raw["models"]),
        dict(raw.get("aliases", {})),
        raw.get("inputs", ""),
        raw.get("inputs_from", ""),
    )


def load_experiment(name: str) -> Experiment:
    """``experiments/<name>.toml``; every key checked, unknown and missing ones named with the file."""
    path = experiments_dir() / f"{name}.toml"
    if not path.exists():
        known = sorted(p.stem for p in experiments_dir().glob("module*.toml"))
        raise InputError(f"no experiment file {path}; known experiments: {', '.join(known)}")
    raw = read_toml(path)
    _check_keys(path, "", raw, _EXPERIMENT_KEYS)
    duration = float(raw["duration_s"])
    if not math.isfinite(duration) or duration <= 0:
        raise InputError(f"{path}: duration_s must be positive, got {duration}")
    timestep = raw.get("timestep_s")
    if timestep is not None and not (math.isfinite(timestep) and timestep > 0):
        raise InputError(f"{path}: timestep_s must be positive, got {timestep}")
    muscles = raw.get("muscles", "none")
    if muscles not in MUSCLES:
        raise InputError(f"{path}: muscles must be one of {', '.join(MUSCLES)}, got {muscles!r}")
    if (muscles == "driven") != bool(raw.get("controls")):
        raise InputError(
            f"{path}: a 'driven' experiment names its controls, and only it: muscles = {muscles!r}, "
            f"controls = {raw.get('controls', '')!r}"
        )
    start = float(raw.get("start_s", 0.0))
    if not math.isfinite(start) or start < 0:
        raise InputError(f"{path}: start_s must be a time >= 0 s, got {start}")
    if not all(isinstance(c, str) for c in raw["free"]):
        raise InputError(f"{path}: 'free' must list coordinate names, got {raw['free']!r}")
    pose = raw.get("pose", {})
    if bad := [k for k, v in pose.items() if not isinstance(v, _NUMBER) or isinstance(v, bool)]:
        raise InputError(f"{path}: [pose] {bad[0]!r} must be a number, got {pose[bad[0]]!r}")
    reference = raw.get("opensim_reference", {})
    if reference:
        _check_keys(path, "[opensim_reference]", reference, _REFERENCE_KEYS)
    regression = raw.get("regression", {})
    if regression:
        _check_keys(path, "[regression]", regression, _REGRESSION_KEYS)
        limits = regression["rmse_deg"]
        if bad := [k for k, v in limits.items() if not isinstance(v, _NUMBER) or isinstance(v, bool) or v <= 0]:
            raise InputError(
                f"{path}: [regression] rmse_deg.{bad[0]} must be a positive number of degrees, got {limits[bad[0]]!r}"
            )
    return Experiment(
        raw["name"],
        int(raw["module"]),
        raw.get("description", ""),
        raw["model"],
        tuple(raw["free"]),
        {k: float(v) for k, v in pose.items()},
        duration,
        muscles,
        raw.get("published", ""),
        path,
        tuple(reference.get("without", ())),
        reference.get("why", ""),
        raw.get("initial_activation"),
        timestep,
        raw.get("controls", ""),
        raw.get("states", ""),
        start,
        raw.get("tracked", ""),
        {k: float(v) for k, v in regression.get("rmse_deg", {}).items()},
        regression.get("why", ""),
    )


def stock_experiments() -> list[str]:
    """Every experiment of the benchmark: modules 1-3 per joint, module 4 per joint, module 7."""
    gravity = [experiment_name(joint, muscles) for muscles in MUSCLE_MODULES for joint in JOINT_EXPERIMENTS]
    return gravity + list(EMG_EXPERIMENTS.values()) + [REACH_EXPERIMENT]


def experiment_name(joint: str, muscles: str) -> str:
    """The experiment of a joint and a ``--muscles`` choice, e.g. ``module2_elbow`` for elbow, passive."""
    if joint not in JOINT_EXPERIMENTS or muscles not in MUSCLE_MODULES:
        raise InputError(
            f"no experiment for joint {joint!r} with muscles {muscles!r}; joints: "
            f"{', '.join(sorted(JOINT_EXPERIMENTS))}, muscles: {', '.join(MUSCLE_MODULES)}"
        )
    return f"module{MUSCLE_MODULES[muscles]}_{joint}"
