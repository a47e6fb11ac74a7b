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
        Friction coefficient μ ≥ 0 between the obstacle and the body (0: frictionless).
    epsilon : float
        Regularization speed ε [m/s] > 0 of the friction law (as on the floor).
    law : {"paper", "smooth"}
        The regularized Coulomb law (as on the floor).
    contact_stiffness : float
        Penalty stiffness k [Pa/m] ≥ 0; 0 (the default): 100 E / h, E the body's Young's
        modulus and h the size of its smallest face in the face set, so that a point
        penetrates a hundredth of an element layer's compression under the same pressure.
    face_set : str
        The body's face set that may touch the obstacle (``"bottom"`` by default; a face set
        of the mesh's sides for pegs and walls beside the body).
    """

    def __init__(self, mu: float = 0.0, epsilon: float = 1e-4, law: str = "paper",
                 contact_stiffness: float = 0.0, face_set: str = "bottom"):
        self.mu, self.epsilon = real(mu, "mu"), real(epsilon, "epsilon")
        self.law, self.face_set = word(law, "law"), word(face_set, "face_set")
        self.contact_stiffness = real(contact_stiffness, "contact_stiffness")
        self._shape = self._make_shape()
        self._spec = _core.ObstacleSpec(obstacle=self._shape, mu=self.mu, epsilon=self.epsilon, law=self.law,
                                        contact_stiffness=self.contact_stiffness, face_set=self.face_set)

    def _make_shape(self):
        raise NotImplementedError

    def distance(self, x) -> float:
        """The distance d [m] of the point x to the obstacle's surface (< 0 inside)."""
        return self._shape.distance(np.asarray(x, dtype=float))[0]

    def _friction_repr(self) -> str:
        return f"mu={self.mu}, face_set={self.face_set!r}"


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

    def __repr__(self) -> str:
        return f"Terrain({self.x.size}×{self.z.size} grid, {self._friction_repr()})"
