"""How busy the machine was while a run was timed: the CPU time other processes took, and the load average.

A wall time means little without it: the same run gave MuJoCo "3x" OpenSim's speed on a loaded
machine and 7x quiet. What slows a timing is CPU that *other* processes take meanwhile, so the
measure is the machine's busy time (``/proc/stat``, every CPU) less this process's own CPU time
(every thread, and children it waited for), over the interval: a run with a like-for-like twin
keeps both cores of a 2-core machine busy itself, which is no load. Where ``/proc/stat`` is absent
(macOS, BSD), the 1-minute load average less our own use stands in: coarse, as it lags a minute.

Take a :func:`sample` at the start and the end of the timed interval; :meth:`MachineLoad.between`
gives the figure. A sample costs about 0.1 ms (one line of ``/proc/stat`` and two system calls;
``benchmarks/provenance_cost.py``).
"""

from __future__ import annotations

import os
import time
from dataclasses import asdict, dataclass

__all__ = ["LoadSample", "MachineLoad", "sample", "LOADED_OTHERS_CORES", "PROC_STAT"]

LOADED_OTHERS_CORES = 0.25
"""Other processes using more than this many cores on average [cores] make a timing "loaded".

Why a quarter of a core: a timed run and its like-for-like twin (in threads) use both cores of the
project's 2-core machines, so a quarter core that others take is an eighth of the machine, and the
run waits about an eighth longer, or more (shared caches, preemption): as large as the differences
its timings are read for. On the project's 2-core machine a loaded run gave MuJoCo 3x OpenSim's
speed, the same run quiet 7x (issue 19). With more cores than a run uses the threshold is cautious:
others there need not take ours."""

PROC_STAT = "/proc/stat"
_BUSY_FIELDS = (0, 1, 2, 5, 6, 7)
"""user, nice, system, irq, softirq, steal of ``/proc/stat``'s ``cpu`` line (guest time is inside user;
idle and iowait are idle; steal is CPU the hypervisor gave to another machine, so load too)"""


@dataclass(frozen=True)
class LoadSample:
    """The machine and this process at one instant."""

    wall_s: float
    """:func:`time.perf_counter` [s]"""
    own_cpu_s: float
    """this process's user and system CPU time, every thread, and its waited-for children's [s]"""
    busy_cpu_s: float | None
    """every CPU's busy time since boot, summed [s]; None without ``/proc/stat``"""
    load_average: tuple[float, float, float] | None
    """1, 5 and 15-minute load averages [runnable tasks]; None where the system gives none"""


@dataclass(frozen=True)
class MachineLoad:
    """How much CPU other processes took over a timed interval, and the load averages around it."""

    interval_s: float
    cores: int
    own_cores: float
    """this process's CPU time over the interval [cores on average]"""
    others_cores: float | None
    """other processes' CPU time over the interval [cores on average]; None where nothing measures it"""
    resolution_cores: float
    """how far ``others_cores`` may be off [cores]: the CPU counters' ticks (1/``SC_CLK_TCK`` s) at both ends"""
    load_average_start: tuple[float, float, float] | None
    load_average_end: tuple[float, float, float] | None
    source: str
    """``/proc/stat``, ``load average`` (the fallback) or ``none``"""

    @property
    def loaded(self) -> bool | None:
        """Others took more than :data:`LOADED_OTHERS_CORES` beyond the measure's resolution; None: unknown."""
        if self.others_cores is None:
            return None
        return self.others_cores - self.resolution_cores > LOADED_OTHERS_CORES

    def describe(self) -> str:
        """One phrase, e.g. "other processes used 0.91 of 2 cores on average (loaded)"."""
        if self.others_cores is None:
            return "machine load not measured"
        state = "loaded" if self.loaded else "quiet"
        how = "" if self.source == PROC_STAT else f", from the {self.source}"
        return f"other processes used {self.others_cores:.2f} of {self.cores} cores on average ({state}{how})"

    def as_dict(self) -> dict:
        """As ``metrics.json`` holds it (load averages as lists), with the verdict and its threshold."""
        values = {k: list(v) if isinstance(v, tuple) else v for k, v in asdict(self).items()}
        return {**values, "loaded": self.loaded, "loaded_above_cores": LOADED_OTHERS_CORES}

    @classmethod
    def from_dict(cls, values: dict) -> MachineLoad:
        """The load as :meth:`as_dict` wrote it into ``metrics.json``."""

        def triple(v: list[float] | None) -> tuple[float, float, float] | None:
            return None if v is None else (float(v[0]), float(v[1]), float(v[2]))

        return cls(
            float(values["interval_s"]),
            int(values["cores"]),
            float(values["own_cores"]),
            None if values["others_cores"] is None else float(values["others_cores"]),
            float(values["resolution_cores"]),
            triple(values["load_average_start"]),
            triple(values["load_average_end"]),
            str(values["source"]),
        )

    @classmethod
    def between(cls, start: LoadSample, end: LoadSample) -> MachineLoad:
        """The load from ``start`` to ``end``, two samples of this process."""
        interval = max(end.wall_s - start.wall_s, 1e-9)
        cores = os.cpu_count() or 1
        own = (end.own_cpu_s - start.own_cpu_s) / interval
        tick_s = 1.0 / _clock_ticks_per_s()
        if start.busy_cpu_s is not None and end.busy_cpu_s is not None:
            others: float | None = (end.busy_cpu_s - start.busy_cpu_s) / interval - own
            # each CPU's counter and our own clock are read to a tick, at both ends
            resolution, source = (2 * cores + 2) * tick_s / interval, PROC_STAT
        elif end.load_average is not None:
            others, resolution, source = end.load_average[0] - own, 0.0, "load average"
        else:
            others, resolution, source = None, 0.0, "none"
        if others is not None:
            others = min(max(others, 0.0), float(cores))
        return cls(interval, cores, own, others, resolution, start.load_average, end.load_average, source)


def sample() -> LoadSample:
    """Now: the wall clock, our CPU time, the machine's busy time and the load average."""
    times = os.times()
    return LoadSample(
        time.perf_counter(),
        times.user + times.system + times.children_user + times.children_system,
        _busy_cpu_s(read_proc_stat()),
        _load_average(),
    )


def read_proc_stat() -> str | None:
    """The first line of ``/proc/stat`` (every CPU's time, in ticks), or None where there is none."""
    try:
        with open(PROC_STAT) as stat:
            return stat.readline()
    except OSError:
        return None


def _busy_cpu_s(line: str | None) -> float | None:
    fields = (line or "").split()
    if len(fields) < 9 or fields[0] != "cpu":
        return None
    ticks = [int(v) for v in fields[1:]]
    return sum(ticks[k] for k in _BUSY_FIELDS) / _clock_ticks_per_s()


def _load_average() -> tuple[float, float, float] | None:
    try:
        return os.getloadavg()
    except (AttributeError, OSError):  # Windows has none; some systems cannot tell
        return None


def _clock_ticks_per_s() -> int:
    try:
        return int(os.sysconf("SC_CLK_TCK"))
    except (AttributeError, ValueError, OSError):
        return 100  # Linux's USER_HZ everywhere
