"""OpenSim 4.6 reference for muscle-tendon path lengths, moment arms and wrapping.

Scores a MuJoCo conversion; fits wrap replacements.  Poses give independent
coordinates (rad or m, missing ones 0), dependent ones follow the couplers
(``model.full_pose``); all coordinates are unlocked, none clamped.

"Muscles" here are all forces with a path, in ForceSet order, as the
converter writes a tendon for each: path actuators and ligaments (a
``Ligament`` is no PathActuator; its path is read from its ``path`` property).

Moment arms (m) have OpenSim's sign, ``r = -dL/dq``, about an independent
coordinate with the coupled ones following it (``computeMomentArm`` projects a
unit speed onto the constraints: DELT1 about shoulder_elv equals the
coupler-consistent difference to 1e-9 m, ~50 % off the girdle-fixed one).

* ``"computeMomentArm"`` (default; ~0.3 ms a call): the generalized force of a
  unit tension, what OpenSim's dynamics applies, but not always ``-dL/dq``.
  It skips segments with both ends on one body, so a MovingPathPoint beside a
  point of its own body loses its motion term (APL, FPL about flexion: ~half;
  PECM, LAT about shoulder_elv).  It holds wrap tangent points still, exact only
  for locally shortest wraps, which OpenSim's ellipsoids, tori and the SUP
  cylinder (no axial slope off the surface; wrong sign about pro_sup) are not.
  Two wraps on one segment (PQ) leak ~1e-5 m into unrelated coordinates.
* ``"finite_difference"`` (as fast): central differences of the length, step
  1e-6 (converged to 1e-9 m), the ``-dL/dq`` of a MuJoCo tendon with equal
  lengths.  If the one-sided slopes differ by more than ``_FD_TOL`` (kink or
  jump), each is checked against a double step; a lone smooth side is used,
  NaN if neither is.  Lengths jump where a ConditionalPathPoint switches
  (active on its range +-1e-5; BRA at elbow_flexion -1e-5: 5.3 mm) and where
  OpenSim's wrapping fails at extreme poses (lengths of 119 m or NaN, jumps,
  slopes of m/rad: TMIN, DELT3, INFSP, LAT, ECRL): ``PathSamples.suspect``.

Wrapping: ``GeometryPath.getCurrentPath(state)`` lists the active PathPoints and
two ``PathWrapPoint`` per acting wrap;
``PathWrapPoint.safeDownCast(p).getWrapObject().getName()`` names its object
(PathWraps are all "pathwrap"; ``getPreviousWrap()`` is an opaque SwigPyObject;
``PathWrap.getWrapObject()`` before ``initSystem`` kills the process; the
``range`` is 1-based, -1 = whole path).  Results do not depend on pose order.
"""

from __future__ import annotations

import hashlib
import json
import os
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from converters.stamps import code_stamp, library_stamp
from upexdyn_mj.opensim_engine.model import apply_pose, coordinate_names, enforced_couplers, full_pose, load_model
from upexdyn_mj.progress import bar

__all__ = ["PathSamples", "coordinate_ranges", "crossed_coordinates", "path_points_in_ground", "path_samples"]

METHODS = ("computeMomentArm", "finite_difference")
SUSPECT_ARM_M = 0.1  # m: no upper-limb moment arm is this long
CHORD_TOLERANCE_M = 1e-4  # m: OpenSim refines wrap tangents to 0.1 deg, far below this
SUSPECT_LENGTH = 2.0  # longest plausible path / (optimal fiber length + tendon slack length)
_FD_TOL = 1e-4  # m: allowed difference between one-sided slopes
_SAMPLED_BY = (Path(__file__).resolve(), Path(__file__).resolve().with_name("model.py"))
Wrapping = list[list[list[tuple[str, int]]]]


