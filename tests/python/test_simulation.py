"""Dynamic runs through the Python API: the sliding block's Coulomb stop, result
arrays and their invariants, and clear errors."""

import math
import re
import time

import numpy as np
import pytest

import elastoslide as es

G = 9.81


@pytest.mark.validation
def test_sliding_block_stops_at_the_coulomb_distance(record_validation):
    # Reference: v0²/(2μg) and v0/(μg) for a rigid block, within 1 %.
    block = es.Beam(length=0.02, width=0.02, height=0.02, divisions=(2, 2, 2))
    stiff = es.StVenantKirchhoff(young=1.7e10, poisson=0.48, density=1.7e3)
    sim = es.Simulation(block, stiff, floor=es.RoughPlane(mu=1.0), gravity=G)
    res = sim.run(t_end=0.07, dt=1e-4, output_interval=1e-4, initial_velocity=(0.0, 0.0, 0.5))
    distance = res.com[-1, 2] - res.com[0, 2]
    record_validation("sliding_block_python.distance", distance, reference=0.25 / (2 * G), tolerance=0.01,
                      relation="rel", unit="m")
    stop = res.time[np.argmax(np.abs(res.com_velocity[:, 2]) < 1e-3 * 0.5)]
    record_validation("sliding_block_python.stop_time", stop, reference=0.5 / G, tolerance=0.01, relation="rel",
                      unit="s")
    # The kinetic energy went into friction.
    assert res.energy["friction_dissipation"][-1] == pytest.approx(res.energy["kinetic"][0], rel=1e-3)


def test_reaction_pressure_at_rest_carries_the_weight():
    body = es.Beam(length=0.1, width=0.005, height=0.005, divisions=(20, 2, 2))
    material = es.StVenantKirchhoff(young=1.7e8, poisson=0.48, density=1.7e3)
    sim = es.Simulation(body, material, floor=es.RoughPlane(normal_pressure="reaction"), gravity=G,
                        integrator="hht", alpha=-0.3)
    res = sim.run(t_end=0.01, dt=1e-3)
    weight = 1.7e3 * 0.1 * 0.005 * 0.005 * G
    np.testing.assert_allclose(res.normal_force.sum(axis=1), weight, rtol=1e-6)


def test_paper_beam_results_are_complete_and_balanced():
    body = es.Beam(length=0.1, width=0.005, height=0.005, divisions=(20, 2, 2))
    material = es.StVenantKirchhoff(young=1.7e8, poisson=0.48, density=1.7e3)
    program = es.programs.PiecewiseLinear([0.0, 0.05, 0.1], [0.0, 3e-3, 0.0])
    sim = es.Simulation(body, material, floor=es.RoughPlane(mu=1.0, epsilon=1e-4),
                        loads=[es.EndTorque("tail", program)], gravity=G)
    res = sim.run(t_end=0.1, dt=1e-3, output_interval=0.01)
    np.testing.assert_allclose(res.time, np.linspace(0, 0.1, 11), atol=1e-15)  # output times hit exactly
    n, c = body.num_nodes, len(body.node_set("bottom"))
    assert res.positions.shape == (11, n, 3) and res.velocities.shape == (11, n, 3)
    assert res.sliding_velocity.shape == (11, c, 2) and res.friction_traction.shape == (11, c, 2)
    assert res.com.shape == (11, 3) and res.newton_iterations.shape == res.step_dt.shape
    # The bottom stays on the plane; the normal forces carry the weight.
    assert np.abs(res.positions[:, res.contact_nodes, 1]).max() == 0.0
    weight = 1.7e3 * 0.1 * 0.005 * 0.005 * G
    np.testing.assert_allclose(res.normal_force.sum(axis=1), weight, rtol=1e-12)
    # Energy balance W_ext = ΔK + ΔU + D to 1 % of the work done.
    e = res.energy
    assert e["external_work"][-1] > 0
    assert abs(e["numerical"][-1]) < 1e-2 * e["external_work"][-1]
    # Friction opposes sliding at every contact point that slides; the torque (3e-3 N·m)
    # is above the friction moment μ m g l / 4 = 1.04e-3 N·m, so the whole body turns and
    # (nearly) every point slides.
    v, t = res.sliding_velocity[-5], res.friction_traction[-5]
    moving = np.linalg.norm(v, axis=1) > 1e-3
    assert moving.sum() >= 0.9 * len(moving)
    assert np.all(np.sum(v[moving] * t[moving], axis=1) < 0)


