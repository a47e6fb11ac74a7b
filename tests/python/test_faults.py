"""The README's fault table, one test per row: every class of bad input and every fault
gives the named error (or the named result state) the table promises, with what it
keeps. A row's test fails if the behaviour regresses."""

import json
import math
import os
import re
import signal
import subprocess
import sys
import textwrap
import time

import h5py
import numpy as np
import pytest

import elastoslide as es
from elastoslide import cli

NAN, INF = float("nan"), float("inf")
BODY = es.Beam(length=0.1, width=0.005, height=0.005, divisions=(10, 1, 1))
SVK = es.StVenantKirchhoff(young=1.7e8, poisson=0.48, density=1.7e3)


def beam_with_wrong_element():
    nodes = BODY.nodes.copy()
    elements = BODY.elements.copy()
    elements[3] = elements[3][[1, 0, 2, 3, 4, 5, 6, 7]]  # two corners swapped: inverted
    return es.HexMesh(nodes, elements)


# Row -> (what is done, the error, a fragment of its message). All at construction or at
# the start of run(), before anything is computed.
BAD_INPUTS = {
    "type: divisions": (lambda: es.Beam(divisions=(4.5, 1, 1)), ValueError, "divisions must be three integers"),
    "type: body": (lambda: es.Simulation("beam", SVK), ValueError, "body must be an elastoslide Beam"),
    "type: material": (lambda: es.Simulation(BODY, "steel"), ValueError, "material must be"),
    "type: load": (lambda: es.Simulation(BODY, SVK, loads=[3.0]), ValueError, "loads must be"),
    "type: moment": (lambda: es.EndTorque("head", "strong"), ValueError, "moment must be"),
    "type: material constant": (lambda: es.StVenantKirchhoff(young="x", poisson=0.3, density=1e3), ValueError,
                                "young must be a number, got 'x'"),
    "type: force shape": (lambda: es.NodalForce("head", [1.0, 2.0]), ValueError, "force must be three"),
    "infinite: nodal force nodes": (lambda: es.NodalForce([INF], [0.0, 0.0, 1.0]), ValueError, "nodes must be a node set name or node ids"),
    "type: nodal force nodes": (lambda: es.NodalForce([0.5], [0.0, 0.0, 1.0]), ValueError, "nodes must be a node set name or node ids"),
    "type: initial_velocity shape": (lambda: es.Simulation(BODY, SVK).run(t_end=1e-3, initial_velocity=np.zeros(4)),
                                     ValueError, "initial_velocity must have shape"),
    "type: initial_displacement shape": (lambda: es.Simulation(BODY, SVK).run(
        t_end=1e-3, initial_displacement=np.zeros((3, 3))), ValueError, "initial displacement must have one row per node"),
    "NaN: Young's modulus": (lambda: es.StVenantKirchhoff(young=NAN, poisson=0.3, density=1e3), ValueError,
                             "Young's modulus must be a finite positive number"),
    "inf: moment": (lambda: es.EndTorque("head", INF), ValueError, "moment must be a finite number"),
    "NaN: gravity": (lambda: es.Simulation(BODY, SVK, gravity=NAN), ValueError, "gravity must be a finite number"),
    "NaN: t_end": (lambda: es.Simulation(BODY, SVK).run(t_end=NAN), ValueError, "t_end must be a finite positive"),
    "NaN: friction": (lambda: es.RoughPlane(mu=NAN), ValueError, "friction coefficient mu must be finite"),
    "NaN: nodal force": (lambda: es.NodalForce("head", [0.0, NAN, 0.0]), ValueError, "force must be three finite"),
    "non-physical: Poisson's ratio 0.5": (lambda: es.NeoHookean(young=1e6, poisson=0.5, density=1e3), ValueError,
                                          "Poisson's ratio must lie in (-1, 0.5)"),
    "non-physical: density 0": (lambda: es.StVenantKirchhoff(young=1e6, poisson=0.3, density=0.0), ValueError,
                                "density must be a finite positive"),
    "non-physical: epsilon 0": (lambda: es.RoughPlane(epsilon=0.0), ValueError, "epsilon"),
    "non-physical: mu < 0": (lambda: es.RoughPlane(mu=-1.0), ValueError, "mu must be finite and >= 0"),
    "non-physical: gravity < 0": (lambda: es.Simulation(BODY, SVK, gravity=-9.81), ValueError, "gravity"),
    "non-physical: dt <= 0": (lambda: es.Simulation(BODY, SVK).run(t_end=1e-3, dt=0.0), ValueError,
                              "dt must be a finite positive"),
    "broken mesh: inverted element": (beam_with_wrong_element, ValueError, "element 3"),
    "broken mesh: node id out of range": (lambda: es.HexMesh(BODY.nodes, BODY.elements + 1000), ValueError,
                                          "node"),
    "broken mesh: repeated node": (lambda: es.HexMesh(BODY.nodes, np.array([[0, 0, 2, 3, 4, 5, 6, 7]])),
                                   ValueError, "element 0 repeats node 0"),
    "broken mesh: wrong shape": (lambda: es.HexMesh(BODY.nodes[:, :2], BODY.elements), ValueError,
                                 "must have shape (N, 3)"),
    "unknown name: end section": (lambda: es.Simulation(BODY, SVK, loads=[es.EndTorque("middle", 1e-3)]),
                                  ValueError, "unknown face set 'middle'"),
    "unknown name: section position": (lambda: es.Simulation(BODY, SVK, loads=[es.SectionTorque(0.0333, 1e-3)]),
                                       ValueError, "no cross-section of the mesh at Z"),
    "unknown name: node set": (lambda: es.Simulation(BODY, SVK, loads=[es.NodalForce("nose", [0, 0, 1.0])]),
                               ValueError, "unknown node set 'nose'"),
    "unknown name: clamp": (lambda: es.Simulation(BODY, SVK, clamp="wall"), ValueError, "unknown node set 'wall'"),
    "unknown name: integrator": (lambda: es.Simulation(BODY, SVK, integrator="bogus"), ValueError,
                                 "unknown integrator 'bogus'"),
    "unknown name: element (at run)": (lambda: es.Simulation(BODY, SVK, element="hex27").run(t_end=1e-3),
                                       ValueError, "unknown element 'hex27'"),
    "out of range: HHT alpha": (lambda: es.Simulation(BODY, SVK, integrator="hht", alpha=-0.5), ValueError,
                                "HHT alpha must lie in [-1/3, 0]"),
    "unknown name: normal pressure": (lambda: es.RoughPlane(normal_pressure="pressure"), ValueError,
                                      "unknown normal_pressure 'pressure'"),
    "program: negative duration": (lambda: es.programs.Trapezoid(rise=-1.0, hold=0.1, fall=0.1), ValueError,
                                   "must be a finite duration >= 0"),
    "program: times not increasing": (lambda: es.programs.PiecewiseLinear([0.0, 0.0], [1.0, 2.0]), ValueError,
                                      "strictly increasing"),
    "program: zero period": (lambda: es.programs.Sine(1.0, 0.0), ValueError, "the sine period must be > 0"),
    "program: NaN value": (lambda: es.programs.PiecewiseLinear([0.0, 1.0], [0.0, NAN]), ValueError, "finite"),
}


