"""Bodies: a hex8 mesh from arrays, and the structured beam of the paper."""

from __future__ import annotations

from collections.abc import Iterable
from numbers import Integral

import numpy as np

from .. import _core
from .arguments import real


class HexMesh:
    """A validated mesh of 8-node hexahedra.

    Parameters
    ----------
    nodes : array_like, shape (N, 3)
        Reference coordinates X, Y, Z [m].
    elements : array_like of int, shape (E, 8)
        Node ids per element in hex8 order: corners (ξ, η, ζ) = 0(-,-,-) 1(+,-,-)
        2(+,+,-) 3(-,+,-) 4(-,-,+) 5(+,-,+) 6(+,+,+) 7(-,+,+).

    Raises
    ------
    ValueError
        Wrong shapes, non-finite coordinates, node ids out of range, repeated nodes, or
        an element with a non-positive Jacobian (inverted or badly ordered); the message
        names the element or node.
    """

    def __init__(self, nodes, elements):
        self._mesh = _core.HexMesh(nodes, elements)

    @property
    def nodes(self) -> np.ndarray:
        """(N, 3) reference coordinates [m]."""
        return self._mesh.nodes

    @property
    def elements(self) -> np.ndarray:
        """(E, 8) connectivity."""
        return self._mesh.elements

    @property
    def num_nodes(self) -> int:
        return self._mesh.num_nodes

    @property
    def num_elements(self) -> int:
        return self._mesh.num_elements

    @property
    def node_set_names(self) -> list[str]:
        return self._mesh.node_set_names

    @property
    def face_set_names(self) -> list[str]:
        return self._mesh.face_set_names

    def node_set(self, name: str) -> np.ndarray:
        """Sorted node ids of the set `name` (ValueError listing the known sets if absent)."""
        return np.asarray(self._mesh.node_set(name), dtype=np.int64)

    def add_node_set(self, name: str, nodes) -> None:
        """Add (or replace) a named node set."""
        self._mesh.add_node_set(name, [int(n) for n in np.asarray(nodes).ravel()])

    def add_face_set(self, name: str, faces) -> None:
        """Add (or replace) a named face set of (element, local face 0..5) pairs."""
        self._mesh.add_face_set(name, [(int(e), int(f)) for e, f in faces])

    def boundary_faces(self) -> np.ndarray:
        """(F, 4) node ids of the mesh's boundary faces (those no two elements share),
        counter-clockwise seen from outside, so the right-hand normal points out of the
        body: the surface to draw. Computed by the core."""
        return np.asarray(self._mesh.boundary_faces(), dtype=np.int64)

    def boundary_face_elements(self) -> np.ndarray:
        """(F,) the element each of :meth:`boundary_faces` belongs to."""
        return np.asarray(self._mesh.boundary_face_elements(), dtype=np.int64)

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.num_nodes} nodes, {self.num_elements} elements)"


class Beam(HexMesh):
    """The beam X ∈ [-b/2, b/2], Y ∈ [0, h], Z ∈ [0, l] as a structured hex8 mesh.

    Parameters
    ----------
    length, width, height : float
        l, b, h [m]; the paper's beam is 0.1 × 0.005 × 0.005.
    divisions : tuple of 3 int
        Elements along Z, across X, along Y.

    Node and face sets: ``tail`` (Z = 0), ``head`` (Z = l), ``bottom`` (Y = 0, the
    contact zone), ``top``.
    """

    def __init__(self, length: float = 0.1, width: float = 0.005, height: float = 0.005,
                 divisions=(40, 2, 2)):
        divisions = tuple(divisions) if isinstance(divisions, Iterable) else (divisions,)
        if len(divisions) != 3 or not all(isinstance(d, Integral) for d in divisions):
            raise ValueError(f"divisions must be three integers (along Z, X, Y), got {divisions!r}")
        nz, nx, ny = (int(d) for d in divisions)
        length, width, height = real(length, "length"), real(width, "width"), real(height, "height")
        self._mesh = _core.make_beam_mesh(length, width, height, nz, nx, ny)
        self.length, self.width, self.height = length, width, height
        self.divisions = (nz, nx, ny)

    def __repr__(self) -> str:
        return (f"Beam(length={self.length}, width={self.width}, height={self.height}, "
                f"divisions={self.divisions})")
