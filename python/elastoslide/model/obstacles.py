"""Rigid obstacles of the world: inclines and walls, pegs, boxes, terrain.

Each obstacle carries its friction and the face set of the body that may touch it; the
core pushes that face set's nodes out of it by a penalty on the distance and applies
regularized Coulomb friction in its tangent plane (cpp/elastoslide/contact/obstacle_contact.hpp).
"""

from __future__ import annotations

import numpy as np

from .. import _core
from .arguments import real, word


class Obstacle:
    """What every obstacle takes besides its shape.

    Parameters
    ----------
    mu : float
        Friction coefficient μ ≥ 0 between the obstacle and the body (0: frictionless);
        the default of ``forward``, ``backward`` and ``lateral``.
    forward, backward, lateral : float, optional
        Body-frame coefficients ≥ 0 (as :class:`~elastoslide.RoughPlane`'s): friction then
        acts along the body's axis F e_Z projected on the obstacle's tangent plane (head-ward
        ``forward``, tail-ward ``backward``) and across it (``lateral``). Where the axis is
        normal to the surface, every slide is across the body: ``lateral``, isotropic.
    form : {"direction", "per_axis"}
        The body-frame law's form (as the floor's).
    epsilon : float
        Regularization speed ε [m/s] > 0 of the friction law (as on the floor).
    law : {"paper", "smooth"}
        The regularized Coulomb law (as on the floor).
    contact_stiffness : float
        Penalty stiffness k [Pa/m] ≥ 0; 0 (the default): 100 E / h, E the body's Young's
        modulus and h the size of its smallest face in the face set, so that a point
        penetrates a hundredth of an element layer's compression under the same pressure.
    face_set : str
        The body's face set that may touch the obstacle: ``"boundary"`` (the default, unless
        the mesh has a set of that name) is the body's whole surface; a smaller set (the
        ``"bottom"`` of a body on a slope) makes fewer contact points.
    """

    def __init__(self, mu: float = 0.0, epsilon: float = 1e-4, law: str = "paper",
                 contact_stiffness: float = 0.0, face_set: str = "boundary", forward: float | None = None,
                 backward: float | None = None, lateral: float | None = None, form: str = "direction"):
        self.mu, self.epsilon = real(mu, "mu"), real(epsilon, "epsilon")
        self.law, self.face_set, self.form = word(law, "law"), word(face_set, "face_set"), word(form, "form")
        self.contact_stiffness = real(contact_stiffness, "contact_stiffness")
        given = {name: value for name, value in (("forward", forward), ("backward", backward), ("lateral", lateral))
                 if value is not None}
        # (forward, backward, lateral), each defaulting to mu; None: isotropic μ.
        self.body_frame = tuple(real(given.get(name, self.mu), name) for name in ("forward", "backward", "lateral")
                                ) if given else None
        self._shape = self._make_shape()
        self._spec = _core.ObstacleSpec(obstacle=self._shape, mu=0.0 if given else self.mu, epsilon=self.epsilon,
                                        law=self.law, contact_stiffness=self.contact_stiffness,
                                        face_set=self.face_set, body_frame=self.body_frame, form=self.form)

    def _make_shape(self):
        raise NotImplementedError

    def distance(self, x) -> float:
        """The distance d [m] of the point x to the obstacle's surface (< 0 inside)."""
        return self._shape.distance(np.asarray(x, dtype=float))[0]

    def world_surface(self, extent):
        """The obstacle's surface for the 3D views (:func:`elastoslide.output.view_3d.plot_3d`'s
        ``surfaces``) where it lies over the ground area ``extent = ((x_min, x_max), (z_min,
        z_max))`` [m]: ``(vertices (V, 3), triangles (T, 3))``. Vertical surfaces (pegs,
        walls) are drawn up to a tenth of the extent's span."""
        raise NotImplementedError

    def _friction_repr(self) -> str:
        if self.body_frame:
            forward, backward, lateral = self.body_frame
            return f"forward={forward}, backward={backward}, lateral={lateral}, face_set={self.face_set!r}"
        return f"mu={self.mu}, face_set={self.face_set!r}"


