"""Optimizers of a control :class:`~elastoslide.control.Problem`: scipy's L-BFGS-B and SLSQP on
the exact gradients, and CMA-ES (the ``cma`` package) as the gradient-free baseline; progress,
a history file and resume.

The optimizers work in the parameters scaled to their bounds, x = (θ − lower) / (upper − lower)
∈ [0, 1] (torques of 1e-3 N·m beside periods of 0.5 s), over the free parameters (those whose
bounds differ), and scipy's on J / |J(start)|; the history stores θ and J themselves.

History: a CSV file, one row an evaluation: ``evaluation``, ``value``, ``gradient_norm`` (of
dJ/dθ; empty for CMA-ES), ``wall_seconds`` (of that evaluation), then θ by parameter name and,
with a gradient, ``d/<name>``. Resume: the optimizer is run again from its start and each
evaluation whose θ is in the history (bit for bit: the file stores ``repr`` of each number) is
read from it instead of run, so a deterministic optimizer (L-BFGS-B, SLSQP, CMA-ES with its
seed) retraces its path and continues where the file ends.
"""

from __future__ import annotations

import csv
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .control import Problem

METHODS = ("L-BFGS-B", "SLSQP", "cma")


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
        Per evaluation: evaluation, value, gradient_norm, wall_seconds, theta (and gradient).
    """

    theta: np.ndarray
    value: float
    terms: dict
    evaluations: int
    round_start: int
    step_times: list | None
    computed: int
    wall_seconds: float
    message: str
    history: list = field(repr=False, default_factory=list)


class _Evaluator:
    """The problem's evaluations in scaled parameters, each booked in the history (and its file)."""

    def __init__(self, problem: Problem, history_path, resume: bool, bar):
        self.problem, self.bar = problem, bar
        self.free = problem.upper > problem.lower
        self.span = np.where(self.free, problem.upper - problem.lower, 1.0)
        self.rows, self.cache, self.computed, self.round_start = [], {}, 0, 0
        self.path = None if history_path is None else Path(history_path)
        self.columns = ["evaluation", "value", "gradient_norm", "wall_seconds"] + problem.names + \
            [f"d/{name}" for name in problem.names]
        if self.path is not None and resume and self.path.is_file():
            for row in _read_history(self.path, problem):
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

    def cached(self, theta, gradient: bool):
        """The history's row of θ (taken from the cache), or None."""
        rows = [r for r in self.cache.get(tuple(theta), []) if r["gradient"] is not None or not gradient]
        if not rows:
            return None
        self.cache[tuple(theta)].remove(rows[0])
        return rows[0]

    def __call__(self, x, gradient: bool):
        theta = self.theta(x)
        row = self.cached(theta, gradient)
        if row is None:
            start = time.perf_counter()
            out = self.problem.evaluate(theta, gradient=gradient)
            g = np.asarray(out["gradient"], dtype=float) if gradient else None
            row = {"value": float(out["value"]), "terms": out["terms"], "theta": theta, "gradient": g,
                   "gradient_norm": float(np.linalg.norm(g)) if gradient else math.nan,
                   "wall_seconds": time.perf_counter() - start}
            self.computed += 1
        return self.book(row, gradient)

    def population(self, xs, client) -> list:
        """J at each of `xs`, those not in the history evaluated as one population by the
        design studies' evaluator (:func:`elastoslide.population.evaluate_population`: in this
        process, or on a Dask `client`); each gets the population's wall time divided by its size."""
        from .population import evaluate_population

        thetas = [self.theta(x) for x in xs]
        rows = [self.cached(theta, False) for theta in thetas]
        todo = [k for k, row in enumerate(rows) if row is None]
        if todo:
            start = time.perf_counter()
            done = evaluate_population(self.problem, [thetas[k] for k in todo], client)
            wall = (time.perf_counter() - start) / len(todo)
            for k, value in zip(todo, done.values):
                rows[k] = {"value": float(value), "terms": {}, "theta": thetas[k], "gradient": None,
                           "gradient_norm": math.nan, "wall_seconds": wall}
            self.computed += len(todo)
        return [self.book(row, False) for row in rows]

    def book(self, row: dict, gradient: bool):
        """Appends the evaluation to the history; J (and the scaled gradient)."""
        row = {**row, "evaluation": len(self.rows)}
        self.rows.append(row)
        self._append(row)
        if self.bar is not None:
            self.bar.update(1)
            self.bar.set_postfix(J=f"{min(_ordered(r) for r in self.rows):.6g}")
        if not gradient:
            return row["value"]
        return row["value"], row["gradient"][self.free] * self.span[self.free]

    def _append(self, row):
        if self.path is None:
            return
        g = row["gradient"]
        values = [row["evaluation"], row["value"], "" if g is None else row["gradient_norm"], row["wall_seconds"]]
        values += list(row["theta"]) + ([""] * len(row["theta"]) if g is None else list(g))
        with self.path.open("a", newline="") as f:
            csv.writer(f).writerow([v if isinstance(v, str) else repr(float(v)) if isinstance(v, float) else v
                                    for v in values])