@dataclass
class PathSamples:
    """Result of :func:`path_samples`.

    ``muscles``: forces with a path (module docstring), ForceSet order unless
    requested; ``coordinates``: the independent ones (columns of ``poses``
    (n_pose, n_coord), rad or m, and last axis of ``moment_arm_m`` (n_pose,
    n_muscle, n_coord), m, NaN where not requested or where finite
    differences met jumps on both sides);
    ``length_m`` (n_pose, n_muscle), m; ``wrapping`` (if requested): per pose
    and muscle, ``(wrap object, i)`` for each wrap acting on the segment from
    PathPointSet point i (0-based) to the next; ``wall_s``: compute time, s;
    ``suspect`` (n_pose, n_muscle): failed wrapping or jumps: the length is
    NaN or above ``SUSPECT_LENGTH`` (optimal fiber + tendon slack length; a
    ligament's resting length), or
    a requested moment arm is NaN or longer than ``SUSPECT_ARM_M``, or the
    length is shorter than ``chord_m``, the polyline through OpenSim's own
    current path points (with several wraps on one segment OpenSim 4.6 can
    report a length up to 5 cm shorter than that polyline, which no path
    through those points can be).
    """

    muscles: list[str]
    coordinates: list[str]
    poses: np.ndarray
    length_m: np.ndarray
    moment_arm_m: np.ndarray
    wrapping: Wrapping | None
    opensim_version: str
    wall_s: float
    suspect: np.ndarray | None = None
    chord_m: np.ndarray | None = None
    """(n_pose, n_muscle) polyline length through the current path's points, wrap points included"""


class _Session:
    """A model with every coordinate unlocked, initialised, with its paths."""

    def __init__(self, model_path: str | os.PathLike[str]) -> None:
        self.osim, self.model = load_model(model_path)
        self.couplers = enforced_couplers(self.osim, self.model)
        self.cs = self.model.getCoordinateSet()
        names = coordinate_names(self.model)
        self.independent = [n for n in names if n not in self.couplers]
        for name in names:
            self.cs.get(name).setDefaultLocked(False)
        self.state = self.model.initSystem()
        fs = self.model.getForceSet()
        forces = [fs.get(i) for i in range(fs.getSize())]
        # Every force with a path, as the converter writes a tendon for each: path actuators (muscles) and
        # ligaments alike (Ligament is a Force, not a PathActuator, but holds a "path" property too).
        found = [
            (f, self.osim.AbstractGeometryPath.safeDownCast(f.getPropertyByName("path").getValueAsObject()))
            for f in forces
            if f.hasProperty("path")
        ]
        self.paths = {f.getName(): path for f, path in found if path is not None}
        self.max_length = {f.getName(): self._longest(f) for f, path in found if path is not None}

    def _longest(self, force: Any) -> float:
        """Longest plausible length of ``force``'s path (m): SUSPECT_LENGTH times its nominal length."""
        if (muscle := self.osim.Muscle.safeDownCast(force)) is not None:
            return SUSPECT_LENGTH * (muscle.getOptimalFiberLength() + muscle.getTendonSlackLength())
        if (ligament := self.osim.Ligament.safeDownCast(force)) is not None:
            # MoBL-ARMS's glenohumeral ligaments reach 1.3 resting lengths over the fitting poses
            return SUSPECT_LENGTH * ligament.getRestingLength()
        return np.inf

    def geometry(self, muscle: str) -> Any:
        """The GeometryPath of ``muscle`` (None for other path types)."""
        return self.osim.GeometryPath.safeDownCast(self.paths[muscle])

    def set_pose(self, pose: Mapping[str, float]) -> None:
        """Apply ``pose`` (independent values) and realize Position."""
        apply_pose(self.model, self.state, full_pose(self.osim, self.model, self.couplers, pose))
        self.model.realizePosition(self.state)

    def muscles(self, muscles: Sequence[str] | None) -> list[str]:
        if bad := [m for m in muscles or () if m not in self.paths]:
            raise ValueError(
                f"{bad} are not path actuators or ligaments (forces with a path); available: {list(self.paths)}"
            )
        return list(self.paths) if muscles is None else list(muscles)

    def independent_of(self, name: str) -> set[str]:
        """Independent coordinates that drive coordinate ``name``."""
        if name not in self.couplers:
            return {name}
        return set().union(*(self.independent_of(n) for n in self.couplers[name][1]))


