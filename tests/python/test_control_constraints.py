"""Constraints of the control problem ([[control.constraints]]): each term's and each
constraint's exact gradient against central differences of its value, SLSQP and trust-constr on
an effort budget (the budget active, the KKT condition at the optimum, an infeasible start),
the named configuration errors, pickling, and the history with constraints through resume.

The problem is small: a 10×1×1 beam for 20 ms, two end torques on hats over [0, T]
(4 parameters), the body's turn (heading) maximized under an effort budget: the turn grows
with the net torque, so the budget binds at one optimum (M1 = M2), inside the bounds."""

import copy
import csv
import json
import pickle
import re

import numpy as np
import pytest

from elastoslide.config import ConfigError
from elastoslide.control import Problem
from elastoslide.control.optimizers import HistoryMismatch, optimize
from elastoslide.control.terms import FEASIBILITY_TOLERANCE

BUDGET = 1e-8  # [N²·m²·s]: constant torques of 5e-4 N·m at both ends spend 1e-8 in 20 ms

SPEC = {
    "body": {"length": 0.1, "width": 0.005, "height": 0.005, "divisions": [10, 1, 1]},
    "material": {"young": 1.7e8, "poisson": 0.48, "density": 1.7e3},
    "floor": {"mu": 1.0},
    "run": {"t_end": 0.02},
    "control": {
        "torques": [
            {"end": "tail", "label": "M1", "basis": {"type": "piecewise_linear", "knots": [0.0, 0.02]},
             "initial": [3e-4, 2e-4], "bounds": [-3e-3, 3e-3]},
            {"end": "head", "label": "M2", "basis": {"type": "piecewise_linear", "knots": [0.0, 0.02]},
             "initial": [2e-4, 1e-4], "bounds": [-3e-3, 3e-3]},
        ],
        "objective": [{"term": "heading", "weight": -1.0}],
        "constraints": [{"term": "effort", "label": "effort budget", "upper": BUDGET},
                        {"term": "com_displacement", "direction": [1.0, 0.0], "label": "drift", "lower": -1e-3,
                         "upper": 1e-3}],
    },
}


@pytest.fixture(scope="module")
def problem():
    return Problem(SPEC, "budget problem")


def central_differences(problem, theta, key, delta):
    """d(key's values)/dθ by central differences of step `delta`, shape (values, n)."""
    columns = []
    for j in range(theta.size):
        e = np.zeros_like(theta)
        e[j] = delta
        plus, minus = problem.evaluate(theta + e)[key], problem.evaluate(theta - e)[key]
        columns.append([(plus[k] - minus[k]) / (2 * delta) for k in plus])
    return np.array(columns).T


def test_term_and_constraint_gradients_match_central_differences(problem):
    # On one step sequence (fix_steps), with a step of 1e-8 N·m (1e-5 of the torques): each
    # row against its own value's central differences, to 1e-5 relative.
    theta = np.array([8e-4, -3e-4, -6e-4, 4e-4])
    steps = problem.fix_steps(theta)
    try:
        exact = problem.evaluate(theta, gradient=True)
        terms = central_differences(problem, theta, "terms", 1e-8)
        constraints = central_differences(problem, theta, "constraints", 1e-8)
        # The API's arrays (the replay of the steps differs from the gradient's run by Newton's tolerance).
        np.testing.assert_allclose(problem.constraint_values(theta), list(exact["constraints"].values()), rtol=1e-6)
        np.testing.assert_allclose(problem.constraint_jacobian(theta), list(exact["constraint_gradients"].values()),
                                   rtol=1e-6)
    finally:
        problem.step_times = None
    assert list(exact["constraints"]) == ["effort budget", "drift"]
    for fd, exact_rows in ((terms, exact["term_gradients"]), (constraints, exact["constraint_gradients"])):
        for row, (name, gradient) in zip(fd, exact_rows.items()):
            assert np.linalg.norm(gradient - row) < 1e-5 * np.linalg.norm(row), name
    # Constraints take no part in J: its gradient is its one term's.
    np.testing.assert_allclose(exact["gradient"], -exact["term_gradients"]["heading"], rtol=1e-14)
    # The effort is the trapezoidal rule of M1² + M2² on the run's steps, the hats' M linear in t.
    t = np.array([0.0] + steps)
    m1, m2 = theta[0] + (theta[1] - theta[0]) * t / 0.02, theta[2] + (theta[3] - theta[2]) * t / 0.02
    squared = m1**2 + m2**2
    assert exact["constraints"]["effort budget"] == pytest.approx(
        np.sum(0.5 * np.diff(t) * (squared[1:] + squared[:-1])), rel=1e-12)


