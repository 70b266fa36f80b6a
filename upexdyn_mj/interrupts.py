"""SIGINT and SIGTERM end the process within a moment, leaving complete results or none.

Python runs a signal handler in the main thread, between bytecodes. The default one raises
``KeyboardInterrupt``, which unwinds through ``ThreadPoolExecutor``'s exit: that waits for every MuJoCo
thread to finish its whole run (a Ctrl-C 10 s into the ms41 module 2 elbow run took 17.6 s more to
end, with a traceback). The handler :func:`install` puts in its place ends the process from where it
is instead: it removes the partial outputs registered with :func:`register`, ends the child processes
(the report's workers), lets the caller say what happened, and calls ``os._exit`` with
:data:`EXIT_CODE`. Threads in C are not waited for: nothing they hold is kept. Work that keeps the GIL
for long (OpenSim's forward integration) runs in a child process (:func:`in_child`), so that the
handler can run at all.

What must not be cut in two (moving a complete set of files into place) runs under :func:`deferred`:
a signal during it is acted on as soon as it ends. The simulated time a run has reached
(:func:`reached`) is handed to the caller's report, so it can say where the run stopped.
"""

from __future__ import annotations

import os
import pickle
import shutil
import signal
import sys
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from types import FrameType
from typing import Any, TypeVar

__all__ = [
    "EXIT_CODE",
    "SIGNALS",
    "install",
    "handled",
    "register",
    "unregister",
    "deferred",
    "reached",
    "reached_s",
    "written",
    "before_workers",
    "leave_to_parent",
    "in_child",
]

EXIT_CODE = 130
"""128 + SIGINT: what a shell reports for a command ended by Ctrl-C"""
SIGNALS = (signal.SIGINT, signal.SIGTERM)

_T = TypeVar("_T")
_partials: list[Path] = []
_written: list[Path] = []
_reached: dict[int, float] = {}
_deferring = 0
_pending = False
_report: Callable[[float | None, list[Path]], None] | None = None


def install(report: Callable[[float | None, list[Path]], None]) -> None:
    """From now on SIGINT and SIGTERM end the process with :data:`EXIT_CODE`, after the partial outputs
    are removed and ``report`` was called with the simulated time reached [s] (None where none is known)
    and the results moved into place complete before the signal (:func:`written`).

    Only the main thread may install it (Python's rule for signal handlers).
    """
    global _report
    _report = report
    for number in SIGNALS:
        signal.signal(number, _on_signal)


def handled() -> bool:
    """Whether :func:`install` was called: this process ends itself on a signal (the ``upexdyn-run`` command)."""
    return _report is not None


def before_workers() -> None:
    """Call before starting worker processes (``multiprocessing``).

    ``os._exit`` skips multiprocessing's finalizers, so its resource tracker, a process of its own
    that outlives this one, removes the pool's semaphores itself and warns of each "leaked semaphore"
    on stderr, after the one line. The exit is deliberate and the semaphores are removed: the tracker,
    which reads ``PYTHONWARNINGS`` when it starts, is told to keep that warning to itself.
    """
    quiet = "ignore::UserWarning:multiprocessing.resource_tracker"
    given = os.environ.get("PYTHONWARNINGS", "")
    if quiet not in given.split(","):
        os.environ["PYTHONWARNINGS"] = f"{given},{quiet}" if given else quiet


