"""Declarative experiments (``experiments/*.toml``) resolved against a model family."""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field, replace
from pathlib import Path

from upexdyn_mj.data import REPO, data_root

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

__all__ = ["Family", "Experiment", "load_family", "load_experiment", "EXPERIMENTS", "JOINT_EXPERIMENTS",
           "MUSCLE_MODULES", "experiment_name"]

EXPERIMENTS = REPO / "experiments"
JOINT_EXPERIMENTS = {"shoulder": "module1_shoulder", "elbow": "module1_elbow", "wrist": "module1_wrist"}
MUSCLE_MODULES = {"none": 1, "passive": 2, "identical": 3}
"""``--muscles`` of the CLI: module 1 (no muscles), 2 (all passive), 3 (the identical ones passive)"""


@dataclass(frozen=True)
class Family:
    name: str
    root: str
    folder: str
    results: str
    coupled_in_degrees: bool
    models: dict[str, str]
    aliases: dict[str, str] = field(default_factory=dict)

    def model_path(self, role: str, *, release: str | None = None, tutorial33: str | None = None) -> Path:
        if role not in self.models:
            raise KeyError(f"family {self.name} has no {role!r} model; it has {sorted(self.models)}")
        return self._base(release, tutorial33) / self.models[role]

    def published_path(
        self, relative: str, *, release: str | None = None, tutorial33: str | None = None
    ) -> Path | None:
        if not self.results or not relative:
            return None
        return self._base(release, tutorial33) / self.results / relative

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

    def for_family(self, family: Family) -> Experiment:
        """Coordinate names translated to ``family``'s (for the demo arm)."""
        free = tuple(family.coordinate(c) for c in self.free)
        pose = {family.coordinate(k): v for k, v in self.pose.items() if family.coordinate(k)}
        return replace(self, free=free, pose=pose)


def _toml(path: Path) -> dict:
    with path.open("rb") as handle:
        return tomllib.load(handle)


def load_family(name: str) -> Family:
    families = _toml(EXPERIMENTS / "families.toml")
    if name not in families:
        raise KeyError(f"unknown family {name!r}; choose from {sorted(families)}")
    raw = families[name]
    return Family(name, raw["root"], raw["folder"], raw.get("results", ""), raw.get("coupled_in_degrees", False),
                  dict(raw["models"]), dict(raw.get("aliases", {})))


def load_experiment(name: str) -> Experiment:
    path = EXPERIMENTS / f"{name}.toml"
    if not path.exists():
        known = sorted(p.stem for p in EXPERIMENTS.glob("module*.toml"))
        raise KeyError(f"no experiment file {path}; known experiments: {known}")
    raw = _toml(path)
    duration = float(raw["duration_s"])
    if not math.isfinite(duration) or duration <= 0:
        raise ValueError(f"{path}: duration_s must be positive, got {duration}")
    reference = raw.get("opensim_reference", {})
    without = tuple(reference.get("without", ()))
    if without and not reference.get("why"):
        raise ValueError(f"{path}: [opensim_reference] leaves out {list(without)} but gives no 'why'")
    return Experiment(raw["name"], int(raw["module"]), raw.get("description", ""), raw["model"],
                      tuple(raw["free"]), {k: float(v) for k, v in raw.get("pose", {}).items()},
                      duration, raw.get("muscles", "none"), raw.get("published", ""), path, without,
                      reference.get("why", ""), raw.get("initial_activation"), raw.get("timestep_s"))


def experiment_name(joint: str, muscles: str) -> str:
    """The experiment of a joint and a ``--muscles`` choice, e.g. ``module2_elbow`` for elbow, passive."""
    if joint not in JOINT_EXPERIMENTS or muscles not in MUSCLE_MODULES:
        raise KeyError(f"no experiment for joint {joint!r} with muscles {muscles!r}; joints: "
                       f"{sorted(JOINT_EXPERIMENTS)}, muscles: {sorted(MUSCLE_MODULES)}")
    return f"module{MUSCLE_MODULES[muscles]}_{joint}"
