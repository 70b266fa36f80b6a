"""MuJoCo's integrator and time step per muscle experiment, by their figures: wall time and fidelity.

For each family and experiment (default: ms41 and schutte2014, every muscle experiment OpenSim 4.6 has a
run of), the stock run (RK4 at the experiment's step, the path engine once per step) and each variant:
RK4 at another step (``--step 1e-3 --step 2e-3``) and MuJoCo's implicit integrators at the experiment's
step (``--integrator implicitfast --integrator implicit``; one evaluation per step, so the engine computes
every path at each). Per run: the simulation wall time [s], the worst coordinate's RMSE against OpenSim 4.6
like for like and as is [deg] and its change from the stock run's, and the largest difference of the
trajectory from the stock run's [deg]. A variant holds where every figure is within :data:`HOLD_DEG` of
the stock run's. Each experiment's choice is written beside its ``timestep_s`` in ``experiments/``.
Wall times compare runs of one sitting only; run on a quiet machine.
"""

from __future__ import annotations

import argparse

import numpy as np

from upexdyn_mj.harness.experiments import load_experiment, load_family, stock_experiments
from upexdyn_mj.harness.reference_runs import recorded_failure
from upexdyn_mj.harness.run import MUSCLE_TIMESTEP_S, Request, run

HOLD_DEG = 0.005
"""a variant may move each like-for-like and as-is figure by this much (issue 20's figure)"""


def _worst(metrics: dict, reference: str) -> float | None:
    values = [s[reference]["rmse_deg"] for s in metrics["scores"].values() if s.get(reference)]
    return max(values) if values else None


def _gap_deg(a, b) -> float:  # type: ignore[no-untyped-def]
    """The largest difference between two outcomes' trajectories [deg], ``b`` interpolated at ``a``'s times."""
    return max(
        float(np.max(np.abs(a.trajectory_deg[c] - np.interp(a.time_s, b.time_s, b.trajectory_deg[c]))))
        for c in a.trajectory_deg
    )


def _row(name: str, label: str, outcome, stock=None) -> str:  # type: ignore[no-untyped-def]
    m = outcome.metrics
    figures = [
        (_worst(m, "opensim"), None if stock is None else _worst(stock.metrics, "opensim")),
        (_worst(m, "opensim_as_is"), None if stock is None else _worst(stock.metrics, "opensim_as_is")),
    ]
    cells, holds = [], True
    for value, base in figures:
        change = None if value is None or base is None else value - base
        holds &= change is None or abs(change) <= HOLD_DEG
        cells.append("-" if value is None else f"{value:.4f}" + ("" if change is None else f" ({change:+.4f})"))
    gap = "" if stock is None else f"{_gap_deg(outcome, stock):10.4f}  {'holds' if holds else 'moves'}"
    return f"{name:17} {label:16} {m['wall_s']:7.2f}  {cells[0]:>18} {cells[1]:>18} {gap}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--family", action="append", help="default: ms41 and schutte2014")
    parser.add_argument("--experiment", action="append", help="default: every muscle experiment")
    parser.add_argument("--step", action="append", type=float, default=[], help="RK4 steps to try [s]")
    parser.add_argument("--integrator", action="append", default=[], choices=("implicit", "implicitfast"))
    args = parser.parse_args()
    names = args.experiment or [n for n in stock_experiments() if load_experiment(n).muscles != "none"]
    print(f"{'experiment':17} {'run':16} {'sim_s':>7}  {'like for like':>18} {'as is':>18} {'gap_deg':>10}")
    for family_name in args.family or ["ms41", "schutte2014"]:
        family = load_family(family_name)
        print(f"[{family_name}]")
        for name in names:
            if (failure := recorded_failure(family_name, name)) is not None:
                print(f"{name:17} no OpenSim 4.6 run: {failure[:80]}")
                continue
            experiment = load_experiment(name).for_family(family)
            step = experiment.timestep_s or MUSCLE_TIMESTEP_S
            stock = run(Request(experiment=experiment, family=family))
            print(_row(name, f"RK4 {step * 1e3:g} ms", stock), flush=True)
            variants = [
                (f"RK4 {h * 1e3:g} ms", Request(experiment=experiment, family=family, timestep_s=h))
                for h in args.step
                if h != step
            ]
            variants += [
                (f"{i} {step * 1e3:g} ms", Request(experiment=experiment, family=family, integrator=i))
                for i in args.integrator
            ]
            for label, request in variants:
                try:
                    print(_row(name, label, run(request), stock), flush=True)
                except Exception as error:
                    print(f"{name:17} {label:16} failed: {str(error)[:120]}", flush=True)


if __name__ == "__main__":
    main()
