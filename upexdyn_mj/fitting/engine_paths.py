"""Muscle-tendon lengths and moment arms of a converted model from the path engine (OpenSim's own paths).

The counterpart of :func:`upexdyn_mj.fitting.mujoco_paths.sample_tendons` for ``--paths opensim``: the
same poses and the same :class:`~upexdyn_mj.fitting.mujoco_paths.TendonSamples`, each length from
:func:`~upexdyn_mj.runtime.opensim_paths.engine.compute_path` and each moment arm from the generalized
force of a unit tension along the path (what the runtime applies) through the joints a coordinate moves.
Poses are taken in order, each path's previous wraps carried from one to the next as OpenSim carries them.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import mujoco
import numpy as np

from upexdyn_mj.fitting.mujoco_paths import TendonSamples, pose_arrays
from upexdyn_mj.runtime.model_info import ModelInfo
from upexdyn_mj.runtime.opensim_paths.engine import ENTRY_COLUMNS, MAX_ENTRIES, compute_path, generalized_force
from upexdyn_mj.runtime.opensim_paths.tables import path_tables
from upexdyn_mj.runtime.wraps.common import RESULT_SIZE, fresh_previous

__all__ = ["sample_engine"]


def sample_engine(
    model: mujoco.MjModel,
    info: ModelInfo,
    poses: Sequence[Mapping[str, float]],
    muscles: Sequence[str],
    coordinates: Sequence[str],
) -> TendonSamples:
    """Lengths and moment arms at ``poses`` (independent values, rad or m; others 0) for ``muscles``."""
    tables = path_tables(model, list(muscles))
    n = max(len(tables.wraps), 1)
    previous = np.zeros((n, RESULT_SIZE))
    for row in previous:
        fresh_previous(row)
    wrap_length, cache = np.zeros(n), np.zeros((n, 2, 4))
    entries, q = np.zeros((MAX_ENTRIES, ENTRY_COLUMNS)), np.zeros(model.nv)
    data = mujoco.MjData(model)
    lengths = np.zeros((len(poses), len(muscles)))
    arms = np.zeros((len(poses), len(muscles), len(coordinates)))
    all_qpos, all_maps = pose_arrays(model, info, poses, coordinates)
    for i, (qpos, maps) in enumerate(zip(all_qpos, all_maps, strict=True)):
        data.qpos[:] = qpos
        mujoco.mj_kinematics(model, data)
        for k in range(len(muscles)):
            count, lengths[i, k] = compute_path(
                tables.paths[k],
                tables.points,
                tables.functions,
                tables.coordinates,
                tables.wraps,
                tables.objects,
                data.qpos,
                data.xpos,
                data.xmat,
                previous,
                wrap_length,
                entries,
                cache,
            )
            generalized_force(
                entries,
                count,
                tables.points,
                tables.functions,
                tables.coordinates,
                data.qpos,
                data.xpos,
                data.xmat,
                model.body_parentid,
                model.body_jntadr,
                model.body_jntnum,
                model.jnt_type,
                model.jnt_dofadr,
                data.xanchor,
                data.xaxis,
                cache,
                q,
            )
            arms[i, k] = maps @ q  # the power of a unit tension per unit coordinate speed: -dL/dc
    # no polyline of its own: the report judges OpenSim's samples by the MuJoCo tendon's (same points)
    return TendonSamples(list(muscles), list(coordinates), lengths, arms, np.full(lengths.shape, np.nan))
