"""Optimizers of a control :class:`~elastoslide.control.Problem`: scipy's L-BFGS-B, SLSQP and
trust-constr on the exact gradients, and CMA-ES (the ``cma`` package) as the gradient-free
baseline; progress, a history file and resume.

The optimizers work in the parameters scaled to their bounds, x = (θ − lower) / (upper − lower)
∈ [0, 1] (torques of 1e-3 N·m beside periods of 0.5 s), over the free parameters (those whose
bounds differ), and scipy's on ``J / |J(start)|``; the history stores θ and J themselves.

Constraints (the problem's ``[[control.constraints]]``): SLSQP and trust-constr take them as
inequalities (upper − c) / s ≥ 0 and (c − lower) / s ≥ 0, s the constraint's scale, with their
exact Jacobians dc/dx = dc/dθ · (upper − lower) in the same scaled parameters; J, its gradient
and the constraints at one θ come from one run. L-BFGS-B and CMA-ES refuse a constrained
problem. The best point of a constrained run is its best feasible one (every constraint within
:data:`~elastoslide.control.terms.FEASIBILITY_TOLERANCE` of its scale), else the least infeasible.

History: a CSV file, one row an evaluation: ``evaluation``, ``value``, ``gradient_norm`` (of
dJ/dθ; empty for CMA-ES), ``wall_seconds`` (of that evaluation), with constraints
``constraint:<label>`` (each one's value) and ``max_violation`` (in units of their scales), then
θ by parameter name and, with a gradient, ``d/<name>`` (of J) and ``d(<label>)/<name>`` (of
each constraint). Resume: the optimizer is run again from its start and each
evaluation whose θ is in the history (bit for bit: the file stores ``repr`` of each number) is
read from it instead of run, so a deterministic optimizer (L-BFGS-B, SLSQP, CMA-ES with its
seed) retraces its path and continues where the file ends; a history whose columns are not
those of the problem is refused (:class:`HistoryMismatch`).
"""

from __future__ import annotations

import csv
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .problem import Problem
from .terms import FEASIBILITY_TOLERANCE

METHODS = ("L-BFGS-B", "SLSQP", "trust-constr", "cma")
CONSTRAINED_METHODS = ("SLSQP", "trust-constr")


class HistoryMismatch(ValueError):
    """A history file that is not of the problem resumed: the message names the columns that differ."""


@dataclass
class OptimizationResult:
    """The best evaluation of an optimization.

    Attributes
    ----------
    theta : ndarray, shape (n,)
    value : float
        J at `theta`.
    terms : dict
        Term name -> J_k at `theta`.
    constraints : dict
        Constraint label -> its value at `theta` (empty without constraints).
    max_violation : float
        The constraints' largest violation there, in units of their scales.
    feasible : bool
        Every constraint holds at `theta` (within FEASIBILITY_TOLERANCE); True without constraints.
    evaluation : int
        The history's row of `theta`.
    evaluations : int
        Runs of the problem (the history's rows, including those read on resume).
    round_start : int
        The first evaluation of the last round.
    step_times : list of float or None
        The step sequence of the last round, on which `value` was computed (None: each run's own).
    computed : int
        Runs done by this call (not read from the history).
    wall_seconds : float
        Of this call.
    message : str
        The optimizer's.
    history : list of dict
        Per evaluation: evaluation, value, gradient_norm, wall_seconds, theta, constraints,
        max_violation (and gradient, constraint_gradients).
    """

    theta: np.ndarray
    value: float
    terms: dict
    constraints: dict
    max_violation: float
    feasible: bool
    evaluation: int
    evaluations: int
    round_start: int
    step_times: list | None
    computed: int
    wall_seconds: float
    message: str
    history: list = field(repr=False, default_factory=list)


