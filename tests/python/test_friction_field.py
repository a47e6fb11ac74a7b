"""Friction fields, ``es.RoughPlane(mu=callable)`` (floor.py, contact/friction_field.hpp):
a uniform field is the uniform plane, a step in μ is the patch layout, a stiff bar slides
down a friction gradient as the analytic ODE says, bad callables give the named error,
and a run on a field resumes exactly from its checkpoint."""

import json
import math

import numpy as np
import pytest

import elastoslide as es
from elastoslide.model.specification import specification

G = 9.81
NAN = float("nan")
STIFF = es.StVenantKirchhoff(young=1.7e10, poisson=0.48, density=1.7e3)
SVK = es.StVenantKirchhoff(young=1.7e8, poisson=0.48, density=1.7e3)
BEAM = es.Beam(length=0.1, width=0.005, height=0.005, divisions=(10, 2, 2))
BAR = es.Beam(length=0.04, width=0.01, height=0.01, divisions=(4, 1, 1))


def turning(floor, t_end=0.02, **run):
    """The paper's beam turned by a tail torque 3e-3 sin(2πt/0.05) N·m: stick and slip."""
    loads = [es.EndTorque("tail", es.programs.Sine(amplitude=3e-3, period=0.05))]
    return es.Simulation(BEAM, SVK, floor, loads, gravity=G).run(t_end=t_end, output_interval=0.002, **run)


def sliding(floor, velocity, t_end):
    """The stiff bar launched at `velocity` (X, Y, Z) [m/s], steps of at most 0.1 ms."""
    return es.Simulation(BAR, STIFF, floor, gravity=G).run(t_end=t_end, dt=1e-4, output_interval=1e-4,
                                                           initial_velocity=velocity)


def largest_difference(a, b):
    return np.max(np.abs(a.positions - b.positions)) / np.max(np.abs(a.positions - a.positions[0]))


def test_a_uniform_field_is_the_uniform_plane():
    # Same coefficients at every point and step: the same trajectory to round-off (1e-12 of
    # the motion), isotropic and anisotropic.
    plane = turning(es.RoughPlane(mu=0.7))
    field = turning(es.RoughPlane(mu=lambda x, z: 0.7))
    assert largest_difference(field, plane) <= 1e-12
    snake = turning(es.RoughPlane(forward=0.7, backward=1.05, lateral=1.4))
    snake_field = turning(es.RoughPlane(mu=lambda x, z: (0.7, 1.05, 1.4), anisotropic=True))
    assert largest_difference(snake_field, snake) <= 1e-12


def test_an_anisotropic_field_of_equal_coefficients_is_the_isotropic_plane():
    # The direction form with equal coefficients is the isotropic law exactly; the run
    # differs by its solver path only (LU, Newton on the displacements alone, both to
    # Newton's tolerance, 1e-9 here): to 1e-9 of the motion (measured: 1.4e-11).
    plane = turning(es.RoughPlane(mu=0.7), newton_tolerance=1e-9)
    field = turning(es.RoughPlane(mu=lambda x, z: (0.7, 0.7, 0.7), anisotropic=True), newton_tolerance=1e-9)
    difference = largest_difference(field, plane)
    print(f"[friction field] equal anisotropic coefficients vs the isotropic plane: {difference:.2e}")
    assert difference <= 1e-9


def step_at(x0, low, high):
    return lambda x, z: low if x < x0 else high


