"""Results of a dynamic run: numpy arrays at the output times."""

from __future__ import annotations

import errno
import json
import shutil
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .provenance import provenance

ENERGY_KEYS = ("kinetic", "strain", "external_work", "active_work", "friction_dissipation", "numerical")
LAYOUT_VERSION = 4  # 3: attributes state and message, group specification/, rotation, step records; 4: contact
READABLE_LAYOUTS = (2, 3, 4)  # outputs (gap, normal_pressure, contact_state)
# Contact states (the core's ContactState): the codes of Results.contact_state.
CONTACT_STATES = {0: "open", 1: "stick", 2: "slip"}
# A run file's state: "running" from its creation until the run ends (a file left so was
# written by a process that died: kill -9, power loss), then "complete", "interrupted"
# (Ctrl-C) or "failed" (with the error's message).
STATES = ("running", "complete", "interrupted", "failed")

# Per-output arrays: HDF5 dataset name -> (snapshot key, trailing shape given N nodes, C contacts).
_SERIES = {
    "displacements": ("displacement", lambda n, c: (n, 3)),
    "velocities": ("velocity", lambda n, c: (n, 3)),
    "com": ("com", lambda n, c: (3,)),
    "com_velocity": ("com_velocity", lambda n, c: (3,)),
    "angular_momentum": ("angular_momentum", lambda n, c: (3,)),
    "rotation": ("rotation", lambda n, c: ()),
    "sliding_velocity": ("sliding_velocity", lambda n, c: (c, 2)),
    "friction_traction": ("friction_traction", lambda n, c: (c, 2)),
    "normal_force": ("normal_force", lambda n, c: (c,)),
    "normal_pressure": ("normal_pressure", lambda n, c: (c,)),
    "gap": ("gap", lambda n, c: (c,)),
    "contact_state": ("contact_state", lambda n, c: (c,)),
}
# The contact outputs of layout 4, and what a file of an earlier layout reads as.
_CONTACT_SERIES = {"normal_pressure": np.nan, "gap": np.nan, "contact_state": -1}

# Per-output arrays of each obstacle's contact points: dataset obstacles/<k>/<name> -> trailing shape given C_k.
_OBSTACLE_SERIES = {"gap": (), "normal_force": (), "force": (3,), "contact_state": ()}

# What every readable file holds (the others are optional or of later layouts), and what each is.
REQUIRED_DATASETS = {
    "time": "the output times", "mesh/nodes": "the reference node coordinates",
    "mesh/elements": "the mesh connectivity", "displacements": "the node displacements, hence positions",
    "velocities": "the node velocities", "com": "the centre of mass", "com_velocity": "its velocity",
    "angular_momentum": "the angular momentum", "contact_nodes": "the contact points",
    "sliding_velocity": "the sliding velocities", "friction_traction": "the friction tractions",
    "normal_force": "the normal forces", **{f"energy/{key}": "an energy term" for key in ENERGY_KEYS},
}

# Per-step records: HDF5 dataset steps/<name> (the core's step_records key) -> Results attribute, dtype.
STEP_FIELDS = {
    "time": ("step_time", float),
    "dt": ("step_dt", float),
    "newton_iterations": ("newton_iterations", np.int64),
    "factorizations": ("step_factorizations", np.int64),
    "error": ("step_error", float),
    "rejections": ("step_rejections", np.int64),
}


