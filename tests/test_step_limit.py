"""The largest stable RK4 step (:mod:`upexdyn_mj.harness.step_limit`): RK4's own region, every stock
experiment's step inside its bound, and the bound where a run starts to gain energy."""

from __future__ import annotations

import math

import numpy as np
import pytest

from upexdyn_mj.harness.step_limit import rk4_limit_s


@pytest.mark.parametrize(
    ("eigenvalue", "limit"),
    [
        # RK4's stability region meets the negative real axis at -2.785293563 and the imaginary axis at 2 sqrt(2)
        # (|R(iy)|^2 = 1 - y^6/72 + y^8/576); the bisection runs to 1e-12 of |R| and 60 halvings
        (-1.0, 2.785293563405),
        (-100.0, 0.02785293563405),
        (1j * -1e-12 - 10.0, 0.2785293563405),
    ],
)
def test_the_rk4_limit_on_the_negative_real_axis(eigenvalue, limit):
    assert rk4_limit_s(complex(eigenvalue)) == pytest.approx(limit, rel=1e-9)


def test_the_rk4_limit_of_a_lightly_damped_oscillator_is_near_the_imaginary_axis_bound():
    # omega = 100 rad/s, damping ratio 1e-6: h omega -> 2 sqrt(2) as the damping goes to 0
    omega, zeta = 100.0, 1e-6
    root = complex(-zeta * omega, omega * math.sqrt(1 - zeta**2))
    assert rk4_limit_s(root) == pytest.approx(2 * math.sqrt(2) / omega, rel=1e-4)


def test_a_growing_mode_sets_no_limit():
    assert rk4_limit_s(complex(3.0, 0.0)) == math.inf and rk4_limit_s(complex(0.0, 0.0)) == math.inf


def _experiment_model(
    family_name: str,
    name: str,
    *,
    timestep_s: float | None = None,
    set_values: dict[str, float] | None = None,
    specs: dict | None = None,
    drop_idle_muscles: bool = True,
):
    from upexdyn_mj.harness.experiments import load_experiment, load_family
    from upexdyn_mj.harness.inputs import resolve_start
    from upexdyn_mj.harness.models import writer_spec
    from upexdyn_mj.harness.mujoco_engine import prepare
    from upexdyn_mj.harness.run import MUSCLE_TIMESTEP_S, Request
    from upexdyn_mj.harness.subject import read_subject
    from upexdyn_mj.runtime.model_info import describe

    experiment = load_experiment(name)
    request = Request(experiment, load_family(family_name))
    specs = {} if specs is None else specs
    path = request.model_path()
    if path not in specs:
        model = read_subject(path)
        specs[path] = (model, writer_spec(model.osim))
    model, spec = specs[path]
    start = resolve_start(
        experiment=experiment,
        muscles=model.muscles,
        info=describe(spec),
        free=experiment.free,
        set_values=set_values or {},
        controls_path=request.input_path("controls"),
        states_path=request.input_path("states"),
        start_s=experiment.start_s,
        duration_s=experiment.duration_s,
    )
    step = timestep_s or experiment.timestep_s or (MUSCLE_TIMESTEP_S if experiment.muscles != "none" else 1e-3)
    return (
        experiment,
        start,
        prepare(spec, free=experiment.free, values=start.values, timestep_s=step, drop_idle_muscles=drop_idle_muscles),
    )


def _check_stock_steps(family: str, names: list[str]) -> None:
    from upexdyn_mj.harness.step_limit import experiment_step_limit

    specs: dict = {}
    for name in names:
        # idle muscles kept (pruning them costs 2 s a model): MoBL-ARMS's muscles share their activation time
        # constants, so the activation bound is the same, and the restraints' do not depend on muscles
        experiment, _, model = _experiment_model(family, name, specs=specs, drop_idle_muscles=False)
        limit = experiment_step_limit(model, muscles=experiment.muscles != "none")
        assert limit is not None and limit.step_s > 2 * model.model.opt.timestep, (name, limit)