def _crossed(ses: _Session, muscle: str) -> list[str]:
    """Coordinates of the joints on the smallest subtree that joins the bodies
    of all path points and wrap objects, plus those that moving and conditional
    points follow, mapped to independent coordinates (all for other path types)."""
    if (gp := ses.geometry(muscle)) is None:
        return list(ses.independent)
    js, parent = ses.model.getJointSet(), {}
    for j in (js.get(i) for i in range(js.getSize())):
        parent[j.getChildFrame().findBaseFrame().getName()] = (j.getParentFrame().findBaseFrame().getName(), j)
    pps, ws = gp.getPathPointSet(), gp.getWrapSet()
    points = [pps.get(k) for k in range(pps.getSize())]
    frames = [p.getParentFrame() for p in points] + [ws.get(k).getWrapObject().getFrame() for k in range(ws.getSize())]
    chains = []
    for body in {f.findBaseFrame().getName() for f in frames}:
        chains.append([body])
        while chains[-1][-1] in parent:
            chains[-1].append(parent[chains[-1][-1]][0])
    common = set.intersection(*(set(c) for c in chains))
    coords: set[str] = set()
    for chain in chains:
        for body in chain[: next(i for i, b in enumerate(chain) if b in common)]:
            joint = parent[body][1]
            coords |= {joint.get_coordinates(k).getName() for k in range(joint.numCoordinates())}
    for p in points:
        if (mp := ses.osim.MovingPathPoint.safeDownCast(p)) is not None:
            for get in (mp.getXCoordinate, mp.getYCoordinate, mp.getZCoordinate):
                try:
                    coords.add(get().getName())
                except RuntimeError:  # no coordinate on this axis
                    pass
        elif (cp := ses.osim.ConditionalPathPoint.safeDownCast(p)) is not None:
            coords.add(cp.getCoordinate().getName())
    independent = set().union(*(ses.independent_of(c) for c in coords))
    return [n for n in ses.independent if n in independent]


def crossed_coordinates(
    model_path: str | os.PathLike[str], muscles: Sequence[str] | None = None
) -> dict[str, list[str]]:
    """Per muscle (ForceSet order): the independent coordinates whose moment
    arm is not identically zero, decided from the topology (:func:`_crossed`)."""
    ses = _Session(model_path)
    return {m: _crossed(ses, m) for m in ses.muscles(muscles)}


def _wraps(ses: _Session, muscle: str) -> list[tuple[str, int]]:
    """(wrap object, PathPointSet index of the point before it) for each wrap acting now."""
    if (gp := ses.geometry(muscle)) is None:
        return []
    pps = gp.getPathPointSet()
    index = {pps.get(k).getName(): k for k in range(pps.getSize())}
    cur, last, out = gp.getCurrentPath(ses.state), -1, []
    for p in (cur.get(k) for k in range(cur.getSize())):
        if (wp := ses.osim.PathWrapPoint.safeDownCast(p)) is None:
            last = index[p.getName()]
        elif (item := (wp.getWrapObject().getName(), last)) not in out:
            out.append(item)
    return out


def _fd_arms(
    ses: _Session, pose: Mapping[str, float], coord: str, names: list[str], length0: np.ndarray, step: float
) -> np.ndarray:
    """``-dL/dcoord`` (m) of ``names`` by finite differences (module docstring)."""

    def slope(sign: float) -> np.ndarray:
        ses.set_pose({**pose, coord: float(pose.get(coord, 0.0)) + sign * step})
        return (np.array([ses.paths[m].getLength(ses.state) for m in names]) - length0) / (sign * step)

    plus, minus = slope(1.0), slope(-1.0)
    out = -(plus + minus) / 2
    if (odd := np.abs(plus - minus) > _FD_TOL).any():
        ok_p, ok_m = np.abs(plus - slope(2.0)) < _FD_TOL, np.abs(minus - slope(-2.0)) < _FD_TOL
        one = np.where(ok_p & ~ok_m, -plus, np.where(ok_m & ~ok_p, -minus, np.nan))
        out = np.where(odd & ~(ok_p & ok_m), one, out)
    return out