class _Evaluator:
    """The problem's evaluations in scaled parameters, each booked in the history (and its file).

    The last evaluation is kept: J, its gradient and the constraints that an optimizer asks
    for one after the other at one θ are one run and one row."""

    def __init__(self, problem: Problem, history_path, resume: bool, bar):
        self.problem, self.bar = problem, bar
        self.free = problem.upper > problem.lower
        self.span = np.where(self.free, problem.upper - problem.lower, 1.0)
        self.rows, self.cache, self.computed, self.round_start = [], {}, 0, 0
        self.budget, self.last = math.inf, None
        self.path = None if history_path is None else Path(history_path)
        self.columns = _history_columns(problem)
        if self.path is not None and resume and self.path.is_file():
            for row in _read_history(self.path, problem, self.columns):
                self.cache.setdefault(tuple(row["theta"]), []).append(row)
        if self.path is not None:
            with self.path.open("w", newline="") as f:
                csv.writer(f).writerow(self.columns)

    def theta(self, x) -> np.ndarray:
        theta = self.problem.lower.copy()
        theta[self.free] += np.clip(np.asarray(x, dtype=float), 0.0, 1.0) * self.span[self.free]
        return theta

    def scaled(self, theta) -> np.ndarray:
        return ((np.asarray(theta, dtype=float) - self.problem.lower) / self.span)[self.free]

    def scaled_gradient(self, gradient) -> np.ndarray:
        """A derivative by θ (last axis) as one by x: dθ/dx = upper − lower on the free parameters."""
        return np.asarray(gradient)[..., self.free] * self.span[self.free]

    def cached(self, theta, gradient: bool):
        """The history's row of θ (taken from the cache), or None."""
        rows = [r for r in self.cache.get(tuple(theta), []) if r["gradient"] is not None or not gradient]
        if not rows:
            return None
        self.cache[tuple(theta)].remove(rows[0])
        return rows[0]

    def row(self, x, gradient: bool) -> dict:
        """The evaluation at x: the last one if it is at the same θ (and has the gradient asked
        for), else a new row, read from the history or run (_Budget once the budget is spent)."""
        theta = self.theta(x)
        if self.last is not None and np.array_equal(self.last["theta"], theta) and \
                (self.last["gradient"] is not None or not gradient):
            return self.last
        if len(self.rows) >= self.budget:
            raise _Budget
        row = self.cached(theta, gradient)
        if row is None:
            start = time.perf_counter()
            out = self.problem.evaluate(theta, gradient=gradient)
            g = np.asarray(out["gradient"], dtype=float) if gradient else None
            row = {"value": float(out["value"]), "terms": out["terms"], "theta": theta, "gradient": g,
                   "gradient_norm": float(np.linalg.norm(g)) if gradient else math.nan,
                   "constraints": out["constraints"], "max_violation": out["max_violation"],
                   "constraint_gradients": _jacobian(self.problem, out["constraint_gradients"]) if gradient else None,
                   "wall_seconds": time.perf_counter() - start}
            self.computed += 1
        self.last = self.book(row)
        return self.last

    def __call__(self, x, gradient: bool):
        """J at x (and its scaled gradient)."""
        row = self.row(x, gradient)
        return (row["value"], self.scaled_gradient(row["gradient"])) if gradient else row["value"]

    def population(self, xs, client) -> list:
        """J at each of `xs`, those not in the history evaluated as one population by the
        design studies' evaluator (:func:`elastoslide.studies.population.evaluate_population`: in this
        process, or on a Dask `client`); each gets the population's wall time divided by its size."""
        from ..studies.population import evaluate_population

        thetas = [self.theta(x) for x in xs]
        rows = [self.cached(theta, False) for theta in thetas]
        todo = [k for k, row in enumerate(rows) if row is None]
        if todo:
            start = time.perf_counter()
            done = evaluate_population(self.problem, [thetas[k] for k in todo], client)
            wall = (time.perf_counter() - start) / len(todo)
            for k, value in zip(todo, done.values):
                rows[k] = {"value": float(value), "terms": {}, "theta": thetas[k], "gradient": None,
                           "gradient_norm": math.nan, "constraints": {}, "max_violation": 0.0,
                           "constraint_gradients": None, "wall_seconds": wall}
            self.computed += len(todo)
        return [self.book(row)["value"] for row in rows]

    def book(self, row: dict) -> dict:
        """Appends the evaluation to the history; the row as booked."""
        row = {**row, "evaluation": len(self.rows)}
        self.rows.append(row)
        self._append(row)
        if self.bar is not None:
            self.bar.update(1)
            self.bar.set_postfix(J=f"{min(self.rows, key=_rank)['value']:.6g}")
        return row

    def _append(self, row):
        if self.path is None:
            return
        g, constrained = row["gradient"], bool(self.problem.constraints)
        values = [row["evaluation"], row["value"], "" if g is None else row["gradient_norm"], row["wall_seconds"]]
        if constrained:
            values += [row["constraints"][c.label] for c in self.problem.constraints] + [row["max_violation"]]
        values += list(row["theta"])
        values += [""] * len(row["theta"]) if g is None else list(g)
        if constrained:
            values += [""] * (len(self.problem.constraints) * self.problem.size) if g is None else \
                list(row["constraint_gradients"].ravel())
        with self.path.open("a", newline="") as f:
            csv.writer(f).writerow([v if isinstance(v, str) else repr(float(v)) if isinstance(v, float) else v
                                    for v in values])


