"""The path engine's cost over the poses a simulation visits: microseconds per evaluation of every path.

Each scenario is a stock ms41 experiment's model, locked as its run locks it (every muscle kept), stepped
through OpenSim 4.6's own trajectory of the experiment (the committed reference run) at the experiment's
time step: one exact evaluation of every path (length and generalized force) per step, the wraps' previous
results and the kept wraps carried from step to step as the runtime carries them. Reported per scenario, in
CPU time of this process (a busy machine's other processes do not count; on a quiet one it is the wall time):
all paths per evaluation, each path, and the paths grouped by the costliest wrap kind they have.

``--save FILE.npz`` keeps every length [m] and generalized force; ``--compare FILE.npz`` gives the largest
differences of this engine from the saved one at every state (an engine change must keep OpenSim's
answers: lengths within 1e-9 m, generalized forces within 1e-8 m).
"""

from __future__ import annotations

import argparse
import time
from dataclasses import dataclass

import mujoco
import numpy as np
from numba import njit

from converters.mjcf import write_mjcf
from converters.osim import read_osim
from upexdyn_mj.harness.experiments import load_experiment, load_family
from upexdyn_mj.harness.mujoco_engine import prepare
from upexdyn_mj.harness.reference_runs import reference_path, stored_run
from upexdyn_mj.runtime.model_info import describe
from upexdyn_mj.runtime.opensim_paths.engine import (
    ENTRY_COLUMNS,
    MAX_ENTRIES,
    NEAR_COLUMNS,
    NEAR_SLOTS,
    compute_path,
    generalized_force,
)
from upexdyn_mj.runtime.opensim_paths.tables import WRAP_KINDS, PathTables, path_tables
from upexdyn_mj.runtime.wraps.common import RESULT_SIZE, fresh_previous

FAMILY = "ms41"
SCENARIOS = ("module2_elbow", "module2_shoulder", "module2_wrist", "module4_elbow", "module4_shoulder", "module7_reach")
"""the module 2 and 4 sweeps (module 4's wrist has no OpenSim run) and the reach"""
DEFAULT_STEP_S = 5e-4  # the runner's muscle step where an experiment names none
_KIND_NAMES = {v: k for k, v in WRAP_KINDS.items()}
_KIND_ORDER = ("torus", "ellipsoid", "cylinder", "sphere", "none")
"""a path is counted under the costliest kind of wrap it has"""


@dataclass(frozen=True)
class States:
    """One scenario's model and the kinematics of each step, stacked (n_states, ...)."""

    name: str
    model: mujoco.MjModel
    tables: PathTables
    qpos: np.ndarray
    xpos: np.ndarray
    xmat: np.ndarray
    xanchor: np.ndarray
    xaxis: np.ndarray
    idle: tuple[str, ...]
    """the paths the experiment's run leaves out (they span no free coordinate)"""


@dataclass(frozen=True)
class Timing:
    name: str
    states: int
    total_us: float
    """all paths, one evaluation [us], timed together"""
    per_path_us: dict[str, float]
    kinds: dict[str, tuple[str, ...]]
    idle: tuple[str, ...]
    lengths_m: np.ndarray
    """(n_states, n_paths)"""
    forces_m: np.ndarray
    """(n_states, n_paths, nv): generalized force of a unit tension [m or 1]"""


