"""Versions and builds: one version (CMakeLists.txt's project version) for the package
metadata, ``es.__version__``, ``elastoslide --version``, results files and summaries,
which also carry the core's build (compiler, build type, instruction sets)."""

import json
import re
import subprocess
import sys
from importlib.metadata import version
from pathlib import Path

import h5py

import elastoslide as es
from elastoslide.output.summary import run_summary

ROOT = Path(__file__).resolve().parents[2]


def cmake_project_version():
    text = (ROOT / "CMakeLists.txt").read_text()
    return re.search(r"project\(elastoslide VERSION ([0-9.]+)", text).group(1)


def test_one_version_everywhere():
    assert es.__version__ == cmake_project_version() == version("elastoslide")


def test_build_info_names_the_compiled_and_running_isas():
    info = es.build_info()
    assert set(info) == {"version", "compiler", "build_type", "isa_baseline", "kernel_isas", "kernel_isa", "eigen"}
    assert info["version"] == es.__version__
    assert info["kernel_isas"][0] == info["isa_baseline"]
    assert info["kernel_isa"] in info["kernel_isas"]
    assert re.fullmatch(r"(GCC|Clang) \d+\.\d+.*", info["compiler"])
    assert info["build_type"] == "Release"
    assert re.fullmatch(r"3\.\d+\.\d+", info["eigen"])


def test_cli_version():
    script = Path(sys.executable).with_name("elastoslide")
    done = subprocess.run([str(script), "--version"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    info = es.build_info()
    assert done.stdout.startswith(f"elastoslide {es.__version__} (core: {info['compiler']}, Release, ")
    assert f"running {info['kernel_isa']})" in done.stdout


def short_run(out=None):
    body = es.Beam(length=0.1, width=0.005, height=0.005, divisions=(10, 1, 1))
    material = es.StVenantKirchhoff(young=1.7e8, poisson=0.48, density=1.7e3)
    return es.Simulation(body, material, es.RoughPlane(), gravity=9.81).run(t_end=0.002, dt=1e-3, out=out)


def expect_provenance(version_, build):
    assert version_ == es.__version__
    assert build == es.build_info()


def test_results_files_carry_the_version_and_build(tmp_path):
    res = short_run(out=tmp_path / "run.h5")  # written by the run
    res.save(tmp_path / "saved.h5")           # and by save()
    for name in ("run.h5", "saved.h5"):
        with h5py.File(tmp_path / name) as f:
            expect_provenance(f.attrs["elastoslide_version"], json.loads(f.attrs["build"]))


def test_summary_carries_the_version_and_build():
    class Config:
        title = "provenance"

    summary = json.loads(json.dumps(run_summary(Config(), short_run(), 0.1)))  # as summary.json holds it
    expect_provenance(summary["elastoslide"]["version"], summary["elastoslide"]["build"])
