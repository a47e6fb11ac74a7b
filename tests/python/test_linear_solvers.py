"""The linear solvers inside a model: UMFPACK (LU) and the band Cholesky give the CHOLMOD
answer on SPD problems, static and dynamic; on an indefinite tangent the automatic solver falls back to
UMFPACK within the step, where CHOLMOD alone can only cut the step."""

import math

import numpy as np
import pytest

import elastoslide as es

SLENDER = dict(length=0.1, width=0.001, height=0.001, divisions=(50, 1, 1))
PAPER_NU0 = es.StVenantKirchhoff(young=1.7e8, poisson=0.0, density=1.7e3)


def test_static_roll_up_needs_the_fallback_and_umfpack_alone_solves_it():
    # M = πEI/l (half a circle): the follower couple's load stiffness makes the tangent
    # indefinite on the way, so CHOLMOD alone fails; "auto" (CHOLMOD, UMFPACK where it
    # fails) and UMFPACK alone reach the elastica's half turn with the same iterates
    # (1e-10 of the displacement).
    body = es.Beam(**SLENDER)
    moment = math.pi * 1.7e8 * (0.001**4 / 12) / 0.1

    def solve(solver):
        return es.solve_static(body, PAPER_NU0, loads=[es.EndTorque("head", moment)], clamp="tail", steps=10,
                               linear_solver=solver)

    with pytest.raises(es.SolverError, match="not positive definite"):
        solve("cholmod")
    auto, lu = solve("auto"), solve("umfpack")
    scale = np.abs(auto.displacements[-1]).max()
    assert np.abs(lu.displacements[-1] - auto.displacements[-1]).max() < 1e-10 * scale
    assert lu.end_angles[-1, 0] == pytest.approx(math.pi, rel=0.01)


@pytest.mark.parametrize("solver", ["umfpack", "band"])
def test_other_solvers_run_the_dynamics_as_cholmod_does(solver):
    body = es.Beam(length=0.1, width=0.005, height=0.005, divisions=(10, 1, 1))
    sim = es.Simulation(body, PAPER_NU0, es.RoughPlane(), loads=[es.EndTorque("tail", es.programs.Sine(3e-3, 0.02))],
                        integrator="hht", alpha=-0.3)
    runs = {name: sim.run(t_end=0.01, dt=1e-3, adaptive=False, output_interval=5e-3, linear_solver=name)
            for name in ("cholmod", solver)}
    np.testing.assert_array_equal(runs[solver].step_dt, runs["cholmod"].step_dt)
    scale = np.abs(runs["cholmod"].displacements[-1]).max()
    assert np.abs(runs[solver].displacements[-1] - runs["cholmod"].displacements[-1]).max() < 1e-9 * scale


def test_automatic_solver_falls_back_to_umfpack_on_an_indefinite_tangent():
    # A floating bar released from an axial compression of 0.8 %, beyond its Euler
    # strain (≈ 0.5 % free–free, ν = 0), with a small bow: once the steps have grown,
    # M/(βh²) + K is indefinite. "auto" factors those steps with UMFPACK, so it takes the
    # steps "umfpack" takes and ends where it ends (1e-9); "cholmod" alone must cut them.
    body = es.Beam(length=0.1, width=0.005, height=0.005, divisions=(10, 1, 1))
    u0 = np.zeros((body.num_nodes, 3))
    u0[:, 2] = -0.008 * (body.nodes[:, 2] - 0.05)
    u0[:, 0] = 1e-5 * np.sin(np.pi * body.nodes[:, 2] / 0.1)
    sim = es.Simulation(body, PAPER_NU0, None, gravity=0.0)
    runs = {solver: sim.run(t_end=0.004, dt=2e-3, adaptive=False, output_interval=0.004, initial_displacement=u0,
                            linear_solver=solver) for solver in ("auto", "umfpack", "cholmod")}
    auto, lu, cholesky = runs["auto"], runs["umfpack"], runs["cholmod"]
    np.testing.assert_allclose(auto.step_dt, lu.step_dt, rtol=1e-12)
    scale = np.abs(lu.displacements[-1]).max()
    assert np.abs(auto.displacements[-1] - lu.displacements[-1]).max() < 1e-9 * scale
    assert cholesky.step_dt.max() < 0.75 * auto.step_dt.max() and len(cholesky.step_dt) > len(auto.step_dt)
