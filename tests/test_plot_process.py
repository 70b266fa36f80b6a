"""A run's figure drawn in a process of its own (the ``upexdyn-run`` command's): the file it would draw here,
its errors raised here, nothing left running.

The forking side runs in a child Python of its own, as the command does (a fork of the test process would
copy pytest's threads and state).
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
from conftest import REPO

from upexdyn_mj.harness.outcome import Outcome
from upexdyn_mj.harness.plot_process import PlotProcess

_PROGRAM = r"""
import json, multiprocessing, sys, time
from pathlib import Path
sys.path.insert(0, sys.argv[2])
from test_plot_process import outcome
from upexdyn_mj.harness.plot_process import PlotProcess
from upexdyn_mj.harness.plotting import plot_run

out = Path(sys.argv[1])
plotter = PlotProcess()
plotter.draw(outcome(), out / "child.png")
plotter.finish()
plot_run(outcome(), out / "here.png")
failing = PlotProcess()
failing.draw(outcome(), out / "no such folder" / "plot.png")
try:
    failing.finish()
    error = None
except Exception as raised:
    error = type(raised).__name__
idle = PlotProcess()
began = time.perf_counter()
idle.close()
closing_s = time.perf_counter() - began
print(json.dumps({"error": error, "closing_s": closing_s, "left": len(multiprocessing.active_children())}))
"""


def outcome() -> Outcome:
    """A one-coordinate run with a reference, and states the figure does not need."""
    t = np.linspace(0.0, 2.0, 2001)
    ours = 40.0 * np.exp(-t) * np.cos(6.0 * t)
    metrics = {
        "engine": "mujoco",
        "experiment": "module1_elbow",
        "family": "demo",
        "wall_s": 0.25,
        "opensim_without": [],
        "scores": {"elbow_flexion": {"published": {"rmse_deg": 0.0123}}},
    }
    return Outcome(
        metrics,
        t,
        {"elbow_flexion": ours},
        {"elbow_flexion": {"published": (t[::10], ours[::10] + 0.01)}},
        states_columns={"/forceset/BIClong/activation": np.zeros_like(t)},
    )


def test_a_figure_drawn_in_the_child_is_the_file_drawn_here_and_its_error_is_raised_here(tmp_path):
    done = subprocess.run(
        [sys.executable, "-c", _PROGRAM, str(tmp_path), str(Path(__file__).parent)],
        cwd=REPO,
        check=True,
        capture_output=True,
        text=True,
    )
    answer = json.loads(done.stdout.strip().splitlines()[-1])
    assert (tmp_path / "child.png").read_bytes() == (tmp_path / "here.png").read_bytes()
    assert answer["error"] == "FileNotFoundError", "drawing into a folder that is not there fails as it would here"
    assert answer["closing_s"] < 1.0, "a child that got no figure is ended, not waited for"
    assert answer["left"] == 0


def test_without_fork_the_figure_is_drawn_here(tmp_path, monkeypatch):
    import multiprocessing

    def no_fork(method: str) -> None:
        raise ValueError(f"cannot find context for {method!r}")  # what Windows says

    monkeypatch.setattr(multiprocessing, "get_context", no_fork)
    plotter = PlotProcess()
    plotter.draw(outcome(), tmp_path / "plot.png")
    assert (tmp_path / "plot.png").stat().st_size > 0, "drawn at once, in this process"
    plotter.finish()
    plotter.close()
