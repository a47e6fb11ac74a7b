"""Populations through the evaluator on a local Dask cluster of 2 worker processes: a
CMA-ES run (the cma package, fixed seed) equals the same run evaluated serially; a
worker that dies under an evaluation is replaced and the evaluation run again; a
problem's gradients come back with its values; a failed evaluation is a NaN with its
error."""

import dataclasses
import os
import sys

import cloudpickle
import cma
import numpy as np
import pytest

from elastoslide import cli
from elastoslide.studies.population import ConfigProblem, evaluate_population
from elastoslide.studies.study_file import load_study

# The workers cannot import this test module: its problem classes travel by value.
cloudpickle.register_pickle_by_value(sys.modules[__name__])


def coarse_problem() -> ConfigProblem:
    """θ = (amplitude, period) of examples/study_program_II.toml on a 10x1x1 mesh; f = the
    lateral step per period."""
    study = load_study(cli.PRESETS / "study_program_II.toml")
    return ConfigProblem(dataclasses.replace(study, fixed={"body.divisions": [10, 1, 1]}), "lateral_step_per_period")


def cma_es(problem, client) -> tuple:
    strategy = cma.CMAEvolutionStrategy([0.6e-3, 0.5], 1.0, {
        "seed": 5, "popsize": 6, "maxiter": 2, "CMA_stds": [2e-4, 0.1],
        "bounds": [[0.2e-3, 0.35], [1.2e-3, 0.8]], "verbose": -9})
    values = []
    while not strategy.stop():
        thetas = strategy.ask()
        population = evaluate_population(problem, thetas, client)
        assert population.errors == [""] * len(thetas)
        strategy.tell(thetas, population.values.tolist())
        values.append(population.values)
    return np.array(values), strategy.result.xbest, strategy.mean


def test_cma_es_on_the_cluster_equals_the_serial_run(dask_cluster):
    problem = coarse_problem()
    serial = cma_es(problem, None)
    cluster = cma_es(problem, dask_cluster)
    assert serial[0].shape == (2, 6) and (serial[0] < 0).all()  # every member steps sideways (−x)
    for s, c in zip(serial, cluster):
        np.testing.assert_allclose(c, s, rtol=1e-12, atol=0)


class DiesOnce:
    """The wrapped problem, except that the first evaluation anywhere kills its process."""

    def __init__(self, problem, marker):
        self.problem, self.marker = problem, str(marker)

    def __call__(self, theta):
        try:
            os.close(os.open(self.marker, os.O_CREAT | os.O_EXCL | os.O_WRONLY))
        except FileExistsError:
            return self.problem(theta)
        os._exit(1)


def test_a_worker_dying_under_an_evaluation_is_replaced(dask_cluster, tmp_path):
    problem = coarse_problem()
    thetas = [[0.3e-3, 0.5], [0.6e-3, 0.35], [0.9e-3, 0.65], [0.45e-3, 0.8]]
    population = evaluate_population(DiesOnce(problem, tmp_path / "died"), thetas, dask_cluster)
    assert (tmp_path / "died").exists()
    assert population.errors == [""] * 4
    np.testing.assert_allclose(population.values, evaluate_population(problem, thetas).values, rtol=1e-12, atol=0)


class AlwaysDies:
    def __call__(self, theta):
        os._exit(1)


def test_an_evaluation_that_kills_every_worker_is_given_up(dask_cluster):
    # The local cluster runs it again twice (retries = 2), then gives up: a NaN with the error.
    population = evaluate_population(AlwaysDies(), [[0.0]], dask_cluster)
    assert np.isnan(population.values[0]) and population.errors[0].startswith("KilledWorker")


class Rosenbrock:
    def __call__(self, theta):
        return self.value_and_gradient(theta)[0]

    def value_and_gradient(self, theta):
        x, y = theta
        if x > 10:
            raise ValueError("outside the trust region")
        return (1 - x) ** 2 + 100 * (y - x * x) ** 2, np.array([-2 * (1 - x) - 400 * x * (y - x * x), 200 * (y - x * x)])


def test_gradients_and_failures_come_back_in_order(dask_cluster):
    # A multi-start of gradient optimizers evaluates its current points as one population.
    starts = np.array([[-1.2, 1.0], [0.0, 0.0], [11.0, 0.0], [1.0, 1.0]])
    population = evaluate_population(Rosenbrock(), starts, dask_cluster, gradient=True)
    assert population.values[[0, 1, 3]] == pytest.approx([24.2, 1.0, 0.0], abs=1e-12)
    np.testing.assert_allclose(population.gradients[[0, 1, 3]], [[-215.6, -88.0], [-2.0, 0.0], [0.0, 0.0]],
                               rtol=1e-12, atol=1e-12)
    assert np.isnan(population.values[2]) and np.isnan(population.gradients[2]).all()
    assert population.errors[2] == "ValueError: outside the trust region"
    failed = evaluate_population(coarse_problem(), [[0.6e-3, 0.5], [5.0, 0.5]], dask_cluster)
    assert failed.values[0] < 0 and np.isnan(failed.values[1])
    assert failed.errors[1].startswith("RunFailed: SolverError:")
    with pytest.raises(ValueError, match="ConfigProblem supplies no gradient"):
        evaluate_population(coarse_problem(), starts, gradient=True)
    with pytest.raises(ValueError, match="objective must be one of the study's outputs"):
        ConfigProblem(coarse_problem().study, "speed")