def path_samples(
    model_path: str | os.PathLike[str],
    poses: Sequence[Mapping[str, float]],
    *,
    muscles: Sequence[str] | None = None,
    moment_arms: bool | Mapping[str, Sequence[str]] = True,
    wrapping: bool = False,
    method: str = "computeMomentArm",
    fd_step: float = 1e-6,
    cache_dir: str | os.PathLike[str] | None = None,
    progress: bool = False,
) -> PathSamples:
    """Path lengths (m), moment arms (m) and acting wraps of the forces with a path at ``poses``.

    Args:
        model_path: ``.osim`` file.
        poses: independent coordinate values, rad or m (missing ones 0).
        muscles: forces with a path, e.g. muscles and ligaments (default: all, ForceSet order).
        moment_arms: True: every crossed (muscle, coordinate) pair
            (:func:`crossed_coordinates`); a mapping: these coordinates per
            muscle; False: none.  Pairs not requested are NaN.
        wrapping: also report the wraps acting per pose and muscle.
        method: ``"computeMomentArm"`` or ``"finite_difference"`` (module docstring).
        fd_step: finite-difference step, rad or m.
        cache_dir: if given, results are kept there as .npz, keyed by the
            sha256 of the model file, the poses, the options, this code and OpenSim's version.
        progress: draw a progress bar over the poses (tqdm, on stderr).
    """
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    poses = [{k: float(v) for k, v in p.items()} for p in poses]
    spec = moment_arms if isinstance(moment_arms, bool) else {m: list(c) for m, c in moment_arms.items()}
    key = {
        "poses": poses,
        "muscles": None if muscles is None else list(muscles),
        "moment_arms": spec,
        "wrapping": wrapping,
        "method": method,
        "fd_step": fd_step,
    }
    if cache_dir is not None and (file := _cache_file(cache_dir, model_path, key)).is_file():
        return _load_cache(file)
    start = time.perf_counter()
    ses = _Session(model_path)
    names, coords = ses.muscles(muscles), ses.independent
    spec = _arms_asked(ses, names, coords, spec)
    length = np.zeros((len(poses), len(names)))
    chord = np.zeros((len(poses), len(names)))
    arms = np.full((len(poses), len(names), len(coords)), np.nan)
    wraps: Wrapping = []
    for k, pose in enumerate(bar(poses, desc="OpenSim 4.6 path samples", unit="pose", requested=progress)):
        ses.set_pose(pose)
        length[k] = [ses.paths[m].getLength(ses.state) for m in names]
        chord[k] = [_chord(ses, m) for m in names]
        if wrapping:
            wraps.append([_wraps(ses, m) for m in names])
        _moment_arms(ses, pose, names, coords, spec, method, fd_step, length[k], arms[k])
    suspect = _suspect(ses, names, coords, spec, length, chord, arms)
    out = PathSamples(
        names,
        list(coords),
        np.array([[p.get(c, 0.0) for c in coords] for p in poses]),
        length,
        arms,
        wraps if wrapping else None,
        ses.osim.GetVersion(),
        time.perf_counter() - start,
        suspect,
        chord,
    )
    if cache_dir is not None:
        _save_cache(file, out)
    return out


def _arms_asked(ses: _Session, names: list[str], coords: list[str], spec) -> dict[str, list[str]]:  # type: ignore[no-untyped-def]
    """The (muscle -> coordinates) whose moment arms ``path_samples`` computes: ``spec`` checked, or for True
    every crossed pair."""
    if isinstance(spec, bool):
        spec = {m: _crossed(ses, m) for m in names} if spec else {}
    if bad := [m for m in spec if m not in names]:
        raise ValueError(f"moment_arms names {bad}, which are not among the muscles {names}")
    if bad := sorted({c for cs in spec.values() for c in cs if c not in coords}):
        raise ValueError(f"moment_arms coordinates {bad} are not independent; independent: {coords}")
    return spec


def _moment_arms(  # type: ignore[no-untyped-def]
    ses: _Session, pose, names: list[str], coords: list[str], spec: dict, method: str, fd_step: float, length, arms
) -> None:
    """One pose's asked moment arms into ``arms`` (muscles x coordinates) [m]; the pose is set again after."""
    row = {m: i for i, m in enumerate(names)}
    for j, c in enumerate(coords):
        by_coord = [m for m in names if c in spec.get(m, ())]
        if not (rows := [row[m] for m in by_coord]):
            continue
        if method == "computeMomentArm":
            coord = ses.cs.get(c)
            arms[rows, j] = [ses.paths[m].computeMomentArm(ses.state, coord) for m in by_coord]
        else:
            arms[rows, j] = _fd_arms(ses, pose, c, by_coord, length[rows], fd_step)
            ses.set_pose(pose)


