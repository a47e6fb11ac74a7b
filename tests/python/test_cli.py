"""The command line and the configurations: a run directory holds valid files (HDF5
that reopens with the run's arrays, a ParaView series meshio reads, PNGs, a GIF, a
summary), `plot` redraws it, bad configurations name the key; and the physics of the
paper's Program II under both readings of M1 = M2."""

import json
import subprocess
import sys
import tomllib
from pathlib import Path

import meshio
import numpy as np
import pytest
from matplotlib.image import imread
from PIL import Image

import elastoslide as es
from elastoslide import cli
from elastoslide.config import ConfigError, load_config, parse_config
from elastoslide.output import plots

SMALL = """
title = "small run"
[body]
length = 0.1
width = 0.005
height = 0.005
divisions = [10, 1, 1]
[material]
young = 1.7e8
poisson = 0.48
density = 1.7e3
[floor]
mu = 1.0
[run]
t_end = 0.05
dt = 1e-3
output_interval = 0.01
integrator = "hht"
alpha = -0.3
[output]
snapshot_times = [0.01, 0.03, 0.05]
[[loads]]
type = "end_torque"
label = "M1"
end = "tail"
moment = { type = "trapezoid", rise = 0.01, hold = 0.02, fall = 0.01, amplitude = 1.2e-3 }
[[loads]]
type = "active_moment"
moment = { type = "travelling_wave", amplitude = 1e-3, period = 0.05, wavelength = 0.1 }
"""


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    directory = tmp_path_factory.mktemp("run")
    config = directory / "small.toml"
    config.write_text(SMALL)
    results = cli.run_case(config, directory / "out", progress=False)
    return directory / "out", results


def test_run_directory_holds_valid_files(run_dir):
    out, results = run_dir
    back = es.Results.load(out / "results.h5")
    for name in ("time", "positions", "velocities", "com", "sliding_velocity", "newton_iterations"):
        np.testing.assert_array_equal(getattr(back, name), getattr(results, name))
    for key, values in results.energy.items():
        np.testing.assert_array_equal(back.energy[key], values)
    for name in ("programs", "snapshots", "shapes", "com", "trajectory", "sliding_velocity", "contact_state",
                 "energies"):
        image = imread(out / f"{name}.png")
        assert image.shape[0] > 100 and image.shape[1] > 100 and image.std() > 0
    with Image.open(out / "top_view.gif") as gif:
        assert gif.format == "GIF" and gif.n_frames == len(results.time)
    series = meshio.read(out / "vtk" / "results_0005.vtu")
    np.testing.assert_allclose(series.point_data["displacement"], results.displacements[5], rtol=0, atol=1e-15)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["steps"] == len(results.step_dt)
    assert summary["com_displacement_m"]["x"] == pytest.approx(results.com[-1, 0] - results.com[0, 0], abs=1e-18)
    assert tomllib.loads((out / "config.toml").read_text()) == tomllib.loads(SMALL)


def test_plot_redraws_a_run_directory(run_dir):
    out, _ = run_dir
    (out / "com.png").unlink()
    (out / "top_view.gif").unlink()
    assert cli.main(["plot", str(out)]) == 0
    assert imread(out / "com.png").std() > 0
    assert (out / "top_view.gif").stat().st_size > 0
    assert not (out / "view_3d.png").exists()  # only with --3d


def test_plot_3d_writes_the_3d_views(run_dir):
    out, results = run_dir
    assert cli.main(["plot", str(out), "--3d"]) == 0
    for name in ("view_3d", "view_3d_stress", "view_3d_contact_state"):
        with Image.open(out / f"{name}.png") as image:
            assert image.size == (1200, 800) and np.asarray(image.convert("L")).std() > 0
    with Image.open(out / "view_3d.gif") as gif:
        assert gif.n_frames == len(results.time)


@pytest.mark.parametrize("edit, message", [
    (lambda d: d["body"].update(colour="red"), "body: unknown key 'colour'"),
    (lambda d: d["material"].update(young="stiff"), "material: young must be a number"),
    (lambda d: d["run"].pop("t_end"), "run: missing key 't_end'"),
    (lambda d: d["loads"][0].update(type="push"), "loads[0].type must be one of"),
    (lambda d: d["loads"][0]["moment"].update(type="square"), "loads[0].moment.type must be one of"),
    (lambda d: d["loads"][0]["moment"].update(rise=-1.0), "loads[0]"),
    (lambda d: d["body"].update(divisions=[10, 1]), "body.divisions must be a list of three integers"),
    (lambda d: d["floor"].update(mu=-1.0), "floor"),
    (lambda d: d["material"].update(model="jelly"), "material.model must be one of"),
    (lambda d: d["body"].update(shape="sphere"), "body.shape must be one of box, round, file"),
    (lambda d: d["body"].update(shape="round"), "body: missing key 'radius'"),
    (lambda d: d["body"].update(profile={"z": [0.0, 0.1], "width": [0.005, 0.002], "height": [0.005, 0.005]}),
     "give the section as width and height or as profile, not both"),
    (lambda d: [d["body"].pop("width"), d["body"].pop("height"),
                d["body"].update(profile={"z": [0.0, 0.1], "width": [0.005, -0.001], "height": [0.005, 0.005]})],
     "width at section 9 (Z = 0.09 m) must be finite and positive [m], got -0.0004"),  # the first below 0
])
def test_bad_configurations_name_the_key(edit, message):
    data = tomllib.loads(SMALL)
    edit(data)
    with pytest.raises(ConfigError) as error:
        parse_config(data, "small.toml")
    assert message in str(error.value)
    assert str(error.value).startswith("small.toml")


