"""Loads: parameter holders that the core turns into nodal forces."""

from __future__ import annotations

import math
from numbers import Real

import numpy as np

from .. import _core
from .programs import as_program


class _Torque:
    def __init__(self, moment, follower: bool):
        self.program = as_program(moment, "moment")
        self.source = moment  # as given: a run's specification names a callable by it
        self.moment = float(moment) if isinstance(moment, Real) else None
        self.follower = bool(follower)

    def static_moment(self) -> float:
        if self.moment is None:
            raise ValueError(f"{self!r}: a static solve needs a constant moment, not a time program")
        return self.moment


class EndTorque(_Torque):
    """A torque about +Y on the tail (Z = 0) or head (Z = l) cross-section.

    Applied as the paper's couple forces: a self-equilibrated traction linear across
    the width. A positive torque turns +Z toward +X.

    Parameters
    ----------
    end : {"tail", "head"}
        The section; any face set of the body may be named too.
    moment : float or program
        Torque M [N·m]: a number (constant; in a static solve its value at load factor
        1) or a time program from :mod:`elastoslide.programs`.
    follower : bool
        True (default): the couple turns with the section and keeps its moment M,
        with its load stiffness. False: a dead couple fixed in space, whose moment
        falls as M cos θ when the section turns by θ.
    """

    def __init__(self, end: str, moment, follower: bool = True):
        if not isinstance(end, str):
            raise ValueError(f"end must be 'tail' or 'head', got {end!r}")
        if isinstance(moment, Real) and not math.isfinite(moment):
            raise ValueError(f"moment must be a finite number [N·m], got {moment!r}")
        super().__init__(moment, follower)
        self.end = end

    def _couple(self, mesh) -> _core.SectionCouple:
        return _core.SectionCouple(mesh._mesh, self.end, self.follower)

    def __repr__(self) -> str:
        return f"EndTorque({self.end!r}, {self.moment if self.moment is not None else self.program!r})"


class SectionTorque(_Torque):
    """A torque about +Y on the cross-section Z = z (couple forces, as EndTorque).

    Parameters
    ----------
    z : float
        Section position [m]; the mesh must have nodes there.
    moment : float or program
    follower : bool
    """

    def __init__(self, z: float, moment, follower: bool = True):
        if not isinstance(z, Real) or not math.isfinite(z):
            raise ValueError(f"z must be a finite number [m], got {z!r}")
        super().__init__(moment, follower)
        self.z = float(z)

    def _couple(self, mesh) -> _core.SectionCouple:
        return _core.SectionCouple.at_section(mesh._mesh, self.z, self.follower)

    def __repr__(self) -> str:
        return f"SectionTorque({self.z!r}, {self.moment if self.moment is not None else self.program!r})"


class NodalForce:
    """The same force on every node of a node set (a dynamic load).

    Parameters
    ----------
    nodes : str or sequence of int
        Node set name (e.g. ``"head"``) or node ids.
    force : array_like, shape (3,)
        Force on each node at factor 1 [N].
    factor : float or program
        Time factor of the force (default 1: constant).
    """

    def __init__(self, nodes, force, factor=1.0):
        try:
            f = np.asarray(force, dtype=float)
        except (TypeError, ValueError):
            f = np.zeros(0)
        if f.shape != (3,) or not np.all(np.isfinite(f)):
            raise ValueError(f"force must be three finite numbers [N], got {force!r}")
        if not isinstance(nodes, str):
            try:
                ids = np.asarray(nodes, dtype=float).ravel()
            except (TypeError, ValueError):
                ids = np.array([np.nan])
            if ids.size == 0 or not np.all(np.isfinite(ids) & (ids >= 0) & (ids == np.round(ids))):
                raise ValueError(f"nodes must be a node set name or node ids (integers >= 0), got {nodes!r}")
        self.nodes, self.force, self.program = nodes, f, as_program(factor, "factor")
        self.source = factor  # as given: a run's specification names a callable by it

    def _node_ids(self, mesh) -> list[int]:
        ids = mesh.node_set(self.nodes) if isinstance(self.nodes, str) else np.asarray(self.nodes).ravel()
        return [int(n) for n in ids]

    def __repr__(self) -> str:
        return f"NodalForce({self.nodes!r}, {self.force.tolist()!r})"


class ActiveMoment:
    """An internal active (muscle) bending moment M_a(Z, t) about +Y or +X [N·m].

    Applied as an active fibre stress along the body's axis, linear across the width
    (about Y) or the height (about X), whose resultant on each cross-section is M_a: no
    net external force or torque, so the muscles move the body only through friction.
    About Y, M_a > 0 tensions the +X side and curves the body toward +X in the plane (a
    uniform M_a bends it as a tail couple −M_a with a head couple +M_a would). About X,
    M_a > 0 tensions the top and curves the body up, out of the plane (lifting; with
    ``RoughPlane(contact="unilateral")`` parts of the body leave the floor). Both axes may
    act together: two ActiveMoment loads.

    Parameters
    ----------
    moment : float, program, TravellingWave or callable
        A number or a time program: the same moment all along the body.
        ``programs.TravellingWave(...)``: a serpenoid wave. A callable ``m(z, t)``
        taking the array of sampling stations Z [m] and the time [s] and returning one
        moment per station (called once per step).
    axis : {"Y", "X"}
        The bending axis: ``"Y"`` in the plane (the default), ``"X"`` out of it.
    """

    def __init__(self, moment, axis: str = "Y"):
        if isinstance(moment, _core.MomentField):
            self.field = moment
        elif isinstance(moment, (_core.TimeProgram, Real)) and not isinstance(moment, bool):
            self.field = _core.UniformField(as_program(moment, "moment"))
        elif callable(moment):
            self.field = _core.CallableField(moment)
        else:
            raise ValueError(f"moment must be a number, a program, a TravellingWave or a callable m(z, t), "
                             f"got {moment!r}")
        if axis not in ("Y", "X"):
            raise ValueError(f"axis must be 'Y' (in the plane) or 'X' (out of it), got {axis!r}")
        self.moment = moment
        self.axis = axis

    def _active(self, mesh) -> _core.ActiveMoment:
        return _core.ActiveMoment(mesh._mesh, self.field, self.axis)

    def __repr__(self) -> str:
        return f"ActiveMoment({self.moment!r})" if self.axis == "Y" else f"ActiveMoment({self.moment!r}, axis='X')"


Torque = (EndTorque, SectionTorque)
