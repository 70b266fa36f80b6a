"""The figure of a run: each free coordinate against time, with its references.

matplotlib is imported when a figure is drawn, not with this module, and only its
``Figure`` with the Agg canvas: no pyplot (its import costs more, it sets a
process-wide backend and keeps figures registered until closed).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from upexdyn_mj.harness.outcome import Outcome

__all__ = ["plot_run", "load_matplotlib"]

_STYLE = {
    "published": ("k", "--", "published (CompareResults)"),
    "opensim": ("tab:orange", ":", "OpenSim 4.6"),
    "opensim_as_is": ("tab:gray", "-.", "OpenSim 4.6 as is"),
    "tracked": ("tab:green", "--", "kinematics CMC tracked"),
}


def load_matplotlib() -> None:
    """Import what :func:`plot_run` needs now (about 0.25 s), e.g. in a thread while a simulation runs."""
    import matplotlib.backends.backend_agg
    import matplotlib.figure  # noqa: F401


def plot_run(outcome: Outcome, path: Path) -> None:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    names = list(outcome.trajectory_deg)
    fig = Figure(figsize=(7, 3.2 * len(names)))
    FigureCanvasAgg(fig)  # the canvas pyplot's Agg backend would give it
    axes = fig.subplots(len(names), 1, squeeze=False)
    m = outcome.metrics
    for ax, name in zip(axes[:, 0], names, strict=True):
        ax.plot(outcome.time_s, outcome.trajectory_deg[name], color="tab:blue", lw=1.5, label=m["engine"])
        if name in outcome.without_deg:
            ax.plot(
                outcome.time_s,
                outcome.without_deg[name],
                color="tab:cyan",
                lw=1,
                label=f"{m['engine']} without {', '.join(m['opensim_without'])}",
            )
        for key, ref in outcome.references[name].items():
            if ref is not None:
                color, style, label = _STYLE[key]
                if key == "opensim" and m.get("opensim_without"):
                    label += f" without {', '.join(m['opensim_without'])}"
                scores = m["scores"][name][key]
                ax.plot(
                    ref[0], ref[1], color=color, ls=style, lw=1.5, label=f"{label}: RMSE {scores['rmse_deg']:.3g} deg"
                )
        ax.set_xlabel("time [s]")
        ax.set_ylabel(f"{name} [deg]")
        ax.legend(loc="best", fontsize=8)
        ax.grid(alpha=0.3)
    fig.suptitle(f"{m['experiment']} ({m['family']}), {m['engine']}: {m['wall_s']:.3f} s wall", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
