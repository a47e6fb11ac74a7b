"""A design study run on Dask into a study directory: each point's configuration goes to
a worker as a task, its row comes back and is appended to the table as it arrives; an
interrupted study keeps its rows and resumes without running them again.

A study directory holds:

- ``study.json``: the study with its base configuration inline (what a resume reads);
- ``rows.jsonl``: one JSON row per finished run, appended (and flushed) as each arrives;
- ``table.csv``, ``table.parquet``: the rows in point order: the point's ``index``, its
  parameters, outputs, ``status`` ("ok"; "failed": the run failed, ``error`` says how;
  "lost": the task never finished, its worker died too often, run again on resume),
  ``error``, ``wall_seconds``, ``cpu_seconds``, ``worker``;
- the figures (:mod:`elastoslide.studies.study_plots`) and ``summary.json`` (totals);
- ``runs/run_<index>.h5``: each run's Results, with ``save_results``.
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from .distributed import DEFAULT_RETRIES, dask_client, map_tasks
from ..output.provenance import provenance
from .study import Study, StudyError
from .study_file import parse_study
from .study_plots import save_study_figures
from .study_task import run_point

STUDY_FILE, ROWS_FILE = "study.json", "rows.jsonl"


@dataclass
class SweepResult:
    """What a study run left: its table (one row per finished point, in point order) and
    its summary (as in ``summary.json``)."""

    table: pd.DataFrame
    summary: dict


def run_study(study: Study, out, client=None, scheduler: str | None = None, workers: int | None = None,
              retries: int = DEFAULT_RETRIES, progress: bool = True) -> SweepResult:
    """Run every point of `study` on Dask into the new study directory `out`.

    Parameters
    ----------
    study : Study
    out : str or Path
        Study directory (created; it must not hold a study already).
    client : distributed.Client, optional
        Run on this client's cluster.
    scheduler : str, optional
        Or connect to the scheduler at this address.
    workers : int, optional
        Or start a local cluster of this many single-threaded worker processes (default:
        one per core); see :func:`elastoslide.studies.distributed.dask_client`.
    retries : int
        How many times a task whose worker died is started again.
    progress : bool
        Show a progress bar.

    Returns
    -------
    SweepResult
        On Ctrl-C, what finished, with ``summary["interrupted"]`` true: continue with
        :func:`resume_study`.
    """
    out = Path(out)
    if (out / ROWS_FILE).exists():
        raise StudyError(f"{out} holds a study already: continue it with `elastoslide sweep --resume {out}` "
                         f"or choose another directory")
    out.mkdir(parents=True, exist_ok=True)
    (out / STUDY_FILE).write_text(json.dumps(study.to_dict(), indent=1) + "\n")
    (out / ROWS_FILE).touch()
    return execute(study, out, {}, client, scheduler, workers, retries, progress)


def resume_study(out, client=None, scheduler: str | None = None, workers: int | None = None,
                 retries: int = DEFAULT_RETRIES, progress: bool = True) -> SweepResult:
    """Continue the study in the directory `out`: run the points that have no row yet (or
    whose task was lost), keep the others. Parameters as :func:`run_study`."""
    out = Path(out)
    if not (out / STUDY_FILE).is_file():
        raise StudyError(f"{out}: not a study directory (no {STUDY_FILE})")
    study = parse_study(json.loads((out / STUDY_FILE).read_text()), str(out / STUDY_FILE), out)
    return execute(study, out, finished_rows(out), client, scheduler, workers, retries, progress)


def finished_rows(out: Path) -> dict:
    """Index -> row of the runs in ``rows.jsonl`` that finished (a lost task's row is
    left out, and so is a last line cut short by a crash)."""
    rows = {}
    path = out / ROWS_FILE
    lines = path.read_text().splitlines() if path.exists() else []
    for line in lines:
        try:
            row = json.loads(line)
        except json.JSONDecodeError:
            continue
        if row["status"] != "lost":
            rows[row["index"]] = row
    return rows


def execute(study: Study, out: Path, rows: dict, client, scheduler, workers, retries, progress) -> SweepResult:
    points = study.points()
    todo = [index for index in range(len(points)) if index not in rows]
    if study.save_results:
        (out / "runs").mkdir(exist_ok=True)
    tasks = [{"index": index, "config": study.config(points[index]), "outputs": study.outputs,
              "derived": study.derived,
              "results": str((out / "runs" / f"run_{index:04d}.h5").resolve()) if study.save_results else None}
             for index in todo]
    ran, interrupted, worker_count = [], False, 0
    start = time.perf_counter()
    cut_short = (out / ROWS_FILE).read_bytes()[-1:] not in (b"", b"\n")  # a crash mid-line
    with open(out / ROWS_FILE, "a") as log:
        if cut_short:
            log.write("\n")

        def record(position: int, value) -> None:
            index = todo[position]
            row = value if isinstance(value, dict) else lost_row(index, value, study)
            row = {"index": index, **points[index], **{k: v for k, v in row.items() if k != "index"}}
            rows[index] = row
            ran.append(row)
            log.write(json.dumps(row) + "\n")
            log.flush()

        if tasks:
            with dask_client(client, scheduler, workers, retries) as dask:
                worker_count = len(dask.scheduler_info()["workers"])
                try:
                    map_tasks(run_point, tasks, dask, record, retries, progress, study.title or "study")
                except KeyboardInterrupt:
                    interrupted = True
    wall = time.perf_counter() - start
    table = pd.DataFrame([rows[index] for index in sorted(rows)],
                         columns=["index", *study.parameter_columns, *study.output_columns,
                                  "status", "error", "wall_seconds", "cpu_seconds", "worker"])
    table.to_csv(out / "table.csv", index=False)
    table.to_parquet(out / "table.parquet", index=False)
    save_study_figures(study, table, out)
    summary = totals(study, table, ran, len(points), wall, worker_count, interrupted)
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    return SweepResult(table, summary)


def lost_row(index: int, error: BaseException, study: Study) -> dict:
    """The row of a task that never finished."""
    return {"index": index, **dict.fromkeys(study.output_columns, math.nan), "status": "lost",
            "error": f"{type(error).__name__}: {error}", "wall_seconds": math.nan, "cpu_seconds": math.nan,
            "worker": ""}


def totals(study: Study, table: pd.DataFrame, ran: list, points: int, wall: float, workers: int,
           interrupted: bool) -> dict:
    """The study's ``summary.json``: counts over the table; times over this session's runs.
    The speed-up over serial is estimated as the sum of the runs' wall times over the
    study's wall time."""
    status = table["status"].value_counts()
    run_wall = sum(row["wall_seconds"] for row in ran if row["status"] != "lost")
    return {
        "title": study.title,
        "points": points,
        "rows": len(table),
        "ok": int(status.get("ok", 0)),
        "failed": int(status.get("failed", 0)),
        "lost": int(status.get("lost", 0)),
        "missing": points - len(table),
        "interrupted": interrupted,
        "ran_this_session": len(ran),
        "workers": workers,
        "study_wall_seconds": wall,
        "run_wall_seconds": run_wall,
        "run_cpu_seconds": sum(row["cpu_seconds"] for row in ran if row["status"] != "lost"),
        "speedup_over_serial": run_wall / wall if ran else None,
        "elastoslide": provenance(),
    }
