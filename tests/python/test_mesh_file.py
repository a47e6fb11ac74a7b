"""Meshes from files (model/mesh_file.py): a Gmsh file's physical groups and an Abaqus file's
element sets become node and face sets equal to the structured beam's; bad files are named
errors before anything runs."""

import re

import meshio
import numpy as np
import pytest

import elastoslide as es


def beam_file_mesh(body, groups):
    """A meshio mesh of `body`'s hexahedra with one quad block per group, the boundary quads
    q for which groups[name](X[q]) holds ((F, 4, 3) node coordinates -> (F,) bool; quads as
    boundary_faces() orders them)."""
    x, quads = body.nodes, body.boundary_faces()
    blocks = [("hexahedron", body.elements)]
    for name, keep in groups.items():
        blocks.append(("quad", quads[keep(x[quads])]))
    return x, blocks


GROUPS = {"bottom": lambda x: np.all(x[..., 1] == 0.0, axis=1), "tail": lambda x: np.all(x[..., 2] == 0.0, axis=1),
          "head": lambda x: np.all(x[..., 2] == 0.1, axis=1)}


def test_gmsh_physical_groups_are_the_beams_sets(tmp_path):
    body = es.Beam(length=0.1, width=0.005, height=0.004, divisions=(6, 2, 2))
    points, blocks = beam_file_mesh(body, GROUPS)
    # Gmsh 2.2: a physical tag per cell, named in $PhysicalNames (field_data: tag, dimension).
    tags = [np.full(len(cells), 1 + k) for k, (_, cells) in enumerate(blocks)]
    field = {"body": np.array([1, 3])} | {name: np.array([2 + k, 2]) for k, name in enumerate(GROUPS)}
    meshio.write(tmp_path / "beam.msh", meshio.Mesh(points, blocks, cell_data={
        "gmsh:physical": tags, "gmsh:geometrical": tags}, field_data=field), file_format="gmsh22", binary=False)
    mesh = es.read_mesh(tmp_path / "beam.msh")
    np.testing.assert_array_equal(mesh.nodes, body.nodes)
    np.testing.assert_array_equal(mesh.elements, body.elements)
    for name in GROUPS:
        np.testing.assert_array_equal(mesh.face_set(name), body.face_set(name), err_msg=name)
        np.testing.assert_array_equal(mesh.node_set(name), body.node_set(name), err_msg=name)
    assert len(mesh.node_set("body")) == body.num_nodes  # a volume group: a node set


def test_abaqus_element_sets_of_a_round_beam(tmp_path):
    body = es.RoundBeam(length=0.1, radius=0.002, divisions=(4, 8, 1))
    # The lower half of the lateral surface: quads below the axis spanning two sections.
    axis = 0.5 * body.nodes[:, 1].max()
    lower = lambda x: np.all(x[..., 1] <= axis * (1 + 1e-12), axis=1) & (np.ptp(x[..., 2], axis=1) > 0)  # noqa: E731
    points, blocks = beam_file_mesh(body, {"bottom": lower})
    # An element set per group (meshio's cell_sets: per block, the ids of the cells in it).
    meshio.write(tmp_path / "rod.inp", meshio.Mesh(points, blocks, cell_sets={
        "bottom": [np.array([], dtype=int), np.arange(len(blocks[1][1]))]}))
    mesh = es.HexMesh.from_file(tmp_path / "rod.inp")
    np.testing.assert_allclose(mesh.nodes, body.nodes, rtol=1e-12, atol=1e-15)
    np.testing.assert_array_equal(mesh.face_set("bottom"), body.face_set("bottom"))


def test_unused_nodes_are_dropped(tmp_path):
    body = es.Beam(divisions=(2, 1, 1))
    points = np.vstack([[9.0, 9.0, 9.0], body.nodes])  # node 0 belongs to no hexahedron
    meshio.write(tmp_path / "extra.vtu", meshio.Mesh(points, [("hexahedron", body.elements + 1)]))
    mesh = es.read_mesh(tmp_path / "extra.vtu")
    np.testing.assert_array_equal(mesh.nodes, body.nodes)
    np.testing.assert_array_equal(mesh.elements, body.elements)


CUBE = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]], float)
HEX = ("hexahedron", np.arange(8).reshape(1, 8))


