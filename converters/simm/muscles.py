"""SIMM muscles and wrap objects to the intermediate model's paths, wrap objects and muscles.

Units, as applied below: path points in metres in their segment's frame;
conditional-point ranges and moving-point function x in gencoord units
(degrees for a rotational gencoord, converted to rad); ``pennation_angle`` in
degrees (to rad); ``max_contraction_velocity`` in optimal fiber lengths per
second (as OpenSim's); wrap-object ``xyz_*_rotation`` in degrees, while
``rotationangle`` is kept by SIMM without conversion, i.e. radians
(FORMAT_NOTES.md section 5, inferred).

Muscle models ([EX] ``write_xml_muscles``): ``muscle_model 4``, or none, is
Schutte1993, converted to a Schutte1993Muscle_Deprecated with the file's
curves and the dynamic parameters ``timescale``, ``activation1``,
``activation2`` and ``damping``. Other models (9 Thelen2003, 1 and 2
Delp1990, 7 a ligament) have no muscle dynamics in the runtime: their path is
converted and the muscle is listed as not converted.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from converters import functions as fn
from converters.errors import ModelError, UnsupportedElement
from converters.model import (
    ActiveRange,
    Coordinate,
    Frame,
    GeometryPath,
    LocationFunction,
    PathPoint,
    PathWrap,
    RawComponent,
    WrapObject,
)
from converters.muscles import Muscle, MuscleParameterError, schutte_muscle
from converters.rotations import axis_angle, rotation_xyz, xyz_from_matrix
from converters.simm.functions import SimmFunction, resolve, to_model_function
from converters.simm.musclefile import SimmMuscle, SimmPoint
from converters.simm.records import SimmWrapObject, Skipped
from converters.simm.reparametrize import Reparametrization

__all__ = ["convert_wrap_object", "convert_muscle", "MODEL_NAMES", "SCHUTTE_MODELS"]

DEG = math.pi / 180.0
SCHUTTE_MODELS = (None, 4)
_SCHUTTE_DYNAMIC = ("timescale", "activation1", "activation2", "damping")
MODEL_NAMES = {1: "Delp1990Muscle", 2: "Delp1990Muscle", 4: "Schutte1993Muscle", 7: "ligament", 9: "Thelen2003Muscle"}
# The path engine evaluates these kinds only (converters.mjcf.opensim_paths).
_PATH_FUNCTIONS = (fn.Constant, fn.Linear, fn.PiecewiseLinear, fn.CubicSpline)
_QUADRANTS = {"none": "all", "full": "all", "all": "all", "x": "+x", "y": "+y", "z": "+z"}


def convert_wrap_object(wrap: SimmWrapObject, bodies: set[str]) -> WrapObject:
    """``wrap`` on its segment; ModelError naming the line if the segment is not a converted body."""
    if wrap.segment not in bodies:
        raise ModelError(
            wrap.origin.file,
            wrap.origin.element,
            f"wrap object {wrap.name!r} is on undefined segment {wrap.segment!r}",
            sorted(bodies),
        )
    if wrap.rotation_axis is not None and wrap.rotation_angle is not None:
        rotation = axis_angle(wrap.rotation_axis, wrap.rotation_angle)  # rotationangle: radians, as SIMM stores it
    elif wrap.space_rotation_deg is not None:
        x, y, z = (v * DEG for v in wrap.space_rotation_deg)
        # Space-fixed X, then Y, then Z is R = Rz Ry Rx.
        rotation = axis_angle((0, 0, 1), z) @ axis_angle((0, 1, 0), y) @ axis_angle((1, 0, 0), x)
    else:
        rotation = rotation_xyz([v * DEG for v in (wrap.body_rotation_deg or (0.0, 0.0, 0.0))])
    radius = wrap.radius_m
    needed = {"sphere": 1, "cylinder": 1, "ellipsoid": 3, "torus": 2}[wrap.kind]
    if len(radius) != needed:
        raise ModelError(
            wrap.origin.file,
            wrap.origin.element,
            f"a {wrap.kind} wrap object takes {needed} radius value(s), {wrap.name!r} has {len(radius)}",
        )
    dimensions = (radius[0], wrap.height_m) if wrap.kind == "cylinder" else radius
    return WrapObject(
        wrap.name,
        wrap.kind,
        wrap.segment,
        wrap.translation_m,
        xyz_from_matrix(rotation),
        tuple(dimensions),
        _QUADRANTS.get(wrap.quadrant, wrap.quadrant),
        wrap.active,
        f"{wrap.origin} (wrap object {wrap.name})",
    )


def convert_muscle(
    muscle: SimmMuscle,
    functions: Mapping[int, SimmFunction],
    coordinates: Mapping[str, Coordinate],
    bodies: set[str],
    wraps: Mapping[str, WrapObject],
    methods: Mapping[str, str],
    remaps: Mapping[str, Reparametrization] | None = None,
) -> tuple[GeometryPath, Muscle | None, list[RawComponent], list[Skipped]]:
    """The path of ``muscle``, its Schutte1993 muscle (None if not converted) and what is left out.

    ``remaps``: gencoords whose coordinate is one of their DOFs (:mod:`converters.simm.reparametrize`).
    """
    source = f"{muscle.origin} (muscle {muscle.name})"
    points = tuple(
        _point(muscle, k, p, functions, coordinates, bodies, remaps or {}) for k, p in enumerate(muscle.points, 1)
    )
    if len(points) < 2:
        raise ModelError(
            muscle.origin.file,
            muscle.origin.element,
            f"muscle {muscle.name!r} has {len(points)} path point(s); a path needs at least 2",
        )
    path_wraps, skipped = [], []
    for use in muscle.wraps:
        if use.name not in wraps:
            # SIMM ignores an unknown wrap object with a warning ([RMU]); here it is listed instead.
            skipped.append(
                Skipped(
                    "wrapobject", f"{muscle.name}: {use.name}", "the joint file defines no such wrap object", use.origin
                )
            )
            continue
        path_wraps.append(PathWrap(use.name, use.method or methods[use.name], use.point_range, str(use.origin)))
    model = muscle.model[0] if muscle.model else None
    kind = "Schutte1993Muscle_Deprecated" if model in SCHUTTE_MODELS else MODEL_NAMES.get(model or 0, "")
    raw: list[RawComponent] = []
    converted = None
    missing = [k for k in ("max_force", "optimal_fiber_length", "tendon_slack_length") if k not in muscle.numbers]
    if model not in SCHUTTE_MODELS:
        label = MODEL_NAMES.get(model or 0, "an unknown model")
        raw.append(
            RawComponent(
                f"SIMM muscle_model {model} ({label}; no muscle dynamics in the runtime)", muscle.name, "", source
            )
        )
        kind = kind or f"SIMM muscle_model {model}"
    elif missing:
        raw.append(
            RawComponent(f"SIMM muscle without force parameters (lacks {', '.join(missing)})", muscle.name, "", source)
        )
    else:
        converted = _schutte(muscle, functions, source)
        if "force_velocity_curve" in muscle.curves:
            # Kept in SchutteCurves, but OpenSim 4.6's Schutte1993 (and so the runtime) has the relation built in.
            where = muscle.curves["force_velocity_curve"]
            skipped.append(
                Skipped(
                    "force_velocity_curve",
                    muscle.name,
                    "the runtime's Schutte1993 uses its "
                    "built-in force-velocity relation, as OpenSim 4.6 does, not the file's curve",
                    where[1] if isinstance(where, tuple) else where.origin,
                )
            )
        for name in sorted(set(muscle.dynamic) - set(_SCHUTTE_DYNAMIC)):
            # e.g. the Pipeline's fibre "mass": OpenSim's Schutte1993 muscle has no such parameter.
            skipped.append(
                Skipped(
                    f"dynamic parameter {name}",
                    muscle.name,
                    "not a parameter of the Schutte1993 muscle the runtime computes",
                    muscle.dynamic[name][1],
                )
            )
    return GeometryPath(muscle.name, kind, points, tuple(path_wraps), source), converted, raw, skipped


def _schutte(muscle: SimmMuscle, functions: Mapping[int, SimmFunction], source: str) -> Muscle:
    numbers = {k: v for k, (v, _) in muscle.numbers.items()}
    pennation_deg = numbers.get("pennation_angle", 0.0)
    if not 0.0 <= pennation_deg <= 90.0:
        origin = muscle.numbers["pennation_angle"][1]
        raise ModelError(
            origin.file, origin.element, f"pennation_angle of {muscle.name!r} must be 0 to 90 deg, got {pennation_deg}"
        )
    curves = {}
    for name, curve in muscle.curves.items():
        simm = resolve(dict(functions), curve[0], curve[1]) if isinstance(curve, tuple) else curve
        # Curves are normalized on both axes: no unit conversion.
        curves[name] = to_model_function(simm) if simm.kind == "natural_cubic" else None
        if curves[name] is None:
            raise UnsupportedElement(
                simm.origin.file,
                simm.origin.element,
                f"muscle {muscle.name!r}: the {name} must be a natural cubic spline for "
                f"Schutte1993, got a {simm.kind} function",
            )
    dynamic = {k: v for k, (v, _) in muscle.dynamic.items()}
    try:
        return schutte_muscle(
            muscle.name,
            max_isometric_force=numbers["max_force"],
            optimal_fiber_length=numbers["optimal_fiber_length"],
            tendon_slack_length=numbers["tendon_slack_length"],
            pennation_angle_at_optimal=pennation_deg * DEG,
            max_contraction_velocity=numbers.get("max_contraction_velocity"),
            time_scale=dynamic.get("timescale"),
            activation1=dynamic.get("activation1"),
            activation2=dynamic.get("activation2"),
            damping=dynamic.get("damping"),
            source=source,
            **curves,
        )
    except MuscleParameterError as exc:
        simm_key = {"max_isometric_force": "max_force"}.get(exc.parameter, exc.parameter)
        origin = muscle.numbers.get(simm_key, (0.0, muscle.origin))[1]
        raise ModelError(origin.file, origin.element, str(exc)) from None


def _point(
    muscle: SimmMuscle,
    index: int,
    point: SimmPoint,
    functions: Mapping[int, SimmFunction],
    coordinates: Mapping[str, Coordinate],
    bodies: set[str],
    remaps: Mapping[str, Reparametrization],
) -> PathPoint:
    where = point.origin
    if point.segment not in bodies:
        raise ModelError(
            where.file,
            where.element,
            f"muscle {muscle.name!r}: point {index} is on undefined segment {point.segment!r}",
            sorted(bodies),
        )

    def coordinate(name: str) -> Coordinate:
        if name not in coordinates:
            raise ModelError(
                where.file,
                where.element,
                f"muscle {muscle.name!r}: point {index} uses gencoord {name!r}, which drives no converted joint",
                sorted(coordinates),
            )
        return coordinates[name]

    active = None
    if point.active_range is not None:
        gencoord, lo, hi = point.active_range
        c = coordinate(gencoord)
        scale = DEG if c.motion_type.value == "rotational" else 1.0  # ranges are in gencoord units
        if gencoord in remaps:
            r = remaps[gencoord]
            ends = sorted((r.to_u(lo * r.file_scale), r.to_u(hi * r.file_scale)))
            active = ActiveRange(gencoord, ends[0], ends[1])
        else:
            active = ActiveRange(gencoord, lo * scale, hi * scale)
    moving = [p for p in point.coordinates if isinstance(p, tuple)]
    if not moving:
        location = tuple(float(v) for v in point.coordinates)  # type: ignore[arg-type]
        return PathPoint(
            f"{muscle.name}-P{index}",
            Frame(point.segment),
            location,  # type: ignore[arg-type]
            active_range=active,
            source=str(where),
        )
    functions_xyz = []
    for value in point.coordinates:
        if not isinstance(value, tuple):
            # A fixed coordinate of a moving point: a constant of the first moving one's gencoord.
            functions_xyz.append(LocationFunction(moving[0][1], fn.Constant(float(value))))
            continue
        number, gencoord = value
        c = coordinate(gencoord)
        if gencoord in remaps:
            raise UnsupportedElement(
                where.file,
                where.element,
                f"muscle {muscle.name!r}: moving point {index} "
                f"follows gencoord {gencoord!r}, whose coordinate is re-expressed by a DOF",
            )
        scale = DEG if c.motion_type.value == "rotational" else 1.0
        f = to_model_function(resolve(dict(functions), number, where), x_scale=scale)  # y is metres
        if not isinstance(f, _PATH_FUNCTIONS):
            raise UnsupportedElement(
                where.file,
                where.element,
                f"muscle {muscle.name!r}: moving point {index} uses a "
                f"{type(f).__name__}; the path engine takes natural cubic or linear functions",
            )
        functions_xyz.append(LocationFunction(gencoord, f))
    location = tuple(
        float(np.asarray(lf.function.value(coordinates[lf.coordinate].default_value))) for lf in functions_xyz
    )
    return PathPoint(
        f"{muscle.name}-P{index}",
        Frame(point.segment),
        location,  # type: ignore[arg-type]
        moving=(functions_xyz[0], functions_xyz[1], functions_xyz[2]),
        active_range=active,
        source=str(where),
    )
