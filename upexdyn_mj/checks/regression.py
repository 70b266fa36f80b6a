"""Cross-platform regression checks: a MuJoCo run against its committed OpenSim 4.6 run, within the
tolerance its experiment file gives (``[regression] rmse_deg.<family>``, with the reason beside it).

CI runs every stock experiment of every family that has a committed reference
(``tests/test_regression.py``); a change that moves a result beyond its tolerance fails with one line
naming the experiment, the family, the coordinate and the figure.
"""

from __future__ import annotations

from upexdyn_mj.harness.experiments import Experiment

__all__ = ["regressions"]


def regressions(metrics: dict, experiment: Experiment, family: str) -> list[str]:
    """One line per free coordinate whose RMSE against OpenSim 4.6 (like for like) exceeds the tolerance;
    a line too where the run has no OpenSim figure to check, or the experiment no tolerance for the family."""
    where = f"{experiment.name} [{family}]"
    limit = experiment.regression_rmse_deg.get(family)
    if limit is None:
        return [f"{where}: {experiment.source} gives no [regression] rmse_deg.{family}"]
    out = []
    for coordinate, scores in metrics["scores"].items():
        score = scores.get("opensim")
        if score is None:
            out.append(f"{where} {coordinate}: no OpenSim 4.6 figure to check ({metrics.get('opensim_reference', '')})")
        elif not score["rmse_deg"] <= limit:  # NaN fails too
            out.append(
                f"{where} {coordinate}: RMSE {score['rmse_deg']:.4f} deg against OpenSim 4.6 (max "
                f"{score['max_abs_deg']:.4f}, final {score['final_mean_deg']:.3f} vs "
                f"{score['reference_final_mean_deg']:.3f} deg) exceeds its tolerance {limit:g} deg "
                f"({experiment.regression_why})"
            )
    return out