def test_a_step_in_mu_is_the_patch_layout():
    # μ = 0.4 for X < 0, 1.0 beyond (a patch X ∈ [0, 1) m): the bar slides along Z across
    # the edge, half of it on either side and no point crossing, so a point's coefficient
    # is the same whether sampled per step or per Newton iterate: equal to round-off.
    patch = es.RoughPlane(mu=0.4, patches=[{"x": (0.0, 1.0), "z": (-1.0, 1.0), "mu": 1.0}])
    field = es.RoughPlane(mu=step_at(0.0, 0.4, 1.0))
    a, b = sliding(patch, (0.0, 0.0, 0.1), 0.02), sliding(field, (0.0, 0.0, 0.1), 0.02)
    assert largest_difference(b, a) <= 1e-12
    # Sliding across the edge (at 0.2 m/s in +X from X ∈ [-5, 5] mm over the edge at
    # X = -4 mm), the trailing points cross it after 1 mm: the field holds a point's μ for
    # the step it crosses in, a patch switches it within Newton; the stopping places agree
    # within a step's travel (0.1 ms at 0.2 m/s).
    edge, v0 = -0.004, 0.2
    patch = es.RoughPlane(mu=0.4, patches=[{"x": (edge, 1.0), "z": (-1.0, 1.0), "mu": 1.0}])
    a = sliding(patch, (v0, 0.0, 0.0), 0.04)
    b = sliding(es.RoughPlane(mu=step_at(edge, 0.4, 1.0)), (v0, 0.0, 0.0), 0.04)
    travel = a.com[-1, 0] - a.com[0, 0]
    difference = abs(b.com[-1, 0] - a.com[-1, 0])
    print(f"[friction field] step across the edge: stops {difference:.2e} m apart (travel {travel:.4f} m)")
    assert travel > 0.0015  # the trailing points crossed
    assert difference <= v0 * 1e-4


@pytest.mark.validation
def test_a_bar_slides_down_a_friction_gradient_as_the_ode_says(record_validation):
    # μ = μ0 + k (Z − Z0) along the path: the weight-shared normal force makes the net
    # friction μ(Z_com) m g (linear μ), so s'' = −g (μ0 + k s), s the distance slid:
    # s = (μ0/k)(cos ωt − 1) + (v0/ω) sin ωt, ω = √(g k), stopping at
    # tan ωt* = v0 k / (μ0 ω), s* = (√(μ0² + k v0²/g) − μ0)/k (the uniform μ0: 24 % longer).
    mu0, k, v0 = 0.4, 10.0, 0.5
    z0 = BAR.nodes[:, 2].mean()
    res = sliding(es.RoughPlane(mu=lambda x, z: mu0 + k * (z - z0)), (0.0, 0.0, v0), 0.1)
    omega = math.sqrt(G * k)
    t_stop = math.atan(v0 * k / (mu0 * omega)) / omega
    s_stop = (math.sqrt(mu0**2 + k * v0**2 / G) - mu0) / k
    s = res.com[:, 2] - res.com[0, 2]
    stop = res.time[np.argmax(res.com_velocity[:, 2] < 1e-4)]
    sliding_phase = res.time < t_stop
    exact = (mu0 / k) * (np.cos(omega * res.time) - 1) + (v0 / omega) * np.sin(omega * res.time)
    error = np.max(np.abs(s - exact)[sliding_phase]) / s_stop
    print(f"[friction field] gradient: stops at {stop:.4f} s (ODE {t_stop:.4f} s), slid {s[-1]:.5f} m "
          f"(ODE {s_stop:.5f} m), largest path error {error:.2e} of it")
    # as pytest.approx(t_stop, rel=0.01, abs=1e-3) asserted it: the larger of the two bounds
    record_validation("friction_gradient.stop_time", stop, reference=t_stop, tolerance=max(0.01 * t_stop, 1e-3),
                      relation="abs", unit="s")
    record_validation("friction_gradient.distance", s[-1], reference=s_stop, tolerance=0.01, relation="rel", unit="m")
    record_validation("friction_gradient.path_error", error, tolerance=0.01)


