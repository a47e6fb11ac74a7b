"""ParaView output: a .pvd collection of .vtu files (meshio), one per output time."""

from __future__ import annotations

from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

from .. import _core

_VOIGT_TO_FULL = [[0, 3, 5], [3, 1, 4], [5, 4, 2]]


def _tensor(voigt: np.ndarray) -> np.ndarray:
    return voigt[:, _VOIGT_TO_FULL]


def write_vtk(results, body, material, directory, element: str = "stabilized") -> Path:
    """Write `results` as ``directory/results.pvd`` + ``results_NNNN.vtu``.

    Point data: displacement, velocity [m, m/s], and on the contact nodes the sliding
    velocity and friction traction (zero elsewhere), the normal pressure [Pa], the gap [m]
    and the contact state (0 open, 1 stick, 2 slip; −1 off the contact zone); on each
    obstacle k's points ``obstacle_k_force`` (its force on the body [N], zero elsewhere),
    ``obstacle_k_gap`` [m] and ``obstacle_k_contact_state`` (−1 elsewhere). Cell data: Green strain and Cauchy
    stress [Pa] (3×3) at each element's mean deformation gradient, computed by the core.
    Returns the .pvd path.
    """
    import meshio

    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    model = _core.Model(body._mesh, material, element, [], [])
    nodes, cells = body.nodes, [("hexahedron", body.elements)]
    n = body.num_nodes
    entries = []
    for k, t in enumerate(results.time):
        sliding = np.zeros((n, 3))
        traction = np.zeros((n, 3))
        sliding[results.contact_nodes, 0] = results.sliding_velocity[k, :, 0]
        sliding[results.contact_nodes, 2] = results.sliding_velocity[k, :, 1]
        traction[results.contact_nodes, 0] = results.friction_traction[k, :, 0]
        traction[results.contact_nodes, 2] = results.friction_traction[k, :, 1]
        contact = {"normal_pressure": np.zeros(n), "gap": np.zeros(n), "contact_state": np.full(n, -1, np.int8)}
        for name, values in contact.items():
            values[results.contact_nodes] = getattr(results, name)[k]
        for j, obstacle in enumerate(results.obstacles):
            touching = {"force": np.zeros((n, 3)), "gap": np.zeros(n), "contact_state": np.full(n, -1, np.int8)}
            for name, values in touching.items():
                values[obstacle.nodes] = getattr(obstacle, name)[k]
                contact[f"obstacle_{j}_{name}"] = values
        green, cauchy = model.element_strain_stress(results.displacements[k])
        mesh = meshio.Mesh(
            nodes, cells,
            point_data={"displacement": results.displacements[k], "velocity": results.velocities[k],
                        "sliding_velocity": sliding, "friction_traction": traction, **contact},
            cell_data={"green_strain": [_tensor(np.asarray(green)).reshape(-1, 9)],
                       "cauchy_stress": [_tensor(np.asarray(cauchy)).reshape(-1, 9)]},
        )
        name = f"results_{k:04d}.vtu"
        meshio.write(out / name, mesh)
        entries.append(f'    <DataSet timestep="{t!r}" part="0" file={quoteattr(name)}/>')
    pvd = out / "results.pvd"
    pvd.write_text('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n  <Collection>\n'
                   + "\n".join(entries) + "\n  </Collection>\n</VTKFile>\n")
    return pvd