@pytest.mark.parametrize("row", sorted(BAD_INPUTS))
def test_bad_input_is_a_named_error(row):
    make, error, fragment = BAD_INPUTS[row]
    with pytest.raises(error) as info:
        make()
    assert fragment in str(info.value)


# Configurations: (TOML edit of a valid config, fragment of the CLI's one error line).
SMALL = textwrap.dedent("""
    [body]
    length = 0.1
    width = 0.005
    height = 0.005
    divisions = [4, 1, 1]
    [material]
    young = 1.7e8
    poisson = 0.48
    density = 1.7e3
    [floor]
    mu = 1.0
    [run]
    t_end = 0.004
    dt = 1e-3
    output_interval = 2e-3
    integrator = "hht"
    alpha = -0.3
    [output]
    vtk = false
    gif = false
    [[loads]]
    type = "end_torque"
    end = "tail"
    moment = 1e-3
    """)
BAD_CONFIGS = {
    "config: unknown key": (("[body]", "[body]\ncolour = 'red'"), "body: unknown key 'colour'"),
    "config: wrong type": (("young = 1.7e8", "young = 'stiff'"), "material: young must be a number"),
    "config: missing key": (("t_end = 0.004\n", ""), "run: missing key 't_end'"),
    "config: bad value": (("poisson = 0.48", "poisson = 0.7"), "material: Poisson's ratio must lie in"),
    "config: unknown end": (('end = "tail"', 'end = "middle"'), "unknown face set 'middle'"),
    "config: unknown integrator": (('integrator = "hht"', 'integrator = "bogus"'), "unknown integrator 'bogus'"),
    "config: bad program parameter": (("moment = 1e-3", "moment = { type = 'sine', amplitude = 1e-3, period = 0 }"),
                                      "loads[0].moment"),
    "config: section_torque off the mesh": (('type = "end_torque"\nend = "tail"', 'type = "section_torque"\nz = 0.03'),
                                            "no cross-section of the mesh at Z"),
    "config: nodal_force on an unknown set": (('type = "end_torque"\nend = "tail"\nmoment = 1e-3',
                                               'type = "nodal_force"\nnodes = "nose"\nforce = [0, 0, 1e-3]'),
                                              "unknown node set 'nose'"),
    "config: vtk not a flag": (("vtk = false", "vtk = 'no'"), "output: vtk must be true or false"),
    "config: gif not a flag": (("gif = false", "gif = 0"), "output: gif must be true or false"),
    "config: not TOML": (("[body]", "[body"), "not valid TOML"),
}


