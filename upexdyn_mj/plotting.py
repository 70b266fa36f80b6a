"""Figures: a run (each free coordinate against time, with its references); a muscle path (length and
moment arms against each coordinate it crosses, MuJoCo and OpenSim)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

if TYPE_CHECKING:
    from upexdyn_mj.runner import Outcome

__all__ = ["plot_run", "plot_paths"]

_STYLE = {"published": ("k", "--", "published (CompareResults)"), "opensim": ("tab:orange", ":", "OpenSim 4.6"),
          "opensim_as_is": ("tab:gray", "-.", "OpenSim 4.6 as is")}


def plot_run(outcome: Outcome, path: Path) -> None:
    names = list(outcome.trajectory_deg)
    fig, axes = plt.subplots(len(names), 1, figsize=(7, 3.2 * len(names)), squeeze=False)
    m = outcome.metrics
    for ax, name in zip(axes[:, 0], names, strict=True):
        ax.plot(outcome.time_s, outcome.trajectory_deg[name], color="tab:blue", lw=1.5, label=m["engine"])
        if name in outcome.without_deg:
            ax.plot(outcome.time_s, outcome.without_deg[name], color="tab:cyan", lw=1,
                    label=f"{m['engine']} without {', '.join(m['opensim_without'])}")
        for key, ref in outcome.references[name].items():
            if ref is not None:
                color, style, label = _STYLE[key]
                if key == "opensim" and m.get("opensim_without"):
                    label += f" without {', '.join(m['opensim_without'])}"
                scores = m["scores"][name][key]
                ax.plot(ref[0], ref[1], color=color, ls=style, lw=1.5,
                        label=f"{label}: RMSE {scores['rmse_deg']:.3g} deg")
        ax.set_xlabel("time [s]")
        ax.set_ylabel(f"{name} [deg]")
        ax.legend(loc="best", fontsize=8)
        ax.grid(alpha=0.3)
    fig.suptitle(f"{m['experiment']} ({m['family']}), {m['engine']}: {m['wall_s']:.3f} s wall", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_paths(muscle: str, column: int, arrays: dict, path: Path) -> None:
    """Length and moment arm of ``muscle`` along every sweep of a coordinate it crosses, both engines."""
    import numpy as np  # noqa: PLC0415

    plan, reference, mine = arrays["plan"], arrays["reference"], arrays["mine"]
    crossed = [j for j, c in enumerate(reference.coordinates)
               if np.isfinite(reference.moment_arm_m[:, column, j]).any()]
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
