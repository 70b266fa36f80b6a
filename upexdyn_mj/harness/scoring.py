"""Compare a trajectory with a reference: RMSE, maximum difference, final posture."""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

__all__ = ["Score", "score", "final_mean"]


@dataclass(frozen=True)
class Score:
    rmse_deg: float
    max_abs_deg: float
    final_mean_deg: float
    """mean of the run over the reference's last second [deg]"""
    reference_final_mean_deg: float

    def as_dict(self) -> dict[str, float]:
        return asdict(self)


def final_mean(time_s: np.ndarray, values: np.ndarray, window_s: float = 1.0) -> float:
    """Time average of ``values`` over the last ``window_s`` seconds (linear between samples)."""
    t_end = time_s[-1]
    grid = np.linspace(t_end - window_s, t_end, 1001)
    return float(np.mean(np.interp(grid, time_s, values)))


def score(time_s: np.ndarray, run_deg: np.ndarray, ref_time_s: np.ndarray, ref_deg: np.ndarray) -> Score:
    """Score ``run_deg`` against ``ref_deg`` at the reference's own sample times.

    Both in degrees (or in the coordinate's own unit for coupled coordinates,
    converted to degrees by the caller). The run is interpolated linearly onto
    the reference times inside the common span.
    """
    end = min(time_s[-1], ref_time_s[-1])
    keep = ref_time_s <= end + 1e-9
    ref_t, ref_y = ref_time_s[keep], ref_deg[keep]
    at_ref = np.interp(ref_t, time_s, run_deg)
    diff = at_ref - ref_y
    # Both final means on the reference's own time grid, so sparse published samples weigh alike.
    return Score(
        rmse_deg=float(np.sqrt(np.mean(diff**2))),
        max_abs_deg=float(np.max(np.abs(diff))),
        final_mean_deg=final_mean(ref_t, at_ref),
        reference_final_mean_deg=final_mean(ref_t, ref_y),
    )
