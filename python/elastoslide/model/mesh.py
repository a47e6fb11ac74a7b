"""Bodies: a hex8 mesh from arrays (or a mesh file: :mod:`~elastoslide.model.mesh_file`), the
structured beam of the paper with an optional cross-section profile, and the round beam."""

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

    def face_set(self, name: str) -> np.ndarray:
        """(F, 2) sorted (element, local face 0..5) pairs of the set `name` (ValueError listing
        the known sets if absent)."""
        return np.asarray(self._mesh.face_set(name), dtype=np.int64).reshape(-1, 2)

    @classmethod
    def from_file(cls, path) -> "HexMesh":
        """The hexahedral mesh in the file `path`, read with meshio: see :func:`read_mesh`."""
        from .mesh_file import read_mesh

        return read_mesh(path)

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
    """The beam X ∈ [-b/2, b/2], Y ∈ [0, h], Z ∈ [0, l] as a structured hex8 mesh,
    prismatic or with a cross-section profile b(Z), h(Z).

    Parameters
    ----------
    length : float
        l [m]; the paper's beam is 0.1 × 0.005 × 0.005.
    width, height : float, optional
        b, h [m] of a prismatic beam (default 0.005 each). Leave them out when `profile` is given.
    divisions : tuple of 3 int
        Elements along Z, across X, along Y.
    profile : callable or array_like, optional
        The section's width and height along Z [m]: a callable ``profile(z)`` taking the
        array of section positions Z_k = l k / nz (k = 0..nz) and returning ``(widths,
        heights)`` (each an array of nz + 1 values or one number), or an array of shape
        (nz + 1, 2) of (width, height) per section. Section k spans X ∈ [-b_k/2, b_k/2],
        Y ∈ [0, h_k] (the bottom stays on the plane); between sections b and h are linear.

    Node and face sets: ``tail`` (Z = 0), ``head`` (Z = l), ``bottom`` (Y = 0, the
    contact zone), ``top``.

    Raises
    ------
    ValueError
        Sizes that are not finite and positive, a profile of the wrong shape or with a
        non-finite or non-positive value (the message names the section and its Z), both
        `profile` and `width` / `height`, divisions that are not three integers >= 1.
    """

    def __init__(self, length: float = 0.1, width: float | None = None, height: float | None = None,
                 divisions=(40, 2, 2), profile=None):
        nz, nx, ny = _divisions(divisions, "(along Z, X, Y)")
        length = real(length, "length")
        if profile is None:
            width = real(0.005 if width is None else width, "width")
            height = real(0.005 if height is None else height, "height")
            self._mesh = _core.make_beam_mesh(length, width, height, nz, nx, ny)
            widths, heights = np.full(nz + 1, width), np.full(nz + 1, height)
        else:
            if width is not None or height is not None:
                raise ValueError("give the section as width and height or as profile, not both")
            widths, heights = _profile_columns(profile, _section_positions(length, nz), ("width", "height"))
            self._mesh = _core.make_profiled_beam_mesh(length, widths.tolist(), heights.tolist(), nx, ny)
        self.length, self.divisions, self.profile = length, (nz, nx, ny), profile
        self.section_z = _section_positions(length, nz)
        self.widths, self.heights = widths, heights
        # The largest section: the body's bounding size (the section itself, prismatic).
        self.width, self.height = float(widths.max()), float(heights.max())

    def __repr__(self) -> str:
        if self.profile is not None:
            return f"Beam(length={self.length}, divisions={self.divisions}, profile={self.profile!r})"
        return (f"Beam(length={self.length}, width={self.width}, height={self.height}, "
                f"divisions={self.divisions})")


