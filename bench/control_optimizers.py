"""L-BFGS-B on exact gradients against CMA-ES on the paper's control problem (a), the largest
lateral CoM displacement (examples/control_lateral.toml), from the same start and in one run:
evaluations, wall time and the best objective of each (in its own terms: L-BFGS-B's on the
step sequence of its last round, CMA-ES's on each run's own steps, and both re-evaluated on
their own steps), the wall time L-BFGS-B took to reach CMA-ES's best, and the hybrid: L-BFGS-B from CMA-ES's
best. Writes bench/control_optimizers.json.

Usage: python bench/control_optimizers.py [--evaluations N] [--out FILE]
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from elastoslide.control import Problem
from elastoslide.control.optimizers import optimize

PRESET = Path(__file__).resolve().parents[1] / "examples" / "control_lateral.toml"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--lbfgsb-evaluations", type=int, default=60)
    parser.add_argument("--cma-evaluations", type=int, default=200)
    parser.add_argument("--polish-evaluations", type=int, default=30)
    parser.add_argument("--out", type=Path, default=Path(__file__).with_name("control_optimizers.json"))
    args = parser.parse_args()
    problem = Problem.from_toml(PRESET)
    report = {"problem": str(PRESET.name), "parameters": problem.size}
    runs = {}
    for method, budget in (("L-BFGS-B", args.lbfgsb_evaluations), ("cma", args.cma_evaluations)):
        start = time.perf_counter()
        result = optimize(problem, method, max_evaluations=budget, population=10, seed=1)
        runs[method] = result
        walls = np.cumsum([row["wall_seconds"] for row in result.history])
        report[method] = {"best_value": result.value, "terms": result.terms, "evaluations": result.evaluations,
                          "wall_seconds": time.perf_counter() - start, "evaluation_seconds": float(walls[-1]),
                          "message": result.message, "theta": result.theta.tolist(),
                          # Both bests on the steps their own runs choose: comparable across methods.
                          "best_value_own_steps": problem.value(result.theta)}
    # When (wall time of its evaluations) L-BFGS-B first matched CMA-ES's best.
    target = runs["cma"].value
    values = np.array([row["value"] for row in runs["L-BFGS-B"].history])
    walls = np.cumsum([row["wall_seconds"] for row in runs["L-BFGS-B"].history])
    reached = np.nonzero(values <= target)[0]
    report["lbfgsb_reaches_cma_best"] = bool(reached.size)
    report["lbfgsb_seconds_to_cma_best"] = float(walls[reached[0]]) if reached.size else None
    report["lbfgsb_evaluations_to_cma_best"] = int(reached[0]) + 1 if reached.size else None
    report["lbfgsb_time_over_cma_time"] = (float(walls[reached[0]]) / report["cma"]["evaluation_seconds"]
                                           if reached.size else None)
    # The hybrid: L-BFGS-B (one round of 30) from CMA-ES's best.
    start = time.perf_counter()
    polish = optimize(problem, "L-BFGS-B", theta0=runs["cma"].theta, max_evaluations=args.polish_evaluations)
    report["cma_then_lbfgsb"] = {"best_value": polish.value, "best_value_own_steps": problem.value(polish.theta),
                                 "terms": polish.terms, "evaluations": polish.evaluations,
                                 "wall_seconds": time.perf_counter() - start, "message": polish.message,
                                 "theta": polish.theta.tolist()}
    args.out.write_text(json.dumps(report, indent=2) + "\n")
    print(json.dumps({k: v for k, v in report.items() if k not in ("L-BFGS-B", "cma", "cma_then_lbfgsb")}, indent=2))


if __name__ == "__main__":
    main()