@pytest.mark.parametrize("cells,match", [
    ([("tetra", np.array([[0, 1, 3, 4]]))], "tetra cells.*8-node hexahedron only"),
    ([HEX, ("tetra", np.array([[0, 1, 3, 4]]))], "tetra cells"),
    ([("quad", np.array([[0, 1, 2, 3]]))], r"no hexahedron cells \(found: quad\)"),
])
def test_files_without_hexahedra_only_are_named_errors(tmp_path, cells, match):
    meshio.write(tmp_path / "bad.vtu", meshio.Mesh(CUBE, cells))
    with pytest.raises(ValueError, match=match):
        es.read_mesh(tmp_path / "bad.vtu")


def gmsh_file(tmp_path, blocks, groups):
    """A Gmsh 2.2 file of `blocks` whose cells carry the physical tags `groups[name]` names."""
    tags = [np.asarray(t) for t in groups.pop("_tags")]
    meshio.write(tmp_path / "m.msh", meshio.Mesh(CUBE, blocks, cell_data={"gmsh:physical": tags,
                                                                          "gmsh:geometrical": tags},
                                                 field_data=groups), file_format="gmsh22", binary=False)
    return tmp_path / "m.msh"


@pytest.mark.parametrize("blocks,groups,match", [
    # a group with no cells: an empty face set
    ([HEX, ("quad", np.array([[0, 1, 5, 4]]))], {"_tags": [[1], [2]], "bottom": np.array([2, 2]),
                                                  "lid": np.array([3, 2])}, "group 'lid' is empty"),
    # triangles are no hexahedron's faces
    ([HEX, ("triangle", np.array([[0, 1, 5]]))], {"_tags": [[1], [2]], "bottom": np.array([2, 2])},
     "group 'bottom' has triangle cells"),
    # a quad through the body, no element's face
    ([HEX, ("quad", np.array([[0, 1, 6, 7]]))], {"_tags": [[1], [2]], "bottom": np.array([2, 2])},
     "group 'bottom'.*not a face of any element"),
])
def test_bad_groups_are_named_errors(tmp_path, blocks, groups, match):
    with pytest.raises(ValueError, match=match):
        es.read_mesh(gmsh_file(tmp_path, blocks, groups))


def test_missing_and_unreadable_files_are_named_errors(tmp_path):
    with pytest.raises(ValueError, match="no such mesh file"):
        es.read_mesh(tmp_path / "none.msh")
    (tmp_path / "junk.msh").write_text("not a mesh\n")
    with pytest.raises(ValueError, match="junk.msh: meshio cannot read it"):
        es.read_mesh(tmp_path / "junk.msh")


def test_a_configuration_reads_its_mesh_file_relative_to_itself(tmp_path):
    from elastoslide.cli import PRESETS
    from elastoslide.config import ConfigError, load_config

    body = es.Beam(length=0.1, width=0.005, height=0.004, divisions=(6, 2, 2))
    points, blocks = beam_file_mesh(body, GROUPS)
    (tmp_path / "meshes").mkdir()
    meshio.write(tmp_path / "meshes" / "beam.inp", meshio.Mesh(points, blocks, cell_sets={
        name: [np.array([], dtype=int)] + [np.arange(len(c)) if j == k else np.array([], dtype=int)
                                           for j, (_, c) in enumerate(blocks[1:])]
        for k, name in enumerate(GROUPS)}))
    # Program I (end torques at the tail and the head) on the file's body.
    paper = (PRESETS / "paper_program_I.toml").read_text()
    text = re.sub(r"^\[body\].*?\n(?=\[)", '[body]\nshape = "file"\nfile = "meshes/beam.inp"\n\n', paper,
                  flags=re.S | re.M)
    (tmp_path / "run.toml").write_text(text)
    config = load_config(tmp_path / "run.toml")
    np.testing.assert_allclose(config.body.nodes, body.nodes, rtol=1e-12, atol=1e-15)
    np.testing.assert_array_equal(config.body.face_set("bottom"), body.face_set("bottom"))
    (tmp_path / "run.toml").write_text(text.replace('file = "meshes/beam.inp"', 'file = "meshes/beam.inp"\nradius = 1.0'))
    with pytest.raises(ConfigError, match="key 'radius' does not apply to shape = 'file'"):
        load_config(tmp_path / "run.toml")
