"""Progress of one long simulation: a bar with the time left, once a run is estimated at over a minute.

The estimate is the wall time so far over the simulated time so far, times the simulated time left; it is
taken again after every chunk (:data:`upexdyn_mj.harness.chunks.CHUNK_S`), so a run that slows
down part way (the path engine computing every stage) gets its bar then. Drawn only where
:func:`upexdyn_mj.progress.shown` (a terminal, not ``--quiet``).
"""

from __future__ import annotations

import sys
import time
from typing import TYPE_CHECKING

from upexdyn_mj.progress import shown

if TYPE_CHECKING:
    from tqdm import tqdm

__all__ = ["RunProgress", "SHOW_OVER_S"]

SHOW_OVER_S = 60.0
"""[s wall] a run estimated to take longer than this in all shows its progress"""


class RunProgress:
    """Call with the simulated time done [s] after each chunk; :meth:`close` at the end."""

    def __init__(self, duration_s: float, desc: str = "simulating", *, show_over_s: float = SHOW_OVER_S) -> None:
        self.duration_s = duration_s
        self.desc = desc
        self.show_over_s = show_over_s
        self.began = time.perf_counter()
        self.bar: tqdm | None = None  # type: ignore[type-arg]

    def estimated_total_s(self, done_s: float) -> float:
        """[s wall] the whole run's time as estimated with ``done_s`` of it simulated."""
        spent = time.perf_counter() - self.began
        return spent * self.duration_s / done_s if done_s > 0 else 0.0

    def __call__(self, done_s: float) -> None:
        if self.bar is None:
            if not shown() or self.estimated_total_s(done_s) <= self.show_over_s:
                return
            from tqdm import tqdm  # imported for a bar only (0.05-0.1 s)

            # initial: tqdm's rate, and so the time left, counts the time from here on only; a tick comes once
            # per chunk, each worth drawing (mininterval 0)
            self.bar = tqdm(
                total=round(self.duration_s, 6),
                initial=round(done_s, 6),
                desc=self.desc,
                unit="s simulated",
                file=sys.stderr,
                leave=False,
                mininterval=0.0,
                bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.2f}/{total:.2f} s simulated "
                "[{elapsed}<{remaining} left]",
            )
            return
        self.bar.update(round(done_s, 6) - self.bar.n)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
            self.bar = None
