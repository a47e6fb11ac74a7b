"""Actuation from Python: callables as programs and as active moment fields (sampled by
the core once per step) reproduce the built-in programs exactly; an active moment keeps
a floating body's centre of mass and balances its energy; bad inputs name the problem."""

import math

import numpy as np
import pytest

import elastoslide as es

PAPER = dict(young=1.7e8, poisson=0.48, density=1.7e3)


def beam(nz=10):
    return es.Beam(length=0.1, width=0.005, height=0.005, divisions=(nz, 1, 1))


def run(loads, floor=None, t_end=0.02, integrator="trapezoidal", gravity=9.81):
    floor = floor if floor is not None else es.RoughPlane(mu=1.0, epsilon=1e-4)
    sim = es.Simulation(beam(), es.StVenantKirchhoff(**PAPER), floor, loads, gravity=gravity,
                        integrator=integrator)
    return sim.run(t_end=t_end, dt=1e-3, output_interval=5e-3)


def test_callable_program_equals_the_builtin_one():
    builtin = run([es.EndTorque("head", es.programs.Sine(amplitude=2e-3, period=0.05))])
    callable_ = run([es.EndTorque("head", lambda t: 2e-3 * math.sin(2 * math.pi * t / 0.05))])
    np.testing.assert_allclose(callable_.positions, builtin.positions, rtol=0, atol=1e-12 * 0.1)


def test_callable_field_equals_the_travelling_wave():
    wave = es.programs.TravellingWave(amplitude=5e-3, period=0.05, wavelength=0.1, phase=0.3)
    builtin = run([es.ActiveMoment(wave)])

    def field(z, t):
        return 5e-3 * np.sin(2 * np.pi * (t / 0.05 - z / 0.1) + 0.3)

    custom = run([es.ActiveMoment(field)])
    np.testing.assert_allclose(custom.positions, builtin.positions, rtol=0, atol=1e-12 * 0.1)
    # The field object evaluates like the formula.
    z = np.linspace(0, 0.1, 7)
    np.testing.assert_allclose(wave(z.tolist(), 0.01), field(z, 0.01), rtol=1e-14, atol=1e-18)


def floating_wave_run(integrator):
    # No floor, no gravity: only internal forces act.
    wave = es.programs.TravellingWave(amplitude=2e-2, period=0.05, wavelength=0.1,
                                      envelope=es.programs.PiecewiseLinear([0, 0.02], [0, 1]))
    sim = es.Simulation(beam(), es.StVenantKirchhoff(**PAPER), None, [es.ActiveMoment(wave)], gravity=0.0,
                        integrator=integrator)
    # Momentum is conserved by the converged steps: Newton solves them tightly (to 1e-12 of
    # the force scale) on the default step control's steps (~400 with the midpoint rule;
    # `tolerance=1e-12`, the step error's tolerance, would take 50,000).
    res = sim.run(t_end=0.05, dt=1e-3, output_interval=5e-3, newton_tolerance=1e-12)
    assert len(res.step_dt) < 1000
    return res


@pytest.mark.validation
def test_active_moment_keeps_a_floating_body_in_place(record_validation):
    res = floating_wave_run("midpoint")
    assert np.abs(res.displacements[:, :, 0]).max() > 1e-3 * 0.1  # it bends
    np.testing.assert_allclose(res.com, res.com[:1].repeat(len(res.time), 0), rtol=0, atol=1e-12)
    # Midpoint rule: angular momentum exact (measured 3.5e-16 kg·m²/s with Newton to 1e-12; 8.8e-13 with
    # Newton at its default 1e-6; the trapezoidal rule gives 4.9e-12 here).
    record_validation("muscles_python.midpoint_angular_momentum", np.abs(res.angular_momentum).max(), tolerance=1e-13,
                      unit="kg·m²/s")


@pytest.mark.validation
def test_muscle_work_goes_into_kinetic_and_strain_energy(record_validation):
    res = floating_wave_run("trapezoidal")
    e = res.energy
    assert e["active_work"][-1] > 0
    assert e["external_work"][-1] == 0.0
    # Measured remainder 2.7e-7 of the muscle work (184 steps).
    remainder = abs(e["active_work"][-1] - (e["kinetic"][-1] + e["strain"][-1] - e["strain"][0]))
    record_validation("muscles_python.energy_remainder", remainder / e["active_work"][-1], tolerance=1e-4)