def _suspect(ses: _Session, names: list[str], coords: list[str], spec: dict, length, chord, arms):  # type: ignore[no-untyped-def]
    """(poses x muscles) samples not to trust: an asked moment arm huge or NaN, a length beyond the path's
    longest, or shorter than the polyline through OpenSim's own current path points."""
    row = {m: i for i, m in enumerate(names)}
    asked = np.zeros(arms.shape, bool)
    for m, cs in spec.items():
        asked[:, row[m], [coords.index(c) for c in cs]] = True
    suspect = (asked & ~(np.abs(np.nan_to_num(arms, nan=np.inf)) <= SUSPECT_ARM_M)).any(axis=2)
    suspect |= ~(length <= np.array([ses.max_length[m] for m in names]))
    suspect |= length < chord - CHORD_TOLERANCE_M
    return suspect


def _chord(ses: _Session, muscle: str) -> float:
    geometry = ses.geometry(muscle)
    if geometry is None:
        return 0.0
    path = geometry.getCurrentPath(ses.state)
    points = np.array([path.get(i).getLocationInGround(ses.state).to_numpy() for i in range(path.getSize())])
    return float(np.linalg.norm(np.diff(points, axis=0), axis=1).sum())


def _cache_file(cache_dir: str | os.PathLike[str], model_path: str | os.PathLike[str], key: Mapping) -> Path:
    """Keyed by the model file, the request, this code and OpenSim's version: any of them changes the samples."""
    stamp = code_stamp(*_SAMPLED_BY) + library_stamp("opensim", "numpy")
    digest = hashlib.sha256(Path(model_path).read_bytes() + json.dumps(key, sort_keys=True).encode() + stamp.encode())
    return Path(cache_dir) / f"opensim_paths_{digest.hexdigest()[:40]}.npz"


def _save_cache(file: Path, s: PathSamples) -> None:
    file.parent.mkdir(parents=True, exist_ok=True)
    tmp = file.with_suffix(".tmp.npz")
    np.savez(
        tmp,
        muscles=np.array(s.muscles, dtype=str),
        coordinates=np.array(s.coordinates, dtype=str),
        poses=s.poses,
        length_m=s.length_m,
        moment_arm_m=s.moment_arm_m,
        suspect=s.suspect,
        chord_m=s.chord_m,
        wrapping=np.array(json.dumps(s.wrapping)),
        opensim_version=np.array(s.opensim_version),
        wall_s=np.array(s.wall_s),
    )
    os.replace(tmp, file)


def _load_cache(file: Path) -> PathSamples:
    with np.load(file, allow_pickle=False) as z:
        wraps = json.loads(str(z["wrapping"]))
        if wraps is not None:
            wraps = [[[(str(n), int(i)) for n, i in per_m] for per_m in per_pose] for per_pose in wraps]
        return PathSamples(
            z["muscles"].tolist(),
            z["coordinates"].tolist(),
            z["poses"],
            z["length_m"],
            z["moment_arm_m"],
            wraps,
            str(z["opensim_version"]),
            float(z["wall_s"]),
            z["suspect"],
            z["chord_m"],
        )


def path_points_in_ground(
    model_path: str | os.PathLike[str], poses: Sequence[Mapping[str, float]], muscle: str
) -> list[np.ndarray]:
    """Per pose: (n_point, 3) ground positions (m) of the current path of
    ``muscle``: active path points and wrap tangent points, in path order."""
    ses = _Session(model_path)
    gp, out = ses.geometry(ses.muscles([muscle])[0]), []
    for pose in poses:
        ses.set_pose(pose)
        cur = gp.getCurrentPath(ses.state)
        out.append(np.array([cur.get(k).getLocationInGround(ses.state).to_numpy() for k in range(cur.getSize())]))
    return out


def coordinate_ranges(model_path: str | os.PathLike[str], *, include_locked: bool = False) -> dict[str, tuple]:
    """Independent coordinate -> (min, max), rad or m, clipped to +-pi; the
    coordinates the file locks (MoBL-ARMS: r_z) are left out unless asked for."""
    osim, model = load_model(model_path)
    couplers, cs = enforced_couplers(osim, model), model.getCoordinateSet()
    return {
        n: (max(cs.get(n).getRangeMin(), -np.pi), min(cs.get(n).getRangeMax(), np.pi))
        for n in coordinate_names(model)
        if n not in couplers and (include_locked or not cs.get(n).getDefaultLocked())
    }