@pytest.mark.parametrize("mu, anisotropic, message", [
    (lambda x, z: NAN, False, r"the friction field at contact point \d+ \(X = .* m, Z = .* m\) at t = 0 s: "
                              r"the forward friction coefficient must be finite and >= 0, got nan"),
    (lambda x, z: (1.0, -0.5, 1.0), True, r"at t = 0 s: the backward friction coefficient must be finite and >= 0"),
    (lambda x, z: "rough", False, r"the friction field callable must return a number, mu .*got 'rough' at \(X, Z\)"),
    (lambda x, z: (1.0, 2.0), False, r"must return a number, mu \(anisotropic=True: three.*got \(1.0, 2.0\)"),
    (lambda x, z: 1.0, True, r"must return three numbers \(forward, backward, lateral\), got 1.0"),
    (lambda x, z: True, False, r"must return a number, mu .*got True"),
    (lambda x, z: 1 / 0, False, r"(?s)the friction field callable raised at \(X, Z\) = .*division by zero.*"
                                r"\(sampling the friction field at t = 0 s\)"),
])
def test_a_bad_callable_is_named(mu, anisotropic, message):
    with pytest.raises(ValueError, match=message):
        sliding(es.RoughPlane(mu=mu, anisotropic=anisotropic), (0.0, 0.0, 0.1), 1e-3)


def test_a_bad_value_mid_run_keeps_the_results_before_it():
    # Negative beyond Z = 41 mm: the head (Z = 40 mm) gets there after 10 ms at 0.1 m/s.
    floor = es.RoughPlane(mu=lambda x, z: 0.1 if z < 0.041 else -1.0)
    with pytest.raises(ValueError, match=r"at t = 0.0\d+ s: the forward friction coefficient .* got -1") as error:
        sliding(floor, (0.0, 0.0, 0.1), 0.05)
    results = error.value.results
    assert results.state == "failed" and 0.009 <= results.time[-1] < 0.011


def test_floor_arguments_repr_and_specification():
    def bumpy(x, z):
        return 1.0 + 0.5 * math.sin(100 * z)

    floor = es.RoughPlane(mu=bumpy)
    assert floor.field is bumpy and floor.mu is None and not floor.body_frame and floor.lateral is None
    assert repr(floor).startswith("RoughPlane(mu=callable test_friction_field.test_floor_arguments_repr_and_"
                                  "specification.<locals>.bumpy, epsilon=")
    snake = es.RoughPlane(mu=bumpy, anisotropic=True)
    assert snake.body_frame and "anisotropic=True, form='direction'" in repr(snake)
    spec = json.loads(specification(es.Simulation(BAR, STIFF, snake))["floor"])
    assert spec["mu"].startswith("callable test_friction_field.") and spec["anisotropic"] is True
    for kwargs, message in [({"mu": bumpy, "lateral": 2.0}, "a friction field mu\\(x, z\\) gives every coefficient: "
                                                            "drop lateral"),
                            ({"mu": 1.0, "anisotropic": True}, "anisotropic=True declares what a callable"),
                            ({"mu": bumpy, "anisotropic": 1}, "anisotropic must be True or False"),
                            ({"mu": bumpy, "patches": [{"x": (0, 1), "z": (0, 1), "mu": 1}]},
                             "a plane has patches or a field, not both")]:
        with pytest.raises(ValueError, match=message):
            es.RoughPlane(**kwargs)


def gradient(x, z):
    return 0.6 + 8 * x + 4 * z


def test_a_run_on_a_field_resumes_as_the_uninterrupted_one(tmp_path):
    # The checkpoint holds the samples the held factorization was made with; the state's
    # own are sampled again from it: the resumed run ends where the whole one does (1e-12).
    floor = es.RoughPlane(mu=gradient)
    whole = turning(floor, t_end=0.02)
    turning(floor, t_end=0.01, out=tmp_path / "run.h5")
    resumed = turning(floor, t_end=0.02, out=tmp_path / "resumed.h5", resume=tmp_path / "run.h5")
    motion = np.max(np.abs(whole.positions[-1] - whole.positions[0]))
    assert np.max(np.abs(resumed.positions[-1] - whole.positions[-1])) <= 1e-12 * motion