def _jacobian(problem: Problem, gradients: dict) -> np.ndarray:
    """The constraints' gradients (label -> (n,)) as one array, shape (m, n)."""
    return np.array([gradients[c.label] for c in problem.constraints], dtype=float).reshape(-1, problem.size)


def _history_columns(problem: Problem) -> list:
    labels = [c.label for c in problem.constraints]
    columns = ["evaluation", "value", "gradient_norm", "wall_seconds"]
    if labels:
        columns += [f"constraint:{label}" for label in labels] + ["max_violation"]
    columns += problem.names + [f"d/{name}" for name in problem.names]
    return columns + [f"d({label})/{name}" for label in labels for name in problem.names]


def _read_history(path: Path, problem: Problem, columns: list) -> list:
    with path.open(newline="") as f:
        reader = csv.DictReader(f)
        found = reader.fieldnames or []
        if found != columns:
            missing = [c for c in columns if c not in found]
            extra = [c for c in found if c not in columns]
            differ = (f"no column {missing[0]!r}" if missing else f"a column {extra[0]!r} the problem does not have"
                      if extra else "its columns in another order")
            raise HistoryMismatch(f"{path}: the history is not of this problem ({differ}; the problem's parameters "
                                  f"and constraints: {', '.join(problem.names + [c.label for c in problem.constraints])})")
        rows = []
        for line in reader:
            theta = np.array([float(line[name]) for name in problem.names])
            grad = jacobian = None
            if line["gradient_norm"]:
                grad = np.array([float(line[f"d/{name}"]) for name in problem.names])
                jacobian = np.array([[float(line[f"d({c.label})/{name}"]) for name in problem.names]
                                     for c in problem.constraints]).reshape(-1, problem.size)
            rows.append({"value": float(line["value"]), "terms": {}, "theta": theta, "gradient": grad,
                         "gradient_norm": float(line["gradient_norm"]) if grad is not None else math.nan,
                         "constraints": {c.label: float(line[f"constraint:{c.label}"]) for c in problem.constraints},
                         "max_violation": float(line["max_violation"]) if problem.constraints else 0.0,
                         "constraint_gradients": jacobian, "wall_seconds": float(line["wall_seconds"])})
        return rows


