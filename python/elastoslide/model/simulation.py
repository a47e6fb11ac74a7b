"""Dynamic runs on the rough plane (the core's implicit integrator and step control)."""

from __future__ import annotations

import contextlib
import math
import signal

import numpy as np

from .. import _core
from .arguments import real, word
from .floor import RoughPlane
from .obstacles import Obstacle
from .loads import ActiveMoment, NodalForce, Torque
from .mesh import HexMesh
from ..output.results import Results
from .specification import NothingToResume, check_resume, specification

# The package's run options; every default is the core's (cpp/elastoslide/model/simulation.hpp).
DEFAULTS = _core.SimulationOptions()


@contextlib.contextmanager
def deferred_sigint():
    """Ctrl-C (SIGINT) within the block is noted, and the block's owner raises it where it
    can stop cleanly: yields a function that says whether one came. The run loop checks it
    after each output, so that the KeyboardInterrupt lands in run() and not in whatever
    Python code the signal happens to interrupt (one raised in a weakref callback or a
    destructor, e.g. h5py's while an output is written, is printed and lost, and the run
    went on). A second Ctrl-C raises at once. SIGINT is left as it is where its handler
    is not Python's default (ignored, or the program's own) or outside the main thread."""
    pending = [False]

    def note(signum, frame):
        if pending[0]:
            raise KeyboardInterrupt
        pending[0] = True

    try:
        previous = signal.getsignal(signal.SIGINT)
        installed = previous is signal.default_int_handler
        if installed:
            signal.signal(signal.SIGINT, note)
    except ValueError:  # not the main thread: signals are the main thread's
        installed = False
    try:
        yield lambda: pending[0]
    finally:
        if installed:
            signal.signal(signal.SIGINT, previous)


def landing_tolerance(t: float) -> float:
    """Times within this of `t` [s] are `t`: the core's step loop lands on a target once
    it is within 1e-12 max(1, |t|) (Simulation::step_until), so a resume or an output
    within it of the checkpoint would take no step."""
    return 1e-12 * max(1.0, abs(t))


