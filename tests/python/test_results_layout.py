"""The result files as written, against the layout the README documents (datasets,
shapes, groups, attributes), and the VTK cell data against an analytic homogeneous
deformation (Green strain ½(FᵀF − I), Cauchy stress F S Fᵀ / J of each law)."""

import json

import h5py
import meshio
import numpy as np
import pytest

import elastoslide as es

BODY = es.Beam(length=0.1, width=0.005, height=0.005, divisions=(4, 1, 1))
SVK = es.StVenantKirchhoff(young=1.7e8, poisson=0.48, density=1.7e3)


def test_hdf5_layout_as_written(tmp_path):
    path = tmp_path / "run.h5"
    res = es.Simulation(BODY, SVK, es.RoughPlane(), [es.EndTorque("tail", 1e-3)]).run(
        t_end=0.002, dt=1e-3, output_interval=1e-3, out=path)
    n, c, t, e = BODY.num_nodes, len(BODY.node_set("bottom")), 3, BODY.num_elements
    s = len(res.step_dt)
    with h5py.File(path, "r") as f:
        assert set(f) == {"time", "displacements", "velocities", "com", "com_velocity", "angular_momentum",
                          "rotation", "sliding_velocity", "friction_traction", "normal_force", "normal_pressure",
                          "gap", "contact_state", "energy", "steps",
                          "contact_nodes", "mesh", "checkpoint", "specification"}
        shapes = {"time": (t,), "displacements": (t, n, 3), "velocities": (t, n, 3), "com": (t, 3),
                  "com_velocity": (t, 3), "angular_momentum": (t, 3), "rotation": (t,), "sliding_velocity": (t, c, 2),
                  "friction_traction": (t, c, 2), "normal_force": (t, c), "normal_pressure": (t, c), "gap": (t, c),
                  "contact_state": (t, c), "contact_nodes": (c,),
                  "mesh/nodes": (n, 3), "mesh/elements": (e, 8), "steps/time": (s,), "steps/dt": (s,),
                  "steps/newton_iterations": (s,), "steps/factorizations": (s,), "steps/error": (s,),
                  "steps/rejections": (s,)}
        for name, shape in shapes.items():
            assert f[name].shape == shape, name
        assert set(f["energy"]) == {"kinetic", "strain", "external_work", "active_work", "friction_dissipation",
                                    "numerical"}
        assert all(f[f"energy/{key}"].shape == (t,) for key in f["energy"])
        assert set(f["steps"]) == {"time", "dt", "newton_iterations", "factorizations", "error", "rejections"} and set(f["mesh"]) == {"nodes", "elements"}
        assert f["contact_state"].dtype == np.int8
        attrs = dict(f.attrs)
        assert json.loads(attrs.pop("build")) == es.build_info()
        assert attrs == {"layout_version": 4, "state": "complete", "message": "", "interrupted": False,
                         "elastoslide_version": es.__version__}
        spec = f["specification"].attrs
        assert set(spec) == {"model", "material", "loads", "floor", "integrator"}
        assert json.loads(spec["material"]) == {"law": "StVenantKirchhoff", "young": 1.7e8, "poisson": 0.48,
                                                "density": 1.7e3}
        assert json.loads(spec["floor"]) == {"mu": 1.0, "epsilon": 1e-4, "normal_pressure": "weight", "law": "paper"}
        assert f["checkpoint/time"][()] == pytest.approx(0.002)
        np.testing.assert_array_equal(f["mesh/elements"][...], BODY.elements)


def analytic_stress(law, material, f):
    """S of St. Venant–Kirchhoff (λ tr E I + 2μE) or of the compressible Neo-Hookean law
    (μ(I − C⁻¹) + λ ln J C⁻¹), from the Lamé constants of E and ν."""
    young, nu = material.young, material.poisson
    lam, mu = young * nu / ((1 + nu) * (1 - 2 * nu)), young / (2 * (1 + nu))
    c = f.T @ f
    if law is es.StVenantKirchhoff:
        e = 0.5 * (c - np.eye(3))
        return lam * np.trace(e) * np.eye(3) + 2 * mu * e
    inverse = np.linalg.inv(c)
    return mu * (np.eye(3) - inverse) + lam * np.log(np.linalg.det(f)) * inverse


@pytest.mark.parametrize("law", [es.StVenantKirchhoff, es.NeoHookean])
def test_vtk_strain_and_stress_of_a_homogeneous_deformation(law, tmp_path):
    # u = (F − I) X with F a 10 % stretch, shear and rotation: every cell holds the same
    # Green strain and Cauchy stress, the analytic ones (1e-10 of their largest entry).
    material = law(young=1.7e8, poisson=0.3, density=1.7e3)
    f = np.array([[1.1, 0.05, 0.0], [-0.02, 0.95, 0.03], [0.04, 0.0, 1.08]])
    u = BODY.nodes @ (f - np.eye(3)).T
    n, c = BODY.num_nodes, len(BODY.node_set("bottom"))
    results = es.Results(time=np.zeros(1), positions=(BODY.nodes + u)[None], displacements=u[None],
                         velocities=np.zeros((1, n, 3)), com=np.zeros((1, 3)), com_velocity=np.zeros((1, 3)),
                         angular_momentum=np.zeros((1, 3)), rotation=np.zeros(1), contact_nodes=BODY.node_set("bottom"),
                         sliding_velocity=np.zeros((1, c, 2)), friction_traction=np.zeros((1, c, 2)),
                         normal_force=np.zeros((1, c)))
    results.to_vtk(tmp_path, BODY, material)
    cells = meshio.read(tmp_path / "results_0000.vtu").cell_data
    green = cells["green_strain"][0].reshape(-1, 3, 3)
    cauchy = cells["cauchy_stress"][0].reshape(-1, 3, 3)
    exact_green = 0.5 * (f.T @ f - np.eye(3))
    exact_cauchy = f @ analytic_stress(law, material, f) @ f.T / np.linalg.det(f)
    assert np.abs(green - exact_green).max() < 1e-10 * np.abs(exact_green).max()
    assert np.abs(cauchy - exact_cauchy).max() < 1e-10 * np.abs(exact_cauchy).max()
