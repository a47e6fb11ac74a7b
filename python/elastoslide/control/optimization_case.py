"""``elastoslide optimize PROBLEM --out DIR``: an optimization into a directory.

The directory holds ``problem.toml`` (the problem optimized), ``history.csv`` (every
evaluation, see :mod:`elastoslide.control.optimizers`; ``--resume`` continues from it) and the same
as arrays in ``history.h5`` (:func:`write_history_h5`),
``objective.png`` (J per evaluation and the best so far), ``summary.json`` (the method,
counts, wall time, the start's and the best θ and J with its terms; with constraints, their
values at the best point, whether each holds, and the feasibility tolerance), and ``best/``:
the best parameters' run from the problem's start with the run figures (programs,
trajectory, …) and ``results.h5``. The best point of a constrained problem is its best
feasible one (see :mod:`elastoslide.control.optimizers`).
"""

from __future__ import annotations

import json
import shutil
import sys
import time
from pathlib import Path

import numpy as np

from .problem import Problem
from .terms import FEASIBILITY_TOLERANCE
from .optimizers import optimize
from ..output.provenance import provenance


def optimize_case(problem_path, out, method: str | None = None, max_evaluations: int | None = None,
                  resume: bool = False, progress: bool = True) -> dict:
    """Optimize the problem file `problem_path` into the directory `out`; returns the summary."""
    problem = Problem.from_toml(problem_path)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    if Path(problem_path).resolve() != (out / "problem.toml").resolve():
        shutil.copyfile(problem_path, out / "problem.toml")
    method = method or problem.options["method"]
    title = problem.config.title or str(problem_path)
    print(f"elastoslide: optimizing {title} ({problem.size} parameters, {method}) -> {out}", file=sys.stderr)
    start = time.perf_counter()
    result = optimize(problem, method, max_evaluations=max_evaluations, history=out / "history.csv",
                      resume=resume, progress=progress)
    first = result.history[0]
    summary = {
        "title": problem.config.title, "method": method, "message": result.message,
        "evaluations": result.evaluations, "computed": result.computed,
        "wall_seconds": round(time.perf_counter() - start, 3),
        "steps": len(result.step_times) if result.step_times else None,
        "initial": {"value": first["value"], "theta": dict(zip(problem.names, map(float, first["theta"])))},
        "best": {"value": result.value, "evaluation": int(result.evaluation),
                 "terms": {k: float(v) for k, v in result.terms.items()},
                 "theta": dict(zip(problem.names, map(float, result.theta)))},
        "elastoslide": provenance(),
    }
    if problem.constraints:
        summary["best"]["feasible"] = bool(result.feasible)
        summary["best"]["max_violation"] = float(result.max_violation)
        summary["best"]["constraints"] = {
            c.label: {"value": float(result.constraints[c.label]), "lower": c.lower, "upper": c.upper,
                      "holds": c.violation(result.constraints[c.label]) <= FEASIBILITY_TOLERANCE}
            for c in problem.constraints}
        summary["feasibility_tolerance"] = FEASIBILITY_TOLERANCE
    draw_history(result.history, out / "objective.png", title)
    write_history_h5(result.history, problem, out / "history.h5")
    from ..output.plots import save_figures

    (out / "best").mkdir(exist_ok=True)
    best = problem.run(result.theta, out=out / "best" / "results.h5")
    save_figures(best, out / "best", programs=problem.programs(result.theta) or None)  # none: waves alone
    moved = best.com[-1] - best.com[0]
    summary["best"]["com_displacement_m"] = {"x": float(moved[0]), "z": float(moved[2])}
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    print(f"elastoslide: best J = {result.value:.6g} (start {first['value']:.6g}) after {result.evaluations} "
          f"evaluations in {summary['wall_seconds']:.1f} s", file=sys.stderr)
    return summary


def write_history_h5(history: list, problem: Problem, path: Path) -> Path:
    """The history as arrays at `path` (E evaluations, n parameters, m constraints):
    ``theta`` (E, n), ``value``, ``gradient_norm``, ``wall_seconds``, ``max_violation`` (E,),
    ``gradient`` (E, n) and ``constraints`` (E, m), NaN where an evaluation has no gradient;
    the attributes ``parameters`` and ``constraints`` name the columns."""
    import h5py

    def column(key):
        return np.array([row[key] for row in history], dtype=float)

    with h5py.File(path, "w") as f:
        f.attrs["parameters"] = list(problem.names)
        f.attrs["constraints"] = [c.label for c in problem.constraints]
        f["theta"] = np.array([row["theta"] for row in history], dtype=float)
        for key in ("value", "gradient_norm", "wall_seconds", "max_violation"):
            f[key] = column(key)
        f["gradient"] = np.array([np.full(problem.size, np.nan) if row["gradient"] is None else row["gradient"]
                                  for row in history], dtype=float)
        f["constraints"] = np.array([[row["constraints"][c.label] for c in problem.constraints] for row in history],
                                    dtype=float).reshape(len(history), len(problem.constraints))
    return path


def draw_history(history: list, path: Path, title: str) -> Path:
    """J of each evaluation and the best feasible one so far, as PNG at `path`."""
    from ..output.plots import new_figure, save_figure

    values = np.array([row["value"] for row in history])
    feasible = np.array([row["max_violation"] <= FEASIBILITY_TOLERANCE for row in history])
    figure = new_figure((7, 3.5))
    ax = figure.add_subplot()
    ax.plot(np.arange(len(values)), values, ".", color="0.6", label="evaluation")
    ax.plot(np.arange(len(values)), np.minimum.accumulate(np.where(feasible, values, np.inf)),
            label="best feasible so far" if not feasible.all() else "best so far")
    ax.set(xlabel="evaluation", ylabel="objective $J$", title=title)
    ax.legend()
    return save_figure(figure, path)