@pytest.mark.parametrize("row", sorted(BAD_CONFIGS))
def test_bad_configuration_is_one_line_and_exit_code_2(row, tmp_path, capsys):
    (old, new), fragment = BAD_CONFIGS[row]
    assert old in SMALL
    config = tmp_path / "case.toml"
    config.write_text(SMALL.replace(old, new, 1))
    assert cli.main(["run", str(config), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("elastoslide: error: ") and fragment in err[0], err


def test_plot_of_a_missing_directory_is_exit_code_2(tmp_path, capsys):
    assert cli.main(["plot", str(tmp_path / "nowhere")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no such configuration file" in err[0]


def test_unreadable_and_foreign_files_are_named(tmp_path):
    text = tmp_path / "notes.h5"
    text.write_text("not HDF5")
    with pytest.raises(ValueError, match="cannot be read as an HDF5 results file"):
        es.Results.load(text)
    with h5py.File(tmp_path / "other.h5", "w") as f:
        f["x"] = [1, 2]
    with pytest.raises(ValueError, match="not an elastoslide results file"):
        es.Results.load(tmp_path / "other.h5")
    with pytest.raises(ValueError, match="no checkpoint"):
        es.Simulation(BODY, SVK).run(t_end=1e-3, resume=tmp_path / "other.h5")
    with pytest.raises(ValueError, match="cannot be read"):
        es.Simulation(BODY, SVK).run(t_end=1e-3, resume=text)


# Faults during the run.
def torqued(moment, **options):
    return es.Simulation(BODY, SVK, es.RoughPlane(), loads=[es.EndTorque("tail", moment)], **options)


def newton_cuts(message: str) -> tuple:
    """(cuts, first attempt [s], last cause) from a SolverError's message."""
    found = re.search(r"the step was cut (\d+) times from (\S+) s to below dt_min = \S+ s; last cause: (.*)$", message)
    assert found, message
    return int(found[1]), float(found[2]), found[3]


def test_newton_divergence_is_a_solver_error_keeping_the_results(tmp_path):
    # One Newton iteration allowed, to a residual of 1e-14 of the force scale: no step
    # converges, and the step control halves the step from its first attempt (the error
    # estimate's, 9e-5 s) down to dt_min on Newton's failures. (A step error
    # `tolerance=1e-14` would instead start the steps at dt_min: one cut, no halving.)
    with pytest.raises(es.SolverError) as info:
        torqued(5e-3).run(t_end=0.01, dt=1e-3, max_iterations=1, newton_tolerance=1e-14, dt_min=0.5e-6,
                          out=tmp_path / "run.h5")
    error = info.value
    assert error.time == 0.0 and len(error.residuals) >= 1
    cuts, first, cause = newton_cuts(str(error))
    assert cause == "no convergence in 1 iterations" and first > 100 * 0.5e-6 and cuts >= 5
    assert error.results.state == "failed" and error.results.time.tolist() == [0.0]
    back = es.Results.load(tmp_path / "run.h5")
    assert back.state == "failed" and back.message == str(error) and back.time.tolist() == [0.0]


def test_inverted_elements_stop_the_run_with_a_solver_error(tmp_path):
    # A torque 1000 times the paper's on a soft body: every step size inverts an element
    # until the step falls below dt_min; outputs before the failure are kept.
    soft = es.NeoHookean(young=1e5, poisson=0.3, density=1.7e3)
    ramp = es.programs.PiecewiseLinear([0.0, 0.002, 0.003], [0.0, 0.0, 2.0])
    sim = es.Simulation(BODY, soft, es.RoughPlane(), loads=[es.EndTorque("tail", ramp)])
    with pytest.raises(es.SolverError) as info:
        sim.run(t_end=0.004, dt=1e-3, output_interval=1e-3, out=tmp_path / "run.h5")
    assert 0.002 <= info.value.time < 0.004
    kept = info.value.results
    assert kept.state == "failed" and kept.time[-1] >= 0.002 - 1e-12
    assert es.Results.load(tmp_path / "run.h5").time.tolist() == kept.time.tolist()


def test_a_run_that_stalls_on_the_tipping_floor_stops_within_seconds_keeping_the_results():
    # The anisotropic snake preset on unilateral contact (the bench's W9: mu_lat = 2 > B/(2H)
    # tips the sections onto their edges): from about t = 0.02 s Newton fails on a third of
    # the step attempts while the accepted steps use a ten-thousandth of their error
    # allowance. The run stops as stalled (time/stall_watch.hpp) near t = 0.026 s instead of
    # crawling at 1e-6 s steps (it took 300 s for 0.08 s), naming the rule's counts.
    from elastoslide.cli import PRESETS
    from elastoslide.config import load_config

    cfg = load_config(PRESETS / "snake_anisotropic.toml")
    floor = es.RoughPlane(forward=1.0, backward=1.5, lateral=2.0, contact="unilateral")
    body = es.Beam(length=0.1, width=0.005, height=0.005, divisions=(40, 2, 2))
    with pytest.raises(es.SolverError, match=r"the run stalls at t = \S+ s: \d+ of the last 100 step attempts "
                                             r"failed to converge") as info:
        es.Simulation(body, cfg.material, floor, cfg.loads).run(t_end=0.1, output_interval=0.01)
    assert 0.01 < info.value.time < 0.05
    kept = info.value.results
    assert kept.state == "failed" and kept.time[-1] >= 0.01


@pytest.mark.parametrize("callable_, fragment", [
    (lambda t: 1 / 0 if t > 0.0025 else 0.0, "the program callable raised"),
    (lambda t: NAN if t > 0.0025 else 0.0, "the program callable returned nan"),
    (lambda t: "much" if t > 0.0025 else 0.0, "must return a number"),
])
def test_a_failing_load_callable_is_a_value_error_keeping_the_results(callable_, fragment, tmp_path):
    with pytest.raises(ValueError) as info:
        torqued(callable_).run(t_end=0.005, dt=1e-3, output_interval=1e-3, out=tmp_path / "run.h5")
    assert fragment in str(info.value)
    kept = info.value.results
    assert kept.state == "failed" and kept.time[-1] == pytest.approx(0.002)
    back = es.Results.load(tmp_path / "run.h5")
    assert back.state == "failed" and fragment in back.message and back.time[-1] == pytest.approx(0.002)


def test_ctrl_c_keeps_the_results_and_stops_a_loop_of_runs(tmp_path):
    # Ctrl-C during the step after t = 2.5 ms, landing inside the load's callable as
    # Python's SIGINT handler raises it (raised directly: a process started with SIGINT
    # ignored, a background job of a shell script, has no such handler): run() keeps every
    # output so far, in err.results and in the file (both "interrupted"), and raises the
    # KeyboardInterrupt again, so that a loop over runs stops at the first.
    def moment(t):
        if t > 0.0025:
            raise KeyboardInterrupt
        return 1e-3

    started = []
    with pytest.raises(KeyboardInterrupt) as info:
        for k in range(3):
            started.append(k)
            torqued(moment).run(t_end=0.005, dt=1e-3, output_interval=1e-3, out=tmp_path / f"run_{k}.h5")
    assert started == [0]
    res = info.value.results
    assert res.state == "interrupted" and res.interrupted and res.time[-1] == pytest.approx(0.002)
    back = es.Results.load(tmp_path / "run_0.h5")
    assert back.state == "interrupted" and back.time.tolist() == res.time.tolist()


INTERRUPT_AT = [None]  # the time after which `sigint_moment` sends SIGINT to its process (None: never)


def sigint_moment(t):
    if INTERRUPT_AT[0] is not None and t > INTERRUPT_AT[0]:
        INTERRUPT_AT[0] = None
        os.kill(os.getpid(), signal.SIGINT)  # Ctrl-C, delivered by the kernel mid-step
    return 3e-3 * math.sin(2 * math.pi * t / 0.05)


def test_sigint_during_a_run_with_interpolated_outputs_resumes_to_the_uninterrupted_result(tmp_path,
                                                                                           sigint_raises):
    # A real SIGINT in the step after t = 25.1 ms, with outputs every 0.5 ms and the steps
    # of the error control (~0.9 ms) covering them (interpolated): the run stops after the
    # output in progress with KeyboardInterrupt and the results up to there, the last output
    # inside a step; the file resumes from there to the uninterrupted run's outputs and end
    # state (1e-10 relative).
    def sim():
        return es.Simulation(BODY, SVK, es.RoughPlane(), loads=[es.EndTorque("tail", sigint_moment)],
                             integrator="hht", alpha=-0.3)

    run = dict(t_end=0.04, output_interval=0.5e-3)
    INTERRUPT_AT[0] = 0.0251
    with pytest.raises(KeyboardInterrupt) as info:
        sim().run(**run, out=tmp_path / "interrupted.h5")
    assert INTERRUPT_AT[0] is None  # it was the SIGINT
    kept = info.value.results
    full = sim().run(**run)
    assert kept.state == "interrupted" and 0.0245 <= kept.time[-1] <= 0.026
    assert np.abs(full.step_time - kept.time[-1]).min() > 1e-5  # the last output is inside a step
    resumed = sim().run(**run, resume=tmp_path / "interrupted.h5")
    assert resumed.state == "complete" and resumed.time[0] == kept.time[-1]
    assert_resumed_as_uninterrupted(resumed, full)


def assert_resumed_as_uninterrupted(resumed, full):
    """Every output of `resumed` equals the uninterrupted run's at its time (1e-10 relative)."""
    at = np.searchsorted(full.time, resumed.time - 1e-12)
    np.testing.assert_allclose(full.time[at], resumed.time, rtol=0, atol=1e-12)
    for name in ("displacements", "velocities"):
        reference = getattr(full, name)[at]
        assert np.abs(getattr(resumed, name) - reference).max() < 1e-10 * np.abs(reference).max(), name


KILLED_RUN = textwrap.dedent("""
    import math, os, signal, sys
    import elastoslide as es

    mode, path, out = sys.argv[1], sys.argv[2], sys.argv[3]
    dt, output_interval = (None if sys.argv[4] == "none" else float(sys.argv[4])), float(sys.argv[5])

    def moment(t):
        if mode == "killed" and t > 0.0251:
            os.kill(os.getpid(), signal.SIGKILL)  # kill -9 in the middle of a step
        return 3e-3 * math.sin(2 * math.pi * t / 0.05)

    body = es.Beam(length=0.1, width=0.005, height=0.005, divisions=(10, 1, 1))
    sim = es.Simulation(body, es.StVenantKirchhoff(young=1.7e8, poisson=0.48, density=1.7e3), es.RoughPlane(),
                        loads=[es.EndTorque("tail", moment)], integrator="hht", alpha=-0.3)
    sim.run(t_end=0.04, dt=dt, output_interval=output_interval, out=out, resume=path if mode == "resume" else None)
    """)


def killed_run(tmp_path, dt, output_interval):
    """A runner of KILLED_RUN in a subprocess: (mode, out file, resume file) -> CompletedProcess."""
    script = tmp_path / "run.py"
    script.write_text(KILLED_RUN)

    def run(mode, out, resume="-"):
        return subprocess.run([sys.executable, str(script), mode, str(resume), str(tmp_path / out), str(dt).lower(),
                               str(output_interval)], capture_output=True, text=True, timeout=120)

    return run


def test_kill_9_leaves_a_running_file_that_resumes_to_the_uninterrupted_result(tmp_path):
    # Outputs every 5 ms, steps of at most 1 ms: the outputs are step ends (landed on).
    run = killed_run(tmp_path, 1e-3, 0.005)

    killed = run("killed", "killed.h5")
    assert killed.returncode == -signal.SIGKILL, killed.stderr
    left = es.Results.load(tmp_path / "killed.h5")
    assert left.state == "running" and left.interrupted
    assert left.time[-1] == pytest.approx(0.025) and len(left.step_dt) == 0  # steps are written at the end
    assert run("resume", "resumed.h5", tmp_path / "killed.h5").returncode == 0
    assert run("full", "full.h5").returncode == 0
    resumed, full = es.Results.load(tmp_path / "resumed.h5"), es.Results.load(tmp_path / "full.h5")
    assert resumed.state == full.state == "complete" and resumed.time[0] == pytest.approx(0.025)
    for name in ("displacements", "velocities"):
        end, reference = getattr(resumed, name)[-1], getattr(full, name)[-1]
        assert np.abs(end - reference).max() < 1e-10 * np.abs(reference).max(), name


def test_kill_9_after_an_interpolated_output_resumes_to_the_uninterrupted_result(tmp_path):
    # Outputs every 0.5 ms, no step cap: the error control's steps (~0.9 ms) cover the
    # outputs, which are interpolated; the kill in the step after 25.1 ms leaves the last
    # output inside a step (its checkpoint is the state of the step that covered it), and
    # the resumed run reaches every later output of the uninterrupted run (1e-10 relative).
    run = killed_run(tmp_path, None, 0.5e-3)
    killed = run("killed", "killed.h5")
    assert killed.returncode == -signal.SIGKILL, killed.stderr
    left = es.Results.load(tmp_path / "killed.h5")
    assert left.state == "running" and 0.02 < left.time[-1] < 0.0251
    assert run("resume", "resumed.h5", tmp_path / "killed.h5").returncode == 0
    assert run("full", "full.h5").returncode == 0
    resumed, full = es.Results.load(tmp_path / "resumed.h5"), es.Results.load(tmp_path / "full.h5")
    assert len(full.time) == 81 and len(full.step_time) < 60  # outputs denser than the steps
    assert np.abs(full.step_time - left.time[-1]).min() > 1e-5  # the last output kept lies inside a step
    assert resumed.state == full.state == "complete" and resumed.time[0] == left.time[-1]
    assert_resumed_as_uninterrupted(resumed, full)


def test_plot_says_a_run_never_finished(tmp_path, capsys):
    directory = tmp_path / "case"
    directory.mkdir()
    (directory / "config.toml").write_text(SMALL)
    res = torqued(1e-3).run(t_end=0.004, dt=1e-3, output_interval=1e-3)
    writer = es.output.results.ResultsWriter(directory / "results.h5", BODY.nodes, BODY.elements, res.contact_nodes)
    for k in range(3):  # three outputs, then the process "dies": the file is never closed
        writer.append({key: value[k] for key, value in snapshot_arrays(res).items()})
    writer.file.flush()
    writer.file.close()
    assert cli.main(["plot", str(directory)]) == 0
    err = capsys.readouterr().err
    assert "the run never finished (state 'running'" in err and "outputs up to t = 0.002 s" in err
    assert (directory / "com.png").exists()


def snapshot_arrays(res):
    arrays = {"displacement": res.displacements, "velocity": res.velocities, "com": res.com,
              "com_velocity": res.com_velocity, "angular_momentum": res.angular_momentum, "rotation": res.rotation,
              "sliding_velocity": res.sliding_velocity, "friction_traction": res.friction_traction,
              "normal_force": res.normal_force, "normal_pressure": res.normal_pressure, "gap": res.gap,
              "contact_state": res.contact_state, "time": res.time}
    arrays.update(res.energy)
    return arrays


def test_unwritable_output_directory_fails_before_the_run(tmp_path):
    with pytest.raises(OSError):
        torqued(1e-3).run(t_end=0.002, dt=1e-3, out=tmp_path / "missing" / "run.h5")


def test_a_full_disk_is_an_os_error_keeping_the_results(tmp_path, monkeypatch):
    # The disk fills up after three outputs: the run stops with an OSError naming the
    # file, its results so far in memory, and the file closed as "failed" with them.
    free = iter([10**12] * 3 + [0] * 100)
    real = es.output.results.shutil.disk_usage
    monkeypatch.setattr(es.output.results.shutil, "disk_usage", lambda path: real(path)._replace(free=next(free)))
    with pytest.raises(OSError, match="the disk is full") as info:
        torqued(1e-3).run(t_end=0.005, dt=1e-3, output_interval=1e-3, out=tmp_path / "run.h5")
    kept = info.value.results
    assert kept.state == "failed" and kept.time[-1] == pytest.approx(0.003)
    back = es.Results.load(tmp_path / "run.h5")
    assert back.state == "failed" and "the disk is full" in back.message
    assert back.time.tolist() == kept.time[:3].tolist()


# Mismatched resume: the checkpoint of a run to 4 ms, resumed by a simulation that
# differs in one part of its specification.
def base(**changes):
    parts = dict(body=BODY, material=SVK, floor=es.RoughPlane(mu=1.0),
                 loads=[es.EndTorque("tail", es.programs.Sine(1e-3, 0.02))], integrator="hht", alpha=-0.3)
    parts.update(changes)
    return es.Simulation(**parts)


@pytest.fixture(scope="module")
def checkpoint(tmp_path_factory):
    path = tmp_path_factory.mktemp("resume") / "run.h5"
    base().run(t_end=0.004, dt=1e-3, output_interval=2e-3, out=path)
    return path


MISMATCHES = {
    "model: mesh": (dict(body=es.Beam(length=0.1, width=0.005, height=0.005, divisions=(10, 1, 2))),
                    "the model differs (elements: "),
    "model: element": (dict(element="plain"), "the model differs (element: 'stabilized' in the checkpoint, 'plain'"),
    "material: law": (dict(material=es.NeoHookean(young=1.7e8, poisson=0.48, density=1.7e3)),
                      "the material differs (law: 'StVenantKirchhoff' in the checkpoint, 'NeoHookean' now)"),
    "material: constant": (dict(material=es.StVenantKirchhoff(young=1.7e8, poisson=0.3, density=1.7e3)),
                           "the material differs (poisson: 0.48 in the checkpoint, 0.3 now)"),
    "loads: program": (dict(loads=[es.EndTorque("tail", es.programs.Sine(1e-3, 0.021))]),
                       "the loads differ (loads[0].moment: 'program"),
    "loads: section": (dict(loads=[es.EndTorque("head", es.programs.Sine(1e-3, 0.02))]),
                       "loads[0].end: 'tail' in the checkpoint, 'head' now"),
    "loads: gravity": (dict(gravity=9.0), "gravity: 9.81 in the checkpoint, 9.0 now"),
    "floor: friction": (dict(floor=es.RoughPlane(mu=0.5)), "the floor differs (mu: 1.0 in the checkpoint, 0.5 now)"),
    "floor: none": (dict(floor=None), "the floor differs"),
    "integrator: scheme": (dict(integrator="trapezoidal"),
                           "the integrator differs (alpha: -0.3 in the checkpoint, None now; "
                           "integrator: 'hht' in the checkpoint, 'trapezoidal' now)"),
    "integrator: alpha": (dict(alpha=-0.1), "alpha: -0.3 in the checkpoint, -0.1 now"),
}


@pytest.mark.parametrize("row", sorted(MISMATCHES))
def test_resume_refuses_a_checkpoint_of_another_specification(row, checkpoint):
    changes, fragment = MISMATCHES[row]
    with pytest.raises(es.CheckpointMismatch) as info:
        base(**changes).run(t_end=0.006, dt=1e-3, output_interval=2e-3, resume=checkpoint)
    assert fragment in str(info.value) and str(checkpoint) in str(info.value)


def test_resume_refuses_a_t_end_not_after_the_checkpoint(checkpoint):
    for t_end in (0.004, 0.003, 0.004 + 5e-13):
        with pytest.raises(es.NothingToResume, match="is not after the checkpoint .* at t = 0.004 s: nothing to resume"):
            base().run(t_end=t_end, dt=1e-3, output_interval=2e-3, resume=checkpoint)
    assert base().run(t_end=0.006, dt=1e-3, output_interval=2e-3, resume=checkpoint).time[-1] == pytest.approx(0.006)


def test_resume_to_the_checkpoints_time_is_refused_at_late_times_too(tmp_path):
    # One rule at every time: a t_end within the core's landing tolerance, 1e-12 max(1, t),
    # of the checkpoint's time is that time, and refused. At t = 10.02 s a t_end 5e-12 s
    # later was accepted before, as a no-op returning 2 outputs without a step (the resume
    # compared with 1e-12 s, the core lands within 1e-11 s there).
    def sim():
        return es.Simulation(BODY, SVK, es.RoughPlane())  # at rest on the floor: a few long steps

    sim().run(t_end=10.02, output_interval=0.5, out=tmp_path / "run.h5")
    for t_end in (10.02, 10.02 + 5e-12, 10.0):
        with pytest.raises(es.NothingToResume, match=r"at t = 10.02 s: nothing to resume"):
            sim().run(t_end=t_end, output_interval=0.5, resume=tmp_path / "run.h5")
    later = sim().run(t_end=10.03, output_interval=0.5, resume=tmp_path / "run.h5")
    assert later.time.tolist() == pytest.approx([10.02, 10.03], abs=1e-12) and len(later.step_dt) >= 1


CLI_IN_A_TERMINAL = textwrap.dedent("""
    import signal, sys
    # SIGINT raises KeyboardInterrupt, as in a terminal (a background job of a shell script
    # starts with SIGINT ignored, and Python then installs no handler).
    signal.signal(signal.SIGINT, signal.default_int_handler)
    from elastoslide.cli import main
    sys.exit(main(sys.argv[1:]))
    """)


def test_cli_ctrl_c_is_exit_code_130_with_the_results_kept_and_plotted(tmp_path):
    # `elastoslide run` of a long case, Ctrl-C (SIGINT) once it writes outputs: exit code
    # 130, one line, and the run directory holds the outputs so far ("interrupted"),
    # their figures and the summary.
    # Outputs every 0.1 s (50 steps each). run() takes the SIGINT after the output in
    # progress: a KeyboardInterrupt raised wherever the signal lands would be lost in a
    # weakref callback of h5py's while an output is written (seen: the run went on to its
    # end and exited with 0).
    config = tmp_path / "case.toml"
    config.write_text(SMALL.replace("t_end = 0.004", "t_end = 20.0").replace("output_interval = 2e-3",
                                                                             "output_interval = 0.1"))
    script = tmp_path / "cli.py"
    script.write_text(CLI_IN_A_TERMINAL)
    out = tmp_path / "out"
    process = subprocess.Popen([sys.executable, str(script), "run", str(config), "--out", str(out), "--quiet"],
                               stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 60
        while not (out / "results.h5").exists() and process.poll() is None and time.monotonic() < deadline:
            time.sleep(0.05)
        time.sleep(1.0)  # outputs are being written
        assert process.poll() is None, process.stderr.read()
        process.send_signal(signal.SIGINT)
        _, err = process.communicate(timeout=120)
    finally:
        process.kill()
    assert process.returncode == 130, err
    last = err.strip().splitlines()[-1]
    assert last.startswith("elastoslide: interrupted (Ctrl-C): results up to t = "), err
    kept = es.Results.load(out / "results.h5")
    assert kept.state == "interrupted" and 0.1 <= kept.time[-1] < 20.0
    assert f"up to t = {kept.time[-1]:g} s are kept" in last
    assert json.loads((out / "summary.json").read_text())["state"] == "interrupted"
    assert (out / "com.png").exists()


def test_cli_solver_failure_is_exit_code_1_with_the_results_kept_and_plotted(tmp_path, capsys):
    # The inverted-element run above as a configuration: exit code 1, one line, and the
    # run directory holds the outputs up to the failure, their figures and the summary.
    failing = SMALL.replace("young = 1.7e8\npoisson = 0.48", "model = 'neo_hookean'\nyoung = 1e5\npoisson = 0.3")
    failing = failing.replace("moment = 1e-3", "moment = { type = 'piecewise_linear', times = [0, 0.002, 0.003], "
                                               "values = [0, 0, 2.0] }")
    failing = failing.replace("output_interval = 2e-3", "output_interval = 1e-3").replace('"hht"', '"trapezoidal"')
    config = tmp_path / "failing.toml"
    config.write_text(failing)
    assert cli.main(["run", str(config), "--out", str(tmp_path / "out"), "--quiet"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and err[1].startswith("elastoslide: the solver failed: ") and "are kept" in err[1]
    kept = es.Results.load(tmp_path / "out" / "results.h5")
    assert kept.state == "failed" and kept.time[-1] >= 0.002 - 1e-12
    assert (tmp_path / "out" / "com.png").stat().st_size > 0
    assert json.loads((tmp_path / "out" / "summary.json").read_text())["state"] == "failed"


def test_cli_without_vtk_and_gif_writes_neither(tmp_path):
    config = tmp_path / "small.toml"
    config.write_text(SMALL)
    assert cli.main(["run", str(config), "--out", str(tmp_path / "out"), "--quiet"]) == 0
    out = tmp_path / "out"
    assert not (out / "vtk").exists() and not (out / "top_view.gif").exists()
    assert (out / "com.png").exists() and es.Results.load(out / "results.h5").state == "complete"
