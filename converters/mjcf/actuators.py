"""Muscles as MuJoCo actuators on their tendons, described completely in the MJCF.

Each muscle is a ``general`` actuator named after it, on the tendon of its
path: ``dyntype``, ``gaintype`` and ``biastype`` "user" with ``actdim`` 2
(activation, fibre length [m]), control = excitation in [0, 1]. The runtime
(:mod:`upexdyn_mj.runtime.muscles`) computes the muscle in compiled
callbacks: the state derivatives in ``mjcb_act_dyn`` and the force, minus the
tendon force, as the bias (gain 0). Everything it needs is in ``<custom>``:

- numeric ``muscle:<name>``: ``[kind, parameters...]``. Kind 1, Schutte1993:
  :data:`SCHUTTE_PARAMETERS`, and numerics ``muscle:<name>:<curve>`` with each
  curve packed as ``[n, x(n), y(n), b(n), c(n), d(n)]`` (OpenSim's SimmSpline),
  or ``[0]`` for OpenSim's built-in exponential passive curve. Kind 2,
  Millard2012EquilibriumMuscle: :data:`MILLARD_FIELDS` then the parameters of
  its four curves (:data:`MILLARD_CURVE_FIELDS`), from which the runtime builds
  the curves exactly as OpenSim does (:mod:`upexdyn_mj.runtime.millard2012`).
"""

from __future__ import annotations

import mujoco
import numpy as np

from converters.functions import CubicSpline, Linear
from converters.mjcf import schema
from converters.mjcf.schema import (
    MILLARD_CURVE_FIELDS,
    MILLARD_FIELDS,
    SCHUTTE_CURVES,
    SCHUTTE_PARAMETERS,
)
from converters.mjcf.schema import MUSCLE_KINDS as KINDS
from converters.model import Model
from converters.muscles import Muscle, SchutteCurves

__all__ = ["add_muscles", "millard_numeric", "pack_spline"]


def pack_spline(function: CubicSpline | Linear) -> np.ndarray:
    """``[n, x(n), y(n), b(n), c(n), d(n)]`` of a SimmSpline (a LinearFunction as two knots)."""
    if isinstance(function, Linear):
        function = CubicSpline((0.0, 1.0), (function.intercept, function.intercept + function.slope))
    if not isinstance(function, CubicSpline):
        raise TypeError(f"a Schutte curve must be a SimmSpline or LinearFunction, got {type(function).__name__}")
    b, c, d = function._coefficients
    return np.concatenate([[float(len(function.x))], function.x, function.y, b, c, d]).astype(float)


def _schutte_curves(muscle: Muscle) -> dict[str, np.ndarray]:
    curves = muscle.curves
    assert isinstance(curves, SchutteCurves)
    packed = {name: pack_spline(getattr(curves, name)) for name in SCHUTTE_CURVES}
    if "passive_force_length_curve" in muscle.defaulted:
        # OpenSim uses exp(8 (l - 1)) / exp(4) when the property is left at its default
        packed["passive_force_length_curve"] = np.zeros(1)
    return packed


def add_muscles(model: Model, spec: mujoco.MjSpec) -> list[tuple[str, str, str]]:
    """Add the supported muscles as actuators; return (kind, name, source) of those left out."""
    omitted = []
    tendons = {t.name for t in spec.tendons}
    for muscle in model.muscles:
        if muscle.kind not in KINDS:
            omitted.append((f"{muscle.kind} (muscle dynamics not written yet)", muscle.name, muscle.source))
            continue
        if not muscle.applies_force:
            omitted.append(
                (f"{muscle.kind} with appliesForce false (OpenSim applies no force)", muscle.name, muscle.source)
            )
            continue
        if muscle.name not in tendons:
            omitted.append((f"{muscle.kind} without a path", muscle.name, muscle.source))
            continue
        actuator = spec.add_actuator(name=muscle.name, target=muscle.name, trntype=mujoco.mjtTrn.mjTRN_TENDON)
        actuator.dyntype = mujoco.mjtDyn.mjDYN_USER
        actuator.gaintype = mujoco.mjtGain.mjGAIN_USER
        actuator.biastype = mujoco.mjtBias.mjBIAS_USER
        actuator.actdim = 2
        actuator.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
        actuator.ctrlrange = [muscle.min_control, muscle.max_control]
        actuator.actlimited = mujoco.mjtLimited.mjLIMITED_FALSE
        actuator.info = muscle.source
        if KINDS[muscle.kind] == schema.MILLARD:
            spec.add_numeric(name=schema.name_of(schema.MUSCLE, muscle.name), data=millard_numeric(muscle))
            continue
        parameters = [float(KINDS[muscle.kind])] + [float(getattr(muscle, p)) for p in SCHUTTE_PARAMETERS]
        spec.add_numeric(name=schema.name_of(schema.MUSCLE, muscle.name), data=parameters)
        for curve, packed in _schutte_curves(muscle).items():
            spec.add_numeric(name=schema.name_of(schema.MUSCLE, muscle.name, curve), data=packed.tolist())
    return omitted


def millard_numeric(muscle: Muscle) -> list[float]:
    """``[2, MILLARD_FIELDS..., curve parameters...]`` of a Millard2012EquilibriumMuscle."""
    values = [float(schema.MILLARD)] + [float(getattr(muscle, f)) for f in MILLARD_FIELDS]
    for curve, fields in MILLARD_CURVE_FIELDS.items():
        values += [float(getattr(getattr(muscle.curves, curve), f)) for f in fields]
    return values
