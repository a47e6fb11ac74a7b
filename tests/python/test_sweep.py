"""Design studies on a local Dask cluster of 2 worker processes: the table equals the
serial runs of the same configurations, built here by hand; a worker killed mid-study is
replaced and the study completes; a failing run is a row with its error; an interrupted
study resumes without running its finished rows again; the CLI's files and errors."""

import copy
import dataclasses
import json
import os
import signal
import threading
import time
import tomllib

import numpy as np
import pandas as pd
import pytest
from matplotlib.image import imread

import elastoslide as es
from elastoslide import cli
from elastoslide.config import parse_config
from elastoslide.studies.study import Parameter, Study
from elastoslide.studies.study_file import load_study
from elastoslide.studies.sweep import finished_rows, resume_study, run_study

BASE = tomllib.loads((cli.PRESETS / "paper_program_II_bending.toml").read_text())
COARSE = {"body.divisions": [10, 1, 1]}
OUTPUTS = ["com_displacement_m.x", "com_displacement_m.z", "max_com_excursion_m", "lateral_step_per_period"]


def coarse_example():
    """examples/study_program_II.toml (5 amplitudes x 4 periods) on a 10x1x1 mesh."""
    study = load_study(cli.PRESETS / "study_program_II.toml")
    return dataclasses.replace(study, fixed=COARSE)


def serial_outputs(amplitude: float, period: float) -> list:
    # The bending preset edited by hand and run in this process.
    data = copy.deepcopy(BASE)
    data["body"]["divisions"] = [10, 1, 1]
    for load, sign in zip(data["loads"], (1, -1)):
        load["moment"]["period"] = period
        load["moment"]["pulse"]["amplitude"] = sign * amplitude
    data["run"]["t_end"] = 2 * period
    results = parse_config(data).run_simulation()
    moved = results.com - results.com[0]
    assert results.time[-1] == pytest.approx(2 * period, abs=1e-12)
    return [moved[-1, 0], moved[-1, 2], np.linalg.norm(moved[:, [0, 2]], axis=1).max(), moved[-1, 0] / 2]


@pytest.fixture(scope="module")
def serial():
    study = coarse_example()
    return pd.DataFrame([serial_outputs(p["amplitude"], p["period"]) for p in study.points()], columns=OUTPUTS)


