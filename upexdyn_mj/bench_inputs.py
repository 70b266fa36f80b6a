"""The muscle check's inputs: what both engines are asked of each muscle, and nothing of either engine.

Every muscle is taken off its path and put on a slider whose length is the
muscle-tendon length, so both engines see the same length and excitation and
nothing else (BENCHMARK.md's modules depend on paths too; this does not):

- **equilibrium grid**: muscle-tendon lengths at which a rigid tendon at slack
  length would put the fibre at :attr:`Bench.norm_fiber_lengths`, times
  :attr:`Bench.activations`; fibres equilibrated, velocity 0;
- **trajectory**: for :attr:`Bench.duration_s`, length
  ``L(t) = L_c + A cos(2 pi f t)`` (fibre between about 0.75 and 1.35 optimal
  lengths, up to about 2.8 optimal lengths per second) and the piecewise-linear
  excitation :attr:`Bench.excitation_knots`; fibres equilibrated at t = 0, where
  the velocity is 0.

MuJoCo's answers are :mod:`upexdyn_mj.checks.muscle_bench`, OpenSim 4.6's
:mod:`upexdyn_mj.opensim_engine.muscle_bench`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from converters.muscles import Muscle

__all__ = ["Bench", "BENCH", "mtu_length", "oscillation", "excitation"]


@dataclass(frozen=True)
class Bench:
    """What the muscle check asks of both engines (SI units; lengths normalized by the optimal fibre length)."""

    norm_fiber_lengths: tuple[float, ...] = tuple(np.round(np.linspace(0.5, 1.7, 13), 3))
    activations: tuple[float, ...] = (0.01, 0.1, 0.3, 0.6, 1.0)
    duration_s: float = 1.0
    report_interval_s: float = 5e-3
    timestep_s: float = 5e-4
    center_norm_fiber_length: float = 1.05
    peak_norm_fiber_length: float = 1.35
    frequency_hz: float = 1.5
    excitation_knots: tuple[tuple[float, float], ...] = field(
        default=((0.0, 0.01), (0.1, 0.01), (0.12, 1.0), (0.4, 1.0), (0.42, 0.2), (0.7, 0.2), (0.75, 0.6), (1.0, 0.6))
    )

    @property
    def omega_rad_s(self) -> float:
        return 2 * math.pi * self.frequency_hz

    @property
    def times_s(self) -> np.ndarray:
        n = round(self.duration_s / self.report_interval_s)
        return np.arange(n + 1) * self.report_interval_s


BENCH = Bench()


def mtu_length(muscle: Muscle, norm_fiber_length: float) -> float:
    """Muscle-tendon length [m] at which the fibre is ``norm_fiber_length`` with the tendon at slack length."""
    fiber = norm_fiber_length * muscle.optimal_fiber_length
    height = muscle.optimal_fiber_length * math.sin(muscle.pennation_angle_at_optimal)
    return muscle.tendon_slack_length + math.sqrt(max(fiber**2 - height**2, 0.0))


def oscillation(muscle: Muscle, bench: Bench = BENCH) -> tuple[float, float]:
    """(centre, amplitude) [m] of the trajectory's muscle-tendon length ``L_c + A cos(omega t)``."""
    center = mtu_length(muscle, bench.center_norm_fiber_length)
    return center, mtu_length(muscle, bench.peak_norm_fiber_length) - center


def excitation(t_s: np.ndarray | float, bench: Bench = BENCH) -> np.ndarray:
    knots = np.array(bench.excitation_knots)
    return np.interp(t_s, knots[:, 0], knots[:, 1])