class ResultsWriter:
    """Writes a run's outputs to HDF5 as they come, flushing after each, so a crash or
    Ctrl-C loses nothing already computed. The layout is that of :meth:`Results.save`;
    the file says ``state = "running"`` until :meth:`close`.

    `specification` (part -> text, from :func:`elastoslide.model.specification.specification`)
    is stored in the group ``specification/``'s attributes, for resume to check."""

    def __init__(self, path, reference_nodes, elements, contact_nodes, specification=None):
        import h5py

        self.path = path
        self.file = h5py.File(path, "w")
        self.n, self.c = reference_nodes.shape[0], len(contact_nodes)
        # Free space an output needs on the disk: four times an output and a checkpoint
        # (3 + 24 doubles a node, 8 a contact point), plus 1 MiB for the step records and HDF5's metadata.
        self.reserve = 4 * 8 * (27 * self.n + 8 * self.c + 16) + 2**20
        f = self.file
        f.attrs["layout_version"] = LAYOUT_VERSION
        f.attrs["state"] = "running"
        f.attrs["message"] = ""
        f.attrs["interrupted"] = True  # until close() says otherwise
        made_by = provenance()
        f.attrs["elastoslide_version"] = made_by["version"]
        f.attrs["build"] = json.dumps(made_by["build"])
        spec = f.create_group("specification")
        for name, text in (specification or {}).items():
            spec.attrs[name] = text
        f["mesh/nodes"] = reference_nodes
        f["mesh/elements"] = elements
        f["contact_nodes"] = np.asarray(contact_nodes, dtype=np.int64)
        f.create_dataset("time", shape=(0,), maxshape=(None,), dtype=float)
        for name, (_, shape) in _SERIES.items():
            tail = shape(self.n, self.c)
            f.create_dataset(name, shape=(0,) + tail, maxshape=(None,) + tail, dtype=_dtype(name),
                             chunks=(1,) + tail if tail and all(tail) else True)  # no contact points: (0, ...)
        for key in ENERGY_KEYS:
            f.create_dataset(f"energy/{key}", shape=(0,), maxshape=(None,), dtype=float)

    @contextmanager
    def _writing(self):
        """The file, with h5py's write failures (a full disk, a lost file system: OSError
        or RuntimeError) raised as one OSError naming the file."""
        try:
            yield self.file
        except (OSError, RuntimeError) as error:
            raise OSError(f"{self.path}: writing the results failed ({str(error).splitlines()[0]})") from None

    def checkpoint(self, state) -> None:
        """Replace the file's checkpoint (group ``checkpoint/``) with `state`."""
        with self._writing() as f:
            if "checkpoint" in f:
                del f["checkpoint"]
            g = f.create_group("checkpoint")
            for key, value in state.items():
                g[key] = np.asarray(value)
            f.flush()  # a process killed before the next output leaves this checkpoint readable

    def append(self, snapshot) -> None:
        """Add one output (and flush). A disk too full to take it is an OSError before
        anything is written: HDF5 does not survive a failed write (the file is left
        unreadable), so the writer stops while the file can still be closed."""
        free = shutil.disk_usage(Path(self.path).resolve().parent).free
        if free < self.reserve:
            raise OSError(errno.ENOSPC, f"{self.path}: the disk is full ({free} bytes free, an output needs "
                                        f"{self.reserve}); the file keeps the outputs before t = {snapshot['time']:g} s")
        with self._writing() as f:
            self._append(f, snapshot)

    def _append(self, f, snapshot) -> None:
        k = f["time"].shape[0]
        f["time"].resize((k + 1,))
        f["time"][k] = snapshot["time"]
        for name, (key, shape) in _SERIES.items():
            d = f[name]
            d.resize((k + 1,) + d.shape[1:])
            d[k] = np.asarray(snapshot[key], dtype=_dtype(name)).reshape(shape(self.n, self.c))
        for key in ENERGY_KEYS:
            d = f[f"energy/{key}"]
            d.resize((k + 1,))
            d[k] = snapshot[key]
        for j, contact in enumerate(snapshot.get("obstacles", ())):
            group = f.require_group(f"obstacles/{j}")
            if "nodes" not in group:  # the first output: the obstacle's contact points
                group["nodes"] = np.asarray(contact["nodes"], dtype=np.int64)
                for name, tail in _OBSTACLE_SERIES.items():
                    shape = (len(contact["nodes"]),) + tail
                    group.create_dataset(name, shape=(0,) + shape, maxshape=(None,) + shape, dtype=_dtype(name),
                                         chunks=(1,) + shape if all(shape) else True)
            for name in _OBSTACLE_SERIES:
                d = group[name]
                d.resize((k + 1,) + d.shape[1:])
                d[k] = np.asarray(contact[name], dtype=_dtype(name)).reshape(d.shape[1:])
        f.flush()

    def close(self, steps: dict, state: str, message: str = "") -> None:
        """Write the step records (`steps`: STEP_FIELDS' keys -> arrays) and the run's final
        `state` (one of STATES but "running"; "failed" with the error's `message`), and
        close the file."""
        if state not in STATES[1:]:
            raise ValueError(f"a run ends complete, interrupted or failed, not {state!r}")
        with self._writing() as f:
            for name, (_, dtype) in STEP_FIELDS.items():
                f[f"steps/{name}"] = np.asarray(steps[name], dtype=dtype)
            f.attrs["state"] = state
            f.attrs["message"] = message
            f.attrs["interrupted"] = state != "complete"
            f.close()


def _dtype(series: str):
    return np.int8 if series == "contact_state" else float


def _open(path):
    """`path` opened read-only with h5py; ValueError naming it if it cannot be."""
    import h5py

    try:
        return h5py.File(path, "r")
    except OSError as error:
        raise ValueError(f"{path}: cannot be read as an HDF5 results file ({error})") from None


