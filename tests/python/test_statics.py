"""Static solves through the Python API: the follower-moment roll-up against the
inextensible elastica (tip x = l(1 − cos θ)/θ, z = l sin θ/θ), equilibrium of the
clamp reaction, and clear errors."""

import math

import numpy as np
import pytest

import elastoslide as es

L, B, E = 0.1, 0.001, 1.7e8
EI = E * B**4 / 12


def roll_up(element="stabilized", steps=20):
    body = es.Beam(length=L, width=B, height=B, divisions=(50, 1, 1))
    material = es.StVenantKirchhoff(young=E, poisson=0.0, density=1.7e3)
    moment = 2 * math.pi * EI / L
    result = es.solve_static(body, material, loads=[es.EndTorque("head", moment)], clamp="tail",
                             steps=steps, element=element)
    return body, moment, result


def tip_error(body, result, k):
    tip = result.positions[k, body.node_set("head")].mean(axis=0)
    theta = 2 * math.pi * result.load_factors[k]
    return math.hypot(tip[0] - L * (1 - math.cos(theta)) / theta, tip[2] - L * math.sin(theta) / theta) / L


def test_roll_up_follows_the_elastica_within_one_percent():
    body, _, result = roll_up()
    assert result.completed and result.load_factors.shape == (20,)
    for k in (4, 9, 14, 19):  # θ = π/2, π, 3π/2, 2π
        assert tip_error(body, result, k) < 0.01
    # The end section turns by θ = M l / (E I).
    np.testing.assert_allclose(result.end_angles[:, 0], 2 * math.pi * result.load_factors, rtol=0.01)


def test_clamp_reaction_balances_the_end_moment():
    # Equilibrium of the whole body: supports carry −M about +Y and no net force, to the
    # Newton tolerance (1e-9 of a force scale that includes the large axial internal forces).
    _, moment, result = roll_up(steps=20)
    np.testing.assert_allclose(result.reaction_moment[:, 1], -moment * result.load_factors, rtol=1e-6)
    assert np.abs(result.reaction_force).max() < 1e-9 * moment / B


def test_plain_element_locks():
    body, _, result = roll_up(element="plain")
    assert tip_error(body, result, 9) > 0.3  # vs < 0.01 for the default element
    assert result.end_angles[-1, 0] < 0.5 * 2 * math.pi


def test_bad_arguments_are_named():
    body = es.Beam(divisions=(4, 1, 1))
    material = es.StVenantKirchhoff(young=1e8, poisson=0.3, density=1e3)
    with pytest.raises(ValueError, match="element"):
        es.solve_static(body, material, element="quadratic")
    with pytest.raises(ValueError, match="linear_solver|bogus"):
        es.solve_static(body, material, linear_solver="bogus")
    with pytest.raises(ValueError, match="middle"):
        es.solve_static(body, material, loads=[es.EndTorque("middle", 1e-3)])
    with pytest.raises(ValueError, match="moment"):
        es.EndTorque("head", float("nan"))
    with pytest.raises(ValueError, match="material"):
        es.solve_static(body, "rubber")
    with pytest.raises(ValueError, match="steps"):
        es.solve_static(body, material, steps=0)


def test_failure_keeps_the_solved_steps():
    # One Newton iteration and no step cuts cannot reach a large rotation: the error
    # carries the steps solved before it.
    body = es.Beam(length=L, width=B, height=B, divisions=(20, 1, 1))
    material = es.StVenantKirchhoff(young=E, poisson=0.0, density=1.7e3)
    with pytest.raises(es.SolverError) as info:
        es.solve_static(body, material, loads=[es.EndTorque("head", 2 * math.pi * EI / L)], steps=4,
                        max_step_cuts=0, max_iterations=2)
    partial = info.value.result
    assert not partial.completed and partial.failure
    assert partial.load_factors.shape[0] == partial.positions.shape[0] < 4


def test_muscle_moment_rolls_the_beam_like_an_end_couple():
    # Uniform M_a = π E I / l on the clamped paper beam bends it by π/2, as a head couple
    # M does (the C++ suite checks the elastica: 0.18 % of l); and M_a with an opposite
    # head couple −M_a leaves it straight (their forces cancel, to round-off).
    body = es.Beam(length=0.1, width=0.005, height=0.005, divisions=(20, 2, 2))
    material = es.StVenantKirchhoff(young=1.7e8, poisson=0.48, density=1.7e3)
    moment = math.pi * 1.7e8 * 0.005**4 / 12 / 0.1
    muscle = es.solve_static(body, material, loads=[es.ActiveMoment(moment)], steps=5)
    couple = es.solve_static(body, material, loads=[es.EndTorque("head", moment)], steps=5)
    head = body.node_set("head")
    tip_m, tip_c = muscle.positions[-1, head].mean(0), couple.positions[-1, head].mean(0)
    assert np.linalg.norm(tip_m - tip_c) < 5e-3 * 0.1
    balanced = es.solve_static(body, material, loads=[es.ActiveMoment(moment), es.EndTorque("head", -moment)],
                               steps=1)
    assert np.abs(balanced.displacements[-1]).max() < 1e-12 * 0.1
