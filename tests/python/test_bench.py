"""The benchmark binary runs in its quick mode and prints one well-formed JSON report.

Only the report's structure and sanity are checked (keys present, numbers finite and
positive where they must be); benchmarks are not timed tests, so no speed is asserted.
"""

import json
import math
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import elastoslide as es

BENCH = Path(__file__).resolve().parents[2] / "build/python/elastoslide_bench"


@pytest.fixture(scope="module")
def report():
    if not BENCH.is_file():
        pytest.skip(f"{BENCH} is not built (run `make install` first)")
    # Without the thread settings in its environment (importing elastoslide sets them),
    # so that the report shows the bench's own.
    env = {k: v for k, v in os.environ.items() if k not in ("OMP_WAIT_POLICY", "OPENBLAS_THREAD_TIMEOUT")}
    done = subprocess.run([str(BENCH), "--quick"], capture_output=True, text=True, timeout=600, env=env)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


def positive(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) and x > 0


def test_sections_present(report):
    for key in ("machine", "kernel", "assembly", "cholmod", "B1", "scaling", "control"):
        assert key in report, key
    assert report["quick"] is True
    # Quick mode skips the long runs.
    for key in ("B1_dt_check", "B1_80x4x4", "B1_160x8x8"):
        assert key not in report, key


def test_machine(report):
    m = report["machine"]
    assert m["nproc"] >= 1
    assert m["compiler"] and m["date"]
    # The bench sets idle threads that do not spin before its libraries load.
    assert m["OMP_WAIT_POLICY"] == "passive" and m["OPENBLAS_THREAD_TIMEOUT"] == "20"


def test_kernel(report):
    k = report["kernel"]
    assert positive(k["dense_gemm_gflops"])
    cases = {(c["element"], c["material"]): c for c in k["cases"]}
    assert set(cases) == {(e, m) for e in ("plain", "stabilized") for m in ("st_venant_kirchhoff", "neo_hookean")}
    for (element, _), c in cases.items():
        for key in ("elements_per_s", "gauss_points_per_s", "gflops", "seconds", "flops_per_element"):
            assert positive(c[key]), (element, key, c[key])
        assert c["points_per_element"] == (8 if element == "plain" else 10)
        assert c["gauss_points_per_s"] == pytest.approx(c["points_per_element"] * c["elements_per_s"])
        assert math.isfinite(c["checksum"])


def test_the_report_names_the_kernels_that_ran(report):
    info = es.build_info()
    assert report["machine"]["isa_baseline"] == info["isa_baseline"]
    assert report["machine"]["kernel_isas"] == ", ".join(info["kernel_isas"])
    assert report["kernel"]["kernel_isa"] == report["machine"]["kernel_isa"] == info["kernel_isa"]
    env = dict(os.environ, ELASTOSLIDE_ISA="baseline")
    forced = subprocess.run([str(BENCH), "--quick", "--only", "kernel"], capture_output=True, text=True, timeout=600,
                            env=env)
    assert forced.returncode == 0, forced.stderr
    assert json.loads(forced.stdout)["kernel"]["kernel_isa"] == info["kernel_isas"][0]


def test_assembly_and_cholmod(report):
    assembly, cholmod = report["assembly"]["cases"], report["cholmod"]["cases"]
    assert [a["mesh"] for a in assembly] == ["10x1x1", "20x2x2"]
    assert [c["mesh"] for c in cholmod] == ["10x1x1", "20x2x2"]
    for a in assembly:
        assert a["dofs"] > 0 and a["nonzeros"] > 0 and a["elements"] > 0
        assert [t["threads"] for t in a["timings"]] == [1, 2]
        assert all(positive(t["seconds"]) for t in a["timings"])
        assert all(positive(t["residual_seconds"]) for t in a["timings"])
        # At least the tangent's own storage (a double and an index a nonzero).
        assert positive(a["peak_rss_mib"]) and a["peak_rss_mib"] > a["nonzeros"] * 12 / 2**20
    for c in cholmod:
        assert c["dofs"] > 0 and c["factor_nonzeros"] > 0
        for key in ("analyze_seconds", "factorize_seconds", "solve_seconds"):
            assert positive(c[key]), key
        assert c["solve_relative_residual"] < 1e-6
        # The band's flops are those of the DOF order filled in, one of CHOLMOD's
        # orderings: never fewer than CHOLMOD's best. "auto" takes the band within 1.5×.
        assert positive(c["band_factorize_seconds"]) and c["band_solve_relative_residual"] < 1e-6
        assert c["flops"] <= c["band_flops"]
        assert c["automatic_choice"] == ("band" if c["band_flops"] <= 1.5 * c["flops"] else "cholmod")
    assert cholmod[1]["automatic_choice"] == "band"  # 20x2x2: 0.90 against 0.71 MFLOP