def test_bad_actuation_inputs_name_the_problem():
    with pytest.raises(ValueError, match="moment"):
        es.ActiveMoment("strong")
    with pytest.raises(ValueError, match="period"):
        es.programs.TravellingWave(amplitude=1.0, period=-1.0, wavelength=0.1)
    with pytest.raises(ValueError, match="wavelength"):
        es.programs.TravellingWave(amplitude=1.0, period=1.0, wavelength=0.0)

    def broken(t):
        raise RuntimeError("sensor offline")

    with pytest.raises(ValueError, match="sensor offline"):
        run([es.EndTorque("head", broken)])
    with pytest.raises(ValueError, match="nan"):
        run([es.EndTorque("head", lambda t: float("nan"))])
    with pytest.raises(ValueError, match="one number per station"):
        run([es.ActiveMoment(lambda z, t: [1.0, 2.0])])


def test_a_callable_failing_mid_run_keeps_the_results(tmp_path):
    def flaky(t):
        if t > 0.012:
            raise RuntimeError("sensor offline")
        return 1e-3

    sim = es.Simulation(beam(), es.StVenantKirchhoff(**PAPER), es.RoughPlane(mu=1.0), [es.EndTorque("head", flaky)])
    with pytest.raises(ValueError, match="sensor offline") as error:
        sim.run(t_end=0.03, dt=1e-3, output_interval=5e-3, out=tmp_path / "run.h5")
    kept = error.value.results
    assert kept.interrupted and kept.time[-1] == pytest.approx(0.01)
    np.testing.assert_array_equal(es.Results.load(tmp_path / "run.h5").positions, kept.positions)


def test_active_moment_about_x_lifts_a_floating_body_out_of_the_plane():
    # About X the muscles bend the body in the YZ plane: a uniform positive moment raises
    # its ends above its middle (no floor, no gravity), with no lateral motion; about both
    # axes at once it bends in both planes. The centre of mass stays put.
    ramp = es.programs.PiecewiseLinear([0, 0.02], [0, 2e-3])

    def bend(loads):
        sim = es.Simulation(beam(), es.StVenantKirchhoff(**PAPER), None, loads, gravity=0.0, integrator="midpoint")
        # The two runs are compared to 5 %: each Δt-converged, with the step error's tolerance
        # at 1/100 of the default (~350 steps; at the default the lift at 0.03 s is 3 % off the
        # converged one, and the comparison fails), and Newton solved tightly.
        res = sim.run(t_end=0.03, dt=1e-3, output_interval=0.03, tolerance=es.model.simulation.DEFAULTS.tolerance / 100,
                      newton_tolerance=1e-12)
        assert len(res.step_dt) < 1000
        return res

    lift = bend([es.ActiveMoment(ramp, axis="X")])
    y, z = lift.positions[-1, :, 1], beam().nodes[:, 2]
    ends, middle = y[(z < 1e-9) | (z > 0.1 - 1e-9)].mean(), y[np.abs(z - 0.05) < 1e-9].mean()
    assert ends - middle > 1e-3 * 0.1
    assert np.abs(lift.displacements[-1, :, 0]).max() < 1e-6 * 0.1  # no sideways bending: the Poisson strain only
    np.testing.assert_allclose(lift.com[-1], lift.com[0], rtol=0, atol=1e-12)
    both = bend([es.ActiveMoment(ramp, axis="X"), es.ActiveMoment(ramp)])
    assert np.abs(both.displacements[-1, :, 0]).max() > 1e-4 * 0.1
    np.testing.assert_allclose(both.displacements[-1, :, 1], lift.displacements[-1, :, 1], rtol=0.05, atol=1e-7)
    assert repr(es.ActiveMoment(1.0, axis="X")) == "ActiveMoment(1.0, axis='X')"
    with pytest.raises(ValueError, match="axis must be 'Y'"):
        es.ActiveMoment(1.0, axis="Z")


def test_config_active_moment_axis():
    from elastoslide.config import ConfigError, parse_config
    data = {"body": {"length": 0.1, "width": 0.005, "height": 0.005, "divisions": [10, 1, 1]},
            "material": PAPER, "run": {"t_end": 0.01},
            "loads": [{"type": "active_moment", "moment": 1e-3, "axis": "X"}]}
    assert parse_config(data).loads[0].axis == "X"
    data["loads"][0]["axis"] = "Z"
    with pytest.raises(ConfigError, match=r"loads\[0\]: axis must be 'Y'"):
        parse_config(data)
