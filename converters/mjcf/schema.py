"""The metadata a converted MJCF carries for the runtime and the harness: names and numeric layouts.

The writer stores what MuJoCo's own elements cannot say in ``<custom>``
``<numeric>`` and ``<text>`` elements named ``<kind>:<name>[:<part>]``:

- ``coordinate:<coordinate>``: :data:`COORDINATE_FIELDS`, that is
  ``qpos = slope * value + offset``, the motion code (:data:`MOTION_CODES`),
  the range and default value [rad or m], and 1 if the coordinate is dependent;
- ``restraint:<force>``: :data:`RESTRAINT_FIELDS`, a CoordinateLimitForce in SI
  units; the ``<text>`` of the same name holds the coordinate it acts on;
- ``inertia:<body>``: :data:`INERTIA_FIELDS`, the exact tensor about the mass
  centre in the MuJoCo body frame [kg m^2], where the ``<inertial>`` had to be
  changed for MuJoCo's compiler;
- ``muscle:<actuator>``: the kind code (:data:`MUSCLE_KINDS`), then for
  Schutte1993 :data:`SCHUTTE_PARAMETERS`, for Millard2012 :data:`MILLARD_FIELDS`
  and its curves' :data:`MILLARD_CURVE_FIELDS`;
- ``muscle:<actuator>:<curve>``: a Schutte1993 curve (:data:`SCHUTTE_CURVES`)
  as ``[n, x(n), y(n), b(n), c(n), d(n)]``, or ``[0]`` for OpenSim's built-in
  passive curve;
- ``opensim_path:<path>`` and ``opensim_wrap:<wrap object>`` (texts, JSON): each path and wrap object
  exactly as OpenSim defines it, for the runtime's path engine (:mod:`converters.mjcf.opensim_paths`);
- ``locked:<coordinate>``: the value [rad or m] of a coordinate an experiment locked and folded away
  (:mod:`upexdyn_mj.runtime.locking`), which the path engine's moving and conditional points still read;
- ``paths:default`` (text): where the runtime takes the muscles' lengths and moment arms from unless a
  run says otherwise, one of :data:`PATHS_CHOICES`: ``opensim`` (the path engine on the
  ``opensim_path:`` texts) or ``mujoco`` (the spatial tendons). A file without it predates the choice
  and runs its tendons.

Writer (:mod:`converters.mjcf`) and readers (:mod:`upexdyn_mj.runtime`) both
take the names and layouts from here and nowhere else.
"""

from __future__ import annotations

from collections.abc import Iterator

import mujoco
import numpy as np

__all__ = [
    "COORDINATE",
    "RESTRAINT",
    "INERTIA",
    "MUSCLE",
    "OPENSIM_PATH",
    "OPENSIM_WRAP",
    "LOCKED",
    "PATHS",
    "PATHS_DEFAULT",
    "PATHS_CHOICES",
    "COORDINATE_FIELDS",
    "MOTION_CODES",
    "MOTION_NAMES",
    "RESTRAINT_FIELDS",
    "INERTIA_FIELDS",
    "MUSCLE_KINDS",
    "SCHUTTE",
    "MILLARD",
    "SCHUTTE_PARAMETERS",
    "SCHUTTE_CURVES",
    "MILLARD_FIELDS",
    "MILLARD_CURVE_FIELDS",
    "name_of",
    "split",
    "numerics",
    "texts",
]

COORDINATE, RESTRAINT, INERTIA, MUSCLE = "coordinate", "restraint", "inertia", "muscle"
OPENSIM_PATH, OPENSIM_WRAP, LOCKED = "opensim_path", "opensim_wrap", "locked"
PATHS, PATHS_DEFAULT = "paths", "paths:default"
PATHS_CHOICES = ("opensim", "mujoco")

COORDINATE_FIELDS = ("slope", "offset", "motion", "range_min", "range_max", "default_value", "dependent")
MOTION_CODES = {"rotational": 0.0, "translational": 1.0, "coupled": 2.0}
MOTION_NAMES = {int(code): name for name, code in MOTION_CODES.items()}
RESTRAINT_FIELDS = ("upper_limit", "lower_limit", "upper_stiffness", "lower_stiffness", "damping", "transition")
INERTIA_FIELDS = ("xx", "yy", "zz", "xy", "xz", "yz")

