"""One entry point for every model format: the reader is chosen by the file's suffix.

``.osim`` is OpenSim's (:func:`converters.osim.read_osim`); ``.jnt`` is a SIMM joint
file (:func:`converters.simm.read_simm`), whose muscle file is ``msl`` or, by
default, the ``.msl`` of the same stem beside it, else the one its ``muscle_file`` line names.
"""

from __future__ import annotations

from pathlib import Path

from converters.errors import UnsupportedElement
from converters.model import Model

__all__ = ["read_model", "is_simm", "MODEL_SUFFIXES"]

MODEL_SUFFIXES = (".osim", ".jnt")


def is_simm(path: str | Path) -> bool:
    """Whether ``path`` names a SIMM model (its joint file), which has no OpenSim counterpart."""
    return Path(path).suffix.lower() == ".jnt"


def read_model(path: str | Path, *, msl: str | Path | None = None) -> Model:
    """The intermediate model of ``path`` (``.osim`` or ``.jnt``).

    Raises:
        UnsupportedElement: another suffix, or ``msl`` given for an ``.osim`` file.
        ParseError, ModelError: from the format's reader, naming the file and the element or line.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix == ".jnt":
        from converters.simm import read_simm

        return read_simm(path, msl)
    if msl is not None:
        raise UnsupportedElement(path, "/", "a muscle file (--msl) goes with a SIMM joint file (.jnt) only")
    if suffix == ".osim":
        from converters.osim import read_osim

        return read_osim(path)
    raise UnsupportedElement(path, "/", f"unknown model file type {path.suffix!r}", MODEL_SUFFIXES)