def optimize(problem: Problem, method: str = "L-BFGS-B", theta0=None, max_iterations: int | None = None,
             max_evaluations: int | None = None, history=None, resume: bool = False, progress: bool = False,
             population: int | None = None, sigma: float | None = None, seed: int = 1,
             steps: str | None = None, round_evaluations: int | None = 30, client=None) -> OptimizationResult:
    """Minimize the problem's objective J(θ) within its bounds (and its constraints).

    Parameters
    ----------
    problem : Problem
    method : {"L-BFGS-B", "SLSQP", "trust-constr", "cma"}
        L-BFGS-B, SLSQP and trust-constr (scipy) use the exact gradients; "cma" is CMA-ES,
        gradient-free. A problem with constraints needs SLSQP or trust-constr (ValueError
        for the others).
    theta0 : array_like, shape (n,), optional
        The start (default: the problem's initial θ).
    max_iterations : int, optional
        The optimizer's iterations (CMA-ES: generations); default the problem's.
    max_evaluations : int, optional
        Runs of the problem at most (default the problem's).
    history : str or Path, optional
        CSV file of every evaluation (see the module docstring).
    resume : bool
        Read the evaluations already in `history` instead of running them again.
    progress : bool
        A tqdm bar over the evaluations.
    population, sigma : optional
        CMA-ES's population size and initial step in the scaled parameters (default the
        problem's; sigma 0.3 of each bound's range).
    seed : int
        CMA-ES's random seed.
    steps : {"initial", "own"}, optional
        "initial" (the default for scipy's methods): every evaluation of a round takes the
        step sequence of the run at the round's start (:meth:`Problem.fix_steps`), so that J
        is smooth in θ; "own" (the default for CMA-ES, which needs no smoothness): the
        problem's :attr:`~Problem.step_times` as they are (None: each run chooses its steps).
    round_evaluations : int or None
        With ``steps="initial"`` and a scipy method: the evaluations of a round; after each
        round the steps are fixed again at its best θ and the optimizer restarts from it, until
        the budget is spent or a round does not improve on its start (None: one round). A
        sequence fitted to the start (at rest, slow) is too coarse for the fast motion an
        optimizer finds, which would exploit its discretization error (on problem (a) a first
        round reached J = −6.7e-5 m that was −4.8e-5 m on the sequence of its own optimum).
        The length of a round does not depend on the budget, so a resumed optimization with a
        larger one retraces the same rounds.

    client : distributed.Client, optional
        CMA-ES: evaluate each generation on this Dask cluster (see
        :func:`elastoslide.studies.distributed.dask_client`); None: in this process.

    Returns
    -------
    OptimizationResult
    """
    if not isinstance(problem, Problem):
        raise ValueError(f"problem must be an elastoslide.control.Problem, got {type(problem).__name__}")
    if method not in METHODS:
        raise ValueError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    if problem.constraints and method not in CONSTRAINED_METHODS:
        raise ValueError(f"method {method!r} does not take constraints; the problem has "
                         f"{len(problem.constraints)} ({', '.join(c.label for c in problem.constraints)}): use "
                         f"{' or '.join(CONSTRAINED_METHODS)}")
    if resume and history is None:
        raise ValueError("resume needs the history file to resume from")
    opts = problem.options
    max_iterations = int(opts["max_iterations"] if max_iterations is None else max_iterations)
    max_evaluations = int(opts["max_evaluations"] if max_evaluations is None else max_evaluations)
    if max_iterations < 1 or max_evaluations < 1:
        raise ValueError(f"max_iterations and max_evaluations must be >= 1, got {max_iterations}, {max_evaluations}")
    steps = steps or ("own" if method == "cma" else "initial")
    if steps not in ("initial", "own"):
        raise ValueError(f"steps must be 'initial' or 'own', got {steps!r}")
    theta0 = problem.initial if theta0 is None else problem._checked(theta0)
    held = problem.step_times  # restored on return: the rounds fix their own
    if steps == "initial":
        problem.fix_steps(theta0)
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=max_evaluations, desc=f"optimize ({method})", unit="run")
    start = time.perf_counter()
    evaluate = _Evaluator(problem, history, resume, bar)
    x0 = evaluate.scaled(theta0)
    try:
        if method == "cma":
            message = _cma(evaluate, x0, max_iterations, max_evaluations,
                           int(opts["population"] if population is None else population),
                           float(opts["sigma"] if sigma is None else sigma), seed, client)
        else:
            while True:
                evaluate.budget = min(max_evaluations, len(evaluate.rows) + (round_evaluations or max_evaluations))
                message = _scipy(evaluate, x0, method, max_iterations)
                this_round = evaluate.rows[evaluate.round_start:]
                best = min(this_round, key=_rank)
                # Another round while the budget lasts and this one moved from its start.
                if steps != "initial" or not round_evaluations or len(evaluate.rows) >= max_evaluations or \
                        _rank(best) >= _rank(this_round[0]):
                    break
                problem.fix_steps(best["theta"])
                evaluate.round_start, evaluate.last = len(evaluate.rows), None
                x0 = evaluate.scaled(best["theta"])
    finally:
        if bar is not None:
            bar.close()
        step_times, problem.step_times = problem.step_times, held
    # The best of the last round: the values of one round share its step sequence.
    best = min(evaluate.rows[evaluate.round_start:], key=_rank)
    terms = best["terms"] or problem.evaluate(best["theta"], step_times=step_times)["terms"]
    return OptimizationResult(theta=best["theta"], value=best["value"], terms=terms, constraints=best["constraints"],
                              max_violation=best["max_violation"],
                              feasible=best["max_violation"] <= FEASIBILITY_TOLERANCE,
                              evaluation=best["evaluation"], evaluations=len(evaluate.rows),
                              round_start=evaluate.round_start, step_times=step_times, computed=evaluate.computed,
                              wall_seconds=time.perf_counter() - start, message=message,
                              history=evaluate.rows)