def _drawn_height(extent) -> float:
    """How high the views draw a surface unbounded upward: a tenth of the ground span."""
    return 0.1 * max(extent[0][1] - extent[0][0], extent[1][1] - extent[1][0])


def _grid(x, z, y):
    """Vertices and triangles of the surface Y = y[j, i] over the grid x[i], z[j]."""
    X, Z = np.meshgrid(x, z)
    vertices = np.column_stack([X.ravel(), np.asarray(y).ravel(), Z.ravel()])
    nx = len(x)
    corner = (np.arange(len(z) - 1)[:, None] * nx + np.arange(nx - 1)[None, :]).ravel()
    triangles = np.concatenate([np.column_stack([corner, corner + 1, corner + nx + 1]),
                                np.column_stack([corner, corner + nx + 1, corner + nx])])
    return vertices, triangles


def _point(value, name: str) -> np.ndarray:
    array = np.asarray(value, dtype=float) if not isinstance(value, str) else None
    if array is None or array.shape != (3,):
        raise ValueError(f"{name} must be three numbers (X, Y, Z), got {value!r}")
    return array


class HalfSpace(Obstacle):
    """The half-space behind the plane through ``point`` with outward ``normal``.

    An incline (normal tilted from +Y) or a wall (normal horizontal). See Obstacle for
    the friction and face-set parameters.
    """

    def __init__(self, point=(0.0, 0.0, 0.0), normal=(0.0, 1.0, 0.0), **friction):
        self.point, self.normal = _point(point, "point"), _point(normal, "normal")
        super().__init__(**friction)

    def _make_shape(self):
        return _core.HalfSpace(self.point, self.normal)

    def world_surface(self, extent):
        n = self.normal / np.linalg.norm(self.normal)
        if abs(n[1]) > 0.1:  # a slope: its plane over the extent
            x, z = np.array(extent[0]), np.array(extent[1])
            X, Z = np.meshgrid(x, z)
            y = self.point[1] - (n[0] * (X - self.point[0]) + n[2] * (Z - self.point[2])) / n[1]
            return _grid(x, z, y)
        # A wall (near vertical, drawn vertical): its trace on the ground across the extent.
        along = np.array([-n[2], 0.0, n[0]]) / np.hypot(n[0], n[2])
        foot = self.point * [1.0, 0.0, 1.0]
        reach = [(np.array([x, 0.0, z]) - foot) @ along for x in extent[0] for z in extent[1]]
        top = np.array([0.0, _drawn_height(extent), 0.0])
        ends = [foot + t * along for t in (min(reach), max(reach))]
        vertices = np.array([ends[0], ends[1], ends[1] + top, ends[0] + top])
        return vertices, np.array([[0, 1, 2], [0, 2, 3]])

    def __repr__(self) -> str:
        return f"HalfSpace(point={self.point.tolist()}, normal={self.normal.tolist()}, {self._friction_repr()})"


class Incline(HalfSpace):
    """The slope rising along +Z at ``angle`` [rad] through ``point``: Y = Y₀ + (Z − Z₀) tan θ.

    Its outward normal is (0, cos θ, −sin θ); a body on it slides toward −Z when
    tan θ > μ. See Obstacle for the friction and face-set parameters.
    """

    def __init__(self, angle: float, point=(0.0, 0.0, 0.0), **friction):
        self.angle = real(angle, "angle")
        if not -np.pi / 2 < self.angle < np.pi / 2:
            raise ValueError(f"angle must be in (-pi/2, pi/2) [rad], got {angle!r}")
        super().__init__(point=point, normal=(0.0, np.cos(self.angle), -np.sin(self.angle)), **friction)