class Simulation:
    """A body on the rough plane (or floating), driven by torques, under gravity.

    Parameters
    ----------
    body : Beam or HexMesh
    material : StVenantKirchhoff or NeoHookean
    floor : RoughPlane or None
        None: a free, floating body (no contact, no friction), unless it has obstacles.
    loads : sequence of EndTorque, SectionTorque, NodalForce or ActiveMoment
        Magnitudes as numbers (constant), time programs or callables.
    gravity : float
        g [m/s²]: body force −g e_Y (the default 9.81). On a floor the run starts from
        the static equilibrium under the weight.
    element : {"stabilized", "plain"}
    clamp : str, sequence of int, or None
        Node set or node ids held fixed (besides the floor's u_Y = 0).
    integrator : {"bossak", "trapezoidal", "hht", "midpoint", "incremental"}
        ``"bossak"`` (default): the Wood–Bossak–Zienkiewicz α-method, second order, with
        every force (friction included) at the step's end, so a sticking contact point
        (a stiff viscous drag in the regularized law) stops in one step instead of
        chattering; elastic modes far above 1/Δt are damped to `rho_infinity`.
        ``"trapezoidal"``: Newmark β = 1/4, γ = 1/2, no numerical damping (chatters where
        friction sticks). ``"hht"``: HHT-α with `alpha` ∈ [−1/3, 0]. ``"midpoint"``: the
        implicit midpoint rule, which conserves linear and angular momentum exactly under
        internal forces. ``"incremental"``: the paper's (3.12), one linearized increment
        per step with no equilibrium correction (drifts; kept to compare).
    alpha : float
        HHT-α parameter (used with ``integrator="hht"``).
    rho_infinity : float
        Bossak's spectral radius at infinite frequency, in [0, 1] (used with
        ``integrator="bossak"``).
    obstacles : sequence of HalfSpace, Incline, Peg, Box or Terrain
        Rigid obstacles of the world besides the floor, each with its friction and the
        face set of the body that touches it. None may hold a node of the body at t = 0
        (ValueError naming the obstacle and the node). Step sensitivities (gradients of
        a control problem) are refused with obstacles; gradient-free optimizers run.
    """

    def __init__(self, body: HexMesh, material, floor=None, loads=(), gravity: float = 9.81,
                 element: str = "stabilized", clamp=None, integrator: str = DEFAULTS.integrator,
                 alpha: float = DEFAULTS.alpha, rho_infinity: float = DEFAULTS.rho_infinity, obstacles=()):
        if not isinstance(body, HexMesh):
            raise ValueError(f"body must be an elastoslide Beam or HexMesh, got {type(body).__name__}")
        if floor is not None and not isinstance(floor, RoughPlane):
            raise ValueError(f"floor must be an elastoslide.RoughPlane or None, got {floor!r}")
        if floor is not None:
            _core.require_floor_fits(body._mesh, floor._plane)  # its contact faces: on the plane if bilateral
        if not isinstance(material, (_core.StVenantKirchhoff, _core.NeoHookean)):
            raise ValueError(f"material must be StVenantKirchhoff or NeoHookean, got {type(material).__name__}")
        self.loads = list(loads)
        for load in self.loads:
            if not isinstance(load, Torque + (NodalForce, ActiveMoment)):
                raise ValueError(f"loads must be EndTorque, SectionTorque, NodalForce or ActiveMoment, got {load!r}")
        if not (isinstance(gravity, (int, float)) and math.isfinite(gravity) and gravity >= 0):
            raise ValueError(f"gravity must be a finite number >= 0 [m/s²], got {gravity!r}")
        self.obstacles = list(obstacles) if not isinstance(obstacles, Obstacle) else [obstacles]
        for obstacle in self.obstacles:
            if not isinstance(obstacle, Obstacle):
                raise ValueError(f"obstacles must be elastoslide HalfSpace, Incline, Peg, Box or Terrain, got {obstacle!r}")
        for k, obstacle in enumerate(self.obstacles):
            try:
                _core.require_obstacle_fits(body._mesh, obstacle._spec)
            except ValueError as error:
                raise ValueError(f"obstacle {k}: {error}") from None
        self.body, self.material, self.floor = body, material, floor
        self.gravity, self.element, self.clamp = float(gravity), word(element, "element"), clamp
        self.integrator, self.alpha = word(integrator, "integrator"), real(alpha, "alpha")
        self.rho_infinity = real(rho_infinity, "rho_infinity")
        # Rejected here rather than at run(): names the core parses, sections and node sets of the body.
        _core.check_integrator(self.integrator, self.alpha, self.rho_infinity)
        for load in self.loads:
            if isinstance(load, Torque):
                load._couple(body)
            elif isinstance(load, NodalForce):
                load._node_ids(body)
        if isinstance(clamp, str):
            body.node_set(clamp)

    def _core_arguments(self) -> dict:
        """The model's keyword arguments of the core's run objects (_core.Simulation, _core.ControlProblem):
        couples, active moments and loads in the order of `loads` within each kind."""
        mesh = self.body
        torques = [load for load in self.loads if isinstance(load, Torque)]
        forces = [load for load in self.loads if isinstance(load, NodalForce)]
        clamped = []
        if self.clamp is not None:
            nodes = mesh.node_set(self.clamp) if isinstance(self.clamp, str) else np.asarray(self.clamp).ravel()
            clamped = [(int(n), c) for n in nodes for c in range(3)]
        return dict(
            mesh=mesh._mesh, material=self.material, element=self.element,
            floor=self.floor._plane if self.floor else None, couples=[load._couple(mesh) for load in torques],
            couple_programs=[load.program for load in torques],
            nodal_loads=[(f._node_ids(mesh), f.force) for f in forces], nodal_programs=[f.program for f in forces],
            active_moments=[load._active(mesh) for load in self.loads if isinstance(load, ActiveMoment)],
            gravity=self.gravity, clamped=clamped, obstacles=[o._spec for o in self.obstacles])

    def run(self, t_end: float, dt: float | None = None, tolerance: float = DEFAULTS.tolerance,
            output_interval: float | None = None, initial_velocity=None, initial_displacement=None,
            progress: bool = False, out=None, resume=None, adaptive: bool = DEFAULTS.adaptive,
            newton_tolerance: float = DEFAULTS.newton_tolerance, max_iterations: int = DEFAULTS.max_iterations,
            dt_min: float = DEFAULTS.dt_min, linear_solver: str = DEFAULTS.linear_solver) -> Results:
        """Integrate from t = 0 to `t_end`.

        Parameters
        ----------
        t_end : float
            End time [s].
        dt : float, optional
            Largest step [s] (default: no cap). With ``adaptive=False``, the fixed step.
        tolerance : float
            Local error tolerance of the step control: the displacement error a step may
            add, estimated after Zienkiewicz & Xie from the change of the acceleration, its
            RMS over the body's mass, as a fraction of the body's largest extent. Each step
            is sized to meet it (and rejected and retried smaller if it does not); halving
            the tolerance makes the steps about 0.8 times as long. Steps are also halved on
            a Newton failure or an inverted element, and land on the loads' kinks, on t_end
            and on the output times (see output_interval).
        output_interval : float, optional
            Time between outputs [s] (default: t_end / 200). Outputs are at these times
            exactly: the steps land on them while the steps are shorter than the interval;
            denser outputs are interpolated within the step that covers them (cubic Hermite
            in the displacements, O(Δt⁴)), so that they do not cap the step.
        initial_velocity : array_like, shape (3,) or (N, 3), optional
            Uniform or per-node initial velocity [m/s] (zero by default).
        initial_displacement : array_like, shape (N, 3), optional
            Start from this displacement instead of the static equilibrium.
        progress : bool
            Show a tqdm progress bar.
        out : str or Path, optional
            HDF5 file written during the run, output by output (layout of
            :meth:`Results.save`, plus the checkpoint of the last output): a crash or
            Ctrl-C loses nothing already computed.
        resume : str or Path, optional
            Continue from the checkpoint in this results file to `t_end` (after the
            checkpoint's time); outputs continue on the same grid. The file's stored
            specification must equal this simulation's (same body, element, clamp,
            material, loads, gravity, floor and integrator), else
            :class:`~elastoslide.model.specification.CheckpointMismatch` names what differs.
            A `t_end` not after the checkpoint's time (the time of the file's last output,
            to within the core's landing tolerance 1e-12 max(1, t)) is refused, always,
            with :class:`~elastoslide.model.specification.NothingToResume`.
        adaptive : bool
            False: fixed steps of `dt` (for Δt studies), without error control.
        newton_tolerance : float
            Newton converges when ‖r‖ ≤ newton_tolerance × the step's force scale.
        max_iterations : int
            Newton iterations at most per step attempt.
        dt_min : float
            A step cut below this [s] stops the run with a SolverError.
        linear_solver : {"auto", "cholmod", "umfpack", "band"}
            ``"auto"``: Cholesky (CHOLMOD's, or LAPACK's band Cholesky in the DOF order
            where that is about as cheap: a beam meshed section by section), falling
            back to UMFPACK where the tangent is indefinite; non-symmetric tangents take
            UMFPACK.

        Returns
        -------
        Results

        Raises
        ------
        KeyboardInterrupt
            Ctrl-C (SIGINT) during the run: the run stops after the output in progress (a
            second Ctrl-C at once; a KeyboardInterrupt raised by a load callable at once);
            the results up to the last output are kept, in ``err.results`` (``state =
            "interrupted"``) and in `out` (closed as "interrupted", resumable), and the
            interrupt propagates, so that a loop over runs stops.
        SolverError
            The step fell below dt_min; the message names the time, the cuts and the cause
            (the inverted element, or Newton's failure); ``err.results`` holds everything
            computed before.
        ValueError
            Bad input, or a program or field callable failed (raised, returned NaN or a
            wrong shape) during the run; then ``err.results`` holds the outputs before it.
        """
        t_end = real(t_end, "t_end")
        if not math.isfinite(t_end) or t_end <= 0:
            raise ValueError(f"t_end must be a finite positive time [s], got {t_end!r}")
        if dt is not None:
            dt = real(dt, "dt")
            if not (math.isfinite(dt) and dt > 0):
                raise ValueError(f"dt must be a finite positive time [s], got {dt!r}")
        output_interval = t_end / 200 if output_interval is None else real(output_interval, "output_interval")
        if not (math.isfinite(output_interval) and output_interval > 0):
            raise ValueError(f"output_interval must be a positive time [s], got {output_interval!r}")
        options = _core.SimulationOptions(
            integrator=self.integrator, alpha=self.alpha, rho_infinity=self.rho_infinity,
            tolerance=real(tolerance, "tolerance"), dt=0.0 if dt is None else dt, dt_min=real(dt_min, "dt_min"),
            adaptive=bool(adaptive), newton_tolerance=real(newton_tolerance, "newton_tolerance"),
            max_iterations=int(max_iterations), linear_solver=word(linear_solver, "linear_solver"))
        mesh = self.body
        sim = _core.Simulation(**self._core_arguments(), options=options)
        velocity = None
        if initial_velocity is not None:
            v = np.asarray(initial_velocity, dtype=float)
            if v.shape == (3,):
                v = np.tile(v, (mesh.num_nodes, 1))
            if v.shape != (mesh.num_nodes, 3):
                raise ValueError(f"initial_velocity must have shape (3,) or ({mesh.num_nodes}, 3), got {v.shape}")
            velocity = v
        sim.initialize(initial_displacement, velocity)
        spec = specification(self) if out is not None or resume is not None else None
        if resume is not None:
            checkpoint, stored = Results.load_checkpoint(resume)
            check_resume(resume, stored, spec)
            # The checkpoint is the state of the step that covered its output (older files:
            # the output's own state).
            resumed_at = float(checkpoint.get("output_time", checkpoint["time"]))
            if not t_end > resumed_at + landing_tolerance(resumed_at):
                raise NothingToResume(f"t_end = {t_end!r} s is not after the checkpoint of {resume} at "
                                      f"t = {resumed_at!r} s: nothing to resume")
            sim.restore(checkpoint)
        start = resumed_at if resume is not None else sim.time

        count = int(math.ceil(t_end / output_interval - 1e-9))
        times = [t for t in (min(t_end, (k + 1) * output_interval) for k in range(count))
                 if t > start + landing_tolerance(start)]
        snapshots = [sim.snapshot_at(start)]
        writer = None
        if out is not None:
            from ..output.results import ResultsWriter

            writer = ResultsWriter(out, mesh.nodes, mesh.elements, sim.contact_nodes, spec)
            writer.append(snapshots[0])
            writer.checkpoint(dict(sim.state(), output_time=start))
        bar = None
        if progress:
            from tqdm import tqdm

            bar = tqdm(total=len(times), desc="elastoslide", unit="output")
        interrupt, failure = None, None
        try:
            with deferred_sigint() as ctrl_c:
                for t in times:
                    snapshots.append(sim.advance_to_output(t, output_interval, t_end))
                    if writer:
                        writer.append(snapshots[-1])
                        writer.checkpoint(dict(sim.state(), output_time=t))
                    if bar:
                        bar.update(1)
                    if ctrl_c():
                        raise KeyboardInterrupt
        except KeyboardInterrupt as error:
            interrupt = error
        # ValueError: a load callable failed mid-run; OSError: the file could not be written (full disk).
        except (_core.SolverError, ValueError, OSError) as error:
            failure = error
        finally:
            if bar:
                bar.close()
            state = "failed" if failure is not None else "interrupted" if interrupt is not None else "complete"
            if writer:
                try:
                    writer.close(sim.step_records(0), state, str(failure or ""))
                except OSError as error:
                    failure = failure or error
        results = Results._from_snapshots(mesh.nodes, mesh.elements, snapshots, sim.contact_nodes, sim.step_records(0),
                                          "failed" if failure is not None else state, str(failure or ""))
        results.timings = sim.timings
        if failure is not None:
            failure.results = results
            raise failure
        if interrupt is not None:
            interrupt.results = results
            raise interrupt
        return results
