"""How a run starts and what drives it: the pose, a states file and a controls file, resolved once for
both engines.

Precedence of an initial coordinate value: the experiment's ``[pose]``, then the
states file, then ``--set``. Speeds come from the states file (free coordinates
only: a locked coordinate does not move). Muscles start at the experiment's
activation (or each file's default), then at the activations the states file
gives; fibres not given by the states file are equilibrated (OpenSim's
``equilibrateMuscles``, static), and the given ones set after.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from upexdyn_mj.errors import InputError
from upexdyn_mj.harness.controls import Controls, read_controls
from upexdyn_mj.harness.experiments import Experiment, Family
from upexdyn_mj.harness.states import InitialStates, describe_states, read_states
from upexdyn_mj.runtime.model_info import ModelInfo

__all__ = ["Start", "resolve_start", "input_file"]


@dataclass(frozen=True)
class Start:
    """A run's start and drive, engine-neutral; values in rad or m, speeds in rad/s or m/s."""

    time_s: float
    values: dict[str, float]
    """every independent coordinate given (pose, states, --set); others are 0"""
    speeds: dict[str, float] = field(default_factory=dict)
    """free coordinates and those coupled to them (a locked coordinate, and what follows it, does not move)"""
    activation: float | None = None
    """every muscle's activation first (None: each file's default_activation)"""
    activations: dict[str, float] = field(default_factory=dict)
    fiber_lengths_m: dict[str, float] = field(default_factory=dict)
    equilibrate: bool = True
    """fibres at equilibrium before the given ``fiber_lengths_m`` are set"""
    controls: Controls | None = None
    notes: dict[str, object] = field(default_factory=dict)
    """where each input came from and what was left to others, for the metrics"""


def input_file(template: str, family: Family, *, release: str | None, tutorial33: str | None) -> Path:
    """An experiment's input: a family input file (``{inputs}``/``{results}`` template), else a path as given."""
    if "{" in template:
        return family.input_path(template, release=release, tutorial33=tutorial33)
    return Path(template)


def _muscle_states(states: InitialStates, muscles: Collection[str]) -> None:
    unknown = sorted((set(states.activations) | set(states.fiber_lengths_m)) - set(muscles))
    if unknown:
        raise InputError(f"{states.source}: states for {unknown[0]!r}, which is no muscle of the model")


def resolve_start(
    *,
    experiment: Experiment,
    muscles: Sequence[str],
    info: ModelInfo,
    free: Collection[str],
    set_values: Mapping[str, float],
    controls_path: Path | None,
    states_path: Path | None,
    start_s: float | None,
    duration_s: float,
) -> Start:
    """Read and check the controls and states of a run; ``set_values`` in display units (deg)."""
    muscles = list(muscles)
    coordinates = list(info.coordinates)
    rotational = [n for n, c in info.coordinates.items() if c.motion_type == "rotational"]
    independent = set(info.independent)
    values = {n: info.coordinates[n].to_internal(v) for n, v in experiment.pose.items()}
    notes: dict[str, object] = {}
    states = None
    if states_path is not None:
        states = read_states(states_path, at_s=start_s, coordinates=coordinates, rotational=rotational)
        if unknown := sorted(set(states.values) - set(coordinates)):
            raise InputError(f"{states_path}: a value for {unknown[0]!r}, which is no coordinate of the model")
        _muscle_states(states, muscles)
        values.update({n: v for n, v in states.values.items() if n in independent})
        start_s = states.time_s
        left = states.not_given(sorted(independent), muscles)
        notes["states"] = describe_states(states, left)
        if states.ignored:
            notes["states_ignored"] = list(states.ignored)
    values.update({n: info.coordinates[n].to_internal(v) for n, v in set_values.items()})
    start = float(start_s if start_s is not None else experiment.start_s)
    controls = None
    if controls_path is not None:
        controls = read_controls(controls_path)
        controls.check(muscles, start, start + duration_s)
        notes["controls"] = (
            f"{controls_path}: {len(controls.curves)} controls, {controls.span_s[0]:g}-{controls.span_s[1]:g} s"
        )
    # free coordinates move, locked ones do not; a dependent coordinate's speed goes too, so that OpenSim
    # starts from consistent speeds (else its projection onto the constraints changes the free ones: the
    # reach's elv_angle started 0.2 rad/s off without shoulder1_r2's); MuJoCo takes them from the couplings
    moving = set(free) | {
        n for n, c in info.coordinates.items() if c.dependent and info.root_coordinate(c.joint) in free
    }
    speeds = {n: v for n, v in (states.speeds if states else {}).items() if n in moving}
    fibres = dict(states.fiber_lengths_m) if states else {}
    equilibrated = sorted(set(muscles) - set(fibres))
    if muscles and experiment.muscles != "none":
        notes["equilibrated"] = (
            "every muscle"
            if not fibres
            else "none: the states file gives every fibre length"
            if not equilibrated
            else f"{len(equilibrated)} not in the states file: {', '.join(equilibrated)}"
        )
    return Start(
        start,
        values,
        speeds,
        experiment.initial_activation,
        dict(states.activations) if states else {},
        fibres,
        bool(equilibrated),
        controls,
        notes,
    )
