"""MuJoCo's warnings kept off the console and out of ``MUJOCO_LOG.TXT``, while :func:`quiet` blocks run.

MuJoCo reports a warning (``mj_warning``: a NaN, infinite or huge ``qpos``, ``qvel`` or ``qacc``, a bad
control, a full constraint arena) twice: it counts it in ``mjData.warning`` (per ``mjtWarning``, with
the index of the DOF or actuator as ``lastinfo``), and its default handler prints a line on standard
error and appends it to ``MUJOCO_LOG.TXT`` in the working directory. Inside :func:`quiet` the second
goes to :func:`_record` instead (``mju_user_warning``, process-wide like every MuJoCo callback): the
text is kept (:func:`recent_warnings`) and logged at DEBUG level to the ``upexdyn_mj.mujoco`` logger,
and the counters, which are per ``MjData`` and so per run, are what a run's diagnosis reads
(:func:`warning_counts`).

The harness runs each simulation inside :func:`quiet`; nothing is installed on import, and
:func:`upexdyn_mj.installed` leaves MuJoCo's handler alone. A handler of the user's own is never
replaced; :func:`use_mujoco_default` keeps MuJoCo's own printing and log file everywhere.
"""

from __future__ import annotations

import logging
import threading
from collections import deque
from collections.abc import Iterator
from contextlib import contextmanager

import mujoco

__all__ = ["quiet", "use_mujoco_default", "recent_warnings", "warning_counts", "KEPT"]

KEPT = 100
"""how many of the latest warning texts :func:`recent_warnings` keeps"""

_LOGGER = logging.getLogger("upexdyn_mj.mujoco")
_RECENT: deque[str] = deque(maxlen=KEPT)
_LOCK = threading.Lock()
_STATE = {"users": 0, "mujoco_default": False}
_SAVED: list[object] = []  # the handler found by the first block to enter, put back by the last to leave


def _record(text: str) -> None:
    """MuJoCo's ``mju_user_warning``: called from C, in whichever thread steps (a ``mujoco.rollout``
    thread too), holding the GIL.

    It must not raise: an exception here becomes ``mju_error`` inside MuJoCo.
    """
    try:
        _RECENT.append(text)
        _LOGGER.debug("MuJoCo: %s", text)
    except Exception:  # a lost log line beats an aborted simulation
        pass


@contextmanager
def quiet() -> Iterator[None]:
    """While the block runs, MuJoCo's warnings are recorded (:func:`recent_warnings`), not printed or
    written to ``MUJOCO_LOG.TXT``.

    Blocks may nest or run in several threads at once: the first to enter installs the handler if
    MuJoCo's default is in place (none of the user's own, and :func:`use_mujoco_default` not asked for),
    the last to leave puts back what it found.
    """
    with _LOCK:
        if _STATE["users"] == 0:
            found = mujoco.get_mju_user_warning()
            _SAVED[:] = [found]
            if found is None and not _STATE["mujoco_default"]:
                mujoco.set_mju_user_warning(_record)
        _STATE["users"] += 1
    try:
        yield
    finally:
        with _LOCK:
            _STATE["users"] -= 1
            if _STATE["users"] == 0 and mujoco.get_mju_user_warning() is _record:
                mujoco.set_mju_user_warning(_SAVED[0])


def use_mujoco_default(enabled: bool = True) -> None:
    """``enabled``: from now on :func:`quiet` leaves MuJoCo's own handler in place (each warning on
    standard error and in ``MUJOCO_LOG.TXT`` of the working directory), and a block running now
    gives it back at once; ``False``: :func:`quiet` records them again."""
    with _LOCK:
        _STATE["mujoco_default"] = enabled
        if enabled and mujoco.get_mju_user_warning() is _record:
            mujoco.set_mju_user_warning(None)
        elif not enabled and _STATE["users"] and mujoco.get_mju_user_warning() is None:
            mujoco.set_mju_user_warning(_record)


def recent_warnings() -> tuple[str, ...]:
    """The texts of the last :data:`KEPT` warnings MuJoCo gave inside :func:`quiet`, oldest first,
    from every thread (which run each came from is in its ``MjData``: :func:`warning_counts`)."""
    return tuple(_RECENT)


def warning_counts(data: mujoco.MjData) -> dict[str, tuple[int, int]]:
    """``data``'s warnings that occurred: ``mjtWarning`` name (``mjWARN_BADQACC``) -> (number, lastinfo).

    ``lastinfo`` is the index the warning names: the qpos address for ``mjWARN_BADQPOS``, the DOF for
    ``mjWARN_BADQVEL`` and ``mjWARN_BADQACC``, the actuator for ``mjWARN_BADCTRL``. A reset
    (``mj_resetData``, which MuJoCo does on a bad qpos, qvel or qacc) zeroes the others.
    """
    out = {}
    for kind in mujoco.mjtWarning.__members__.values():
        if kind == mujoco.mjtWarning.mjNWARNING:
            continue
        stat = data.warning[kind]
        if stat.number:
            out[kind.name] = (int(stat.number), int(stat.lastinfo))
    return out
