"""OpenSim 4.6's answers to the muscle check (its inputs: :mod:`upexdyn_mj.bench_inputs`).

Each muscle of the ``.osim`` file is cloned (every property, curves included)
into a new model, where its path runs from the ground origin to the origin of a
body on a SliderJoint along ground x: the slider's coordinate is the
muscle-tendon length. For the trajectory the coordinates are prescribed
(``Sine`` with phase pi/2, so the speed is the function's own derivative) and a
PrescribedController gives the excitation as a PiecewiseLinearFunction; the
Manager integrates with OpenSim's default integrator at ``accuracy``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from converters.muscles import Muscle
from upexdyn_mj.bench_inputs import BENCH, Bench, mtu_length, oscillation
from upexdyn_mj.opensim_engine.model import opensim_module

__all__ = ["opensim_equilibrium", "opensim_trajectory", "ACCURACY"]

ACCURACY = 1e-8


def _bench_model(osim, osim_path: Path, muscles: Sequence[Muscle]):
    source = osim.Model(str(osim_path))
    forces = source.getForceSet()
    bench = osim.Model()
    bench.setName("muscle_bench")
    bench.setGravity(osim.Vec3(0, 0, 0))
    copies = []
    for muscle in muscles:
        body = osim.Body(f"bench_{muscle.name}", 1.0, osim.Vec3(0), osim.Inertia(1e-3, 1e-3, 1e-3))
        joint = osim.SliderJoint(f"bench_{muscle.name}", bench.getGround(), body)
        coordinate = joint.upd_coordinates(0)
        coordinate.setName(f"bench_{muscle.name}")
        coordinate.setRangeMin(0.0)
        coordinate.setRangeMax(10.0)
        coordinate.setDefaultValue(mtu_length(muscle, 1.0))
        bench.addBody(body)
        bench.addJoint(joint)
        # The clone's proxy owns it until addForce takes it; a downcast proxy never owns.
        owner = forces.get(muscle.name).clone()
        copy = osim.Muscle.safeDownCast(owner)
        path = copy.updGeometryPath()
        path.updWrapSet().clearAndDestroy()
        path.updPathPointSet().clearAndDestroy()
        copy.addNewPathPoint("bench_origin", bench.getGround(), osim.Vec3(0))
        copy.addNewPathPoint("bench_insertion", body, osim.Vec3(0))
        bench.addForce(owner)
        copies.append(copy)
    return bench, copies


def _tendon_forces(bench, state, copies) -> np.ndarray:
    bench.realizeDynamics(state)
    return np.array([c.getTendonForce(state) for c in copies])


def opensim_equilibrium(osim_path: Path, muscles: Sequence[Muscle], bench_spec: Bench = BENCH) -> np.ndarray:
    """Tendon force [N], shape (len(norm_fiber_lengths), len(activations), muscles), after
    ``equilibrateMuscles`` at rest."""
    osim = opensim_module()
    bench, copies = _bench_model(osim, osim_path, muscles)
    state = bench.initSystem()
    coordinates = [bench.getCoordinateSet().get(f"bench_{m.name}") for m in muscles]
    forces = np.zeros((len(bench_spec.norm_fiber_lengths), len(bench_spec.activations), len(muscles)))
    for i, norm_length in enumerate(bench_spec.norm_fiber_lengths):
        for coordinate, muscle in zip(coordinates, muscles, strict=True):
            coordinate.setValue(state, mtu_length(muscle, norm_length), False)
            coordinate.setSpeedValue(state, 0.0)
        for j, activation in enumerate(bench_spec.activations):
            for copy in copies:
                copy.setActivation(state, activation)
            # a deprecated muscle reads its activation from a Velocity-stage cache (see opensim_paths)
            state.invalidateAll(osim.Stage(osim.Stage.Position))
            bench.realizeVelocity(state)
            bench.equilibrateMuscles(state)
            state.invalidateAll(osim.Stage(osim.Stage.Position))
            forces[i, j] = _tendon_forces(bench, state, copies)
    return forces


def opensim_trajectory(
    osim_path: Path, muscles: Sequence[Muscle], bench_spec: Bench = BENCH, accuracy: float = ACCURACY
) -> np.ndarray:
    """Tendon force [N] at ``bench_spec.times_s``, shape (times, muscles), along the prescribed trajectory."""
    osim = opensim_module()
    bench, copies = _bench_model(osim, osim_path, muscles)
    controller = osim.PrescribedController()
    controller.setName("bench_excitation")
    knots = np.array(bench_spec.excitation_knots)
    for muscle, copy in zip(muscles, copies, strict=True):
        center, amplitude = oscillation(muscle, bench_spec)
        coordinate = bench.updCoordinateSet().get(f"bench_{muscle.name}")
        coordinate.setPrescribedFunction(osim.Sine(amplitude, bench_spec.omega_rad_s, math.pi / 2, center))
        coordinate.setDefaultIsPrescribed(True)
        coordinate.setDefaultValue(center + amplitude)
        controller.addActuator(copy)
        excitation = osim.PiecewiseLinearFunction()
        for t_s, value in knots:
            excitation.addPoint(float(t_s), float(value))
        controller.prescribeControlForActuator(copy.getName(), excitation)
    bench.addController(controller)
    state = bench.initSystem()
    for copy in copies:
        copy.setActivation(state, float(knots[0, 1]))
    state.invalidateAll(osim.Stage(osim.Stage.Position))
    bench.realizeVelocity(state)
    bench.equilibrateMuscles(state)
    manager = osim.Manager(bench)
    manager.setIntegratorAccuracy(accuracy)
    manager.initialize(state)
    times = bench_spec.times_s
    forces = np.zeros((len(times), len(muscles)))
    forces[0] = _tendon_forces(bench, state, copies)
    for n, t_s in enumerate(times[1:], start=1):
        state = manager.integrate(float(t_s))
        forces[n] = _tendon_forces(bench, state, copies)
    return forces
