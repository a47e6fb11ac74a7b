"""Named derived quantities of a run: numbers a design study records beside the
summary's, computed from the run's Results arrays by indexing and differences (the
physics stays in the core).

A quantity is given as a table: ``quantity`` (one of :data:`QUANTITIES`) and its keys. A
``period`` is a number [s] or a config path (``"loads[0].moment.period"``) read from each
run's own configuration, so it follows a varied period.
"""

from __future__ import annotations

import math

import numpy as np

from ..config import NUMBER, REQUIRED, ANY, ConfigError, checked, matches
from ..config_paths import get_path

AXES = {"x": 0, "z": 2}  # lateral, longitudinal


def com_step_per_period(results, period: float, axis: str = "x", skip: float = 0) -> float:
    """Net displacement of the centre of mass along `axis` per period [m], over the whole
    periods after the first `skip` ones: (u(t₀ + nT) − u(t₀)) / n, t₀ = skip·T, n as many
    periods as the run covers (the CoM at those instants interpolated between outputs)."""
    start = skip * period
    count = math.floor((results.time[-1] - start) / period + 1e-9)
    if count < 1:
        raise ValueError(f"the run ends at t = {results.time[-1]:g} s: no whole period of {period:g} s "
                         f"after {skip:g} skipped ones")
    u = np.interp([start, start + count * period], results.time, results.com[:, AXES[axis]])
    return float((u[1] - u[0]) / count)


def mean_com_speed(results, period: float, last: float = 1) -> float:
    """Mean in-plane speed of the centre of mass over the last `last` periods [m/s]: the
    distance between its positions at t_end − last·T and t_end, over last·T."""
    span = last * period
    end = results.time[-1]
    if end - span < results.time[0] - 1e-12:
        raise ValueError(f"the run ends at t = {end:g} s: shorter than {last:g} periods of {period:g} s")
    start = max(end - span, results.time[0])
    moved = results.com[-1, [0, 2]] - [np.interp(start, results.time, results.com[:, k]) for k in (0, 2)]
    return float(np.linalg.norm(moved) / span)


QUANTITIES = {
    "com_step_per_period": (com_step_per_period, {"period": (ANY, REQUIRED), "axis": ("a string", "x"),
                                                  "skip": (NUMBER, 0)}),
    "mean_com_speed": (mean_com_speed, {"period": (ANY, REQUIRED), "last": (NUMBER, 1)}),
}


def check_quantity(spec, where: str) -> dict:
    """The table of one derived quantity with defaults filled in (ConfigError naming the key)."""
    if not isinstance(spec, dict) or spec.get("quantity") not in QUANTITIES:
        got = spec.get("quantity") if isinstance(spec, dict) else spec
        raise ConfigError(f"{where}.quantity must be one of {', '.join(QUANTITIES)}, got {got!r}")
    _, schema = QUANTITIES[spec["quantity"]]
    keys = checked({k: v for k, v in spec.items() if k != "quantity"}, schema, where)
    if "axis" in keys and keys["axis"] not in AXES:
        raise ConfigError(f"{where}: axis must be one of {', '.join(AXES)}, got {keys['axis']!r}")
    if not (matches(keys["period"], NUMBER) or isinstance(keys["period"], str)):
        raise ConfigError(f"{where}: period must be a number [s] or a config path, got {keys['period']!r}")
    return {"quantity": spec["quantity"], **keys}


def derived_value(spec: dict, config: dict, results) -> float:
    """The value of the checked quantity `spec` for a run of the configuration `config`."""
    function, _ = QUANTITIES[spec["quantity"]]
    keys = {k: v for k, v in spec.items() if k != "quantity"}
    if isinstance(keys["period"], str):
        keys["period"] = get_path(config, keys["period"])
    period = keys["period"]
    if not (matches(period, NUMBER) and period > 0):
        raise ValueError(f"{spec['quantity']}: the period must be a positive number [s], got {period!r}")
    return function(results, **keys)


__all__ = ["QUANTITIES", "check_quantity", "com_step_per_period", "derived_value", "mean_com_speed"]
