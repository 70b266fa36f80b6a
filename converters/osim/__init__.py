"""Reader for OpenSim ``.osim`` files."""

from converters.osim.reader import read_osim as read_osim

__all__ = ["read_osim"]