@pytest.mark.slow  # 13 experiments of 50-muscle models: 20-40 s a family
@pytest.mark.parametrize("family", ["ms41", "schutte2014"])
def test_no_stock_experiment_step_nor_twice_it_is_refused(family, release_dir, tutorial33_dir):
    """Every stock experiment's own step (0.5 or 1 ms), and twice it, is under its bound: the check refuses no
    step the benchmark or its step studies (half the step) use. The bounds measured on 2026-12-22 are 5.0 ms
    (the ms41 wrist's ligament, at the end of its range) to 0.59 s."""
    from upexdyn_mj.harness.experiments import stock_experiments

    _check_stock_steps(family, stock_experiments())


def test_no_module1_step_nor_twice_it_is_refused(release_dir):
    """The default suite's share of the test above: the three joints without muscles, their ligaments the
    stiffest elements (the ms41 wrist's the stiffest of all)."""
    _check_stock_steps("ms41", ["module1_shoulder", "module1_elbow", "module1_wrist"])


def test_past_the_wrist_bound_rk4_gains_energy(release_dir):
    """The ms41 wrist started against its flexion ligament (1.2 rad, 0.15 rad past its 1.047 rad limit)
    bounces off it; the bound (5.0 ms: 462 N m/rad on 1.5e-3 kg m^2) is where RK4 starts to feed the bounce.
    Measured on 2026-12-22: the lowest flexion after the bounce is 25.43 deg at 1 ms, 25.07 deg at 0.8 times
    the bound and 16.99 deg at 1.2 times it, the run gaining energy at each contact."""
    from upexdyn_mj.harness.mujoco_engine import simulate
    from upexdyn_mj.harness.step_limit import experiment_step_limit

    specs: dict = {}

    def lowest_deg(step: float | None) -> tuple[float, float]:
        experiment, start, model = _experiment_model(
            "ms41", "module1_wrist", timestep_s=step, set_values={"flexion": 1.2}, specs=specs
        )
        bound = experiment_step_limit(model, muscles=False).step_s
        run = simulate(model, duration_s=2.0, muscles="none", start=start)
        return float(np.degrees(run.coordinates["flexion"].min())), bound

    reference, bound = lowest_deg(1e-3)
    assert bound == pytest.approx(5.0e-3, rel=0.05)  # as measured above; the inertia and ligament are the file's
    below, _ = lowest_deg(0.8 * bound)
    above, _ = lowest_deg(1.2 * bound)
    assert abs(below - reference) < 1.0 and reference - above > 5.0, (reference, below, above)


def test_a_restraints_stiffness_is_the_slope_of_opensims_limit_force():
    """``-dF/dq`` of :func:`upexdyn_mj.runtime.restraints.limit_force` (CoordinateLimitForce, checked against
    OpenSim elsewhere) by central differences, and its largest value, 16/9 k two thirds into the onset."""
    from upexdyn_mj.harness.step_limit import _restraint_at
    from upexdyn_mj.runtime.restraints import limit_force

    q_up, q_low, k_up, k_low, damping, width = 0.5, -0.4, 100.0, 60.0, 0.3, 0.2
    row = np.array([0, 0, 1.0, 0.0, q_up, q_low, k_up, k_low, damping, width])
    q = np.linspace(-0.8, 0.9, 341)
    stiffness, _ = _restraint_at(row[None], q)
    e = 1e-6  # central differences of a quintic: O(e^2) error, far below the 1e-6 relative asked
    slope = np.array(
        [
            -(
                limit_force(x + e, 0.0, q_up, q_low, k_up, k_low, damping, width)
                - limit_force(x - e, 0.0, q_up, q_low, k_up, k_low, damping, width)
            )
            / (2 * e)
            for x in q
        ]
    )
    assert stiffness == pytest.approx(slope, rel=1e-6, abs=1e-6)
    peak, _ = _restraint_at(row[None], np.array([q_up + 2 / 3 * width]))
    assert peak[0] == pytest.approx(16 / 9 * k_up, rel=1e-12)
