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

Compiled code is cached on disk (:data:`CACHE`), so it must not hold anything
that differs between processes. The table's address does: compiled code gets it
from :attr:`Registry.compiled_address`, a reference to a process symbol
(``llvmlite.binding.add_symbol``) that LLVM resolves when the code is loaded,
from the cache or freshly compiled, in each process. A Python int global would
be frozen into the cached code as a constant: another process's address.
"""

from __future__ import annotations

import functools
import hashlib
import os
import threading
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import llvmlite.binding as ll
import numpy as np
from llvmlite import ir
from numba import carray, njit, types
from numba.core import caching, cgutils
from numba.extending import intrinsic

from converters.stamps import library_stamp
from upexdyn_mj.errors import CapacityExceeded

if TYPE_CHECKING:
    import mujoco

__all__ = ["Registry", "Registration", "find", "row", "pointer", "address_of", "SLOTS", "CACHE"]

SLOTS = 256

_HERE = Path(__file__).resolve().parent
_COMPILED = tuple(
    _HERE / f"{name}.py"
    for name in (
        "registry",
        "restraints",
        "muscles",
        "schutte1993",
        "millard2012",
        "quintic",
        "opensim_paths/engine",
        "opensim_paths/forces",
        "opensim_paths/geometry",
        "opensim_paths/produced_forces",
        "opensim_paths/wrapping",
        "opensim_paths/kept_wraps",
        "opensim_paths/between_steps",
        "wraps/ellipsoid",
        "wraps/ellipsoid_math",
        "wraps/ellipsoid_surface",
        "wraps/ellipsoid_tangent",
        "wraps/sphere_cylinder",
        "wraps/cylinder_spiral",
        "wraps/wrap_math",
        "wraps/torus",
        "wraps/torus_math",
    )
)
"""the modules whose functions numba caches"""
_SOURCES = (*sorted(_HERE.rglob("*.py")), _HERE.parents[1] / "converters" / "mjcf" / "schema.py")
"""what their compiled code depends on: each other (calls, intrinsics, constants), the rest of the runtime (a
module they come to import is covered before anyone lists it) and the schema's kind codes"""
_LIBRARIES = ("mujoco", "numpy")
"""struct layouts and enum values (mujoco) and array semantics (numpy) the compiled code is built against; numba's
own version is in its index already"""


@functools.cache
def _sources_digest() -> str:
    """One hash of every file in :data:`_SOURCES` and of :data:`_LIBRARIES`' versions, taken at the process's first
    cache look-up."""
    digest = hashlib.sha256(library_stamp(*_LIBRARIES).encode())
    for path in _SOURCES:
        digest.update(path.name.encode())
        digest.update(path.read_bytes() if path.exists() else b"missing")
    return digest.hexdigest()


class _RuntimeSources:
    """Mixin for numba's cache locators, for functions of the runtime's compiled modules only.

    numba stamps a cached function with its own file alone: a cached muscle callback
    would survive an edit of the muscle model it inlines from another module (numba's
    documented limitation). The stamp here covers every file in :data:`_SOURCES`.
    """

    @classmethod
    def from_function(cls, py_func: Callable[..., Any], py_file: str) -> Any:
        if Path(os.path.realpath(py_file)) not in _COMPILED:
            return None
        return super().from_function(py_func, py_file)  # type: ignore[misc]

    def get_source_stamp(self) -> Any:
        return super().get_source_stamp(), _sources_digest()  # type: ignore[misc]


def _numba_caching(name: str) -> Any:
    return getattr(caching, name, None) or getattr(caching, f"_{name}")  # older numba: private names


class _ProjectCache:
    """Mixin for numba's in-tree locator: the project's cache folder instead of ``__pycache__`` beside
    the module, so that an installed package is never written to (:func:`upexdyn_mj.config.cache_dir`,
    ``UPEXDYN_CACHE``)."""

    def __init__(self, py_func: Callable[..., Any], py_file: str) -> None:
        from upexdyn_mj.config import cache_dir

        super().__init__(py_func, py_file)  # type: ignore[call-arg]
        self._cache_path = str(cache_dir() / "numba" / self.get_suitable_cache_subpath(py_file))  # type: ignore[attr-defined]


def _install_locators() -> bool:
    """Put the runtime's locators first in numba's list (once per process); True: cache.

    In order: ``NUMBA_CACHE_DIR`` if set, else the project's cache folder, else (not writable)
    numba's user-wide folder; each with the stamp of :class:`_RuntimeSources`.
    """
    classes = _numba_caching("CacheImpl")._locator_classes  # shared by every cache implementation: edit in place
    if not any(issubclass(c, _RuntimeSources) for c in classes):
        user, in_tree, user_wide = (
            _numba_caching(f"{kind}CacheLocator") for kind in ("UserProvided", "InTree", "UserWide")
        )
        classes[:0] = [
            type("RuntimeUserProvidedCacheLocator", (_RuntimeSources, user), {}),
            type("RuntimeProjectCacheLocator", (_RuntimeSources, _ProjectCache, in_tree), {}),
            type("RuntimeUserWideCacheLocator", (_RuntimeSources, user_wide), {}),
        ]
    return True


