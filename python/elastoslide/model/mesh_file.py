"""Hexahedral meshes read from files through meshio (Gmsh ``.msh``, VTK, XDMF, Abaqus, ...),
with node and face sets from the file's physical groups or cell sets."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .. import _core
from .mesh import HexMesh

# Cells of dimension 3 other than the 8-node hexahedron: the element is hex8 only.
VOLUME_CELLS = {"tetra", "tetra10", "wedge", "wedge15", "pyramid", "pyramid13", "hexahedron20",
                "hexahedron24", "hexahedron27"}
# Cells whose nodes make a node set (and, for quads, a face set of the same name).
SET_CELLS = {"vertex", "line", "line3", "quad", "hexahedron"}


def read_mesh(path) -> HexMesh:
    """The hexahedral mesh in the file `path`, read with meshio.

    The file's ``hexahedron`` cells are the elements (meshio's node order is hex8's); nodes
    that no hexahedron uses are dropped and the rest renumbered in file order. Each named
    group becomes sets of the same name: Gmsh physical groups (``gmsh:physical`` tags named
    by the file's physical names) and meshio cell sets.

    - a group of ``quad`` cells: a face set (each quad matched to the element face with its
      nodes) and the node set of its nodes: a contact zone (``bottom``), an end (``tail``,
      ``head``) for :class:`EndTorque`;
    - a group of vertices, lines or hexahedra: the node set of their nodes.

    Parameters
    ----------
    path : str or Path
        Any format meshio reads (by the file's extension).

    Returns
    -------
    HexMesh

    Raises
    ------
    ValueError
        A missing or unreadable file; no hexahedra; cells of another volume type (tetrahedra,
        wedges, pyramids, quadratic hexahedra); a group that is empty, holds cells of another
        type (triangles), or a quad that is no element's face; an invalid element (as
        :class:`HexMesh`). The message names the file and the group or cell type.
    """
    import meshio

    path = Path(path)
    if not path.is_file():
        raise ValueError(f"{path}: no such mesh file")
    try:
        raw = meshio.read(path)
    except (Exception, SystemExit) as error:  # meshio raises ReadError, KeyError, ...; and exits on an unknown format
        raise ValueError(f"{path}: meshio cannot read it: {error or 'not a mesh format it knows'}") from None
    other = sorted({block.type for block in raw.cells if block.type in VOLUME_CELLS})
    if other:
        raise ValueError(f"{path}: the mesh has {', '.join(other)} cells; elastoslide's element is the "
                         f"8-node hexahedron only (remesh with hexahedra, e.g. gmsh's Recombine and "
                         f"Mesh.SubdivisionAlgorithm = 2, or a transfinite volume)")
    hexes = [block.data for block in raw.cells if block.type == "hexahedron"]
    if not hexes:
        raise ValueError(f"{path}: the mesh has no hexahedron cells (found: "
                         f"{', '.join(sorted({b.type for b in raw.cells})) or 'none'})")
    points = np.asarray(raw.points, dtype=float)
    if points.ndim != 2 or points.shape[1] != 3:
        raise ValueError(f"{path}: the nodes must have 3 coordinates, got shape {points.shape}")
    elements = np.concatenate(hexes).astype(np.int64)
    used = np.unique(elements)
    renumber = np.full(len(points), -1, dtype=np.int64)
    renumber[used] = np.arange(len(used))

    mesh = HexMesh.__new__(HexMesh)
    try:
        mesh._mesh = _core.HexMesh(points[used], renumber[elements])
    except ValueError as error:
        raise ValueError(f"{path}: {error}") from None
    for name, blocks in _named_groups(raw).items():
        _add_sets(mesh, name, blocks, renumber, path)
    return mesh


def _named_groups(raw) -> dict[str, list[tuple[str, np.ndarray]]]:
    """Group name -> its (cell type, cells' node ids) blocks, from meshio cell sets and from
    Gmsh physical tags (cell data ``gmsh:physical`` named by ``field_data``)."""
    groups: dict[str, list[tuple[str, np.ndarray]]] = {}
    for name, per_block in raw.cell_sets.items():
        if name.startswith("gmsh:"):
            continue  # gmsh:bounding_entities and the like: bookkeeping, not groups
        for block, ids in zip(raw.cells, per_block):
            if ids is not None and len(ids):
                groups.setdefault(name, []).append((block.type, block.data[np.asarray(ids, dtype=np.int64)]))
        groups.setdefault(name, [])
    tags = raw.cell_data.get("gmsh:physical")
    if tags is not None:
        for name, (tag, dim) in ((n, tuple(int(v) for v in d[:2])) for n, d in raw.field_data.items()):
            if name in groups:
                continue  # the same group, already read from the cell sets
            blocks = [(block.type, block.data[np.asarray(t) == tag])
                      for block, t in zip(raw.cells, tags) if block.dim == dim]
            groups[name] = [(kind, cells) for kind, cells in blocks if len(cells)]
    return groups


def _add_sets(mesh: HexMesh, name: str, blocks, renumber: np.ndarray, path: Path) -> None:
    if not blocks:
        raise ValueError(f"{path}: group {name!r} is empty (no cells): a node or face set needs at least one")
    wrong = sorted({kind for kind, _ in blocks if kind not in SET_CELLS})
    if wrong:
        raise ValueError(f"{path}: group {name!r} has {', '.join(wrong)} cells; a face set is made of the "
                         f"hexahedra's quad faces, a node set of vertices, lines, quads or hexahedra")
    nodes = renumber[np.concatenate([cells.ravel() for _, cells in blocks]).astype(np.int64)]
    if np.any(nodes < 0):
        raise ValueError(f"{path}: group {name!r} has nodes that no hexahedron uses")
    quads = [renumber[cells.astype(np.int64)] for kind, cells in blocks if kind == "quad"]
    if quads:
        if len(quads) != len(blocks):
            raise ValueError(f"{path}: group {name!r} mixes quads with other cells; a face set holds quads only")
        try:
            faces = mesh._mesh.faces_of_quads(np.concatenate(quads).tolist())
        except ValueError as error:
            raise ValueError(f"{path}: group {name!r}: {error}") from None
        mesh.add_face_set(name, faces)
    mesh.add_node_set(name, np.unique(nodes))
