"""Loads through the Python API against beam theory: a section torque bends only the
part between the clamp and its section, a dead end couple turns the end to
θ = (Ml/EI) cos θ, a nodal force driven by a program moves a floating body by the
double integral of F/m, a suddenly applied tip load on a clamped cantilever swings it to
twice its static deflection, and the weight bends a clamped cantilever by q l⁴/(8EI)."""

import math

import numpy as np
import pytest

import elastoslide as es

E, RHO = 1.7e8, 1.7e3
SLENDER = es.Beam(length=0.1, width=0.001, height=0.001, divisions=(50, 1, 1))
MATERIAL = es.StVenantKirchhoff(young=E, poisson=0.0, density=RHO)
EI = E * 0.001**4 / 12


def test_section_torque_bends_only_up_to_its_section():
    # M at Z = l/2 on the clamped beam: the half to the clamp is an arc of curvature M/EI,
    # so the section turns by M (l/2)/EI; the half beyond carries nothing and stays
    # straight, its end turned as the section (1 %).
    moment = 0.5 * EI / 0.05  # section angle 0.5 rad
    result = es.solve_static(SLENDER, MATERIAL, loads=[es.SectionTorque(0.05, moment), es.EndTorque("head", 0.0)],
                             clamp="tail", steps=5)
    section, head = result.end_angles[-1]
    assert section == pytest.approx(moment * 0.05 / EI, rel=0.01)
    assert head == pytest.approx(section, rel=1e-3)


def test_dead_end_couple_turns_the_end_to_the_cosine_law():
    # A dead couple keeps its force directions, so its moment about the turned section
    # is M cos θ: uniform curvature and θ = (M l/EI) cos θ (1 %); the follower couple of
    # the same M turns the end to M l/EI.
    moment = 1.0 * EI / 0.1
    dead = es.solve_static(SLENDER, MATERIAL, loads=[es.EndTorque("head", moment, follower=False)], clamp="tail",
                           steps=10)
    follower = es.solve_static(SLENDER, MATERIAL, loads=[es.EndTorque("head", moment)], clamp="tail", steps=10)
    a, theta = moment * 0.1 / EI, 0.5
    for _ in range(50):  # Newton on θ − a cos θ = 0
        theta -= (theta - a * math.cos(theta)) / (1 + a * math.sin(theta))
    assert dead.end_angles[-1, 0] == pytest.approx(theta, rel=0.01)
    assert follower.end_angles[-1, 0] == pytest.approx(moment * 0.1 / EI, rel=0.01)


def test_weight_bends_a_clamped_cantilever_by_beam_theory():
    # solve_static(gravity=g): tip deflection q l⁴/(8EI), q = ρ g A (1 %; E = 2e10 Pa makes
    # it 0.13 % of l, so linear theory holds), and the clamp carries the whole weight (1e-9).
    g = 9.81
    stiff = es.StVenantKirchhoff(young=2e10, poisson=0.0, density=RHO)
    result = es.solve_static(SLENDER, stiff, clamp="tail", steps=2, gravity=g)
    q = RHO * g * 0.001**2
    head = SLENDER.node_set("head")
    deflection = -result.displacements[-1, head, 1].mean()
    assert deflection == pytest.approx(q * 0.1**4 / (8 * 2e10 * 0.001**4 / 12), rel=0.01)
    weight = q * 0.1
    np.testing.assert_allclose(result.reaction_force[-1], [0.0, weight, 0.0], atol=1e-9 * weight)


def test_nodal_force_follows_its_program():
    # A ramp factor t/T on a floating body: F_total t/T = m a, so the CoM moves by
    # F_total t³/(6 m T) (1e-4: Bossak's O(Δt²) error on a cubic at Δt = T/200 is 3.3e-5,
    # 1.3e-4 at T/100).
    body = es.Beam(length=0.1, width=0.005, height=0.005, divisions=(10, 1, 1))
    ramp = es.programs.PiecewiseLinear([0.0, 0.02], [0.0, 1.0])
    force = np.array([0.0, 0.0, 1e-3])
    res = es.Simulation(body, MATERIAL, None, [es.NodalForce("head", force, factor=ramp)], gravity=0.0).run(
        t_end=0.02, dt=1e-4)
    mass = RHO * 0.1 * 0.005**2
    total = len(body.node_set("head")) * force[2]
    assert res.com[-1, 2] - res.com[0, 2] == pytest.approx(total * 0.02**3 / (6 * mass * 0.02), rel=1e-4)


def test_clamped_cantilever_swings_to_twice_its_static_deflection():
    # clamp="tail" in a dynamic run: a tip load applied at t = 0 on the undamped
    # cantilever (trapezoidal rule) swings it to the dynamic amplification factor 2 of a
    # step load (first mode: 2 exactly; 2 % here) over its first period
    # 2π/(1.875² √(EI/(ρAl⁴))); the clamped nodes never move.
    body = es.Beam(length=0.1, width=0.005, height=0.005, divisions=(20, 1, 1))
    ei = E * 0.005**4 / 12
    force = 1e-4 / len(body.node_set("head"))
    period = 2 * math.pi / (1.8751**2 * math.sqrt(ei / (RHO * 0.005**2 * 0.1**4)))
    sim = es.Simulation(body, MATERIAL, None, [es.NodalForce("head", [force, 0.0, 0.0])], gravity=0.0, clamp="tail")
    res = sim.run(t_end=1.2 * period, dt=period / 200, output_interval=period / 200)
    head, tail = body.node_set("head"), body.node_set("tail")
    static = 1e-4 * 0.1**3 / (3 * ei)
    assert res.displacements[:, head, 0].mean(axis=1).max() == pytest.approx(2 * static, rel=0.02)
    assert np.abs(res.displacements[:, tail]).max() == 0.0
