"""Progress bars for long work (OpenSim sampling, path fitting, reference runs): tqdm on stderr, with
an estimate of the time left, drawn only where someone watches.

A bar is drawn when its caller asks for one, stderr is a terminal and ``upexdyn-run --quiet`` (or
:func:`set_quiet`) did not silence them; logs and CI get none.
"""

from __future__ import annotations

import sys
from collections.abc import Iterable, Iterator
from typing import TypeVar

__all__ = ["bar", "set_quiet", "shown"]

_T = TypeVar("_T")
_QUIET = False


def set_quiet(quiet: bool) -> None:
    """Silence (or allow again) every progress bar of this process."""
    global _QUIET
    _QUIET = quiet


def shown(requested: bool = True) -> bool:
    """Whether a bar the caller asks for (``requested``) is drawn."""
    return requested and not _QUIET and sys.stderr.isatty()


def bar(
    items: Iterable[_T], *, desc: str, unit: str, requested: bool = True, total: int | None = None, leave: bool = False
) -> Iterator[_T]:
    """``items``, with a bar over them where :func:`shown`."""
    from tqdm import tqdm  # here: importing it costs 0.05-0.1 s that a command without bars need not pay

    return iter(
        tqdm(items, desc=desc, unit=unit, total=total, leave=leave, file=sys.stderr, disable=not shown(requested))
    )
