"""A run's figure drawn in a process of its own, started before the run, so that neither matplotlib's import
(0.3-0.5 s) nor the drawing waits in line with the simulation and the other files.

:class:`PlotProcess` forks a child at once. The child imports matplotlib while its parent reads the model
and simulates, then waits for one figure (:meth:`PlotProcess.draw`), draws it with
:func:`~upexdyn_mj.harness.plotting.plot_run` while the parent writes the run's other files, and answers
(:meth:`PlotProcess.finish`). The parent's interrupt handler ends it with its other children
(:mod:`upexdyn_mj.interrupts`); a parent that ends first leaves it an end of file, on which it ends too.

Where there is no ``fork`` (Windows), or the child cannot be reached, the figure is drawn in this process.
"""

from __future__ import annotations

import signal
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from upexdyn_mj.harness.plotting import plot_run

if TYPE_CHECKING:
    from upexdyn_mj.harness.outcome import Outcome

__all__ = ["PlotProcess"]


class PlotProcess:
    """One figure, drawn in a forked child (or here, where none can be made)."""

    def __init__(self) -> None:
        self._child: Any = None
        self._pending: tuple[Outcome, Path] | None = None
        try:
            import multiprocessing

            context = multiprocessing.get_context("fork")
        except (ImportError, ValueError):  # no fork on this platform: draw() plots here
            return
        job_in, self._jobs = context.Pipe(duplex=False)  # (receiving end, sending end)
        self._answers, answer_out = context.Pipe(duplex=False)
        self._child = context.Process(
            target=_serve, args=(job_in, answer_out, (self._jobs, self._answers)), daemon=True, name="upexdyn-plot"
        )
        self._child.start()
        job_in.close()  # the child's ends: an end left open here would hide the child's exit from recv()
        answer_out.close()

    def draw(self, outcome: Outcome, path: Path) -> None:
        """Hand over the figure of ``outcome`` for ``path``; :meth:`finish` waits until it is written."""
        # the figure needs neither the states (a muscle run's are megabytes) nor the motion
        slim = replace(outcome, states_columns={}, motion=None)
        if self._child is not None:
            try:
                self._jobs.send((slim, Path(path)))
                self._pending = slim, Path(path)
                return
            except (OSError, ValueError):  # the child is gone: draw it here
                self._stop()
        plot_run(slim, Path(path))

    def finish(self) -> None:
        """Wait until the figure handed over is written; raises what drawing it raised."""
        if self._pending is None:
            return
        outcome, path = self._pending
        self._pending = None
        try:
            kind, value = self._answers.recv()
        except (EOFError, OSError):  # the child ended without an answer: draw it here after all
            self._stop()
            plot_run(outcome, path)
            return
        self._stop()
        if kind == "error":
            raise value

    def close(self) -> None:
        """End the child at once if it is still there (a run that failed, or one that drew no figure)."""
        if self._child is not None and self._child.is_alive():
            self._child.terminate()
        self._stop()

    def _stop(self) -> None:
        if self._child is None:
            return
        for end in (self._jobs, self._answers):
            end.close()
        self._child.join()  # it has answered, or was told to end: it is ending
        self._child = None


def _serve(jobs: Any, answers: Any, parents: tuple[Any, Any]) -> None:
    """In the child: matplotlib first, then one figure. SIGTERM (the parent's handler) ends it at once; SIGINT,
    which a terminal sends to every process of the group, is the parent's to act on."""
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    for end in parents:  # the parent's ends, copied by the fork: open here, the parent's exit is no end of file
        end.close()
    from upexdyn_mj.harness.plotting import load_matplotlib

    load_matplotlib()
    try:
        outcome, path = jobs.recv()
    except (EOFError, OSError):  # the parent ended, or closed without a figure
        return
    try:
        plot_run(outcome, path)
        answer: tuple[str, Any] = ("done", None)
    except Exception as error:  # handed to the parent, which raises it
        answer = ("error", error)
    answers.send(answer)
