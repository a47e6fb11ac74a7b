"""The specification of a run, as plain values, and its comparison on resume.

A run file stores, per part of the specification (``model``, ``material``, ``loads``,
``floor``, ``integrator``), one canonical JSON text of the plain parameters the
:class:`~elastoslide.Simulation` is built from; :meth:`Simulation.run` with ``resume=``
refuses a checkpoint whose stored parts differ from the resuming simulation's, naming
each part and key that differs.

Arrays (mesh nodes and elements, clamped node ids) enter as their SHA-256 digests. The
core's time programs keep no readable parameters, so a program enters as the SHA-256 of
its values at the fixed instants :data:`SAMPLE_TIMES` (an active moment field: at its
sampling stations at every 16th of them); a Python callable (a program, a moment field,
a floor's friction field ``mu(x, z)``) enters by its qualified name alone (calling user
code to compare it could have side effects).
"""

from __future__ import annotations

import hashlib
import json

import numpy as np

from .. import _core
from .loads import ActiveMoment, EndTorque, NodalForce, SectionTorque

PARTS = ("model", "material", "loads", "floor", "integrator")

# 1,024 instants log-spaced in [1e-6, 100] s and 3,072 on [0, 100] s at irrational offsets:
# features from microseconds (ramps at the start) to the scale of long runs are seen.
SAMPLE_TIMES = np.concatenate([np.logspace(-6, 2, 1024),
                               100.0 * ((np.arange(3072) + (np.arange(3072) * 0.6180339887498949) % 1) / 3072)])


class CheckpointMismatch(ValueError):
    """A checkpoint that the resuming simulation cannot continue: the message names the
    part of the specification (model, material, loads, floor, integrator) that differs."""


class NothingToResume(ValueError):
    """A resume to a `t_end` not after the checkpoint's time: the resumed run would take
    no step. The message names both times."""


def _digest(array) -> str:
    a = np.ascontiguousarray(array)
    return hashlib.sha256(str(a.dtype).encode() + str(a.shape).encode() + a.tobytes()).hexdigest()[:16]


def callable_name(function) -> str:
    """A user callable as text, ``"callable module.qualname"`` (its code is not compared)."""
    return f"callable {getattr(function, '__module__', '?')}.{getattr(function, '__qualname__', type(function).__name__)}"


def _program(program, source) -> str:
    if callable(source) and not isinstance(source, (_core.TimeProgram, _core.MomentField)):
        return callable_name(source)
    return "program " + _digest(np.array([program(float(t)) for t in SAMPLE_TIMES]))


def _load(load, mesh) -> dict:
    if isinstance(load, EndTorque):
        return {"type": "end_torque", "end": load.end, "follower": load.follower,
                "moment": _program(load.program, load.source)}
    if isinstance(load, SectionTorque):
        return {"type": "section_torque", "z": load.z, "follower": load.follower,
                "moment": _program(load.program, load.source)}
    if isinstance(load, NodalForce):
        return {"type": "nodal_force", "nodes": _digest(np.asarray(load._node_ids(mesh), dtype=np.int64)),
                "force": load.force.tolist(), "factor": _program(load.program, load.source)}
    if isinstance(load, ActiveMoment):
        # The axis only when out of the plane: an in-plane moment's text is that of the
        # releases before the axis.
        axis = {} if load.axis == "Y" else {"axis": load.axis}
        if isinstance(load.field, _core.CallableField):
            return {"type": "active_moment", "moment": _program(None, load.moment), **axis}
        stations = load._active(mesh).stations
        values = np.array([load.field(stations, float(t)) for t in SAMPLE_TIMES[::16]])
        return {"type": "active_moment", "moment": "field " + _digest(values), **axis}
    raise ValueError(f"not a load: {load!r}")


def _floor(floor) -> dict:
    """The floor's parameters; the body-frame and unilateral ones only when used (the
    paper's floor's text is that of the releases before them)."""
    out = {"mu": floor.mu, "epsilon": floor.epsilon, "normal_pressure": floor.normal_pressure, "law": floor.law}
    if floor.field is not None:
        out.update(mu=callable_name(floor.field), anisotropic=floor.anisotropic, form=floor.form)
    elif floor.body_frame:
        out.update(forward=floor.forward, backward=floor.backward, lateral=floor.lateral, form=floor.form)
    if floor.patches:
        out.update(patches=floor.patches)
    if floor.contact == "unilateral":
        out.update(contact=floor.contact, contact_stiffness=floor.contact_stiffness)
    return out


def _world(floor, obstacles):
    """The floor's part, with the obstacles when there are any (without them its text is
    that of the releases before them)."""
    out = None if floor is None else _floor(floor)
    if obstacles:
        out = dict(out or {}, obstacles=[repr(o) for o in obstacles])
    return out


def specification(simulation) -> dict:
    """Part name -> canonical JSON text of that part of `simulation`'s specification."""
    mesh = simulation.body
    material = simulation.material
    floor = simulation.floor
    clamp = simulation.clamp
    if clamp is not None and not isinstance(clamp, str):
        clamp = _digest(np.asarray(clamp, dtype=np.int64).ravel())
    parts = {
        "model": {"nodes": _digest(mesh.nodes), "elements": _digest(mesh.elements), "element": simulation.element,
                  "clamp": clamp},
        "material": {"law": type(material).__name__, "young": material.young, "poisson": material.poisson,
                     "density": material.density},
        "loads": {"gravity": simulation.gravity, "loads": [_load(load, mesh) for load in simulation.loads]},
        "floor": _world(floor, simulation.obstacles),
        "integrator": {"integrator": simulation.integrator,
                       "alpha": simulation.alpha if simulation.integrator == "hht" else None,
                       "rho_infinity": simulation.rho_infinity if simulation.integrator == "bossak" else None},
    }
    return {name: json.dumps(parts[name], sort_keys=True) for name in PARTS}


def _differences(stored, current, where=""):
    """Keys (dotted paths) whose values differ between two decoded parts."""
    if isinstance(stored, dict) and isinstance(current, dict):
        out = []
        for key in sorted(set(stored) | set(current)):
            out += _differences(stored.get(key), current.get(key), f"{where}.{key}" if where else key)
        return out
    if isinstance(stored, list) and isinstance(current, list) and len(stored) == len(current):
        return [d for k, (a, b) in enumerate(zip(stored, current)) for d in _differences(a, b, f"{where}[{k}]")]
    return [] if stored == current else [f"{where or 'value'}: {stored!r} in the checkpoint, {current!r} now"]


def check_resume(path, stored: dict, current: dict) -> None:
    """CheckpointMismatch unless every part of `stored` (read from the run file at
    `path`) equals `current` (from :func:`specification`)."""
    if not stored:
        raise CheckpointMismatch(f"{path}: the file stores no run specification (written by an older "
                                 f"elastoslide), so a resume cannot be checked")
    messages = []
    for name in PARTS:
        if stored.get(name) != current[name]:
            old = json.loads(stored[name]) if name in stored else None
            details = _differences(old, json.loads(current[name]))
            verb = "differ" if name == "loads" else "differs"
            messages.append(f"the {name} {verb} ({'; '.join(details) or 'changed'})")
    if messages:
        raise CheckpointMismatch(f"{path}: cannot resume: " + "; ".join(messages))