def _rank(row: dict) -> tuple:
    """A row's place in comparisons: feasible rows by J, then infeasible ones by their
    violation, failed runs (NaN) last. Without constraints every row is feasible."""
    if not math.isfinite(row["value"]):
        return (2, 0.0)
    if row["max_violation"] <= FEASIBILITY_TOLERANCE:
        return (0, row["value"])
    return (1, row["max_violation"])


class _Budget(Exception):
    """The evaluation budget is spent."""


def _scipy(evaluate: _Evaluator, x0, method: str, max_iterations: int) -> str:
    from scipy.optimize import minimize

    # scipy's stopping tests are absolute (L-BFGS-B: a reduction below 2.2e-9 · max(|J|, 1)),
    # and J is a displacement of micrometres: L-BFGS-B sees J / |J(start)|. SLSQP and
    # trust-constr see J / |dJ/dx(start)|: an SQP's first step is the gradient itself (its
    # quasi-Newton matrix starts as the identity) and its merit function weighs J against the
    # constraints (each O(1) in its scale); from a start at rest, J / |J(start)| grew to 1e3
    # at the optimum and SLSQP wandered, infeasible, for its whole budget.
    scale = [None]

    def fun(x):
        value, gradient = evaluate(x, True)
        if scale[0] is None:
            size = np.linalg.norm(gradient) if method in CONSTRAINED_METHODS else 0.0
            scale[0] = size if size > 0 else abs(value) if value != 0 else 1.0
        return value / scale[0], gradient / scale[0]

    constraints = []
    if evaluate.problem.constraints:
        # One inequality g ≥ 0 a bound: (upper − c) / s and (c − lower) / s.
        sides = [(k, sign, b, c.scale) for k, c in enumerate(evaluate.problem.constraints)
                 for sign, b in ((-1.0, c.upper), (1.0, c.lower)) if b is not None]
        index, sign, bound, size = (np.array(v) for v in zip(*sides))
        labels = [evaluate.problem.constraints[k].label for k in index]

        def inequality(x):
            row = evaluate.row(x, True)
            return sign * (np.array([row["constraints"][label] for label in labels]) - bound) / size

        def inequality_jacobian(x):
            row = evaluate.row(x, True)
            return (sign / size)[:, None] * evaluate.scaled_gradient(row["constraint_gradients"][index])

        constraints = [{"type": "ineq", "fun": inequality, "jac": inequality_jacobian}]
    try:
        r = minimize(fun, x0, jac=True, method=method, bounds=[(0.0, 1.0)] * len(x0), constraints=constraints,
                     options={"maxiter": max_iterations})
        return str(r.message)
    except _Budget:
        return f"stopped after {evaluate.budget} evaluations"


def _cma(evaluate: _Evaluator, x0, max_iterations: int, max_evaluations: int, population: int, sigma: float,
         seed: int, client) -> str:
    import cma

    es = cma.CMAEvolutionStrategy(list(x0), sigma, {"bounds": [0.0, 1.0], "popsize": population, "seed": seed,
                                                   "maxiter": max_iterations, "maxfevals": max_evaluations,
                                                   "verbose": -9})
    while not es.stop() and len(evaluate.rows) + population <= max_evaluations:
        xs = es.ask()
        # A failed run (NaN) is the worst value of its generation.
        values = np.array(evaluate.population(xs, client), dtype=float)
        worst = np.nanmax(values) if np.isfinite(values).any() else 0.0
        es.tell(xs, np.where(np.isfinite(values), values, worst + abs(worst) + 1.0).tolist())
    stop = es.stop()
    return ", ".join(f"{k} = {v}" for k, v in stop.items()) if stop else f"stopped after {len(evaluate.rows)} evaluations"
