"""MJCF writer: intermediate model to ``mujoco.MjSpec``."""

from converters.mjcf.compile import compile_spec as compile_spec
from converters.mjcf.writer import Approximation as Approximation
from converters.mjcf.writer import Conversion as Conversion
from converters.mjcf.writer import record_default_paths as record_default_paths
from converters.mjcf.writer import write_mjcf as write_mjcf

__all__ = ["Approximation", "Conversion", "compile_spec", "record_default_paths", "write_mjcf"]
