"""Evaluation on Dask, from a laptop to a cluster: a client for a local cluster of
single-threaded worker processes or for an existing scheduler, and :func:`map_tasks`,
which runs a function on many plain inputs and hands back each result as it finishes.

Design studies (:mod:`elastoslide.studies.sweep`) and optimizer populations
(:mod:`elastoslide.studies.population`) run through these two, under the same rules: each task
carries plain data (a configuration dict; a parameter vector with its problem), never a
core object; tasks are not pure (``pure=False``: a run is always run); a task whose
worker died is started again on another, up to `retries` times.
"""

from __future__ import annotations

import logging
import os
from contextlib import contextmanager

import dask
from distributed import Client, LocalCluster, as_completed
from tqdm import tqdm

# One run per worker process and one thread per run: the core's OpenMP assembly and
# CHOLMOD's OpenBLAS would otherwise start a thread per core in every worker. Both
# libraries read these when they load, so they are set in the worker's environment.
THREAD_ENVIRONMENT = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}
DEFAULT_RETRIES = 2


def default_workers() -> int:
    """The number of local workers by default: one per core."""
    return os.cpu_count() or 1


@contextmanager
def dask_client(client=None, scheduler: str | None = None, workers: int | None = None,
                retries: int = DEFAULT_RETRIES):
    """A ``distributed.Client`` for the duration of a ``with`` block.

    Parameters
    ----------
    client : distributed.Client, optional
        Use this client (it stays open afterwards).
    scheduler : str, optional
        Address of a running scheduler (``tcp://host:8786``, as ``dask scheduler``
        prints) to connect to; its workers must have elastoslide installed.
    workers : int, optional
        Without `client` or `scheduler`: the size of the ``distributed.LocalCluster``
        started (default: one per core), worker processes with one thread each and
        `THREAD_ENVIRONMENT`, its dashboard on a free port (``client.dashboard_link``).
        It is closed at the end of the block.
    retries : int
        Local cluster: how many times its scheduler starts a task again after the worker
        running it died (``distributed.scheduler.allowed-failures``). An existing
        scheduler keeps its own setting (3 by default).
    """
    if client is not None and scheduler is not None:
        raise ValueError("give a client or a scheduler address, not both")
    if workers is not None and (client is not None or scheduler is not None):
        raise ValueError("workers sizes a local cluster: an existing cluster has its own workers")
    if client is not None:
        yield client
        return
    if scheduler is not None:
        with Client(scheduler) as connected:
            yield connected
        return
    workers = default_workers() if workers is None else workers
    if not (isinstance(workers, int) and workers >= 1):
        raise ValueError(f"workers must be a whole number >= 1, got {workers!r}")
    with dask.config.set({"distributed.scheduler.allowed-failures": int(retries)}):
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, env=THREAD_ENVIRONMENT,
                               dashboard_address=":0", silence_logs=logging.ERROR)
    with cluster, Client(cluster) as local:
        yield local


def map_tasks(function, tasks: list, client, on_result, retries: int = DEFAULT_RETRIES, progress: bool = False,
              description: str = "runs") -> None:
    """Run ``function(task)`` for every task on the client's workers; call
    ``on_result(position, value)`` in this process as each one finishes (in the order
    they finish).

    Parameters
    ----------
    function : callable
        Importable on the workers (a module-level function, or an object of a class
        they can import); it should return its failures rather than raise them.
    tasks : list
        Plain, picklable inputs, one per task.
    client : distributed.Client
    on_result : callable
        ``on_result(position, value)``: `position` indexes `tasks`; `value` is the
        function's return value, or the exception that stopped the task (it raised, even
        after `retries` re-runs, or its worker died too often: ``KilledWorker``).
    retries : int
        Re-runs of a task that raised.
    progress : bool
        Show a tqdm progress bar.

    If the loop is interrupted (Ctrl-C, or an exception in `on_result`), the tasks not
    finished are cancelled before the exception propagates.
    """
    futures = client.map(function, tasks, pure=False, retries=retries)
    positions = {future.key: position for position, future in enumerate(futures)}
    with tqdm(total=len(futures), desc=description, unit="run", disable=not progress) as bar:
        try:
            for future in as_completed(futures):
                try:
                    value = future.result()
                except Exception as error:  # noqa: BLE001 -- handed to on_result, which records it
                    value = error
                on_result(positions[future.key], value)
                bar.update()
        finally:
            client.cancel(futures)
