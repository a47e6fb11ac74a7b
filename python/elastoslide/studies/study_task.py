"""One run of a design study, as a task: a plain configuration in, a plain row out.
This is what travels to a Dask worker (:func:`run_point` and its task dict, no core
object) and what comes back (the row)."""

from __future__ import annotations

import math
import os
import time

from ..config import parse_config
from .derived import derived_value
from ..output.summary import run_summary, scalars


def run_point(task: dict) -> dict:
    """Run one configuration and record its outputs.

    Parameters
    ----------
    task : dict
        ``index`` (the point's number), ``config`` (the run configuration, a dict as
        parsed from TOML), ``outputs`` (summary scalars by dotted name), ``derived``
        (name -> checked quantity table) and ``results`` (an HDF5 file to write the run's
        Results to, or None).

    Returns
    -------
    dict
        ``index``; each output and derived quantity (NaN if the run failed); ``status``
        ("ok" or "failed"); ``error`` (the exception's type and message, "" if none);
        ``wall_seconds`` and ``cpu_seconds`` of the task; ``worker`` (the Dask worker's
        address, or "local pid N" outside a worker). A run that fails in any way is a
        failed row: nothing is raised.
    """
    start, cpu = time.perf_counter(), time.process_time()
    values = dict.fromkeys(list(task["outputs"]) + list(task["derived"]), math.nan)
    status, message = "ok", ""
    try:
        config = parse_config(task["config"], f"run {task['index']}")
        results = config.run_simulation(out=task["results"])
        summary = scalars(run_summary(config, results, time.perf_counter() - start))
        values.update({name: summary[name] for name in task["outputs"]})
        values.update({name: derived_value(spec, task["config"], results) for name, spec in task["derived"].items()})
    except Exception as error:  # noqa: BLE001 -- a failed run is a row, never a crashed study
        values = dict.fromkeys(values, math.nan)
        status, message = "failed", f"{type(error).__name__}: {error}"
    return {"index": task["index"], **values, "status": status, "error": message,
            "wall_seconds": time.perf_counter() - start, "cpu_seconds": time.process_time() - cpu,
            "worker": worker_name()}


def worker_name() -> str:
    """The address of the Dask worker running this, or "local pid N" outside one."""
    from distributed import get_worker

    try:
        return get_worker().address
    except ValueError:
        return f"local pid {os.getpid()}"
