"""GeometryPath::produceForces for a unit tension, as MuJoCo generalized forces (compiled).

A point force wherever the path changes body (directions between the points' ground locations as
OpenSim measures them, :func:`~upexdyn_mj.runtime.opensim_paths.geometry.entry_ground`), applied at
the point's location now through its body's point Jacobian (every hinge and slide from the body to the
world, from MuJoCo's ``xaxis`` and ``xanchor``), and a moving point's work on its coordinate. OpenSim's
MomentArmSolver applies the same forces, so moment arms are OpenSim's by construction.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
from numba import njit

from upexdyn_mj.runtime.opensim_paths.geometry import entry_ground, entry_location, point_slope
from upexdyn_mj.runtime.opensim_paths.tables import MOVING
from upexdyn_mj.runtime.registry import CACHE

__all__ = ["generalized_force"]

# compiled code cannot read MuJoCo's enums: their values, frozen into it by name
_MJ_HINGE, _MJ_SLIDE = int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE)
_SIGNIFICANT_M = np.finfo(float).eps ** 0.875  # SimTK::SignificantReal: closer points have no direction


@njit(cache=CACHE, error_model="numpy")
def generalized_force(
    entries: np.ndarray,
    n: int,
    points: np.ndarray,
    functions: np.ndarray,
    coordinates: np.ndarray,
    qpos: np.ndarray,
    xpos: np.ndarray,
    xmat: np.ndarray,
    body_parentid: np.ndarray,
    body_jntadr: np.ndarray,
    body_jntnum: np.ndarray,
    jnt_type: np.ndarray,
    jnt_dofadr: np.ndarray,
    xanchor: np.ndarray,
    xaxis: np.ndarray,
    cache: np.ndarray,
    out: np.ndarray,
) -> None:
    """``out`` (nv) = the generalized forces of a unit tension along the path (GeometryPath::produceForces):
    directions between the points' (cached) ground locations, each force at the point's location now."""
    out[:] = 0.0
    previous_body = -1
    previous_direction = (0.0, 0.0, 0.0)
    for i in range(n):
        body = int(entries[i, 2])
        here = entry_ground(entries, i, xpos, xmat, cache)
        force = (0.0, 0.0, 0.0)
        if previous_body >= 0 and body != previous_body:
            force = (0.0 - previous_direction[0], 0.0 - previous_direction[1], 0.0 - previous_direction[2])
        if i < n - 1 and int(entries[i + 1, 2]) != body:
            there = entry_ground(entries, i + 1, xpos, xmat, cache)
            d0, d1, d2 = there[0] - here[0], there[1] - here[1], there[2] - here[2]
            norm = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)  # SimTK's Vec3 norm
            if norm >= _SIGNIFICANT_M:
                d0, d1, d2 = d0 / norm, d1 / norm, d2 / norm
            else:
                d0, d1, d2 = np.nan, np.nan, np.nan  # coincident points: NaN, as OpenSim's direction
            force = (force[0] + d0, force[1] + d1, force[2] + d2)
            for k, sign in ((i, 1.0), (i + 1, -1.0)):  # a moving point's own motion, on its x coordinate
                if int(entries[k, 0]) == 0 and int(points[int(entries[k, 1]), 16]) == MOVING:
                    row = int(entries[k, 1])
                    s0, s1, s2 = point_slope(points, row, functions, coordinates, qpos)
                    b = int(entries[k, 2])
                    g0 = xmat[b, 0] * s0 + xmat[b, 1] * s1 + xmat[b, 2] * s2
                    g1 = xmat[b, 3] * s0 + xmat[b, 4] * s1 + xmat[b, 5] * s2
                    g2 = xmat[b, 6] * s0 + xmat[b, 7] * s1 + xmat[b, 8] * s2
                    c = int(points[row, 17])
                    dof = int(coordinates[c, 1])
                    if dof >= 0:  # value = (qpos - offset) / slope: a force on the value is force / slope on qpos
                        out[dof] += sign * (g0 * d0 + g1 * d1 + g2 * d2) / coordinates[c, 2]
            previous_body = body
            previous_direction = (d0, d1, d2)
        else:
            previous_body = -1
            previous_direction = (0.0, 0.0, 0.0)
        if force[0] != 0.0 or force[1] != 0.0 or force[2] != 0.0:
            # out += J(point)^T force for the point on ``body``: every hinge and slide from it to the world
            point = entry_location(entries, i, xpos, xmat)
            b = body
            while b > 0:
                for j in range(body_jntadr[b], body_jntadr[b] + body_jntnum[b]):
                    dof = jnt_dofadr[j]
                    a0, a1, a2 = xaxis[j, 0], xaxis[j, 1], xaxis[j, 2]
                    if jnt_type[j] == _MJ_HINGE:
                        r0, r1, r2 = point[0] - xanchor[j, 0], point[1] - xanchor[j, 1], point[2] - xanchor[j, 2]
                        out[dof] += (
                            force[0] * (a1 * r2 - a2 * r1)
                            + force[1] * (a2 * r0 - a0 * r2)
                            + force[2] * (a0 * r1 - a1 * r0)
                        )
                    elif jnt_type[j] == _MJ_SLIDE:
                        out[dof] += force[0] * a0 + force[1] * a1 + force[2] * a2
                b = body_parentid[b]
