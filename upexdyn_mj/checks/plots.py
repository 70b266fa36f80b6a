"""The figure of a muscle path: length and moment arms against each coordinate it crosses, MuJoCo and OpenSim."""

from __future__ import annotations

from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt

__all__ = ["plot_paths"]


def plot_paths(muscle: str, column: int, arrays: dict, path: Path) -> None:
    """Length and moment arm of ``muscle`` along every sweep of a coordinate it crosses, both engines."""
    plan, reference, mine = arrays["plan"], arrays["reference"], arrays["mine"]
    crossed = [
        j for j, c in enumerate(reference.coordinates) if np.isfinite(reference.moment_arm_m[:, column, j]).any()
    ]
    if not crossed:
        return
    fig, axes = plt.subplots(len(crossed), 2, figsize=(9, 2.2 * len(crossed)), squeeze=False)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    postures = sorted({p for p, _, _ in plan.sweeps})
    for row, j in enumerate(crossed):
        coordinate = reference.coordinates[j]
        for posture, swept, s in plan.sweeps:
            if swept != coordinate:
                continue
            color = colors[postures.index(posture) % len(colors)]
            x = np.degrees(reference.poses[s, j])
            axes[row, 0].plot(x, mine.length_m[s, column] * 1e3, color=color, label=f"MuJoCo, {posture}")
            axes[row, 0].plot(x, reference.length_m[s, column] * 1e3, color=color, ls=":", label="OpenSim 4.6")
            axes[row, 1].plot(x, mine.moment_arm_m[s, column, j] * 1e3, color=color)
            axes[row, 1].plot(x, reference.moment_arm_m[s, column, j] * 1e3, color=color, ls=":")
        axes[row, 0].set_ylabel("length [mm]")
        axes[row, 1].set_ylabel("moment arm [mm]")
        for ax in axes[row]:
            ax.set_xlabel(f"{coordinate} [deg]")
    axes[0, 0].legend(fontsize=6)
    fig.suptitle(f"{muscle}: MuJoCo (solid) vs OpenSim 4.6 (dotted)")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=80)
    plt.close(fig)
