"""Registries of MjData for compiled callbacks without a C build: numba ``cfunc`` plus a table.

MuJoCo's callbacks are global C function pointers that receive ``(mjModel*,
mjData*)``. A numba ``cfunc`` cannot read struct fields by name, so each
``MjData`` a callback serves is *registered*: a row of an int64 table holds its
address (column 0) and the addresses and sizes of the arrays the callback
needs. The arrays of an MjData never move during its lifetime, so the row stays
valid until the :class:`Registration` is closed. The callback finds its row by
the ``mjData*`` it is given (:func:`find`), which keeps several MjData (and
models) usable at once. The restraints (:mod:`upexdyn_mj.runtime.restraints`) and the
muscles (:mod:`upexdyn_mj.runtime.muscles`) each keep one registry.
"""

from __future__ import annotations

import threading
from collections.abc import Sequence
from typing import Any

import mujoco
import numpy as np
from numba import carray, njit, types
from numba.core import cgutils
from numba.extending import intrinsic

__all__ = ["Registry", "Registration", "find", "row", "pointer", "address_of", "SLOTS"]

SLOTS = 256


@intrinsic
def pointer(typingctx, address):  # type: ignore[no-untyped-def]
    """Reinterpret an int64 address as ``void*`` inside compiled code."""
    sig = types.voidptr(types.int64)

    def codegen(context, builder, signature, args):  # type: ignore[no-untyped-def]
        return builder.inttoptr(args[0], cgutils.voidptr_t)

    return sig, codegen


@intrinsic
def address_of(typingctx, ptr):  # type: ignore[no-untyped-def]
    """The int64 address of a ``void*`` inside compiled code."""
    sig = types.int64(types.voidptr)

    def codegen(context, builder, signature, args):  # type: ignore[no-untyped-def]
        return builder.ptrtoint(args[0], cgutils.intp_t)

    return sig, codegen


@njit(cache=False)
def find(table_address: int, columns: int, d_address: int) -> int:
    """The slot of the registry at ``table_address`` that holds ``d_address``, -1 if none."""
    table = carray(pointer(table_address), (SLOTS, columns), np.int64)
    for slot in range(SLOTS):
        if table[slot, 0] == d_address:
            return slot
    return -1


@njit(cache=False)
def row(table_address: int, columns: int, slot: int) -> np.ndarray:
    """Row ``slot`` of the registry at ``table_address``."""
    return carray(pointer(table_address), (SLOTS, columns), np.int64)[slot]


class Registration:
    """Keeps the arrays one registered MjData's row points at alive; :meth:`close` when done."""

    def __init__(self, registry: Registry, slot: int, data: mujoco.MjData, keep: Any) -> None:
        self.registry, self.slot, self.data, self.keep = registry, slot, data, keep

    def close(self) -> None:
        self.registry.release(self.slot)

    def __enter__(self) -> Registration:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


class Registry:
    """An int64 table of :data:`SLOTS` rows of ``columns``: ``[mjData address, ...]``."""

    def __init__(self, columns: int, what: str) -> None:
        self.columns, self.what = columns, what
        self.table = np.zeros((SLOTS, columns), dtype=np.int64)
        self.address = self.table.ctypes.data
        self._lock = threading.Lock()

    def register(self, data: mujoco.MjData, row: Sequence[int], keep: Any = None) -> Registration:
        """Put ``[data address, *row]`` in a free slot; ``keep`` holds what the row's addresses point at."""
        if len(row) != self.columns - 1:
            raise ValueError(f"{self.what} registry rows have {self.columns - 1} values after the address, "
                             f"got {len(row)}")
        with self._lock:
            free = np.nonzero(self.table[:, 0] == 0)[0]
            if len(free) == 0:
                raise RuntimeError(f"more than {SLOTS} MjData registered for {self.what} at once; "
                                   "close some Registrations")
            slot = int(free[0])
            self.table[slot] = (data._address, *row)
        return Registration(self, slot, data, keep)

    def release(self, slot: int) -> None:
        with self._lock:
            self.table[slot] = 0