def in_child(function: Callable[..., _T], /, *args: Any, **kwargs: Any) -> _T:
    """``function(*args, **kwargs)``, where a signal can end it: in a forked child process once
    :func:`install` was called, else here.

    For work that keeps the GIL throughout: OpenSim's SWIG layer never lets go of it, so no Python
    handler runs until ``Manager.integrate`` returns (a Ctrl-C 15 s into ``gravity --engine opensim
    --muscles passive`` ended the process 140 s later). Here the process waits on a pipe, which a
    signal interrupts; its handler ends the child with SIGTERM. The result (or the exception) comes
    back pickled.
    """
    if _report is None:
        return function(*args, **kwargs)
    import multiprocessing

    context = multiprocessing.get_context("fork")  # the child needs what this process has loaded, not a new one
    receive, send = context.Pipe(duplex=False)
    child = context.Process(target=_serve, args=(send, function, args, kwargs), daemon=True)
    # a signal between the fork and multiprocessing's note of the child would leave the child unended (it held
    # the command's output open); held back here, it reaches the handler once the child can be found
    held = signal.pthread_sigmask(signal.SIG_BLOCK, SIGNALS)
    try:
        child.start()
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, held)
    send.close()
    try:
        kind, value = receive.recv()
    except EOFError:
        child.join()
        raise RuntimeError(
            f"the child process running {function.__name__} ended with exit code {child.exitcode} and no result"
        ) from None
    child.join()
    if kind == "error":
        raise value
    return value


def _serve(send: Any, function: Callable[..., Any], args: tuple, kwargs: dict) -> None:  # type: ignore[type-arg]
    """In the child: SIGTERM from the parent ends it at once, SIGINT (the terminal's, to every process of
    the group) is the parent's to act on."""
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, SIGNALS)  # held back by the parent across the fork
    try:
        answer: tuple[str, Any] = ("result", function(*args, **kwargs))
    except BaseException as error:
        answer = ("error", error)
    try:
        if answer[0] == "error":  # an exception whose class takes other arguments than it keeps does not unpickle
            pickle.loads(pickle.dumps(answer[1]))
        send.send(answer)
    except Exception as error:
        from upexdyn_mj.errors import UpexdynError

        kind = UpexdynError if isinstance(answer[1], UpexdynError) else RuntimeError  # still one line to the user
        send.send(("error", kind(str(answer[1]) if kind is UpexdynError else f"{function.__name__}: {error}")))


def leave_to_parent() -> None:
    """For a worker process: ignore SIGINT, which a terminal sends to the whole process group, so that
    only the parent acts on it (its handler ends the workers with SIGTERM)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def register(path: Path) -> None:
    """Remove ``path`` (a file or a folder) if the process is interrupted before :func:`unregister`."""
    _partials.append(Path(path))


def unregister(path: Path) -> None:
    if Path(path) in _partials:
        _partials.remove(Path(path))


def written(path: Path) -> None:
    """``path``, a result, is in place and complete: an interrupt after this does not make it "nothing written"."""
    _written.append(Path(path))


@contextmanager
def deferred() -> Iterator[None]:
    """A block a signal does not cut short: one that arrives during it ends the process after it."""
    global _deferring
    _deferring += 1
    try:
        yield
    finally:
        _deferring -= 1
        if _pending and not _deferring:
            _end()


def reached(time_s: float | None) -> None:
    """The calling thread's run has reached simulated time ``time_s`` [s]; None: it has ended."""
    if time_s is None:
        _reached.pop(threading.get_ident(), None)
    else:
        _reached[threading.get_ident()] = float(time_s)


def reached_s() -> float | None:
    """The simulated time every run under way has reached [s] (the least of them), None where none is.

    A thread that has ended (a run that raised leaves its last time behind) is not under way.
    """
    alive = {thread.ident for thread in threading.enumerate()}
    return min((t for ident, t in _reached.items() if ident in alive), default=None)


def _on_signal(number: int, frame: FrameType | None) -> None:
    global _pending
    if _pending and not _deferring:  # a second Ctrl-C while the first one's handler runs: it is ending already
        return
    _pending = True
    if not _deferring:
        _end()


def _end() -> None:
    for path in reversed(_partials):
        if path.is_dir() and not path.is_symlink():
            shutil.rmtree(path, ignore_errors=True)
        else:
            path.unlink(missing_ok=True)
    if (multiprocessing := sys.modules.get("multiprocessing")) is not None:  # else there are no children
        for child in multiprocessing.active_children():
            child.terminate()
    try:
        if _report is not None:
            # a set written inside a partial folder (the report's runs) went with it
            _report(reached_s(), [path for path in _written if path.exists()])
    finally:
        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except (OSError, ValueError):  # a closed pipe: nothing more to say to it
                pass
        os._exit(EXIT_CODE)