def test_feasibility_is_measured_in_the_constraints_scale(problem):
    over = problem.evaluate(np.array([1e-3, 1e-3, 1e-3, 1e-3]))  # effort 4e-8, 4x the budget
    assert over["max_violation"] == pytest.approx(3.0, rel=1e-9) and not over["feasible"]
    within = problem.evaluate(problem.initial)
    assert within["max_violation"] == 0.0 and within["feasible"]


def kkt_residual(problem, result):
    """The part of dJ/dθ not parallel to the budget's gradient at the optimum, relative to
    |dJ/dθ|, on the optimum's step sequence (that of its last round)."""
    out = problem.evaluate(result.theta, gradient=True, step_times=result.step_times)
    g, c = out["gradient"], out["constraint_gradients"]["effort budget"]
    multiplier = -(g @ c) / (c @ c)  # dJ + λ dc = 0, λ ≥ 0 for an active upper bound
    return np.linalg.norm(g + multiplier * c) / np.linalg.norm(g), multiplier


def test_slsqp_ends_on_the_budget_where_kkt_holds(problem):
    # The optimum lies on the budget (to 1e-3 relative; measured 1e-4), inside the bounds on
    # θ, with dJ/dθ = −λ d(effort)/dθ, λ > 0: the part of dJ/dθ off the budget's gradient is
    # below 5e-3 of |dJ/dθ| (measured 4.5e-4; SLSQP stops at 1e-6 of J's change, which a
    # first-order condition sees about at its square root).
    result = optimize(problem, "SLSQP", max_evaluations=60, max_iterations=100)
    effort = result.constraints["effort budget"]
    assert result.feasible and abs(effort - BUDGET) <= 1e-3 * BUDGET, (effort, result.message)
    assert np.all(np.abs(result.theta) < 0.9 * problem.upper)
    residual, multiplier = kkt_residual(problem, result)
    assert multiplier > 0 and residual < 5e-3, residual
    # By symmetry the best turn puts the same program at both ends, to 1 % of the program
    # (measured 0.35 %: SLSQP's stop leaves a part along the flat antisymmetric direction;
    # read coefficient by coefficient it is 2.4 % of the hat at T, a seventh of the one at 0).
    assert np.linalg.norm(result.theta[:2] - result.theta[2:]) <= 1e-2 * np.linalg.norm(result.theta[:2])
    assert result.value < problem.value(problem.initial)


def test_trust_constr_approaches_the_same_optimum(problem):
    # trust-constr's interior point converges more slowly: after 60 evaluations the budget is
    # met to 1e-2 (measured 1.5e-3 below it) and the KKT residual is below 1e-2 (7e-4).
    result = optimize(problem, "trust-constr", max_evaluations=60, max_iterations=100)
    assert result.feasible and abs(result.constraints["effort budget"] - BUDGET) <= 1e-2 * BUDGET
    residual, multiplier = kkt_residual(problem, result)
    assert multiplier > 0 and residual < 1e-2, residual


def test_an_infeasible_start_ends_feasible(problem):
    # Four times the budget at the start: SLSQP restores feasibility and ends on the budget
    # (measured 17 evaluations, 9e-5 over it).
    result = optimize(problem, "SLSQP", theta0=[1e-3, 1e-3, 1e-3, 1e-3], max_evaluations=60, max_iterations=100)
    assert not result.history[0]["max_violation"] <= FEASIBILITY_TOLERANCE
    assert result.feasible and result.max_violation <= FEASIBILITY_TOLERANCE
    assert abs(result.constraints["effort budget"] - BUDGET) <= 1e-3 * BUDGET


def test_unconstrained_methods_refuse_constraints(problem):
    for method in ("L-BFGS-B", "cma"):
        with pytest.raises(ValueError, match=r"does not take constraints.*effort budget.*SLSQP or trust-constr"):
            optimize(problem, method, max_evaluations=2)