def test_floating_body_keeps_its_momentum():
    # No floor, no gravity: a uniform velocity is a rigid translation forever.
    body = es.Beam(length=0.1, width=0.005, height=0.005, divisions=(10, 1, 1))
    material = es.NeoHookean(young=1.7e8, poisson=0.48, density=1.7e3)
    res = es.Simulation(body, material, floor=None, gravity=0.0).run(
        t_end=0.01, dt=1e-3, initial_velocity=(0.1, 0.0, 0.2))
    np.testing.assert_allclose(res.com_velocity[-1], [0.1, 0.0, 0.2], rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(res.com[-1] - res.com[0], [0.001, 0.0, 0.002], rtol=1e-9, atol=1e-15)


def test_bad_inputs_are_named():
    body = es.Beam(divisions=(4, 1, 1))
    material = es.StVenantKirchhoff(young=1.7e8, poisson=0.48, density=1.7e3)
    with pytest.raises(ValueError, match="normal_pressure"):
        es.RoughPlane(normal_pressure="pressure")
    with pytest.raises(ValueError, match="epsilon"):
        es.RoughPlane(epsilon=0.0)
    with pytest.raises(ValueError, match="mu"):
        es.RoughPlane(mu=-1.0)
    with pytest.raises(ValueError, match="floor"):
        es.Simulation(body, material, floor="concrete")
    with pytest.raises(ValueError, match="gravity"):
        es.Simulation(body, material, gravity=float("nan"))
    sim = es.Simulation(body, material, floor=es.RoughPlane())
    with pytest.raises(ValueError, match="initial_velocity"):
        sim.run(t_end=0.01, initial_velocity=np.zeros((2, 3)))
    with pytest.raises(ValueError, match="t_end"):
        sim.run(t_end=-1.0)
    with pytest.raises(ValueError, match="integrator"):
        es.Simulation(body, material, integrator="leapfrog").run(t_end=0.01)
    with pytest.raises(ValueError, match="moment"):
        es.EndTorque("head", "strong")
    with pytest.raises(ValueError, match="strictly increasing"):
        es.programs.PiecewiseLinear([0.0, 0.0], [1.0, 2.0])


def test_failure_keeps_the_computed_results():
    # One Newton iteration allowed, to a residual of 1e-14 of the force scale: every step
    # fails, the step is halved down to dt_min (Newton's failure each time, not the step
    # error control's) and the run fails at its first step; the error carries the results
    # up to there (the initial state).
    body = es.Beam(divisions=(10, 2, 2))
    material = es.StVenantKirchhoff(young=1.7e8, poisson=0.48, density=1.7e3)
    sim = es.Simulation(body, material, floor=es.RoughPlane(), loads=[es.EndTorque("tail", 5e-3)])
    with pytest.raises(es.SolverError, match=r"cut \d+ times .* last cause: no convergence in 1 iterations") as info:
        sim.run(t_end=0.01, dt=1e-3, max_iterations=1, newton_tolerance=1e-14, dt_min=0.5e-6)
    cuts = int(re.search(r"cut (\d+) times", str(info.value))[1])
    assert cuts >= 5  # halved from the first attempt (the error estimate's), not started at dt_min
    partial = info.value.results
    assert partial.interrupted and partial.time[0] == 0.0 and partial.positions.shape[0] >= 1


@pytest.mark.validation
def test_nodal_force_accelerates_a_floating_body(record_validation):
    # Newton's second law for the whole body: F_total = m a_com, so after t the CoM has
    # moved F t² / (2 m) (a constant force from rest).
    body = es.Beam(length=0.1, width=0.005, height=0.005, divisions=(10, 1, 1))
    material = es.StVenantKirchhoff(young=1.7e8, poisson=0.48, density=1.7e3)
    head = body.node_set("head")
    force = np.array([0.0, 0.0, 1e-3])
    res = es.Simulation(body, material, floor=None, gravity=0.0, loads=[es.NodalForce("head", force)]).run(
        t_end=0.02, dt=1e-3)
    mass = 1.7e3 * 0.1 * 0.005 * 0.005
    expected = len(head) * force[2] * 0.02**2 / (2 * mass)
    record_validation("nodal_force.com_travel", res.com[-1, 2] - res.com[0, 2], reference=expected, tolerance=1e-6,
                      relation="rel", unit="m")
    assert res.energy["external_work"][-1] == pytest.approx(res.energy["kinetic"][-1] + res.energy["strain"][-1],
                                                            rel=1e-3)


def test_results_say_where_the_time_went():
    body = es.Beam(length=0.1, width=0.005, height=0.005, divisions=(10, 1, 1))
    sim = es.Simulation(body, es.StVenantKirchhoff(young=1.7e8, poisson=0.48, density=1.7e3),
                        es.RoughPlane(mu=1.0), [es.EndTorque("tail", 1.2e-3)], integrator="hht", alpha=-0.3)
    start = time.perf_counter()
    res = sim.run(t_end=0.02, dt=1e-3, output_interval=0.005)  # few outputs: the steps are the time
    wall = time.perf_counter() - start
    t = res.timings
    parts = t["assembly_seconds"] + t["factorization_seconds"] + t["solve_seconds"]
    assert 0 < parts <= t["total_seconds"] and 0 <= t["other_seconds"] < t["total_seconds"]
    # The core's clock against this one: its advance() calls are most of run(), never more.
    assert 0.3 * wall < t["total_seconds"] <= wall
    # Every factorization follows a tangent assembly; every step solves at least once.
    assert 0 < t["factorizations"] <= t["tangent_evaluations"]
    # Solves of the attempts the step control rejected count in the timings only.
    assert t["solves"] >= len(res.step_dt) and t["solves"] >= res.newton_iterations.sum()
    assert (t["solves"] == res.newton_iterations.sum()) == (res.step_rejections.sum() == 0)


def test_an_element_inverting_mid_run_is_named_with_the_time():
    # A soft beam whose head couple grows far past what the head element can bear: the
    # step control cuts the step down to dt_min at the instant the head element inverts.
    body = es.Beam(length=0.1, width=0.005, height=0.005, divisions=(10, 1, 1))
    sim = es.Simulation(body, es.StVenantKirchhoff(young=1e6, poisson=0.3, density=1.7e3), es.RoughPlane(),
                        [es.EndTorque("head", es.programs.PiecewiseLinear([0, 0.05], [0, 0.05]))])
    with pytest.raises(es.SolverError) as failure:
        sim.run(0.05)
    message = str(failure.value)
    found = re.search(r"no step from t = ([0-9.e+-]+) s converged: .* element (\d+) inverts", message)
    assert found, message
    t, element = float(found.group(1)), int(found.group(2))
    kept = failure.value.results
    assert 0 < t < 0.05 and kept.step_time[-1] == pytest.approx(t, rel=1e-5)  # the last accepted step's time
    head_nodes = set(body.node_set("head"))
    assert head_nodes & set(body.elements[element])  # the loaded end's element
