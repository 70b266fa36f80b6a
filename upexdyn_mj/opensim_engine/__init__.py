"""The reference platform, OpenSim 4.6, behind one interface: what the harness, fitting and checks use.

``opensim`` itself is imported only when one of these functions runs
(:func:`~upexdyn_mj.opensim_engine.model.opensim_module`); importing this
package needs no OpenSim. Without it they raise
:class:`~upexdyn_mj.errors.OpenSimUnavailable`.
"""

from upexdyn_mj.opensim_engine.forward import OpenSimRun, run_forward
from upexdyn_mj.opensim_engine.muscle_bench import opensim_equilibrium, opensim_trajectory
from upexdyn_mj.opensim_engine.paths import (
    PathSamples,
    coordinate_ranges,
    crossed_coordinates,
    path_points_in_ground,
    path_samples,
)
from upexdyn_mj.opensim_engine.queries import (
    coordinate_motion_types,
    independent_coordinates,
    mass_properties,
    sample_body_frames,
)

__all__ = [
    "OpenSimRun",
    "run_forward",
    "PathSamples",
    "path_samples",
    "crossed_coordinates",
    "coordinate_ranges",
    "path_points_in_ground",
    "sample_body_frames",
    "mass_properties",
    "coordinate_motion_types",
    "independent_coordinates",
    "opensim_equilibrium",
    "opensim_trajectory",
]
