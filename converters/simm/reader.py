"""Read a SIMM model (a joint file and its muscle file) into the intermediate :class:`~converters.model.Model`.

Both files go through SIMM's preprocessor (:mod:`converters.simm.preprocess`)
and share one table of numbered functions, the muscle file's replacing the
joint file's of the same number, as in SIMM. What is read but not converted
(markers, whole-range restraint functions, constraint objects, muscles of
models the runtime lacks, ...) is listed in ``Model.unconverted`` so that the writer's
conversion report names it; see :data:`converters.simm.jointfile.VISUAL_KEYWORDS`
for the display settings ignored by design.
"""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path

from converters.model import Frame, Mesh, Model, RawComponent
from converters.simm.jointfile import read_joint_file
from converters.simm.joints import GROUND, convert_skeleton
from converters.simm.musclefile import MuscleFile, read_muscle_file
from converters.simm.muscles import convert_muscle, convert_wrap_object
from converters.simm.preprocess import preprocess
from converters.simm.records import JointFile, Skipped
from converters.simm.restraints import convert_restraints

__all__ = ["read_simm", "default_muscle_file", "GRAVITY_M_S2"]

_NAMES_SHOWN = 12  # names listed per kind of omission; the count says how many there are
GRAVITY_M_S2 = 9.80665  # the file gives only the axis; [EX] writes this magnitude to OpenSim
_AXES = {"X": 0, "Y": 1, "Z": 2}


def default_muscle_file(jnt_path: str | Path, named: str | None = None) -> Path | None:
    """The ``.msl`` of the same stem beside ``jnt_path`` if there is one, else the file the joint file's
    ``muscle_file`` line names (``named``, or read from the file), relative to it, as SIMM loads it."""
    jnt_path = Path(jnt_path)
    candidate = jnt_path.with_suffix(".msl")
    if candidate.is_file():
        return candidate
    if named is None:
        named = read_joint_file(preprocess(jnt_path), str(jnt_path)).muscle_file
    if named:
        listed = jnt_path.parent / named
        return listed if listed.is_file() else None
    return None


def read_simm(jnt_path: str | Path, msl_path: str | Path | None = None) -> Model:
    """Read the joint file ``jnt_path`` and the muscle file ``msl_path`` (default: :func:`default_muscle_file`;
    none if that finds no file).

    Raises:
        ParseError: a file is not well formed (the message names the file and line, in included files too).
        UnsupportedElement: a construct this converter does not handle.
        ModelError: the files do not make a consistent model (an undefined segment, gencoord or function).
    """
    jnt_path = Path(jnt_path)
    jf = read_joint_file(preprocess(jnt_path), str(jnt_path))
    msl = Path(msl_path) if msl_path is not None else default_muscle_file(jnt_path, jf.muscle_file)
    mf = read_muscle_file(preprocess(msl), str(msl)) if msl is not None else MuscleFile()
    jf.functions.update(mf.functions)  # one table for both files; the muscle file's definitions win
    skeleton = convert_skeleton(jf)
    skipped: list[Skipped] = [*jf.skipped, *mf.skipped, *skeleton.skipped]
    coordinates = {c.name: c for c in skeleton.coordinates}
    restraints, not_restraints = convert_restraints(
        jf.gencoords, coordinates, jf.functions, frozenset(skeleton.reparametrized)
    )
    skipped += not_restraints
    bodies = {GROUND} | {b.name for b in skeleton.bodies}
    wraps = [convert_wrap_object(w, bodies) for w in jf.wrap_objects.values()]
    by_name = {w.name: w for w in wraps}
    methods = {w.name: w.method for w in jf.wrap_objects.values()}
    paths, muscles, raw = [], [], []
    for simm_muscle in mf.muscles:
        path, muscle, left_out, more = convert_muscle(
            simm_muscle, jf.functions, coordinates, bodies, by_name, methods, skeleton.reparametrized
        )
        paths.append(path)
        if muscle is not None:
            muscles.append(muscle)
        raw.extend(left_out)
        skipped.extend(more)
    return Model(
        name=jf.name or jnt_path.stem,
        source_file=str(jnt_path),
        format_version=0,  # SIMM files carry no format version
        ground=GROUND,
        gravity_m_s2=_gravity(jf.gravity),
        bodies=skeleton.bodies,
        joints=skeleton.joints,
        coordinates=skeleton.coordinates,
        limit_forces=tuple(r.force for r in restraints),
        wrap_objects=tuple(wraps),
        paths=tuple(paths),
        muscles=tuple(muscles),
        unconverted=tuple(raw) + _summarise(skipped),
        meshes=_meshes(jf, bodies),
        mesh_dirs=_mesh_dirs(jf, jnt_path),
        approximations=tuple(r.approximation for r in restraints),
    )


def _gravity(axis: str) -> tuple[float, float, float]:
    if axis in ("zero", "none"):
        return (0.0, 0.0, 0.0)
    out = [0.0, 0.0, 0.0]
    out[_AXES[axis[-1].upper()]] = -GRAVITY_M_S2 if axis.startswith("-") else GRAVITY_M_S2
    return (out[0], out[1], out[2])


def _summarise(skipped: list[Skipped]) -> tuple[RawComponent, ...]:
    """One RawComponent per kind of thing left out, naming every item and the line of the first."""
    groups: dict[tuple[str, str], list[Skipped]] = defaultdict(list)
    for item in skipped:
        groups[(item.keyword, item.why)].append(item)
    out = []
    for (keyword, why), items in groups.items():
        shown = list(dict.fromkeys(i.name for i in items))
        names = ", ".join(shown[:_NAMES_SHOWN]) + (
            f", ... ({len(shown) - _NAMES_SHOWN} more)" if len(shown) > _NAMES_SHOWN else ""
        )
        count = f"{len(items)} x " if len(items) > 1 else ""
        out.append(
            RawComponent(
                f"SIMM {keyword} ({why})",
                f"{count}{names}",
                "",
                f"{items[0].origin}" + (f" and {len(items) - 1} more" if len(items) > 1 else ""),
            )
        )
    return tuple(out)


def _meshes(jf: JointFile, bodies: set[str]) -> tuple[Mesh, ...]:
    """Bones of the converted segments (and ground); a skipped segment's bones go with it."""
    return tuple(
        Mesh(bone, Frame(name), segment.scale, f"{segment.origin} (segment {name})")
        for name, segment in jf.segments.items()
        if name in bodies
        for bone in segment.bones
    )


def _mesh_dirs(jf: JointFile, jnt_path: Path) -> tuple[str, ...]:
    """Where SIMM looks for bone files: ``bone_path`` (relative to the joint file), then the joint file's folder."""
    base = jnt_path.resolve().parent
    folders = ([base / jf.bone_path] if jf.bone_path else []) + [base / "bones", base]
    return tuple(dict.fromkeys(str(f) for f in folders))
