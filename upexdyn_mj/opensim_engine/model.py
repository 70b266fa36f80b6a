"""An OpenSim 4.6 model as the other modules of this package use it: loading, coordinates, couplers, poses.

``opensim`` (PyPI 4.6) is imported lazily (:func:`opensim_module`); without it
:class:`~upexdyn_mj.errors.OpenSimUnavailable` says how to install it. On first
use OpenSim's file log sink is removed (else each run writes ``opensim.log``
into the current directory) and the log level is set from
``UPEXDYN_OPENSIM_LOG`` (default ``error``: the models reference .vtp meshes
that are not beside them, one warning each).

Units: OpenSim internal units throughout: s, rad (rotational *and* coupled
coordinates), m, kg, kg m^2.

"Dependent" coordinates are those driven by an enforced
``CoordinateCouplerConstraint`` (MoBL-ARMS: 13 clavicle, scapula, humerus,
shoulder1_r2, wrist_hand_r1/r3); all others are "independent". A pose gives
independent values (missing ones 0); dependent values are computed as
``scale_factor * f(independent)`` and the constraint errors are checked
(``model.assemble`` is the fallback).
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from upexdyn_mj.errors import OpenSimUnavailable

__all__ = [
    "opensim_module",
    "load_model",
    "coordinate_names",
    "enforced_couplers",
    "check_independent",
    "full_pose",
    "constraint_errors",
    "apply_pose",
    "INSTALL_HINT",
]

INSTALL_HINT = "OpenSim 4.6 is not installed: pip install 'upexdyn-mj[opensim]' (or make setup)"
_POSE_TOL = 1e-8  # rad or m: allowed constraint error / pose deviation
_logging_configured = False


def opensim_module() -> Any:
    """Import opensim (lazily) and configure its logging once."""
    global _logging_configured
    try:
        import opensim
    except ImportError as exc:
        raise OpenSimUnavailable(INSTALL_HINT) from exc
    if not _logging_configured:
        opensim.Logger.removeFileSink()
        opensim.Logger.setLevelString(os.environ.get("UPEXDYN_OPENSIM_LOG", "error"))
        _logging_configured = True
    return opensim


def load_model(model_path: str | os.PathLike[str]) -> tuple[Any, Any]:
    """(opensim module, Model loaded from ``model_path``; old formats upgraded)."""
    osim, path = opensim_module(), os.fspath(model_path)
    if not os.path.isfile(path):
        raise FileNotFoundError(path)
    return osim, osim.Model(path)


def coordinate_names(model: Any) -> list[str]:
    """All coordinate names in CoordinateSet order."""
    cs = model.getCoordinateSet()
    return [cs.get(i).getName() for i in range(cs.getSize())]


def enforced_couplers(osim: Any, model: Any) -> dict[str, tuple[Any, list[str], float]]:
    """Enforced couplers: dependent -> (constraint, independent names, scale)."""
    out: dict[str, tuple[Any, list[str], float]] = {}
    cset = model.getConstraintSet()
    for i in range(cset.getSize()):
        cc = osim.CoordinateCouplerConstraint.safeDownCast(cset.get(i))
        if cc is None or not cc.get_isEnforced():
            continue
        names = cc.getIndependentCoordinateNames()
        ind = [names.get(k) for k in range(names.getSize())]
        scale = float(cc.getPropertyByName("scale_factor").toString())
        out[cc.getDependentCoordinateName()] = (cc, ind, scale)
    return out


def check_independent(kind: str, names: Sequence[str], allowed: Sequence[str]) -> None:
    """Raise ValueError if a requested name is not an independent coordinate."""
    if bad := [n for n in names if n not in allowed]:
        raise ValueError(
            f"{kind} {bad} are not independent coordinates of the model; independent coordinates: {list(allowed)}"
        )


def full_pose(
    osim: Any, model: Any, couplers: Mapping[str, tuple[Any, list[str], float]], pose: Mapping[str, float]
) -> dict[str, float]:
    """Values for all coordinates: independent from ``pose`` (default 0),
    dependent from the coupler functions (resolved in dependency order)."""
    names = coordinate_names(model)
    independent = [n for n in names if n not in couplers]
    check_independent("pose keys", list(pose), independent)
    values = {n: float(pose.get(n, 0.0)) for n in independent}
    pending = [n for n in names if n in couplers]
    while pending:
        ready = [d for d in pending if all(x in values for x in couplers[d][1])]
        if not ready:
            raise ValueError(f"cyclic coordinate couplers among {pending}")
        for dep in ready:
            cc, ind, scale = couplers[dep]
            x = osim.Vector([values[n] for n in ind])
            values[dep] = scale * cc.getFunction().calcValue(x)
        pending = [d for d in pending if d not in ready]
    return values


def constraint_errors(model: Any, state: Any) -> float:
    """Largest position- or velocity-level constraint error in ``state``."""
    model.realizeVelocity(state)
    errs = np.concatenate([state.getQErr().to_numpy(), state.getUErr().to_numpy()])
    return float(np.abs(errs).max(initial=0.0))


def apply_pose(model: Any, state: Any, values: Mapping[str, float]) -> None:
    """Put ``values`` (all coordinates) into ``state`` with zero speeds and
    check the constraints; unlocked coordinates are set, locked ones checked."""
    cs = model.getCoordinateSet()
    for name, value in values.items():
        coord = cs.get(name)
        if not coord.getLocked(state):
            coord.setValue(state, value, False)
        elif abs(coord.getValue(state) - value) > _POSE_TOL:
            raise RuntimeError(f"locked coordinate {name} is at {coord.getValue(state)}, expected {value}")
        coord.setSpeedValue(state, 0.0)
    if constraint_errors(model, state) > _POSE_TOL:
        model.assemble(state)
        if (err := constraint_errors(model, state)) > _POSE_TOL:
            raise RuntimeError(f"pose violates the model constraints by {err:g}")
