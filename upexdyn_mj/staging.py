"""Outputs written aside and moved into place only when complete: a set of files is all new or all old.

A set is written into ``.<name>.partial-<pid>`` beside its destination (the same file system, so the
move is a rename). When the writing ends without error the set moves into place under
:func:`upexdyn_mj.interrupts.deferred`; on an error, or a signal (:mod:`upexdyn_mj.interrupts`),
the partial copy is removed and the destination is as it was. A ``.partial-``/``.old-`` entry left
by a process that no longer runs (killed with SIGKILL) is removed by the next set of that name:
hidden, it is never taken for results, and the next writer does not trip over it.
"""

from __future__ import annotations

import os
import shutil
from collections.abc import Iterable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path

from upexdyn_mj import interrupts
from upexdyn_mj.errors import OutputExists

__all__ = ["staged_folder", "staged_files", "write_text_whole"]


@contextmanager
def staged_folder(
    destination: Path, members: Iterable[str], *, overwrite: bool = False, result: bool = True
) -> Iterator[Path]:
    """A new folder to write the set of ``destination`` into; it becomes ``destination`` when the block ends.

    ``members``: every name the set can hold. With ``overwrite`` each of them that ``destination``
    holds is replaced or removed, so no file of an earlier set stays beside the new ones; without,
    any of them there raises :class:`OutputExists`. Other entries of ``destination`` stay. ``result``:
    the set is a result (not a cache), which an interrupted process names as written.
    """
    destination, members = _through_link(Path(destination)), tuple(members)
    existing = [destination / m for m in members if _exists(destination / m)]
    if existing and not overwrite:
        raise OutputExists(f"{existing[0]} exists; pass --overwrite to replace it")
    work = _partial(destination)
    destination.parent.mkdir(parents=True, exist_ok=True)
    interrupts.register(work)
    try:
        work.mkdir()
        yield work
        with interrupts.deferred():
            _move_in(work, destination, members)
            if result:
                interrupts.written(destination)
    finally:
        shutil.rmtree(work, ignore_errors=True)
        interrupts.unregister(work)


@contextmanager
def staged_files(targets: Sequence[Path], *, overwrite: bool = False, result: bool = True) -> Iterator[list[Path]]:
    """Partial paths beside each of ``targets`` to write; all of them are renamed to ``targets`` when the
    block ends without error (its suffix kept: ``.demo.partial-<pid>.xml``, so readers that go by it
    read it), none when it raises. ``result``: as for :func:`staged_folder`."""
    targets = [_through_link(Path(t)) for t in targets]
    if not overwrite and (existing := [t for t in targets if _exists(t)]):
        raise OutputExists(f"{existing[0]} exists; pass --overwrite to replace it")
    works = [t.parent / f".{t.stem}.partial-{os.getpid()}{t.suffix}" for t in targets]
    for target, work in zip(targets, works, strict=True):
        _remove_stale(target.parent, f".{target.stem}")
        interrupts.register(work)
    try:
        yield works
        with interrupts.deferred():
            for work, target in zip(works, targets, strict=True):
                os.replace(work, target)
                if result:
                    interrupts.written(target)
    finally:
        for work in works:
            work.unlink(missing_ok=True)
            interrupts.unregister(work)


def write_text_whole(path: Path, text: str, *, result: bool = True) -> None:
    """``path`` holds ``text`` or what it held before, never a part of it."""
    with staged_files([path], overwrite=True, result=result) as (work,):
        work.write_text(text)


def _through_link(path: Path) -> Path:
    """What a symbolic link names: the set is written there, on its file system (a rename does not cross one)."""
    return path.resolve() if path.is_symlink() else path


def _exists(path: Path) -> bool:
    return path.exists() or path.is_symlink()


def _partial(destination: Path) -> Path:
    _remove_stale(destination.parent, f".{destination.name}")
    work = destination.parent / f".{destination.name}.partial-{os.getpid()}"
    if _exists(work):  # this process's own, from a block that raised before it could remove it
        shutil.rmtree(work, ignore_errors=True)
    return work


def _move_in(work: Path, destination: Path, members: tuple[str, ...]) -> None:
    if not _exists(destination):
        os.rename(work, destination)
        return
    old = destination.parent / f".{destination.name}.old-{os.getpid()}"
    old.mkdir()
    for name in members:
        if _exists(destination / name):
            os.rename(destination / name, old / name)
    for entry in work.iterdir():
        os.rename(entry, destination / entry.name)
    shutil.rmtree(old, ignore_errors=True)


def _remove_stale(folder: Path, prefix: str) -> None:
    """Remove ``<prefix>.partial-<pid>*`` and ``<prefix>.old-<pid>`` in ``folder`` of processes that have ended."""
    if not folder.is_dir():
        return
    for entry in folder.iterdir():
        for kind in (".partial-", ".old-"):
            head, _, tail = entry.name.partition(kind)
            pid = tail.split(".")[0]
            if head == prefix and pid.isdigit() and not _running(int(pid)):
                if entry.is_dir() and not entry.is_symlink():
                    shutil.rmtree(entry, ignore_errors=True)
                else:
                    entry.unlink(missing_ok=True)


def _running(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process
        return True
    return True