def test_b1_run(report):
    b1 = report["B1"]
    assert b1["mesh"] == "40x2x2" and b1["dofs"] > 0
    assert positive(b1["wall_seconds"])
    assert b1["steps"] >= 1 and b1["newton_iterations"] >= 1
    assert len(b1["com_final"]) == 3 and all(math.isfinite(x) for x in b1["com_final"])
    assert b1["notes"]
    split = b1["time_split"]
    for key in ("assembly_seconds", "factorization_seconds", "solve_seconds", "advance_seconds"):
        assert positive(split[key]), key
    assert math.isfinite(split["other_seconds"])
    assert split["tangent_evaluations"] >= 1 and split["factorizations"] >= 1
    assert split["solves"] == b1["newton_iterations"]


def test_scaling(report):
    scaling = report["scaling"]
    cases = scaling["cases"]
    assert [c["mesh"] for c in cases] == ["10x1x1", "20x1x1"]
    assert cases[0]["dofs"] < cases[1]["dofs"]
    assert scaling["trials"] == 1  # 5 in a full run
    for c in cases:
        assert c["steps"] >= 1 and positive(c["seconds_per_step"])
        assert c["timed_from"] > 0 and c["t_end"] > c["timed_from"]
        # The reported trial is the median of the trials listed.
        trials = sorted(c["seconds_per_step_trials"])
        assert len(trials) == scaling["trials"] and c["seconds_per_step"] == trials[len(trials) // 2]
    assert math.isfinite(scaling["exponent"])


def test_workloads(report):
    cases = {c["name"]: c for c in report["workloads"]["cases"]}
    assert set(cases) == {f"W{k}" for k in range(1, 11)}
    for name, c in cases.items():
        assert c["completed"] and c["reference_completed"], name
        for key in ("wall_seconds", "steps", "newton_iterations", "factorizations", "min_step", "max_step"):
            assert positive(c[key]), (name, key, c[key])
        assert c["max_step"] >= c["min_step"]
        assert 0 < c["initialize_seconds"] < c["wall_seconds"]
        assert c["seconds_per_step"] * c["steps"] == pytest.approx(c["wall_seconds"] - c["initialize_seconds"])


def test_workloads_mirror_the_presets(report):
    # W3, W4, W7, W8 and W10 are the presets as shipped: the bench's parameters are the files'.
    from elastoslide.config import load_config

    examples = Path(__file__).resolve().parents[2] / "examples"
    cases = {c["name"]: c for c in report["workloads"]["cases"]}
    program_i = load_config(examples / "paper_program_I.toml")
    tail, head = (load.program for load in program_i.loads)
    w3 = cases["W3"]
    assert program_i.material.young == w3["young"] and program_i.run["t_end"] == w3["t_end_preset"]
    for t in np.linspace(0, 0.8, 161):  # the programs agree with the bench's trapezoids
        assert tail(t) == pytest.approx(trapezoid(t, w3, 0.0, w3["tail_amplitude"]), abs=1e-15)
        assert head(t) == pytest.approx(trapezoid(t, w3, w3["head_start"], w3["head_amplitude"]), abs=1e-15)
    gait = load_config(examples / "serpenoid_gait.toml")
    w4 = cases["W4"]
    assert gait.material.young == w4["young"] and gait.run["t_end"] == w4["t_end_preset"]
    wave = gait.source["loads"][0]["moment"]
    assert (wave["amplitude"], wave["period"], wave["wavelength"]) == (w4["amplitude"], w4["period"], w4["wavelength"])
    snake = load_config(examples / "snake_anisotropic.toml")
    w7 = cases["W7"]
    assert snake.material.young == w7["young"] and snake.run["t_end"] == w7["t_end_preset"]
    wave = snake.source["loads"][0]["moment"]
    assert (wave["amplitude"], wave["period"], wave["wavelength"]) == (w7["amplitude"], w7["period"], w7["wavelength"])
    floor = snake.source["floor"]
    assert (floor["forward"], floor["backward"], floor["lateral"]) == (w7["forward"], w7["backward"], w7["lateral"])
    lifting = load_config(examples / "snake_lifting.toml")
    w8 = cases["W8"]
    assert lifting.material.young == w8["young"] and lifting.run["t_end"] == w8["t_end_preset"]
    wave, lift = (load["moment"] for load in lifting.source["loads"])
    assert (wave["amplitude"], wave["period"], wave["wavelength"]) == (w8["amplitude"], w8["period"], w8["wavelength"])
    assert (lift["amplitude"], lift["period"], lift["wavelength"]) == (w8["lift_amplitude"], w8["period"], w8["wavelength"])
    floor = lifting.source["floor"]
    assert (floor["forward"], floor["backward"], floor["lateral"]) == (w8["forward"], w8["backward"], w8["lateral"])
    assert floor["contact"] == "unilateral"
    pegs = load_config(examples / "peg_array.toml")
    w10 = cases["W10"]
    assert pegs.material.young == w10["young"] and pegs.run["t_end"] == w10["t_end_preset"]
    (wave,) = (load["moment"] for load in pegs.source["loads"])
    assert (wave["amplitude"], wave["period"], wave["wavelength"]) == (w10["amplitude"], w10["period"],
                                                                       w10["wavelength"])
    assert pegs.source["floor"]["mu"] == w10["mu"] and len(pegs.obstacles) == w10["pegs"]
    gates = sorted((side * w10["peg_x"], w10["first_gate"] + k * w10["gate_spacing"]) for k in range(10)
                   for side in (1, -1))
    assert np.allclose(sorted((peg.x, peg.z) for peg in pegs.obstacles), gates, rtol=0, atol=1e-15)
    assert all(peg.radius == w10["peg_radius"] and peg.mu == 0 for peg in pegs.obstacles)
    for preset in (program_i, gait, snake, lifting, pegs):  # the defaults, as the bench runs them
        assert set(preset.run) >= {"tolerance", "dt"} and preset.run["dt"] is None
        assert preset.run["tolerance"] == es.model.simulation.DEFAULTS.tolerance
        assert preset.simulation["integrator"] == es.model.simulation.DEFAULTS.integrator


def trapezoid(t, w, start, amplitude):
    rise, hold, fall = w["rise"], w["hold"], w["fall"]
    s = t - start
    if s <= 0 or s >= rise + hold + fall:
        return 0.0
    if s < rise:
        return amplitude * s / rise
    if s <= rise + hold:
        return amplitude
    return amplitude * (rise + hold + fall - s) / fall


def test_control(report):
    cases = report["control"]["cases"]
    assert [c["floor"].split(":")[0] for c in cases] == ["paper", "snake"]
    for c in cases:
        assert c["parameters"] == 16 and c["t_end"] == 0.05
        for key in ("steps", "forward_seconds", "gradient_seconds", "gradient_over_forward", "gradient_norm"):
            assert positive(c[key]), (key, c[key])


@pytest.mark.slow
def test_the_workloads_hold_one_percent_of_their_references():
    # The workloads as users run them (full length, the public defaults) against their
    # reference runs at 1/100 of the step tolerance: the CoM and rotation histories within
    # 1 % of the reference's largest excursion (the bench's within_1_percent). Two are the
    # documented misses, held to the bound they reach: W3's CoM (1.5-1.6 %: events of many
    # points stopping together, first order in the step; its rotation, the motion the
    # program makes, holds 1 %) at 2 %, and the sidewinding W8's rotation (3.9 %, the same
    # with the friction's normal forces converged to 1e-4: the step control's error; its CoM
    # holds 1 %) at 5 %. The peg array W10, whose history hangs on round-off, is held to its
    # mean speed over the preset's 1.5 s (over 0.25-0.6 s alone the history's jitter moves it
    # by 1.3 %, over 0.25-1 s by 0.5 %: the spread of runs with the pegs moved at round-off). W6 (160x8x8) and W9 (the tipping floor, which does not complete in useful time)
    # are left to the bench.
    if not BENCH.is_file():
        pytest.skip(f"{BENCH} is not built (run `make install` first)")
    done = subprocess.run([str(BENCH), "--only", "workloads", "--workloads", "W1,W2,W3,W4,W5,W7,W8,W10"],
                          capture_output=True, text=True, timeout=2400)
    assert done.returncode == 0, done.stderr
    cases = {c["name"]: c for c in json.loads(done.stdout)["workloads"]["cases"]}
    for name, c in cases.items():
        assert c["completed"] and c["reference_completed"], name
        if name == "W3":
            assert c["rotation_error"] <= 0.01 and c["com_error"] <= 0.02, c
        elif name == "W8":
            assert c["com_error"] <= 0.01 and c["rotation_error"] <= 0.05, c
        elif name == "W10":
            assert c["mean_speed_error"] <= 0.01 and c["within_1_percent"], c
        else:
            assert c["within_1_percent"], c