def test_history_with_constraints_resumes_and_refuses_another_problem(problem, tmp_path):
    history = tmp_path / "history.csv"
    first = optimize(problem, "SLSQP", max_evaluations=4, history=history)
    rows = list(csv.DictReader(history.open()))
    assert len(rows) == 4
    for row, booked in zip(rows, first.history):
        assert float(row["constraint:effort budget"]) == booked["constraints"]["effort budget"]
        assert float(row["max_violation"]) == booked["max_violation"]
        assert float(row["d(drift)/M2[1]"]) == booked["constraint_gradients"][1, 3]
    second = optimize(problem, "SLSQP", max_evaluations=6, history=history, resume=True)
    assert second.computed == 2 and second.evaluations == 6
    for a, b in zip(first.history, second.history):
        assert a["constraints"] == b["constraints"] and np.array_equal(a["constraint_gradients"],
                                                                       b["constraint_gradients"])
    # A smaller budget than the history holds stops at it, rows read from the file counted.
    shorter = optimize(problem, "SLSQP", max_evaluations=3, history=history, resume=True)
    assert shorter.evaluations == 3 and shorter.computed == 0
    # The history of the problem without its constraints is not this problem's.
    spec = copy.deepcopy(SPEC)
    spec["control"]["constraints"] = []
    spec["control"]["objective"].append({"term": "effort", "weight": 1.0})
    other = tmp_path / "other.csv"
    optimize(Problem(spec), "SLSQP", max_evaluations=2, history=other)
    with pytest.raises(HistoryMismatch, match=re.escape("no column 'constraint:effort budget'")):
        optimize(problem, "SLSQP", max_evaluations=3, history=other, resume=True)


def test_pickles_with_its_constraints(problem):
    copy_ = pickle.loads(pickle.dumps(problem))
    assert [c.label for c in copy_.constraints] == ["effort budget", "drift"]
    assert copy_.evaluate(problem.initial)["constraints"] == problem.evaluate(problem.initial)["constraints"]


def constrained(**entry):
    spec = copy.deepcopy(SPEC)
    spec["control"]["constraints"] = [entry]
    return spec


@pytest.mark.parametrize("spec, message", [
    (constrained(term="effort", upper=1e-8, budget=1.0), "control.constraints[0]: unknown key 'budget'"),
    (constrained(term="effort"), "control.constraints[0]: a constraint needs 'lower' and/or 'upper'"),
    (constrained(term="heading", lower=0.2, upper=0.1), "control.constraints[0]: the lower bound 0.2 exceeds"),
    (constrained(term="heading", upper=float("inf")), "control.constraints[0].upper must be a finite number"),
    (constrained(term="heading", lower=float("nan")), "control.constraints[0].lower must be a finite number"),
    (constrained(term="effort", upper="1e-8"), "control.constraints[0].upper must be a finite number"),
    (constrained(term="speed", upper=1.0), "control.constraints[0].term must be one of"),
    (constrained(term="mean_speed", direction=[1.0, 0.0], upper=1.0), "needs window > 0"),
    (constrained(term="com_displacement", lower=1e-6), "control.constraints[0]: term 'com_displacement' needs direction"),
    (constrained(term="heading", upper=0.0), "the bounds are 0, so give scale"),
    (constrained(term="heading", upper=0.0, scale=-1.0), "control.constraints[0].scale must be > 0"),
    (constrained(term="effort", upper=1e-8, weight=1.0), "unknown key 'weight'"),
])
def test_bad_constraints_name_the_key(spec, message):
    with pytest.raises(ConfigError, match=re.escape(message)):
        Problem(spec)


def test_constraint_labels_are_unique():
    spec = copy.deepcopy(SPEC)
    spec["control"]["constraints"].append({"term": "effort", "upper": 1.0, "label": "drift"})
    with pytest.raises(ConfigError, match=re.escape("control.constraints[2]: the label 'drift' is taken")):
        Problem(spec)


def test_cli_summary_reports_the_constraints_at_the_best_point(tmp_path, write_problem):
    from elastoslide.cli import main

    spec = copy.deepcopy(SPEC)
    spec["control"]["method"] = "SLSQP"
    path = write_problem(tmp_path / "problem.toml", spec)
    out = tmp_path / "out"
    assert main(["optimize", str(path), "--out", str(out), "--max-evaluations", "3", "--quiet"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["method"] == "SLSQP" and summary["feasibility_tolerance"] == FEASIBILITY_TOLERANCE
    budget = summary["best"]["constraints"]["effort budget"]
    assert budget["upper"] == BUDGET and budget["lower"] is None and budget["holds"] is True
    assert summary["best"]["feasible"] is True


def test_control_presets_parse():
    # The shipped control problems (examples/control_*.toml) build; the budget preset is the
    # lateral one with its effort penalty turned into a constraint.
    from elastoslide.cli import PRESETS

    problems = {path.stem: Problem.from_toml(path) for path in sorted(PRESETS.glob("control_*.toml"))}
    assert {"control_lateral", "control_longitudinal", "control_diagonal", "control_lateral_budget"} <= set(problems)
    lateral, budget = problems["control_lateral"], problems["control_lateral_budget"]
    assert budget.names == lateral.names and np.array_equal(budget.initial, lateral.initial)
    assert [t[0] for t in budget.objective] == ["com_displacement"] and budget.options["method"] == "SLSQP"
    (effort,) = budget.constraints
    assert effort.term[0] == "effort" and effort.upper == 1e-6 and effort.lower is None