class Peg(Obstacle):
    """A vertical peg: the cylinder of ``radius`` about the line X = ``x``, Z = ``z``.

    Unbounded in Y (it stands through the floor). See Obstacle for the friction and
    face-set parameters.
    """

    def __init__(self, x: float, z: float, radius: float, **friction):
        self.x, self.z, self.radius = real(x, "x"), real(z, "z"), real(radius, "radius")
        super().__init__(**friction)

    def _make_shape(self):
        return _core.Peg(self.x, self.z, self.radius)

    def world_surface(self, extent, segments: int = 24):
        angle = 2 * np.pi * np.arange(segments) / segments
        ring = np.column_stack([self.x + self.radius * np.cos(angle), np.zeros(segments),
                                self.z + self.radius * np.sin(angle)])
        top = ring + [0.0, _drawn_height(extent), 0.0]
        k, following = np.arange(segments), (np.arange(segments) + 1) % segments
        sides = np.concatenate([np.column_stack([k, following, following + segments]),
                                np.column_stack([k, following + segments, k + segments])])
        cap = np.column_stack([np.full(segments - 2, segments), segments + k[1:-1], segments + k[2:]])
        return np.vstack([ring, top]), np.concatenate([sides, cap])

    def __repr__(self) -> str:
        return f"Peg(x={self.x}, z={self.z}, radius={self.radius}, {self._friction_repr()})"


class Box(Obstacle):
    """The axis-aligned box from ``lower`` to ``upper`` (a wall, a step, a block).

    See Obstacle for the friction and face-set parameters.
    """

    def __init__(self, lower, upper, **friction):
        self.lower, self.upper = _point(lower, "lower"), _point(upper, "upper")
        super().__init__(**friction)

    def _make_shape(self):
        return _core.BoxObstacle(self.lower, self.upper)

    def world_surface(self, extent):
        corners = np.array([[(self.lower, self.upper)[i >> k & 1][k] for k in range(3)] for i in range(8)])
        # Each face of the box: the corners with one coordinate at its bound, as two triangles.
        quads = [[0, 1, 3, 2], [4, 5, 7, 6], [0, 1, 5, 4], [2, 3, 7, 6], [0, 2, 6, 4], [1, 3, 7, 5]]
        return corners, np.array([t for q in quads for t in ([q[0], q[1], q[2]], [q[0], q[2], q[3]])])

    def __repr__(self) -> str:
        return f"Box(lower={self.lower.tolist()}, upper={self.upper.tolist()}, {self._friction_repr()})"


class Terrain(Obstacle):
    """Terrain Y = f(X, Z) from heights on a grid, interpolated C¹ (bicubic, Catmull–Rom slopes).

    Parameters
    ----------
    x, z : array_like
        Grid coordinates [m], strictly increasing, at least 2 each.
    heights : array_like, shape (len(z), len(x)), or callable
        Heights [m] at the grid points (row j at Z = z[j]), or a callable ``f(X, Z)``
        evaluated there once. Beyond the grid the edge heights continue.

    The penalty acts on the vertical gap Y − f(X, Z); see Obstacle for the friction and
    face-set parameters.
    """

    def __init__(self, x, z, heights, **friction):
        self.x, self.z = np.asarray(x, dtype=float).ravel(), np.asarray(z, dtype=float).ravel()
        if callable(heights):
            try:
                grid = np.array([[heights(float(xi), float(zj)) for xi in self.x] for zj in self.z], dtype=float)
            except Exception as err:
                raise ValueError(f"the terrain callable failed: {err!r}") from err
        else:
            grid = np.asarray(heights, dtype=float)
        if grid.ndim == 2 and grid.shape == (self.z.size, self.x.size) and not np.isfinite(grid).all():
            j, i = np.argwhere(~np.isfinite(grid))[0]
            raise ValueError(f"the terrain height at X = {self.x[i]:g} m, Z = {self.z[j]:g} m is {grid[j, i]!r}, "
                             "not a finite number")
        if grid.shape != (self.z.size, self.x.size):
            raise ValueError(f"heights must have shape (len(z), len(x)) = ({self.z.size}, {self.x.size}), "
                             f"got {grid.shape}")
        self.heights = grid
        super().__init__(**friction)

    def _make_shape(self):
        return _core.HeightField(self.x.tolist(), self.z.tolist(), self.heights.ravel().tolist())

    def height(self, x: float, z: float) -> float:
        """The interpolated height f(X, Z) [m]."""
        return self._shape.height(real(x, "x"), real(z, "z"))

    def world_surface(self, extent, samples: int = 31):
        x, z = np.linspace(*extent[0], samples), np.linspace(*extent[1], samples)
        return _grid(x, z, [[self._shape.height(xi, zj) for xi in x] for zj in z])

    def __repr__(self) -> str:
        return f"Terrain({self.x.size}×{self.z.size} grid, {self._friction_repr()})"
