"""The step control with the public defaults on the motions users run: the error falls with
the tolerance as its order predicts, the spin (W2) agrees with its reference, the soft
gait (W5) completes, and outputs denser than the steps take none of their own."""

import math

import numpy as np
import pytest

import elastoslide as es

L, B = 0.1, 0.005
PAPER = dict(young=1.7e8, poisson=0.48, density=1.7e3)
FRICTION_MOMENT = 1.0 * 1.7e3 * L * B * B * 9.81 * L / 4  # μ m g l / 4 [N·m]


def spin(divisions):
    """W2: equal end couples 2 Tc sin(2πt/0.5) spin the stiff paper beam (4 Tc in all)."""
    torque = es.programs.Sine(amplitude=2 * FRICTION_MOMENT, period=0.5)
    return es.Simulation(es.Beam(length=L, width=B, height=B, divisions=divisions), es.StVenantKirchhoff(**PAPER),
                         es.RoughPlane(mu=1.0), [es.EndTorque("tail", torque), es.EndTorque("head", torque)])


def test_halving_the_tolerance_cuts_the_error_as_its_order_predicts():
    # Local error O(Δt³) against the tolerance: Δt ∝ tol^(1/3), so the global error, O(Δt²),
    # falls by 2^(2/3) = 1.587 each time the tolerance is halved. Measured on the spin's
    # rotation against a run at a 1000x tighter tolerance: 1.52, 1.54, 1.66.
    sim = spin((20, 1, 1))
    reference = sim.run(0.4, tolerance=2e-8, newton_tolerance=1e-12, output_interval=0.01).rotation
    errors = [np.abs(sim.run(0.4, tolerance=tol, output_interval=0.01).rotation - reference).max()
              for tol in (2e-5, 1e-5, 5e-6, 2.5e-6)]
    for coarse, fine in zip(errors, errors[1:]):
        assert coarse / fine == pytest.approx(2 ** (2 / 3), rel=0.15)


def test_spin_with_the_defaults_agrees_with_its_reference():
    # W2 on the paper beam 40x2x2, shortened to 0.6 s: it failed with the earlier defaults
    # (an inverted element at t = 0.58 s after 70 s of trapezoidal steps).
    sim = spin((40, 2, 2))
    run = sim.run(0.6, output_interval=0.01)
    reference = sim.run(0.6, tolerance=es.model.simulation.DEFAULTS.tolerance / 100, newton_tolerance=1e-12,
                        output_interval=0.01)
    largest = np.abs(reference.rotation).max()
    assert largest > 2 * math.pi  # it spins
    assert np.abs(run.rotation - reference.rotation).max() <= 0.01 * largest
    assert np.all(run.step_error <= 1)


def test_soft_gait_completes_with_the_defaults():
    # W5 (a silicone-like body, E = 1e5 Pa, driven by a muscle wave of half the roll-up
    # moment) shortened to 0.2 s.
    young, second_moment = 1e5, B ** 4 / 12
    wave = es.programs.TravellingWave(amplitude=0.5 * 2 * math.pi * young * second_moment / L, period=0.5,
                                      wavelength=0.1, envelope=es.programs.PiecewiseLinear([0, 0.25], [0, 1]))
    sim = es.Simulation(es.Beam(length=L, width=B, height=B, divisions=(40, 2, 2)),
                        es.NeoHookean(young=young, poisson=0.48, density=1.7e3), es.RoughPlane(mu=1.0),
                        [es.ActiveMoment(wave)])
    res = sim.run(0.2)
    assert res.time[-1] == pytest.approx(0.2) and not res.interrupted
    assert res.energy["active_work"][-1] > 0


def test_outputs_denser_than_the_steps_are_interpolated_and_cost_no_steps():
    # B1 (end couples -/+2e-3 sin(2πt/0.5)) on 20x1x1 for 0.2 s. Outputs every 1 ms fall
    # inside steps of several ms: they are interpolated there (Simulation.snapshot_at), so
    # the steps are those of a run with its only output at the end, bit for bit, and so is
    # the end state; landing on each output would take at least 200 steps.
    couple = es.programs.Sine(amplitude=2e-3, period=0.5)
    sim = es.Simulation(es.Beam(length=L, width=B, height=B, divisions=(20, 1, 1)), es.StVenantKirchhoff(**PAPER),
                        es.RoughPlane(mu=1.0), [es.EndTorque("tail", es.programs.Sine(amplitude=-2e-3, period=0.5)),
                                                es.EndTorque("head", couple)])
    fine, single = sim.run(0.2, output_interval=1e-3), sim.run(0.2, output_interval=0.2)
    np.testing.assert_allclose(fine.time, np.arange(201) * 1e-3, rtol=0, atol=1e-15)
    assert len(fine.step_dt) < 100
    np.testing.assert_array_equal(fine.step_dt, single.step_dt)
    np.testing.assert_array_equal(fine.com[-1], single.com[-1])
    np.testing.assert_array_equal(fine.energy["friction_dissipation"][-1], single.energy["friction_dissipation"][-1])