def _install_loader() -> None:
    """numba's cache look-up, without its refresh of the target context for the runtime's own functions.

    numba refreshes the CPU target before every look-up: the process's first refresh imports and installs
    every typing and lowering implementation numba has (scipy.linalg and every installed package's entry
    points among them), some 0.3-0.5 s of a user's first command, of which loading compiled code needs
    only the runtime library's symbols (NRT's), which the code calls. A miss compiles as ever, and numba's
    compiler refreshes the target itself before it compiles.
    """
    cache_class = _numba_caching("Cache")
    if getattr(cache_class.load_overload, "_runtime_loader", False):
        return
    full = cache_class.load_overload

    def load_overload(self: Any, sig: Any, target_context: Any) -> Any:
        if not isinstance(self._impl.locator, _RuntimeSources):
            return full(self, sig, target_context)
        from numba.core.runtime import rtsys

        rtsys.initialize(target_context)
        with self._guard_against_spurious_io_errors():
            return self._load_overload(sig, target_context)

    load_overload._runtime_loader = True  # type: ignore[attr-defined]
    cache_class.load_overload = load_overload


CACHE = _install_locators()
"""``cache=`` of every numba function of the runtime (importing this module installs the stamp)"""
_install_loader()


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


def _symbol_address(symbol: str) -> Any:
    """An intrinsic: the address of the process symbol ``symbol``, as int64 (resolved when the code is loaded)."""

    @intrinsic
    def symbol_address(typingctx):  # type: ignore[no-untyped-def]
        def codegen(context, builder, signature, args):  # type: ignore[no-untyped-def]
            table = builder.module.globals.get(symbol)
            if table is None:  # an external declaration: the loader finds the symbol add_symbol gave
                table = ir.GlobalVariable(builder.module, ir.IntType(64), name=symbol)
                table.align = 8
            return builder.ptrtoint(table, cgutils.intp_t)

        return types.int64(), codegen

    return symbol_address


# One signature each, compiled (or loaded) at import: with the column count a literal, each registry's
# callers would add a signature, and numba's cache index of a function with several is not safe against
# two processes saving at once (each may number its entry 1).
@njit(types.int64(types.int64, types.int64, types.int64), cache=CACHE)
def find(table_address: int, columns: int, d_address: int) -> int:
    """The slot of the registry at ``table_address`` that holds ``d_address``, -1 if none."""
    table = carray(pointer(table_address), (SLOTS, columns), np.int64)
    for slot in range(SLOTS):
        if table[slot, 0] == d_address:
            return slot
    return -1


@njit(types.int64[::1](types.int64, types.int64, types.int64), cache=CACHE)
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


_TABLES: dict[str, tuple[np.ndarray, threading.Lock]] = {}
"""per symbol, the one table of the process and its lock: loaded code keeps the address until the process ends"""


class Registry:
    """An int64 table of :data:`SLOTS` rows of ``columns``: ``[mjData address, ...]``.

    Compiled code reads the table at :attr:`compiled_address` (call it: an intrinsic
    without arguments); :attr:`address` is the same address for Python. Every
    Registry of one ``what`` in a process shares one table (a module imported again
    gets the table its loaded callbacks already read).
    """

    def __init__(self, columns: int, what: str) -> None:
        self.columns, self.what = columns, what
        symbol = f"upexdyn_mj_{what}_registry"
        if symbol not in _TABLES:
            table = np.zeros((SLOTS, columns), dtype=np.int64)
            ll.add_symbol(symbol, table.ctypes.data)  # before any code that reads it is loaded
            _TABLES[symbol] = table, threading.Lock()
        self.table, self._lock = _TABLES[symbol]
        if self.table.shape[1] != columns:
            raise AssertionError(
                f"the {what} registry has {self.table.shape[1]} columns in this process, not {columns}"
            )  # two versions of the runtime in one process: a bug
        self.address: int = self.table.ctypes.data
        self.compiled_address = _symbol_address(symbol)

    def register(self, data: mujoco.MjData, row: Sequence[int], keep: Any = None) -> Registration:
        """Put ``[data address, *row]`` in a free slot; ``keep`` holds what the row's addresses point at."""
        if len(row) != self.columns - 1:
            raise AssertionError(
                f"{self.what} registry rows have {self.columns - 1} values after the address, got {len(row)}"
            )
        with self._lock:
            free = np.nonzero(self.table[:, 0] == 0)[0]
            if len(free) == 0:
                raise CapacityExceeded(
                    f"more than {SLOTS} MjData registered for {self.what} at once; close some Registrations"
                )
            slot = int(free[0])
            self.table[slot] = (data._address, *row)
        return Registration(self, slot, data, keep)

    def release(self, slot: int) -> None:
        with self._lock:
            self.table[slot] = 0
