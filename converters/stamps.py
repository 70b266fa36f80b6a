"""Stamps for cache keys: what a cached file was made from besides its inputs, the code and the libraries.

A cache keyed by its input file alone survives an edit of the code that converts it, and a cache keyed by a
hand-raised format number survives every edit nobody remembered to count. A stamp hashes the code itself, so
any change to what that code writes changes the key (at the price of a recomputation after a mere comment).
"""

from __future__ import annotations

import functools
import hashlib
import sys
from importlib import metadata
from pathlib import Path

__all__ = ["code_stamp", "library_stamp", "CONVERTERS"]

CONVERTERS = Path(__file__).resolve().parent
"""the converters package: every reader and the MJCF writer"""


@functools.cache
def code_stamp(*roots: Path) -> str:
    """One sha256 of every ``.py`` file under ``roots`` (files or folders): their paths relative to their root
    and their bytes, in a fixed order. About 2 ms for the converters package."""
    digest = hashlib.sha256()
    for root in roots:
        files = sorted(root.rglob("*.py")) if root.is_dir() else [root]
        for file in files:
            digest.update(str(file.relative_to(root.parent)).encode())
            digest.update(file.read_bytes())
    return digest.hexdigest()


@functools.cache
def library_stamp(*distributions: str) -> str:
    """The installed versions of ``distributions`` (``name==version``, or ``name absent``), one per line."""
    return "\n".join(
        f"{name}=={version}" if (version := _version(name)) else f"{name} absent" for name in distributions
    )


def _version(distribution: str) -> str | None:
    """An imported module's ``__version__`` (the same string as its package's metadata for the libraries stamped
    here, and free: reading MuJoCo's metadata costs 30 ms of a user's first command), else the metadata's."""
    version = getattr(sys.modules.get(distribution), "__version__", None)
    if isinstance(version, str):
        return version
    try:
        return metadata.version(distribution)
    except metadata.PackageNotFoundError:
        return None