@pytest.fixture(scope="module")
def swept(dask_cluster, tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep")
    return out, run_study(coarse_example(), out, client=dask_cluster, progress=False)


def assert_same_outputs(table, serial):
    assert list(table["index"]) == list(range(len(serial)))
    np.testing.assert_allclose(table[OUTPUTS].to_numpy(), serial.to_numpy(), rtol=1e-12, atol=0)


def test_a_2d_sweep_on_the_cluster_equals_the_serial_runs(swept, serial):
    out, done = swept
    table = done.table
    assert len(table) == 20 and (table["status"] == "ok").all()
    assert_same_outputs(table, serial)
    assert table["worker"].nunique() == 2 and table["worker"].str.startswith("tcp://").all()
    assert (table["wall_seconds"] > 0).all() and (table["cpu_seconds"] > 0).all()
    pd.testing.assert_frame_equal(pd.read_parquet(out / "table.parquet"), table)
    np.testing.assert_array_equal(pd.read_csv(out / "table.csv")[OUTPUTS].to_numpy(), table[OUTPUTS].to_numpy())
    summary = json.loads((out / "summary.json").read_text())
    assert summary["points"] == summary["ok"] == summary["ran_this_session"] == 20 and summary["failed"] == 0
    assert summary["speedup_over_serial"] == pytest.approx(table["wall_seconds"].sum() / summary["study_wall_seconds"])
    for name in OUTPUTS:
        assert imread(out / f"heat_map_{name}.png").std() > 0


def after_rows(out, count: int, action) -> threading.Thread:
    """A started thread that waits until the study in `out` has written `count` rows, then
    calls action() until it returns true."""
    def watch():
        path = out / "rows.jsonl"
        while not (path.exists() and len(path.read_text().splitlines()) >= count and action()):
            time.sleep(0.002)

    thread = threading.Thread(target=watch)
    thread.start()
    return thread


def test_a_killed_worker_is_replaced_and_the_study_completes(dask_cluster, serial, tmp_path):
    pids = dask_cluster.run(os.getpid)
    out = tmp_path / "killed"
    killed = {}

    def kill_a_busy_worker() -> bool:
        busy = [address for address, keys in dask_cluster.processing().items() if keys and address in pids]
        if busy:
            killed[busy[0]] = pids[busy[0]]
            os.kill(pids[busy[0]], signal.SIGKILL)  # mid-run: the worker has a task
        return bool(busy)

    killer = after_rows(out, 2, kill_a_busy_worker)
    done = run_study(coarse_example(), out, client=dask_cluster, progress=False)
    killer.join()
    (pid,) = killed.values()
    with pytest.raises(ProcessLookupError):
        os.kill(pid, 0)
    assert (done.table["status"] == "ok").all() and done.summary["lost"] == 0
    assert_same_outputs(done.table, serial)  # the run the worker had was run again, by another


def test_a_failing_run_is_a_row_with_its_error(dask_cluster, serial, tmp_path):
    # 5 N·m at each end inverts elements: the solver gives up; the other runs complete.
    study = Study(base=copy.deepcopy(BASE), fixed=COARSE, design="grid", outputs=OUTPUTS[:3], save_results=True,
                  parameters=[Parameter(["loads[0].moment.pulse.amplitude", "loads[1].moment.pulse.amplitude"],
                                        [0.3e-3, 5.0, 0.6e-3, 0.9e-3], name="amplitude", factor=[1.0, -1.0])])
    table = run_study(study, tmp_path, client=dask_cluster, progress=False).table
    assert list(table["status"]) == ["ok", "failed", "ok", "ok"]
    failed = table.iloc[1]
    assert failed["error"].startswith("SolverError:") and "det F <= 0" in failed["error"]
    assert np.isnan(failed[OUTPUTS[:3]].to_numpy(dtype=float)).all()
    # Period 0.5 s, the base's: points 1, 9, 17 of the example's grid.
    np.testing.assert_allclose(table[OUTPUTS[:3]].to_numpy()[[0, 2, 3]],
                               serial[OUTPUTS[:3]].to_numpy()[[1, 9, 17]], rtol=1e-12, atol=0)
    assert imread(tmp_path / "lines.png").std() > 0
    # Each run's results in its own file, the failed one's up to its failure.
    saved = [es.Results.load(tmp_path / "runs" / f"run_{index:04d}.h5") for index in range(4)]
    assert saved[0].com[-1, 0] - saved[0].com[0, 0] == table["com_displacement_m.x"][0]
    assert saved[1].interrupted and not saved[0].interrupted and saved[1].time[-1] < 0.02


def test_an_interrupted_study_resumes_without_running_finished_rows(dask_cluster, serial, tmp_path, sigint_raises):
    out = tmp_path / "interrupted"
    interrupter = after_rows(out, 3, lambda: os.kill(os.getpid(), signal.SIGINT) or True)  # Ctrl-C
    first = run_study(coarse_example(), out, client=dask_cluster, progress=False)
    interrupter.join()
    assert first.summary["interrupted"] and 3 <= first.summary["rows"] < 20
    # A row whose task was lost is run again, and a last line cut short by a crash is skipped.
    lines = (out / "rows.jsonl").read_text().splitlines()
    lost = json.loads(lines[0])
    lost["status"] = "lost"
    (out / "rows.jsonl").write_text("\n".join([json.dumps(lost)] + lines[1:] + ['{"index": 7, "sta']))
    kept = finished_rows(out)
    assert lost["index"] not in kept and len(kept) == len(lines) - 1
    second = resume_study(out, client=dask_cluster, progress=False)
    assert second.summary["ran_this_session"] == 20 - len(kept)
    assert not second.summary["interrupted"] and second.summary["rows"] == second.summary["ok"] == 20
    table = second.table.set_index("index")
    for index, row in kept.items():  # the same rows, not runs again: same wall time and worker
        assert table.loc[index, "wall_seconds"] == row["wall_seconds"] and table.loc[index, "worker"] == row["worker"]
    assert_same_outputs(second.table, serial)
    assert resume_study(out, client=dask_cluster, progress=False).summary["ran_this_session"] == 0


def test_cli_sweeps_against_a_scheduler_address_and_names_bad_studies(dask_cluster, swept, tmp_path, capsys):
    address = dask_cluster.scheduler.address
    study = tmp_path / "study.toml"
    study.write_text(f'base = "{cli.PRESETS / "paper_program_II_bending.toml"}"\n'
                     'outputs = ["com_displacement_m.x"]\n[fixed]\n"body.divisions" = [10, 1, 1]\n"run.t_end" = 0.05\n'
                     '[[parameters]]\npath = "floor.mu"\nvalues = [0.5, 1.0]\n')
    assert cli.main(["sweep", str(study), "--out", str(tmp_path / "out"), "--scheduler", address, "--quiet"]) == 0
    assert "2 ok, 0 failed, 0 lost of 2 points" in capsys.readouterr().err
    assert len(pd.read_csv(tmp_path / "out" / "table.csv")) == 2 and (tmp_path / "out" / "lines.png").exists()
    assert cli.main(["sweep", str(study), "--out", str(tmp_path / "out")]) == 2  # it holds a study
    assert "holds a study already" in capsys.readouterr().err
    assert cli.main(["sweep", "--resume", str(swept[0]), "--scheduler", address, "--quiet"]) == 0
    assert "ran 0 in" in capsys.readouterr().err
    study.write_text(study.read_text().replace('"floor.mu"', '"floor.muu"'))
    assert cli.main(["sweep", str(study), "--out", str(tmp_path / "bad")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "unknown parameter path" in err and "'muu'" in err