def test_cli_reports_errors_without_a_traceback(tmp_path, capsys):
    assert cli.main(["run", str(tmp_path / "missing.toml"), "--out", str(tmp_path / "out")]) == 2
    assert "no such configuration file" in capsys.readouterr().err
    broken = tmp_path / "broken.toml"
    broken.write_text("[body\nlength = 1")
    assert cli.main(["run", str(broken), "--out", str(tmp_path / "out")]) == 2
    assert "not valid TOML" in capsys.readouterr().err


def test_presets_are_valid():
    for name in cli.REPRODUCE + ("serpenoid_gait",):
        config = load_config(cli.PRESETS / f"{name}.toml")
        assert config.material.young > 0 and config.run["t_end"] > 0


def program_II(name, t_end=0.5):
    # The preset on a coarser mesh (20×2×2), over one period of its pulse train.
    data = tomllib.loads((cli.PRESETS / f"{name}.toml").read_text())
    data["body"]["divisions"] = [20, 2, 2]
    data["run"].update(t_end=t_end, output_interval=0.01)
    return parse_config(data).simulation_object().run(t_end=t_end, dt=1e-3, output_interval=0.01)


def test_program_II_with_equal_moment_vectors_is_snake_like_and_keeps_its_centre():
    # Point symmetry about the body's centre: the centre of mass cannot move; the ends
    # bend the same way round, an S (one sign change of the centreline deflection).
    res = program_II("paper_program_II")
    assert np.abs(res.com - res.com[0])[:, [0, 2]].max() < 1e-12
    _, w = plots.centreline_deflection(res)
    k = int(np.argmax(np.abs(w).max(axis=1)))
    assert np.abs(w[k]).max() > 1e-6
    # The centre lies on the symmetry axis (w = 0 there, to round-off): count the sign
    # changes of the deflections that are not.
    inner = w[k, 1:-1]
    signs = np.sign(inner[np.abs(inner) > 1e-9 * np.abs(inner).max()])
    assert np.sum(np.diff(signs) != 0) == 1


def test_program_II_with_equal_bending_moments_crawls_sideways():
    # Mirror symmetry about Z = l/2: no longitudinal motion; a C (no sign change); a
    # net lateral displacement over one period (the pulse rises fast and decays slowly).
    res = program_II("paper_program_II_bending")
    moved = res.com[-1] - res.com[0]
    assert abs(moved[2]) < 1e-12
    assert abs(moved[0]) > 1e-7
    _, w = plots.centreline_deflection(res)
    k = int(np.argmax(np.abs(w).max(axis=1)))
    assert np.sum(np.diff(np.sign(w[k, 1:-1])) != 0) == 0
    # Its depth: self-equilibrated end couples bend the body at the uniform curvature
    # κ = M/EI, a chord deflection κl²/8, of which friction holds back less than half.
    kappa = 0.6e-3 / (1.7e8 * 0.005**4 / 12)
    assert 0.5 * kappa * 0.1**2 / 8 < np.abs(w[k]).max() <= kappa * 0.1**2 / 8
    print(f"net lateral displacement over one period: {moved[0]:.3e} m, peak |w| {np.abs(w[k]).max():.3e} m")


def test_console_script_runs_a_configuration(tmp_path):
    script = Path(sys.executable).with_name("elastoslide")
    config = tmp_path / "small.toml"
    config.write_text(SMALL.replace("t_end = 0.05", "t_end = 0.02"))
    done = subprocess.run([str(script), "run", str(config), "--out", str(tmp_path / "out"), "--quiet"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert es.Results.load(tmp_path / "out" / "results.h5").time[-1] == pytest.approx(0.02)
    bad = subprocess.run([str(script), "run", str(tmp_path / "nothing.toml"), "--out", str(tmp_path / "o")],
                         capture_output=True, text=True, timeout=60)
    assert bad.returncode == 2 and "no such configuration file" in bad.stderr and "Traceback" not in bad.stderr


def test_reproduce_writes_every_case_and_the_sign_study(tmp_path, monkeypatch):
    # The shipped presets on a coarse mesh over 0.05 s (the full run is `make demo`).
    presets = tmp_path / "presets"
    presets.mkdir()
    for name in cli.REPRODUCE:
        text = (cli.PRESETS / f"{name}.toml").read_text()
        text = text.replace("divisions = [40, 2, 2]", "divisions = [10, 1, 1]")
        text = text.replace("t_end = 0.8", "t_end = 0.05").replace("t_end = 1.0", "t_end = 0.05")
        (presets / f"{name}.toml").write_text(text)
    monkeypatch.setattr(cli, "PRESETS", presets)
    assert cli.main(["reproduce", "--out", str(tmp_path / "out"), "--quiet"]) == 0
    for name in cli.REPRODUCE:
        case = tmp_path / "out" / name
        assert es.Results.load(case / "results.h5").time[-1] == pytest.approx(0.05)
        assert (case / "vtk" / "results.pvd").exists() and imread(case / "snapshots.png").std() > 0
    assert imread(tmp_path / "out" / "sign_study.png").std() > 0