def _read_history(path: Path, problem: Problem) -> list:
    with path.open(newline="") as f:
        reader = csv.DictReader(f)
        missing = [name for name in problem.names if name not in (reader.fieldnames or [])]
        if missing:
            raise ValueError(f"{path}: the history is not of this problem (no column {missing[0]!r})")
        rows = []
        for line in reader:
            theta = np.array([float(line[name]) for name in problem.names])
            grad = None
            if line.get("gradient_norm", ""):
                grad = np.array([float(line[f"d/{name}"]) for name in problem.names])
            rows.append({"value": float(line["value"]), "terms": {}, "theta": theta, "gradient": grad,
                         "gradient_norm": float(line["gradient_norm"]) if grad is not None else math.nan,
                         "wall_seconds": float(line["wall_seconds"])})
        return rows


def optimize(problem: Problem, method: str = "L-BFGS-B", theta0=None, max_iterations: int | None = None,
             max_evaluations: int | None = None, history=None, resume: bool = False, progress: bool = False,
             population: int | None = None, sigma: float | None = None, seed: int = 1,
             steps: str | None = None, round_evaluations: int | None = 30, client=None) -> OptimizationResult:
    """Minimize the problem's objective J(θ) within its bounds.

    Parameters
    ----------
    problem : Problem
    method : {"L-BFGS-B", "SLSQP", "cma"}
        L-BFGS-B and SLSQP (scipy) use the exact gradients; "cma" is CMA-ES, gradient-free.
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
        :func:`elastoslide.distributed.dask_client`); None: in this process.

    Returns
    -------
    OptimizationResult
    """
    if not isinstance(problem, Problem):
        raise ValueError(f"problem must be an elastoslide.control.Problem, got {type(problem).__name__}")
    if method not in METHODS:
        raise ValueError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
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
                budget = min(max_evaluations, len(evaluate.rows) + (round_evaluations or max_evaluations))
                message = _scipy(evaluate, x0, method, max_iterations, budget)
                this_round = evaluate.rows[evaluate.round_start:]
                best = min(this_round, key=_ordered)
                # Another round while the budget lasts and this one moved from its start.
                if steps != "initial" or not round_evaluations or len(evaluate.rows) >= max_evaluations or \
                        best["value"] >= this_round[0]["value"]:
                    break
                problem.fix_steps(best["theta"])
                evaluate.round_start = len(evaluate.rows)
                x0 = evaluate.scaled(best["theta"])
    finally:
        if bar is not None:
            bar.close()
        step_times, problem.step_times = problem.step_times, held
    # The best of the last round: the values of one round share its step sequence.
    best = min(evaluate.rows[evaluate.round_start:], key=_ordered)
    terms = best["terms"] or problem.evaluate(best["theta"], step_times=step_times)["terms"]
    return OptimizationResult(theta=best["theta"], value=best["value"], terms=terms, evaluations=len(evaluate.rows),
                              round_start=evaluate.round_start, step_times=step_times, computed=evaluate.computed,
                              wall_seconds=time.perf_counter() - start, message=message,
                              history=evaluate.rows)


def _ordered(row: dict) -> float:
    """A row's J for comparisons, a failed run's (NaN) last."""
    return row["value"] if math.isfinite(row["value"]) else math.inf


class _Budget(Exception):
    """The evaluation budget is spent."""


def _scipy(evaluate: _Evaluator, x0, method: str, max_iterations: int, max_evaluations: int) -> str:
    from scipy.optimize import minimize

    # scipy's stopping tests are absolute (L-BFGS-B: a reduction below 2.2e-9 · max(|J|, 1)),
    # and J is a displacement of micrometres: it sees J / |J(start)|.
    scale = [None]

    def fun(x):
        if len(evaluate.rows) >= max_evaluations:
            raise _Budget
        value, gradient = evaluate(x, True)
        if scale[0] is None:
            scale[0] = abs(value) if value != 0 else 1.0
        return value / scale[0], gradient / scale[0]

    try:
        r = minimize(fun, x0, jac=True, method=method, bounds=[(0.0, 1.0)] * len(x0),
                     options={"maxiter": max_iterations})
        return str(r.message)
    except _Budget:
        return f"stopped after {max_evaluations} evaluations"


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
