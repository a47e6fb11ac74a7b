"""The run summary: what a run did, in numbers. ``elastoslide run`` writes it as
``summary.json``; a design study records its scalars by their dotted names
(``com_displacement_m.x``, ``energy_J.friction_dissipation``, ...)."""

from __future__ import annotations

from numbers import Real

import numpy as np

from .provenance import provenance

# The dotted names of the summary's scalars (:func:`scalars`), checked against a run in
# tests/python/test_study.py; a study's outputs are validated against them before it runs.
SCALARS = (
    "t_end", "wall_seconds", "steps", "newton_iterations", "com_displacement_m.x", "com_displacement_m.z",
    "max_com_excursion_m", "energy_J.kinetic", "energy_J.strain", "energy_J.external_work",
    "energy_J.active_work", "energy_J.friction_dissipation", "energy_J.numerical", "timings.total_seconds",
    "timings.assembly_seconds", "timings.factorization_seconds", "timings.solve_seconds", "timings.other_seconds",
    "timings.residual_evaluations", "timings.tangent_evaluations", "timings.factorizations", "timings.solves",
)


def run_summary(config, results, wall: float) -> dict:
    """The summary of one run.

    Parameters
    ----------
    config : Config
        The configuration that was run.
    results : Results
        Its results (T ≥ 1 outputs).
    wall : float
        Wall time of the run [s].

    Returns
    -------
    dict
        ``title``, ``t_end``, ``state`` (``complete``, ``interrupted`` or ``failed``), ``interrupted``, ``wall_seconds``, ``steps``,
        ``newton_iterations``, ``com_displacement_m`` (``x``, ``z``: end minus start [m]),
        ``max_com_excursion_m`` (largest in-plane distance from the start [m]),
        ``energy_J`` (each term at the end [J]), ``timings`` (the core's) and ``elastoslide``
        (the version and the core's build, :func:`elastoslide.output.provenance.provenance`).
    """
    moved = results.com[-1] - results.com[0]
    return {
        "title": config.title,
        "t_end": float(results.time[-1]),
        "state": results.state,
        "interrupted": bool(results.interrupted),
        "wall_seconds": round(wall, 3),
        "steps": int(len(results.step_dt)),
        "newton_iterations": int(np.sum(results.newton_iterations)),
        "com_displacement_m": {"x": float(moved[0]), "z": float(moved[2])},
        "max_com_excursion_m": float(np.max(np.linalg.norm((results.com - results.com[0])[:, [0, 2]], axis=1))),
        "energy_J": {key: float(values[-1]) for key, values in results.energy.items()},
        "timings": results.timings,
        "elastoslide": provenance(),
    }


def scalars(summary: dict, prefix: str = "") -> dict:
    """The numbers of a summary by dotted name, e.g. ``{"com_displacement_m.x": ...}``
    (nested tables flattened; text and true/false left out)."""
    out = {}
    for key, value in summary.items():
        if isinstance(value, dict):
            out.update(scalars(value, f"{prefix}{key}."))
        elif isinstance(value, Real) and not isinstance(value, bool):
            out[f"{prefix}{key}"] = value
    return out