def scenario_states(name: str, stride: int) -> States:
    experiment = load_experiment(name)
    family = load_family(FAMILY)
    spec = write_mjcf(read_osim(family.model_path(experiment.model))).spec
    info = describe(spec)
    values = {k: info.coordinates[k].to_internal(v) for k, v in experiment.pose.items() if k in info.coordinates}
    time_s, trajectory_deg = stored_run(reference_path(FAMILY, name), experiment.free)
    step_s = experiment.timestep_s or DEFAULT_STEP_S
    times = np.arange(time_s[0], time_s[-1], step_s * stride)
    free = {c: np.interp(times, time_s, np.asarray(trajectory_deg[c])) for c in experiment.free}
    for c in free:  # the reference run is in degrees (translations in m)
        if info.coordinates[c].motion_type != "translational":
            free[c] = np.deg2rad(free[c])
    start = {**values, **{c: float(v[0]) for c, v in free.items()}}
    prepared = prepare(spec, free=experiment.free, values=start, drop_idle_muscles=False)
    idle = prepare(spec, free=experiment.free, values=start).idle_muscles
    model = prepared.model
    data = mujoco.MjData(model)
    stacks: dict[str, list[np.ndarray]] = {k: [] for k in ("qpos", "xpos", "xmat", "xanchor", "xaxis")}
    for i in range(len(times)):
        data.qpos[:] = prepared.initial_qpos
        joints = info.joint_values({**start, **{c: float(v[i]) for c, v in free.items()}})
        for joint, value in joints.items():
            found = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, joint)
            if found >= 0:
                data.qpos[model.jnt_qposadr[found]] = value
        mujoco.mj_kinematics(model, data)
        for key, stack in stacks.items():
            stack.append(getattr(data, key).copy())
    return States(name, model, path_tables(model), *(np.array(stacks[k]) for k in stacks), idle)


@njit
def _run(
    ks,
    qpos,
    xpos,
    xmat,
    xanchor,
    xaxis,
    paths,
    points,
    functions,
    coordinates,
    wraps,
    objects,  # type: ignore[no-untyped-def]
    previous,
    wrap_length,
    entries,
    cache,
    near,
    q,
    parent,
    jntadr,
    jntnum,
    jnttype,
    dofadr,
    lengths,
    forces,
):
    """Every path of ``ks`` at every state in order, as the runtime evaluates them."""
    for t in range(qpos.shape[0]):
        for k in ks:
            n, length = compute_path(
                paths[k],
                points,
                functions,
                coordinates,
                wraps,
                objects,
                qpos[t],
                xpos[t],
                xmat[t],
                previous,
                wrap_length,
                entries,
                cache,
                near,
            )
            generalized_force(
                entries,
                n,
                points,
                functions,
                coordinates,
                qpos[t],
                xpos[t],
                xmat[t],
                parent,
                jntadr,
                jntnum,
                jnttype,
                dofadr,
                xanchor[t],
                xaxis[t],
                cache,
                q,
            )
            lengths[t, k] = length
            forces[t, k, :] = q


def _evaluate(states: States, ks: np.ndarray, lengths: np.ndarray, forces: np.ndarray) -> float:
    """CPU seconds for every path of ``ks`` over every state, from fresh wraps."""
    t, m = states.tables, states.model
    n = max(len(t.wraps), 1)
    previous = np.zeros((n, RESULT_SIZE))
    for row in previous:
        fresh_previous(row)
    arrays = (
        states.qpos,
        states.xpos,
        states.xmat,
        states.xanchor,
        states.xaxis,
        t.paths,
        t.points,
        t.functions,
        t.coordinates,
        t.wraps,
        t.objects,
        previous,
        np.zeros(n),
        np.zeros((MAX_ENTRIES, ENTRY_COLUMNS)),
        np.zeros((n, 2, 4)),
        np.zeros((n + 1, NEAR_SLOTS, NEAR_COLUMNS)),
        np.zeros(m.nv),
        m.body_parentid,
        m.body_jntadr,
        m.body_jntnum,
        m.jnt_type,
        m.jnt_dofadr,
        lengths,
        forces,
    )
    start = time.process_time()  # CPU time: what other processes take of a busy machine does not count
    _run(ks, *arrays)
    return time.process_time() - start


def _kinds(tables: PathTables, k: int) -> tuple[str, ...]:
    p = tables.paths[k]
    return tuple(_KIND_NAMES[int(tables.objects[int(tables.wraps[w, 0]), 0])] for w in range(p[2], p[2] + p[3]))


def measure(states: States) -> Timing:
    names = states.tables.names
    n_states, nv = states.qpos.shape[0], states.model.nv
    lengths, forces = np.zeros((n_states, len(names))), np.zeros((n_states, len(names), nv))
    every = np.arange(len(names))
    total_s = _evaluate(states, every, lengths, forces)
    per_path = {}
    scratch_l, scratch_f = np.zeros_like(lengths), np.zeros_like(forces)
    for k, name in enumerate(names):
        per_path[name] = _evaluate(states, np.array([k]), scratch_l, scratch_f) / n_states * 1e6
    return Timing(
        states.name,
        n_states,
        total_s / n_states * 1e6,
        per_path,
        {name: _kinds(states.tables, k) for k, name in enumerate(names)},
        states.idle,
        lengths,
        forces,
    )


