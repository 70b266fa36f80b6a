"""A run as the user asked for it: the experiment, the family and every override (:class:`Request`)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from upexdyn_mj.harness.experiments import Experiment, Family
from upexdyn_mj.harness.inputs import input_file

__all__ = ["Request"]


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
    integrator: str | None = None  # MuJoCo's: rk4 (None), implicit or implicitfast (benchmarks/integrator_choice.py)
    as_is: bool = False
    """engine opensim: keep the forces the experiment's [opensim_reference] leaves out"""
    cache: Path | None = None
    """where fitted conversions are kept (None: :func:`upexdyn_mj.config.cache_dir`)"""
    controls_file: Path | None = None
    """the controls instead of the experiment's (``upexdyn-run forward --controls``)"""
    states_file: Path | None = None
    """the initial states instead of the experiment's"""
    start_s: float | None = None
    """the start time instead of the experiment's (None: the states file's first row, if one is given)"""
    compare: bool = True
    """a MuJoCo run is scored against OpenSim 4.6 too (committed, else run live); ``forward`` asks for it"""
    paths: str | None = None
    """MuJoCo's muscle paths: ``opensim`` (the path engine), ``mujoco`` (the fitted tendons), None:
    the model's recorded choice (:func:`upexdyn_mj.runtime.install.default_paths`)"""
    path_evaluation: str = "step"
    """with ``opensim`` paths: exact once per RK4 step, carried over between (``step``), or every stage"""
    muscle_file: Path | None = None
    """a SIMM model's muscle file (``--msl``; None: the ``.msl`` beside its ``.jnt``, else its ``muscle_file``)"""
    long: bool = False
    """``--long``: a run without controls may be longer than :data:`upexdyn_mj.harness.duration.MAX_SIMULATED_S`"""

    @property
    def stock(self) -> bool:
        return (
            not self.set_values
            and self.free is None
            and self.duration_s is None
            and self.model_file is None
            and self.controls_file is None
            and self.states_file is None
            and self.start_s is None
            and self.muscle_file is None
        )

    @property
    def label(self) -> str:
        """The run's folder name: experiment and family, or the model file's name for ``--model FILE``."""
        source = self.family.name if self.model_file is None else Path(self.model_file).stem
        suffix = "" if self.engine == "mujoco" else f"_{self.engine}"
        return f"{self.experiment.name}_{source}{suffix}"

    def model_path(self) -> Path:
        if self.model_file is not None:
            return self.model_file
        return self.family.model_path(self.experiment.model, release=self.release, tutorial33=self.tutorial33)

    def input_path(self, kind: str) -> Path | None:
        """The run's ``controls``, ``states`` or ``tracked`` file: the request's own, else the experiment's."""
        given = {"controls": self.controls_file, "states": self.states_file}.get(kind)
        if given is not None:
            return Path(given)
        template = getattr(self.experiment, kind)
        if not template:
            return None
        return input_file(template, self.family, release=self.release, tutorial33=self.tutorial33)
