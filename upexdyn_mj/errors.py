"""The errors a user can cause, all under :class:`UpexdynError`; ``upexdyn-run`` catches that root only."""

from __future__ import annotations

from converters.errors import ConversionError, UpexdynError

__all__ = [
    "UpexdynError",
    "ConversionError",
    "InputError",
    "ModelError",
    "DataNotFound",
    "OutputExists",
    "OpenSimUnavailable",
    "OpenSimFailed",
    "SimulationFailed",
    "UnsupportedMuJoCo",
    "CapacityExceeded",
]


class InputError(UpexdynError, ValueError):
    """An option, experiment file, family, joint or coordinate that is not valid; the message names it."""


class ModelError(UpexdynError, ValueError):
    """A model the runtime cannot serve: a muscle or curve parameter outside OpenSim's range, a path function
    or body it does not know, a joint it cannot fold; the message names the element."""


class UnsupportedMuJoCo(UpexdynError, RuntimeError):
    """The installed MuJoCo's ``mjData`` is not laid out as the compiled callbacks read it (a version outside
    the tested range); the message says what was found."""


class CapacityExceeded(UpexdynError, RuntimeError):
    """More ``MjData`` registered with the compiled callbacks at once than they have slots for."""


class DataNotFound(UpexdynError, FileNotFoundError):
    """A data location is unset or does not hold what it should."""


class OutputExists(UpexdynError, FileExistsError):
    """An output file exists and overwriting it was not asked for."""


class OpenSimUnavailable(UpexdynError, ImportError):
    """The ``opensim`` package (4.6, the reference platform) is not installed."""


class OpenSimFailed(UpexdynError, RuntimeError):
    """OpenSim raised while computing a reference; the message says which run and what OpenSim said."""


class SimulationFailed(UpexdynError):
    """MuJoCo found the simulation unstable (a huge or NaN state or acceleration) and reset it; the message
    says what went bad, when and the likely cause, ``summary`` the same in a line (the report's tables)."""

    def __init__(self, message: str, summary: str = "") -> None:
        super().__init__(message)
        self.summary = summary or message
