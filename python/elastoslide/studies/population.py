"""Population evaluation for optimizers: parameter vectors θ in, objective values (and
gradients, where the problem supplies them) out, in this process or on Dask, under the
rules of design studies (a failed evaluation is a NaN with its error, a task whose
worker died is started again). A CMA-ES generation, or the current points of a
multi-start of gradient optimizers stepping together, is one call of
:func:`evaluate_population`::

    import cma
    from elastoslide.studies.distributed import dask_client
    from elastoslide.studies.population import ConfigProblem, evaluate_population

    problem = ConfigProblem(study, "lateral_step_per_period")   # θ = the study's parameters
    strategy = cma.CMAEvolutionStrategy(x0, sigma0, {"seed": 1})
    with dask_client(workers=2) as client:
        while not strategy.stop():
            thetas = strategy.ask()
            strategy.tell(thetas, evaluate_population(problem, thetas, client).values)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .distributed import DEFAULT_RETRIES, map_tasks
from .study import Study
from .study_task import run_point


class RunFailed(RuntimeError):
    """The run behind an objective value failed; the message is the run's error."""


@dataclass
class Population:
    """Objective values of a population of P parameter vectors of length n.

    Attributes
    ----------
    values : (P,) ndarray
        f(θ_p); NaN where the evaluation failed.
    gradients : (P, n) ndarray or None
        ∇f(θ_p) when asked for (NaN rows where failed).
    errors : list of str
        The error of each failed evaluation ("" where it succeeded).
    """

    values: np.ndarray
    gradients: np.ndarray | None
    errors: list


class ConfigProblem:
    """θ ↦ one output of a run: component k of θ is the value of the study's k-th
    parameter (at its paths, with its factors), the rest of the configuration is the
    study's base and fixed values; the objective is `sign` × the output (−1 to maximize).

    Parameters
    ----------
    study : Study
        Its parameters are θ's components; its design and values are not used.
    objective : str
        One of the study's outputs or derived quantities.
    sign : float
        Factor of the objective (1: minimize the output, −1: maximize it).
    """

    def __init__(self, study: Study, objective: str, sign: float = 1.0):
        if not isinstance(study, Study):
            raise ValueError(f"study must be an elastoslide Study, got {type(study).__name__}")
        if objective not in study.output_columns:
            raise ValueError(f"objective must be one of the study's outputs ({', '.join(study.output_columns)}), "
                             f"got {objective!r}")
        if not (isinstance(sign, (int, float)) and math.isfinite(sign) and sign != 0):
            raise ValueError(f"sign must be a finite non-zero number, got {sign!r}")
        self.study, self.objective, self.sign = study, objective, float(sign)

    def __call__(self, theta) -> float:
        theta = np.asarray(theta, dtype=float).ravel()
        names = self.study.parameter_columns
        if theta.shape != (len(names),):
            raise ValueError(f"theta must have {len(names)} components ({', '.join(names)}), got {theta.shape}")
        row = run_point({"index": 0, "config": self.study.config(dict(zip(names, theta.tolist()))),
                         "outputs": self.study.outputs, "derived": self.study.derived, "results": None})
        if row["status"] != "ok":
            raise RunFailed(row["error"])
        return self.sign * row[self.objective]


def evaluate_member(task: dict) -> dict:
    """One evaluation: ``task`` = ``{"problem", "theta" (list), "gradient" (bool)}`` ->
    ``{"value", "gradient", "error"}``; a failure is returned, never raised."""
    try:
        if task["gradient"]:
            value, gradient = task["problem"].value_and_gradient(np.asarray(task["theta"]))
            gradient = np.asarray(gradient, dtype=float).ravel().tolist()
        else:
            value, gradient = task["problem"](np.asarray(task["theta"])), None
        return {"value": float(value), "gradient": gradient, "error": ""}
    except Exception as error:  # noqa: BLE001 -- a failed evaluation is a NaN with its error
        return {"value": math.nan, "gradient": None, "error": f"{type(error).__name__}: {error}"}


def evaluate_population(problem, thetas, client=None, gradient: bool = False, retries: int = DEFAULT_RETRIES,
                        progress: bool = False) -> Population:
    """Evaluate `problem` at every parameter vector of `thetas`.

    Parameters
    ----------
    problem : callable
        ``problem(theta) -> float``, picklable (a :class:`ConfigProblem`, or an object of
        a class the workers can import); with ``gradient=True`` it must have
        ``value_and_gradient(theta) -> (float, (n,) array)``.
    thetas : array_like, shape (P, n)
        The population.
    client : distributed.Client, optional
        Evaluate on this cluster (see :func:`elastoslide.studies.distributed.dask_client`);
        None: one after the other in this process.
    gradient : bool
        Also return the gradients.
    retries : int
        Re-runs of a task that raised (a task whose worker died is started again by the
        scheduler, see :func:`elastoslide.studies.distributed.dask_client`).
    progress : bool
        Show a progress bar (on a cluster).

    Returns
    -------
    Population
        In the order of `thetas`.
    """
    thetas = np.asarray(thetas, dtype=float)
    if thetas.ndim != 2 or not np.isfinite(thetas).all():
        raise ValueError(f"thetas must be a finite (P, n) array of parameter vectors, got shape {thetas.shape}")
    if gradient and not callable(getattr(problem, "value_and_gradient", None)):
        raise ValueError(f"{type(problem).__name__} supplies no gradient (it has no value_and_gradient method)")
    tasks = [{"problem": problem, "theta": theta.tolist(), "gradient": gradient} for theta in thetas]
    outcomes = [None] * len(tasks)

    def record(position: int, value) -> None:
        outcomes[position] = value if isinstance(value, dict) else {
            "value": math.nan, "gradient": None, "error": f"{type(value).__name__}: {value}"}

    if client is None:
        for position, task in enumerate(tasks):
            record(position, evaluate_member(task))
    else:
        map_tasks(evaluate_member, tasks, client, record, retries, progress, "population")
    gradients = None
    if gradient:
        gradients = np.array([o["gradient"] if o["gradient"] is not None else [math.nan] * thetas.shape[1]
                              for o in outcomes], dtype=float).reshape(thetas.shape)
    return Population(np.array([o["value"] for o in outcomes]), gradients, [o["error"] for o in outcomes])
