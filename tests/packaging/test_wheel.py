"""The repaired wheel of `make wheel` (build/dist) in a fresh virtual environment: it is
tagged manylinux and carries SuiteSparse, OpenBLAS/LAPACK and libgomp in
``elastoslide.libs/``, its module resolves them from there (ldd), a short run and
``elastoslide --version`` work, and the smoke tests pass against it. Run by
``make test-wheel`` (which sets ELASTOSLIDE_WHEEL_DIR); skipped otherwise."""

import os
import re
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

WHEEL_DIR = os.environ.get("ELASTOSLIDE_WHEEL_DIR")
ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.skipif(not WHEEL_DIR, reason="run by `make test-wheel` (ELASTOSLIDE_WHEEL_DIR)")

# The libraries the wheel must bring (a machine with none of the Debian packages runs it).
BUNDLED = ("cholmod", "umfpack", "amd", "colamd", "suitesparseconfig", "openblas", "gomp")
# The smoke tier: the API, a run, results files, versions and the kernels' ISA choice.
SMOKE = ("test_provenance.py", "test_kernel_isa.py", "test_mesh.py", "test_materials.py", "test_simulation.py")


def wheel():
    found = sorted(Path(WHEEL_DIR).glob("elastoslide-*-manylinux_*_x86_64.whl"))
    assert len(found) == 1, f"one repaired wheel expected in {WHEEL_DIR}, found {found}"
    return found[0]


@pytest.fixture(scope="module")
def venv(tmp_path_factory):
    root = tmp_path_factory.mktemp("wheel-venv")
    subprocess.run([sys.executable, "-m", "venv", str(root)], check=True)
    python = root / "bin" / "python"
    subprocess.run([str(python), "-m", "pip", "install", "-q", f"{wheel()}[test]"], check=True)
    return python


def run(python, code):
    done = subprocess.run([str(python), "-c", code], capture_output=True, text=True, cwd=python.parent)
    assert done.returncode == 0, done.stderr
    return done.stdout.strip()


def test_the_wheel_is_manylinux_and_carries_its_libraries():
    assert re.search(r"-manylinux_2_\d+_x86_64\.whl$", wheel().name)
    names = zipfile.ZipFile(wheel()).namelist()
    libs = [n for n in names if n.startswith("elastoslide.libs/")]
    for lib in BUNDLED:
        assert any(Path(n).name.startswith(f"lib{lib}") for n in libs), (lib, libs)
    assert not any("gtest" in n or "elastoslide_bench" in n or n.startswith("test_") for n in names)


def test_the_module_resolves_its_libraries_from_the_wheel(venv):
    module = Path(run(venv, "import elastoslide._core as c; print(c.__file__)"))
    libs = (module.parent.parent / "elastoslide.libs").resolve()
    ldd = subprocess.run(["ldd", str(module)], capture_output=True, text=True, check=True).stdout
    resolved = dict(re.findall(r"^\s*(\S+) => (\S+)", ldd, flags=re.M))
    for lib in BUNDLED:
        hits = [path for name, path in resolved.items() if name.startswith(f"lib{lib}")]
        assert hits, f"lib{lib} is not among the module's libraries:\n{ldd}"
        assert all(Path(path).resolve().parent == libs for path in hits), f"lib{lib} not from {libs}:\n{ldd}"


def test_a_short_run_and_the_version(venv):
    where = run(venv, "import elastoslide; print(elastoslide.__file__)")
    assert str(venv.parent.parent) in where  # the wheel's package, not the source tree's
    com = run(venv, """
import elastoslide as es
body = es.Beam(length=0.1, width=0.005, height=0.005, divisions=(10, 2, 2))
material = es.StVenantKirchhoff(young=1.7e8, poisson=0.48, density=1.7e3)
res = es.Simulation(body, material, es.RoughPlane(), gravity=9.81).run(t_end=0.01, dt=1e-3)
print(res.com[-1][1])
""")
    assert float(com) == pytest.approx(0.0025, rel=1e-3)  # the centre of mass stays at mid-height
    version = subprocess.run([str(venv.with_name("elastoslide")), "--version"], capture_output=True, text=True)
    assert version.returncode == 0 and version.stdout.startswith("elastoslide ")


def test_the_smoke_tests_pass_against_the_wheel(venv, tmp_path):
    tests = [str(ROOT / "tests" / "python" / name) for name in SMOKE]
    done = subprocess.run([str(venv), "-m", "pytest", "-q", "-p", "no:cacheprovider", *tests],
                          capture_output=True, text=True, cwd=tmp_path)
    assert done.returncode == 0, done.stdout[-4000:] + done.stderr[-2000:]