class RoundBeam(HexMesh):
    """A beam of round cross-section along Z: in every section an O-grid of the disk (a
    centre square and four ring blocks), standing for the disk of radius r(Z).

    Straight-edged elements cannot follow the circle, so the section is the regular
    ``n_around``-gon with the disk's second moment π r⁴ / 4: its vertices lie on a circle
    1.3 % beyond r at n_around = 16 (5.3 % at 8), centred on (X, Y) = (0, ρ) so that its
    lowest node is on the plane Y = 0. Its area is within 0.007 % (16) and 0.11 % (8) of
    π r²: the bending stiffness, the mass and the bending frequencies are the disk's.

    Parameters
    ----------
    length : float
        l [m].
    radius : float, optional
        r [m] of a prismatic beam (default 0.0025). Leave it out when `profile` is given.
    divisions : tuple of 3 int
        Elements along Z, around the circle (a multiple of 4) and across the ring from the
        centre square to the circle; (40, 16, 2) by default.
    profile : callable or array_like, optional
        The radius along Z [m]: a callable ``profile(z)`` taking the array of section
        positions Z_k = l k / nz and returning nz + 1 radii (or one number), or an array of
        nz + 1 radii.

    Node and face sets: ``tail`` (Z = 0), ``head`` (Z = l), ``surface`` (the whole lateral
    surface), ``bottom`` (the lateral faces of the lower half, which can touch the floor:
    the contact zone for ``RoughPlane(contact="unilateral")``).

    Raises
    ------
    ValueError
        As :class:`Beam`; and n_around not a multiple of 4.
    """

    def __init__(self, length: float = 0.1, radius: float | None = None, divisions=(40, 16, 2), profile=None):
        nz, n_around, n_radial = _divisions(divisions, "(along Z, around, across the ring)")
        length = real(length, "length")
        if profile is None:
            radius = real(0.0025 if radius is None else radius, "radius")
            radii = np.full(nz + 1, radius)
        else:
            if radius is not None:
                raise ValueError("give the section as radius or as profile, not both")
            (radii,) = _profile_columns(profile, _section_positions(length, nz), ("radius",))
        self._mesh = _core.make_round_beam_mesh(length, radii.tolist(), n_around, n_radial)
        self.length, self.divisions, self.profile = length, (nz, n_around, n_radial), profile
        self.section_z, self.radii = _section_positions(length, nz), radii
        self.radius = float(radii.max())  # the largest section

    def __repr__(self) -> str:
        if self.profile is not None:
            return f"RoundBeam(length={self.length}, divisions={self.divisions}, profile={self.profile!r})"
        return f"RoundBeam(length={self.length}, radius={self.radius}, divisions={self.divisions})"


def _divisions(divisions, meaning: str) -> tuple[int, int, int]:
    divisions = tuple(divisions) if isinstance(divisions, Iterable) else (divisions,)
    if (len(divisions) != 3 or not all(isinstance(d, Integral) and not isinstance(d, bool) for d in divisions)
            or min(divisions) < 1):
        raise ValueError(f"divisions must be three integers >= 1 {meaning}, got {divisions!r}")
    return tuple(int(d) for d in divisions)


def _section_positions(length: float, nz: int) -> np.ndarray:
    """Z_k = l k / nz, k = 0..nz, as the core places the sections (k / nz is exactly 1 at the head)."""
    return length * (np.arange(nz + 1) / nz) if nz > 0 else np.zeros(1)


def _profile_columns(profile, z: np.ndarray, names: tuple[str, ...]) -> tuple[np.ndarray, ...]:
    """The per-section values of `profile` (a callable of Z or an array), one array each of `names`;
    ValueError for the wrong shape (the core names a non-finite or non-positive value by section)."""
    n, k = len(z), len(names)
    shape = f"({n}, {k})" if k > 1 else f"({n},)"
    if callable(profile):
        values = profile(z.copy())
        if k == 1:
            parts = (values,)
        elif isinstance(values, (str, bytes)) or not isinstance(values, Iterable) or len(tuple(values)) != k:
            raise ValueError(f"profile(z) must return ({', '.join(names)}), got {values!r}")
        else:
            parts = tuple(values)
    else:
        try:
            table = np.asarray(profile, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(f"profile must be a callable of Z or an array of shape {shape}, got {profile!r}") from None
        if table.shape != ((n, k) if k > 1 else (n,)):
            raise ValueError(f"profile must have shape {shape} (one row per section, nz + 1), got {table.shape}")
        parts = tuple(table.T) if k > 1 else (table,)
    out = []
    for name, part in zip(names, parts):
        try:
            column = np.broadcast_to(np.asarray(part, dtype=float), (n,)).copy()
        except (TypeError, ValueError):
            raise ValueError(f"profile: the {name} must be a number or {n} numbers (one per section), "
                             f"got {part!r}") from None
        out.append(column)
    return tuple(out)
