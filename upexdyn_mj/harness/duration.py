"""How long a run may be: what its inputs cover, or a stated maximum where nothing limits it.

A driven run (its controls from a file: module 4's EMG, module 7's CMC controls, ``forward --controls``)
cannot run past the controls' last node: OpenSim would extrapolate them without end and MuJoCo follow.
It may go :data:`BEYOND_CONTROLS_S` past them, as the release's module 4 does (6.52 s on controls that
end at 6.505 s). A run that nothing limits (gravity, passive muscles) may simulate at most
:data:`MAX_SIMULATED_S` unless ``--long`` is given: a slip such as ``--duration 1e9`` would otherwise
run silently for months of wall time.
"""

from __future__ import annotations

from pathlib import Path

from upexdyn_mj.errors import InputError
from upexdyn_mj.harness.controls import read_controls

__all__ = ["MAX_SIMULATED_S", "MAX_STEPS", "BEYOND_CONTROLS_S", "check_duration"]

MAX_SIMULATED_S = 60.0
"""the longest run [s simulated] without time-limited inputs unless ``--long``: 12 times the benchmark's
5 s gravity runs, long enough for any of them to settle, short enough that a slip ends in minutes"""
MAX_STEPS = 1_000_000
"""the most MuJoCo steps a run takes unless ``--long``: every step's state is kept (about 1 kB for a
50-muscle model, so 1 GB here), and a slip such as ``--timestep 1e-9`` would otherwise run for days; at the
default 0.5 ms it is 500 s simulated"""
SMALLEST_DEFAULT_STEP_S = 5e-4
"""[s] the step a run without ``--timestep`` or an experiment's ``timestep_s`` takes at least (muscle runs;
1 ms without muscles): the step count is taken at it"""
BEYOND_CONTROLS_S = 0.02
"""[s] a run may end this far past its controls' last node (:meth:`Controls.check`)"""


def check_duration(
    start_s: float,
    duration_s: float,
    *,
    given: str,
    controls: Path | None,
    step_s: float | None,
    mujoco: bool,
    long: bool,
) -> None:
    """:class:`InputError` for a run of ``duration_s`` from ``start_s`` [s] longer than its ``controls`` cover,
    or, without controls, longer than :data:`MAX_SIMULATED_S`, or (in MuJoCo, at ``step_s``, None: the
    default) of more than :data:`MAX_STEPS` steps, unless ``long``; ``given`` names the option or file the
    duration comes from."""
    if controls is not None:
        last = read_controls(controls).span_s[1]
        if start_s + duration_s > last + BEYOND_CONTROLS_S:
            raise InputError(
                f"{given}: the run would end at {start_s + duration_s:g} s, past the end of its "
                f"controls {controls} at {last:g} s; at most {last + BEYOND_CONTROLS_S - start_s:.6g} s "
                f"from the start at {start_s:g} s"
            )
    elif duration_s > MAX_SIMULATED_S and not long:
        raise InputError(
            f"{given}: longer than {MAX_SIMULATED_S:g} s of simulated time, the most a run without "
            "time-limited inputs takes unless --long is given"
        )
    step = step_s or SMALLEST_DEFAULT_STEP_S
    if mujoco and duration_s / step > MAX_STEPS and not long:
        raise InputError(
            f"{given} at a step of {step:g} s: {duration_s / step:,.0f} steps, more than the "
            f"{MAX_STEPS:,} a run takes unless --long is given (each step's state is kept in memory)"
        )
