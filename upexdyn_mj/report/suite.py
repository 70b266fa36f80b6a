"""The benchmark suite: every stock experiment of the chosen families run in MuJoCo, with its figures.

Each run is the one ``upexdyn-run gravity|emg|reach`` makes (:func:`upexdyn_mj.harness.run.run`),
scored against the published results and the committed OpenSim 4.6 runs; its results folder is
written under the report's ``runs/``. A run that fails (MuJoCo resets it, or its inputs are missing)
is kept with its reason: the report lists it instead of leaving it out.
"""

from __future__ import annotations

import multiprocessing
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path

from upexdyn_mj import interrupts
from upexdyn_mj.errors import UpexdynError
from upexdyn_mj.harness.experiments import Experiment, Family, load_experiment, load_family, stock_experiments
from upexdyn_mj.harness.outcome import Outcome
from upexdyn_mj.harness.pictures import Painter
from upexdyn_mj.harness.results import write_outputs
from upexdyn_mj.harness.run import Request, run
from upexdyn_mj.progress import bar
from upexdyn_mj.report import SUITE_FAMILIES

__all__ = ["Entry", "run_suite", "SUITE_FAMILIES"]


@dataclass
class Entry:
    family: str
    experiment: Experiment
    outcome: Outcome | None
    folder: Path | None
    """the run's results folder (trajectory.csv, metrics.json, plot.png, states.sto, start.png, end.png)"""
    error: str = ""
    process_s: float = 0.0
    """wall time of the whole run: conversion, simulation, scoring and files [s]"""
    summary: str = ""
    """``error`` in a line, for a table (a reset run's diagnosis without its measurements); "": ``error``"""

    @property
    def metrics(self) -> dict:
        return self.outcome.metrics if self.outcome is not None else {}


def run_suite(
    out: Path,
    families: tuple[str, ...] = SUITE_FAMILIES,
    experiments: list[str] | None = None,
    *,
    overwrite: bool = False,
    paths: str | None = None,
    painter: Painter | None = None,
    workers: int = 1,
) -> list[Entry]:
    """Every experiment of ``families`` that the family's files serve, results under ``out/runs``;
    ``paths``: MuJoCo's muscle paths (None: each model's default, OpenSim's own); ``painter``: draws each
    run's first and last pose (``start.png``, ``end.png``).

    With ``workers`` > 1 the runs share that many processes, the longest first; files and pictures
    are written here as each run comes back. Each run's figures are the ones it gives alone (every run
    is deterministic and independent); its wall time shares the machine. On 2 cores 2 workers gained
    nothing (211 s against 203 s): a run with a like-for-like twin already keeps both cores busy.
    """
    jobs = []
    for family_name in families:
        family = load_family(family_name)
        for name in experiments or stock_experiments():
            experiment = load_experiment(name).for_family(family)
            if experiment.model in family.models:
                jobs.append((family_name, family, experiment))
    workers = max(1, min(workers, len(jobs)))
    results: dict[int, tuple[Outcome | None, tuple[str, str], float]] = {}
    order = sorted(range(len(jobs)), key=lambda k: -_expected_cost(jobs[k][2]))
    if workers == 1:
        for k in bar(order, desc="benchmark suite", unit="run"):
            results[k] = _run_one(jobs[k][1], jobs[k][2], paths)
    else:
        context = multiprocessing.get_context("spawn")  # fork would copy MuJoCo's and numba's threads' state
        # a Ctrl-C reaches the whole process group: the workers leave it to this process, which ends them
        interrupts.before_workers()
        with ProcessPoolExecutor(workers, mp_context=context, initializer=interrupts.leave_to_parent) as pool:
            futures = {pool.submit(_run_one, jobs[k][1], jobs[k][2], paths): k for k in order}
            for future in bar(as_completed(futures), total=len(futures), desc="benchmark suite", unit="run"):
                results[futures[future]] = future.result()
    entries = []
    for k, (family_name, _, experiment) in enumerate(jobs):
        outcome, (error, summary), process_s = results[k]
        folder = None
        if outcome is not None:
            folder = write_outputs(
                outcome, out / "runs" / f"{experiment.name}_{family_name}", overwrite=overwrite, painter=painter
            )
        entries.append(Entry(family_name, experiment, outcome, folder, error, process_s, summary))
    return entries


def _run_one(
    family: Family, experiment: Experiment, paths: str | None
) -> tuple[Outcome | None, tuple[str, str], float]:
    """One stock run, in whichever process (both are plain data and pickle): its outcome or why it has none
    (in full and in a line), and its wall time [s]."""
    began = time.perf_counter()
    try:
        outcome = run(Request(experiment=experiment, family=family, paths=paths))
    except UpexdynError as error:  # MuJoCo reset the run (SimulationFailed), or its inputs are missing
        return None, (str(error), getattr(error, "summary", str(error))), time.perf_counter() - began
    return outcome, ("", ""), time.perf_counter() - began


def _expected_cost(experiment: Experiment) -> float:
    """Simulated steps, weighted by what each costs (muscles and their paths dominate): for the order only."""
    steps = experiment.duration_s / (experiment.timestep_s or 5e-4)
    return steps * (1.0 if experiment.muscles == "none" else 50.0) * (1 + len(experiment.free))
