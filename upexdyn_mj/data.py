"""Where the model data live: the release, the 3.3 tutorial, or this repository."""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["REPO", "DataNotFound", "data_root", "DOWNLOAD_HELP"]

REPO = Path(__file__).resolve().parent.parent

_ROOTS = {
    "release": ("UPEXDYN_RELEASE", "--release", "MoBL-ARMS Upper Extremity Model", "Benchmarking Simulations"),
    "tutorial33": ("UPEXDYN_TUTORIAL33", "--tutorial33", "MoBL_ARMS_OpenSim_tutorial_33", "ModelFiles"),
}
DOWNLOAD_HELP = (
    "Download the MoBL-ARMS data from https://simtk.org/projects/upexdyn (free account, non-commercial "
    "terms; cite Saul et al. 2015 and McFarland et al. 2019), unpack it, and point {var} (or {option}) at "
    "the folder '{folder}'. Without the data, '--model demo' runs the demo arm shipped with this repository."
)


class DataNotFound(FileNotFoundError):
    """A data location is unset or does not hold what it should."""


def data_root(kind: str, override: str | Path | None = None) -> Path:
    """The folder of ``kind`` ("release", "tutorial33" or "repo").

    Raises:
        DataNotFound: with instructions on where to get the data.
    """
    if kind == "repo":
        return REPO
    if kind not in _ROOTS:
        raise ValueError(f"unknown data root {kind!r}; expected one of {sorted(_ROOTS) + ['repo']}")
    var, option, folder, marker = _ROOTS[kind]
    location = override or os.environ.get(var)
    help_text = DOWNLOAD_HELP.format(var=var, option=option, folder=folder)
    if not location:
        raise DataNotFound(f"{var} is not set and {option} was not given. {help_text}")
    path = Path(location).expanduser()
    if not (path / marker).is_dir():
        raise DataNotFound(f"{path} (from {var} or {option}) has no '{marker}' folder. {help_text}")
    return path
