"""Results files: HDF5 written during the run reopens with the same arrays; save/load
round trip."""

import numpy as np
import pytest

import elastoslide as es


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    path = tmp_path_factory.mktemp("run") / "run.h5"
    body = es.Beam(length=0.1, width=0.005, height=0.005, divisions=(10, 2, 2))
    material = es.StVenantKirchhoff(young=1.7e8, poisson=0.48, density=1.7e3)
    sim = es.Simulation(body, material, es.RoughPlane(), loads=[es.EndTorque("tail", es.programs.Sine(3e-3, 0.1))])
    return path, sim.run(t_end=0.02, dt=1e-3, output_interval=0.005, out=path)


def test_file_written_during_the_run_matches_the_results(run):
    path, res = run
    back = es.Results.load(path)
    for name in ("time", "positions", "velocities", "com", "angular_momentum", "sliding_velocity",
                 "friction_traction", "normal_force", "step_dt", "newton_iterations"):
        np.testing.assert_array_equal(getattr(back, name), getattr(res, name), err_msg=name)
    for key, values in res.energy.items():
        np.testing.assert_array_equal(back.energy[key], values)
    assert not back.interrupted


def test_save_load_round_trip(run, tmp_path):
    _, res = run
    res.save(tmp_path / "copy.h5")
    back = es.Results.load(tmp_path / "copy.h5")
    np.testing.assert_array_equal(back.positions, res.positions)
    np.testing.assert_array_equal(back.contact_nodes, res.contact_nodes)
    # The connectivity travels with the results (a 10 × 2 × 2 beam), in memory and in the files.
    assert res.elements.shape == (40, 8)
    np.testing.assert_array_equal(back.elements, res.elements)
    np.testing.assert_array_equal(es.Results.load(run[0]).elements, res.elements)


def test_load_rejects_other_files(tmp_path):
    import h5py

    with h5py.File(tmp_path / "other.h5", "w") as f:
        f["x"] = [1, 2]
    with pytest.raises(ValueError, match="not an elastoslide results file"):
        es.Results.load(tmp_path / "other.h5")


def test_a_file_without_positions_is_a_clear_error(run, tmp_path):
    import h5py

    _, res = run
    res.save(tmp_path / "copy.h5")
    with h5py.File(tmp_path / "copy.h5", "a") as f:
        del f["displacements"]
    with pytest.raises(ValueError, match=r"copy.h5: the results file has no dataset 'displacements' "
                                         r"\(the node displacements, hence positions\)"):
        es.Results.load(tmp_path / "copy.h5")


def test_resuming_from_a_checkpoint_reaches_the_same_end_state(tmp_path):
    # Stop at t = 0.02 s, resume from the file's checkpoint to 0.04 s: the end state
    # equals an uninterrupted run to 0.04 s (1e-10 relative).
    body = es.Beam(length=0.1, width=0.005, height=0.005, divisions=(10, 2, 2))
    material = es.StVenantKirchhoff(young=1.7e8, poisson=0.48, density=1.7e3)

    def simulation():
        return es.Simulation(body, material, es.RoughPlane(),
                             loads=[es.EndTorque("tail", es.programs.Sine(3e-3, 0.05))])

    full = simulation().run(t_end=0.04, dt=1e-3, output_interval=0.005)
    simulation().run(t_end=0.02, dt=1e-3, output_interval=0.005, out=tmp_path / "first.h5")
    rest = simulation().run(t_end=0.04, dt=1e-3, output_interval=0.005, resume=tmp_path / "first.h5")
    assert rest.time[0] == pytest.approx(0.02) and rest.time[-1] == pytest.approx(0.04)
    scale = np.abs(full.displacements[-1]).max()
    assert np.abs(rest.displacements[-1] - full.displacements[-1]).max() < 1e-10 * scale
    assert np.abs(rest.velocities[-1] - full.velocities[-1]).max() < 1e-10 * np.abs(full.velocities[-1]).max()
    assert rest.energy["friction_dissipation"][-1] == pytest.approx(full.energy["friction_dissipation"][-1], rel=1e-10)


def test_vtk_series_reads_back_with_meshio(run, tmp_path):
    import meshio

    _, res = run
    body = es.Beam(length=0.1, width=0.005, height=0.005, divisions=(10, 2, 2))
    material = es.StVenantKirchhoff(young=1.7e8, poisson=0.48, density=1.7e3)
    pvd = res.to_vtk(tmp_path / "vtk", body, material)
    assert pvd.exists() and pvd.read_text().count("<DataSet") == len(res.time)
    last = meshio.read(tmp_path / "vtk" / f"results_{len(res.time) - 1:04d}.vtu")
    np.testing.assert_allclose(last.point_data["displacement"], res.displacements[-1], rtol=1e-12, atol=0)
    stress = last.cell_data["cauchy_stress"][0].reshape(-1, 3, 3)
    assert stress.shape == (body.num_elements, 3, 3) and np.allclose(stress, stress.transpose(0, 2, 1))
    # Undeformed reference output: zero strain.
    first = meshio.read(tmp_path / "vtk" / "results_0000.vtu")
    assert np.abs(first.cell_data["green_strain"][0]).max() < 1e-4  # only the weight's sag