MUSCLE_KINDS = {"Schutte1993Muscle_Deprecated": 1, "Millard2012EquilibriumMuscle": 2}
SCHUTTE, MILLARD = MUSCLE_KINDS["Schutte1993Muscle_Deprecated"], MUSCLE_KINDS["Millard2012EquilibriumMuscle"]
SCHUTTE_PARAMETERS = (
    "max_isometric_force",
    "optimal_fiber_length",
    "tendon_slack_length",
    "pennation_angle_at_optimal",
    "time_scale",
    "activation1",
    "activation2",
    "damping",
)
SCHUTTE_CURVES = ("tendon_force_length_curve", "active_force_length_curve", "passive_force_length_curve")
MILLARD_FIELDS = (
    "max_isometric_force",
    "optimal_fiber_length",
    "tendon_slack_length",
    "pennation_angle_at_optimal",
    "max_contraction_velocity",
    "fiber_damping",
    "activation_time_constant",
    "deactivation_time_constant",
    "minimum_activation",
    "default_activation",
    "maximum_pennation_angle",
    "ignore_tendon_compliance",
    "ignore_activation_dynamics",
    "min_control",
    "max_control",
)
MILLARD_CURVE_FIELDS = {
    "active_force_length": (
        "min_norm_active_fiber_length",
        "transition_norm_fiber_length",
        "max_norm_active_fiber_length",
        "shallow_ascending_slope",
        "minimum_value",
    ),
    "force_velocity": (
        "concentric_slope_at_vmax",
        "concentric_slope_near_vmax",
        "isometric_slope",
        "eccentric_slope_at_vmax",
        "eccentric_slope_near_vmax",
        "max_eccentric_velocity_force_multiplier",
        "concentric_curviness",
        "eccentric_curviness",
    ),
    "fiber_force_length": (
        "strain_at_zero_force",
        "strain_at_one_norm_force",
        "stiffness_at_low_force",
        "stiffness_at_one_norm_force",
        "curviness",
    ),
    "tendon_force_length": (
        "strain_at_one_norm_force",
        "stiffness_at_one_norm_force",
        "norm_force_at_toe_end",
        "curviness",
    ),
}


def name_of(kind: str, name: str, part: str | None = None) -> str:
    """The element name ``<kind>:<name>[:<part>]``."""
    return f"{kind}:{name}" if part is None else f"{kind}:{name}:{part}"


def split(element: str) -> tuple[str, str]:
    """``(kind, rest)`` of an element name; rest keeps any ``:<part>``."""
    kind, _, rest = element.partition(":")
    return kind, rest


def _items(source: mujoco.MjSpec | mujoco.MjModel, what: str) -> Iterator[tuple[str, object]]:
    if isinstance(source, mujoco.MjSpec):
        for element in getattr(source, f"{what}s"):
            yield element.name, element.data
        return
    if what == "numeric":
        for i in range(source.nnumeric):
            yield source.numeric(i).name, source.numeric(i).data
        return
    raw = bytes(source.text_data)
    for i in range(source.ntext):  # MjModel has no text(i) accessor: read text_data by text_adr/text_size
        start = int(source.text_adr[i])
        data = raw[start : start + int(source.text_size[i])].rstrip(b"\0").decode()
        yield mujoco.mj_id2name(source, mujoco.mjtObj.mjOBJ_TEXT, i), data


def numerics(source: mujoco.MjSpec | mujoco.MjModel, kind: str) -> dict[str, np.ndarray]:
    """``name -> data`` of the numerics of ``kind`` (name without the ``<kind>:`` prefix)."""
    out = {}
    for element, data in _items(source, "numeric"):
        k, rest = split(element)
        if k == kind:
            out[rest] = np.array(data, dtype=float)
    return out


def texts(source: mujoco.MjSpec | mujoco.MjModel, kind: str) -> dict[str, str]:
    """``name -> text`` of the texts of ``kind``."""
    out = {}
    for element, data in _items(source, "text"):
        k, rest = split(element)
        if k == kind:
            out[rest] = str(data)
    return out