@dataclass
class ObstacleContacts:
    """One obstacle's contact points over a run (T output times, C of its points).

    Attributes
    ----------
    nodes : (C,) ndarray
        Node ids of the points (the nodes of the obstacle's face set).
    gap : (T, C) ndarray
        Distance of each point to the obstacle's surface [m] (< 0: penetrating, by the
        penalty's t_n / k where it presses).
    normal_force : (T, C) ndarray
        Magnitude of the obstacle's normal force on each point [N].
    force : (T, C, 3) ndarray
        The obstacle's whole force on each point, normal and friction (X, Y, Z) [N].
    contact_state : (T, C) ndarray of int8
        0 open, 1 stick, 2 slip (``CONTACT_STATES``).
    """

    nodes: np.ndarray
    gap: np.ndarray
    normal_force: np.ndarray
    force: np.ndarray
    contact_state: np.ndarray


@dataclass
class Results:
    """What :meth:`Simulation.run` computed (T output times, N nodes, C contact points, S steps).

    Attributes
    ----------
    time : (T,) ndarray
        Output times [s] (0 and each requested time, hit exactly).
    positions, displacements, velocities : (T, N, 3) ndarray
        x = X + u [m], u [m], v [m/s].
    com, com_velocity : (T, 3) ndarray
        Centre of mass [m] and its velocity [m/s].
    rotation : (T,) ndarray
        The body's rotation about +Y since t = 0 [rad] (the best-fit rigid rotation of
        its nodes in the plane, accumulated step by step so that whole turns count; > 0
        turns +Z toward +X); 0 for a clamped body, NaN in files of layout 2.
    angular_momentum : (T, 3) ndarray
        About the centre of mass [kg·m²/s].
    contact_nodes : (C,) ndarray
        Node ids of the contact points (the bottom face's nodes).
    elements : (E, 8) ndarray of int
        The mesh's connectivity (hex8 node order), for drawing the body; (0, 8) when
        unknown (results built by hand, files saved without it).
    sliding_velocity, friction_traction : (T, C, 2) ndarray
        (X, Z) components at each contact point [m/s], [Pa].
    normal_force : (T, C) ndarray
        Normal force N_a at each contact point [N].
    normal_pressure : (T, C) ndarray
        N_a over the point's lumped area A_a [Pa].
    gap : (T, C) ndarray
        Height Y + u_Y of each contact point above the plane [m] (0 under bilateral
        contact; ≤ 0 by the penetration t_n/k where unilateral contact is closed).
    contact_state : (T, C) ndarray of int8
        0 open (off the plane), 1 stick (sliding below the regularization's knee: the
        viscous drag below the Coulomb bound), 2 slip (at the bound); see
        ``CONTACT_STATES``. NaN / −1 in files of layouts before 4.
    obstacles : list of ObstacleContacts
        Each obstacle's contact points, in the simulation's order (empty without obstacles).
    energy : dict of (T,) ndarray
        ``kinetic``, ``strain``, ``external_work``, ``active_work`` (the active
        moments'), ``friction_dissipation`` (since t = 0) and ``numerical`` (the
        integrator's remainder) [J].
    step_time, step_dt : (S,) ndarray
        End time and size of each accepted step [s].
    newton_iterations, step_factorizations : (S,) ndarray
        Newton iterations (linear solves) and tangent factorizations of each step.
    step_error : (S,) ndarray
        Each step's local error estimate relative to the allowed error (≤ 1 when the step
        size is adaptive).
    step_rejections : (S,) ndarray
        Attempts of each step rejected before it was accepted (error too large, Newton
        failed or an element inverted).
    state : {"complete", "interrupted", "failed", "running"}
        How the run ended: "interrupted" by Ctrl-C, "failed" (a solver failure or a
        load callable's error, see `message`); "running" in a file whose process died
        before the run ended (kill -9, a crash).
    message : str
        The error of a failed run ('' otherwise).
    interrupted : bool
        True unless the run completed (property: ``state != "complete"``).
    timings : dict
        Where the run's wall time went, measured by the core: ``total_seconds``,
        ``assembly_seconds``, ``factorization_seconds``, ``solve_seconds``,
        ``other_seconds``, and counts ``residual_evaluations``, ``tangent_evaluations``,
        ``factorizations``, ``solves`` (empty for loaded results).
    """

    time: np.ndarray
    positions: np.ndarray
    displacements: np.ndarray
    velocities: np.ndarray
    com: np.ndarray
    com_velocity: np.ndarray
    angular_momentum: np.ndarray
    rotation: np.ndarray
    contact_nodes: np.ndarray
    sliding_velocity: np.ndarray
    friction_traction: np.ndarray
    normal_force: np.ndarray
    normal_pressure: np.ndarray = None
    gap: np.ndarray = None
    contact_state: np.ndarray = None
    energy: dict = field(default_factory=dict)
    obstacles: list = field(default_factory=list)
    step_time: np.ndarray = field(default_factory=lambda: np.zeros(0))
    step_dt: np.ndarray = field(default_factory=lambda: np.zeros(0))
    newton_iterations: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    step_factorizations: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    step_error: np.ndarray = field(default_factory=lambda: np.zeros(0))
    step_rejections: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    state: str = "complete"
    message: str = ""
    timings: dict = field(default_factory=dict)
    elements: np.ndarray = None

    def __post_init__(self):
        # Results built without the contact outputs (files before layout 4, by hand) hold
        # NaN / −1 in them.
        for name, missing in _CONTACT_SERIES.items():
            if getattr(self, name) is None:
                setattr(self, name, np.full(np.shape(self.normal_force), missing, dtype=_dtype(name)))
        self.elements = np.zeros((0, 8), np.int64) if self.elements is None else np.asarray(self.elements, np.int64)

    @property
    def interrupted(self) -> bool:
        return self.state != "complete"

    def save(self, path, elements=None) -> None:
        """Write to HDF5 (h5py). Layout: datasets ``time (T,)``, ``displacements``,
        ``velocities (T, N, 3)``, ``com``, ``com_velocity``, ``angular_momentum (T, 3)``, ``rotation (T,)``,
        ``sliding_velocity``, ``friction_traction (T, C, 2)``, ``normal_force``, ``normal_pressure``,
        ``gap (T, C)``, ``contact_state (T, C)`` (int8),
        group ``energy/`` (one ``(T,)`` dataset per term), groups ``obstacles/<k>/`` (``nodes (C_k,)``,
        ``gap``, ``normal_force (T, C_k)``, ``force (T, C_k, 3)``, ``contact_state (T, C_k)``), group ``steps/`` (``time``,
        ``dt``, ``newton_iterations``, ``factorizations``, ``error``, ``rejections``),
        ``contact_nodes (C,)``, ``mesh/nodes (N, 3)``, ``mesh/elements (E, 8)``, group
        ``specification/`` (its attributes: the run's specification, see
        :mod:`elastoslide.model.specification`; empty here); attributes ``layout_version`` (4),
        ``state``, ``message``, ``interrupted``, ``elastoslide_version`` and ``build`` (the
        core's build as JSON, :func:`elastoslide.build_info`). Files written by a run also hold
        ``checkpoint/`` (the state at the last output), from which :meth:`Simulation.run`
        can resume. `elements` (E, 8) replaces :attr:`elements` in the file."""
        reference = self.positions[0] - self.displacements[0] if len(self.time) else np.zeros((0, 3))
        writer = ResultsWriter(path, reference, self.elements if elements is None else elements,
                               self.contact_nodes)
        arrays = {"displacement": self.displacements, "velocity": self.velocities, "com": self.com,
                  "com_velocity": self.com_velocity, "angular_momentum": self.angular_momentum,
                  "rotation": self.rotation,
                  "sliding_velocity": self.sliding_velocity, "friction_traction": self.friction_traction,
                  "normal_force": self.normal_force, "normal_pressure": self.normal_pressure, "gap": self.gap,
                  "contact_state": self.contact_state}
        for k, t in enumerate(self.time):
            snapshot = {key: value[k] for key, value in arrays.items()}
            snapshot.update({key: self.energy[key][k] for key in ENERGY_KEYS}, time=t)
            snapshot["obstacles"] = [dict(nodes=o.nodes, **{name: getattr(o, name)[k] for name in _OBSTACLE_SERIES})
                                     for o in self.obstacles]
            writer.append(snapshot)
        writer.close({name: getattr(self, attribute) for name, (attribute, _) in STEP_FIELDS.items()},
                     "complete" if self.state == "running" else self.state, self.message)

    @classmethod
    def load(cls, path) -> "Results":
        """Read a file written by :meth:`save` or by a run with ``out=`` (ValueError for
        another or an unreadable file)."""
        with _open(path) as f:
            layout = f.attrs.get("layout_version")
            if layout not in READABLE_LAYOUTS:
                raise ValueError(f"{path}: not an elastoslide results file of layout "
                                 f"{' or '.join(map(str, READABLE_LAYOUTS))}")
            missing = [name for name in REQUIRED_DATASETS if name not in f]
            if missing:
                raise ValueError(f"{path}: the results file has no dataset {missing[0]!r} "
                                 f"({REQUIRED_DATASETS[missing[0]]}): it is damaged or was not written by elastoslide")
            nodes = f["mesh/nodes"][...]
            u = f["displacements"][...]
            steps = f["steps"] if "steps" in f else {}
            # Files written before the step controller hold time, dt and newton_iterations only.
            records = {attribute: steps[name][...] if name in steps else np.zeros(0, dtype=dtype)
                       for name, (attribute, dtype) in STEP_FIELDS.items()}
            return cls(
                time=f["time"][...], positions=u + nodes[None], displacements=u,
                velocities=f["velocities"][...], com=f["com"][...], com_velocity=f["com_velocity"][...],
                angular_momentum=f["angular_momentum"][...],
                rotation=f["rotation"][...] if "rotation" in f else np.full(f["time"].shape, np.nan),
                contact_nodes=f["contact_nodes"][...], elements=f["mesh/elements"][...],
                sliding_velocity=f["sliding_velocity"][...], friction_traction=f["friction_traction"][...],
                normal_force=f["normal_force"][...],
                **{name: f[name][...] for name in _CONTACT_SERIES if name in f},
                energy={key: f[f"energy/{key}"][...] for key in ENERGY_KEYS},
                obstacles=[ObstacleContacts(nodes=f[f"obstacles/{j}/nodes"][...],
                                            **{name: f[f"obstacles/{j}/{name}"][...] for name in _OBSTACLE_SERIES})
                           for j in range(len(f["obstacles"]) if "obstacles" in f else 0)],
                **records,
                state=str(f.attrs["state"]) if layout >= 3 else
                ("interrupted" if f.attrs["interrupted"] else "complete"),
                message=str(f.attrs["message"]) if layout >= 3 else "",
            )

    def to_vtk(self, directory, body, material, element: str = "stabilized"):
        """ParaView series ``directory/results.pvd`` (see :func:`elastoslide.output.vtk.write_vtk`)."""
        from .vtk import write_vtk

        return write_vtk(self, body, material, directory, element)

    @staticmethod
    def load_checkpoint(path) -> tuple[dict, dict]:
        """The checkpoint state stored in a run's HDF5 file and the run's specification
        (part -> text; empty if the file stores none). ValueError if the file is not a
        results file or has no checkpoint."""
        with _open(path) as f:
            if f.attrs.get("layout_version") not in READABLE_LAYOUTS or "checkpoint" not in f:
                raise ValueError(f"{path}: no checkpoint in this results file")
            g = f["checkpoint"]
            state = {key: (g[key][()] if g[key].shape == () else g[key][...]) for key in g}
            spec = dict(f["specification"].attrs) if "specification" in f else {}
            return state, {key: str(value) for key, value in spec.items()}

    @classmethod
    def _from_snapshots(cls, reference_nodes, elements, snapshots, contact_nodes, steps, state, message=""):
        def stack(key, shape):
            if not snapshots:
                return np.zeros((0,) + shape)
            return np.stack([np.asarray(s[key], dtype=float).reshape(shape) for s in snapshots])

        n, c = reference_nodes.shape[0], len(contact_nodes)
        u = stack("displacement", (n, 3))
        return cls(
            time=np.array([s["time"] for s in snapshots], dtype=float),
            positions=u + reference_nodes[None],
            displacements=u,
            velocities=stack("velocity", (n, 3)),
            com=stack("com", (3,)),
            com_velocity=stack("com_velocity", (3,)),
            angular_momentum=stack("angular_momentum", (3,)),
            rotation=stack("rotation", ()),
            contact_nodes=np.asarray(contact_nodes, dtype=np.int64),
            elements=elements,
            sliding_velocity=stack("sliding_velocity", (c, 2)),
            friction_traction=stack("friction_traction", (c, 2)),
            normal_force=stack("normal_force", (c,)),
            normal_pressure=stack("normal_pressure", (c,)),
            gap=stack("gap", (c,)),
            contact_state=stack("contact_state", (c,)).astype(np.int8),
            energy={k: np.array([s[k] for s in snapshots], dtype=float) for k in ENERGY_KEYS},
            obstacles=[ObstacleContacts(
                nodes=np.asarray(contact["nodes"], dtype=np.int64),
                **{name: np.stack([np.asarray(s["obstacles"][j][name], dtype=_dtype(name)) for s in snapshots])
                   for name in _OBSTACLE_SERIES})
                for j, contact in enumerate(snapshots[0].get("obstacles", ()) if snapshots else ())],
            **{attribute: np.asarray(steps[name], dtype=dtype) for name, (attribute, dtype) in STEP_FIELDS.items()},
            state=state, message=message,
        )
