"""The benchmark suite: every stock experiment of the chosen families run in MuJoCo, with its figures.

Each run is the one ``upexdyn-run gravity|emg|reach`` makes (:func:`upexdyn_mj.harness.run.run`),
scored against the published results and the committed OpenSim 4.6 runs; its results folder is
written under the report's ``runs/``. A run that fails (MuJoCo resets it, or its inputs are missing)
is kept with its reason: the report lists it instead of leaving it out.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

from upexdyn_mj.errors import UpexdynError
from upexdyn_mj.harness.experiments import Experiment, load_experiment, load_family, stock_experiments
from upexdyn_mj.harness.outcome import Outcome
from upexdyn_mj.harness.results import write_outputs
from upexdyn_mj.harness.run import Request, run
from upexdyn_mj.progress import bar

__all__ = ["Entry", "run_suite", "SUITE_FAMILIES"]

SUITE_FAMILIES = ("ms41", "schutte2014")
"""the families of BENCHMARK.md whose files serve every module (ms33 and millard41 repeat ms41's paths)"""


@dataclass
class Entry:
    family: str
    experiment: Experiment
    outcome: Outcome | None
    folder: Path | None
    """the run's results folder (trajectory.csv, metrics.json, plot.png, states.sto)"""
    error: str = ""
    process_s: float = 0.0
    """wall time of the whole run: conversion, simulation, scoring and files [s]"""

    @property
    def metrics(self) -> dict:
        return self.outcome.metrics if self.outcome is not None else {}


def run_suite(out: Path, families: tuple[str, ...] = SUITE_FAMILIES, experiments: list[str] | None = None,
              *, overwrite: bool = False, paths: str | None = None) -> list[Entry]:
    """Every experiment of ``families`` that the family's files serve, results under ``out/runs``;
    ``paths``: MuJoCo's muscle paths (None: each model's default, OpenSim's own)."""
    jobs = []
    for family_name in families:
        family = load_family(family_name)
        for name in experiments or stock_experiments():
            experiment = load_experiment(name).for_family(family)
            if experiment.model in family.models:
                jobs.append((family_name, family, experiment))
    entries = []
    for family_name, family, experiment in bar(jobs, desc="benchmark suite", unit="run"):
        began = time.perf_counter()
        try:
            outcome = run(Request(experiment=experiment, family=family, paths=paths))
        except UpexdynError as error:  # MuJoCo reset the run (SimulationFailed), or its inputs are missing
            entries.append(Entry(family_name, experiment, None, None, str(error), time.perf_counter() - began))
            continue
        folder = write_outputs(outcome, out / "runs" / f"{experiment.name}_{family_name}", overwrite=overwrite)
        entries.append(Entry(family_name, experiment, outcome, folder, "", time.perf_counter() - began))
    return entries