def by_kind(timing: Timing) -> dict[str, float]:
    """Microseconds per evaluation of the paths whose costliest wrap is of each kind."""
    out = dict.fromkeys(_KIND_ORDER, 0.0)
    for name, us in timing.per_path_us.items():
        kinds = timing.kinds[name]
        out[next((k for k in _KIND_ORDER if k in kinds), "none")] += us
    return out


def report(timing: Timing, top: int) -> None:
    print(
        f"{timing.name}: {timing.states} states, all {len(timing.per_path_us)} paths {timing.total_us:.1f} us "
        f"per evaluation (per path summed: {sum(timing.per_path_us.values()):.1f} us)"
    )
    run = [name for name in timing.per_path_us if name not in timing.idle]
    print(
        f"  the {len(run)} paths its run computes (the rest span no free coordinate): "
        f"{sum(timing.per_path_us[name] for name in run):.1f} us"
    )
    print("  by costliest wrap kind: " + ", ".join(f"{k} {us:.1f}" for k, us in by_kind(timing).items()))
    for name, us in sorted(timing.per_path_us.items(), key=lambda item: -item[1])[:top]:
        print(f"    {name:10s} {us:8.2f} us  {' '.join(timing.kinds[name])}")


def compare(timings: list[Timing], saved: np.lib.npyio.NpzFile) -> None:
    for timing in timings:
        if f"{timing.name}/lengths" not in saved:
            print(f"{timing.name}: not in the saved file")
            continue
        old_l, old_f = saved[f"{timing.name}/lengths"], saved[f"{timing.name}/forces"]
        if old_l.shape != timing.lengths_m.shape:
            print(f"{timing.name}: saved with other states ({old_l.shape} against {timing.lengths_m.shape})")
            continue
        both = np.isfinite(old_l) & np.isfinite(timing.lengths_m)
        nan_changed = int(np.sum(np.isnan(old_l) != np.isnan(timing.lengths_m)))
        dl = np.abs(timing.lengths_m - old_l)[both]
        df = np.nanmax(np.abs(timing.forces_m - old_f), axis=2)[both]
        worst = np.unravel_index(np.argmax(np.where(both, np.abs(timing.lengths_m - old_l), 0.0)), old_l.shape)
        print(
            f"{timing.name}: against the saved engine, length max {dl.max():.3g} m "
            f"(state {worst[0]}, {timing.per_path_us and list(timing.per_path_us)[worst[1]]}), generalized force "
            f"max {df.max():.3g} m, NaN changed at {nan_changed} samples"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scenarios", nargs="+", default=list(SCENARIOS), choices=SCENARIOS)
    parser.add_argument("--stride", type=int, default=1, help="take every n-th step (quicker, coarser)")
    parser.add_argument("--top", type=int, default=8, help="paths shown per scenario")
    parser.add_argument("--save", help="keep lengths and generalized forces in this .npz")
    parser.add_argument("--compare", help="compare with a .npz written by --save")
    args = parser.parse_args()
    timings = []
    for name in args.scenarios:
        states = scenario_states(name, args.stride)
        if not timings:  # compile once, outside the timing
            _evaluate(
                states,
                np.array([0]),
                np.zeros((states.qpos.shape[0], len(states.tables.names))),
                np.zeros((states.qpos.shape[0], len(states.tables.names), states.model.nv)),
            )
        timing = measure(states)
        report(timing, args.top)
        timings.append(timing)
    if args.save:
        np.savez_compressed(
            args.save,
            **{f"{t.name}/lengths": t.lengths_m for t in timings},
            **{f"{t.name}/forces": t.forces_m for t in timings},
        )
    if args.compare:
        compare(timings, np.load(args.compare))


if __name__ == "__main__":
    main()
