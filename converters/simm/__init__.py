"""Reader of SIMM models: a joint file (``.jnt``) and its muscle file (``.msl``)."""

from converters.simm.reader import default_muscle_file as default_muscle_file
from converters.simm.reader import read_simm as read_simm

__all__ = ["read_simm", "default_muscle_file"]
