"""Quasi-static equilibrium by load stepping (the core's Newton solver)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import _core
from .loads import ActiveMoment, Torque
from .mesh import HexMesh


@dataclass
class StaticResult:
    """Converged load steps of :func:`solve_static` (S steps, N nodes, C couples).

    Attributes
    ----------
    load_factors : (S,) ndarray
        λ of each step (k / steps).
    displacements, positions : (S, N, 3) ndarray
        u and x = X + u [m].
    reaction_force, reaction_moment : (S, 3) ndarray
        Force [N] and moment [N·m] of the supports on the body, the moment about the
        supports' reference centroid.
    strain_energy : (S,) ndarray
        [J]
    end_angles : (S, C) ndarray
        Section angle about +Y of each torque's section [rad], unwrapped.
    newton_iterations : (S,) ndarray
        Newton iterations spent reaching each step (cut attempts included).
    completed : bool
    failure : str
        Why the solve stopped early ('' if it completed).
    residual_histories : list of list of float
        ‖r‖ per Newton iteration of every solve, cut attempts included [N].
    """

    load_factors: np.ndarray
    displacements: np.ndarray
    positions: np.ndarray
    reaction_force: np.ndarray
    reaction_moment: np.ndarray
    strain_energy: np.ndarray
    end_angles: np.ndarray
    newton_iterations: np.ndarray
    completed: bool
    failure: str = ""
    residual_histories: list = field(default_factory=list, repr=False)


def _constraints(body: HexMesh, clamp) -> list[tuple[int, int]]:
    if clamp is None:
        return []
    nodes = body.node_set(clamp) if isinstance(clamp, str) else np.asarray(clamp, dtype=np.int64).ravel()
    return [(int(n), c) for n in nodes for c in range(3)]


def solve_static(body: HexMesh, material, loads=(), clamp="tail", steps: int = 20,
                 element: str = "stabilized", gravity: float = 0.0, max_step_cuts: int = 8,
                 tolerance: float = 1e-9, max_iterations: int = 30,
                 linear_solver: str = "auto") -> StaticResult:
    """Static equilibrium under loads ramped by λ = 1/steps, 2/steps, …, 1.

    Parameters
    ----------
    body : HexMesh or Beam
    material : StVenantKirchhoff or NeoHookean
    loads : sequence of EndTorque, SectionTorque or ActiveMoment
        Constant magnitudes at λ = 1; an ActiveMoment contributes its field at t = 0,
        scaled by λ.
    clamp : str, sequence of int, or None
        Node set (default ``"tail"``) or node ids whose displacement is held at zero.
    steps : int
        Load steps; each is kept in the result. A step Newton cannot solve is halved
        up to `max_step_cuts` times.
    element : {"stabilized", "plain"}
        ``"stabilized"`` (default): mean-strain hex8 with energy-sampling stabilization,
        free of shear and volumetric locking. ``"plain"``: full 2×2×2 integration, which
        locks in bending; kept for comparison.
    gravity : float
        g [m/s²] of a body force −g e_Y, ramped with the loads.
    tolerance : float
        Newton converges when ‖r‖ ≤ tolerance × the force scale of the step.
    linear_solver : {"auto", "cholmod", "umfpack", "band"}
        ``"auto"``: CHOLMOD, or LAPACK's band Cholesky in the DOF order where that is
        about as cheap, falling back to UMFPACK where the tangent is indefinite.

    Returns
    -------
    StaticResult

    Raises
    ------
    ValueError
        Bad input (the message names it).
    SolverError
        A load step failed after all cuts; ``err.result`` holds the steps solved before.
    """
    if not isinstance(body, HexMesh):
        raise ValueError(f"body must be an elastoslide Beam or HexMesh, got {type(body).__name__}")
    if not isinstance(material, (_core.StVenantKirchhoff, _core.NeoHookean)):
        raise ValueError(f"material must be StVenantKirchhoff or NeoHookean, got {type(material).__name__}")
    loads = list(loads)
    for load in loads:
        if not isinstance(load, Torque + (ActiveMoment,)):
            raise ValueError(f"solve_static takes EndTorque, SectionTorque or ActiveMoment loads, got {load!r}")
    torques = [load for load in loads if isinstance(load, Torque)]
    couples = [load._couple(body) for load in torques]
    active = [load._active(body) for load in loads if isinstance(load, ActiveMoment)]
    model = _core.Model(body._mesh, material, element, _constraints(body, clamp), couples, active)
    newton = _core.NewtonOptions()
    newton.residual_tolerance = float(tolerance)
    newton.max_iterations = int(max_iterations)
    options = _core.StaticOptions(int(steps), int(max_step_cuts), newton, linear_solver)
    state = _core.LoadState([load.static_moment() for load in torques], np.array([0.0, -float(gravity), 0.0]))
    state.active_moments = [a.sample(0.0) for a in active]
    raw = _core.solve_static(model, state, options)
    result = _to_result(body, raw, len(couples))
    if not raw.completed:
        error = _core.SolverError(raw.failure)
        error.result = result
        raise error
    return result


def _to_result(body: HexMesh, raw, num_couples: int) -> StaticResult:
    n = body.num_nodes
    u = np.array(raw.displacements, dtype=float).reshape(-1, n, 3)
    return StaticResult(
        load_factors=np.array(raw.load_factors, dtype=float),
        displacements=u,
        positions=u + body.nodes[None, :, :],
        reaction_force=np.array(raw.reaction_forces, dtype=float).reshape(-1, 3),
        reaction_moment=np.array(raw.reaction_moments, dtype=float).reshape(-1, 3),
        strain_energy=np.array(raw.strain_energies, dtype=float),
        end_angles=np.array(raw.couple_angles, dtype=float).reshape(len(raw.load_factors), num_couples),
        newton_iterations=np.array(raw.newton_iterations, dtype=int),
        completed=bool(raw.completed),
        failure=raw.failure,
        residual_histories=[list(r.residual_norms) for r in raw.reports],
    )
