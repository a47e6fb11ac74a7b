"""The terms a control problem scores and bounds, as its ``[control]`` table configures them:
``[[control.objective]]`` entries (J = Σ weight · term, minimized) and ``[[control.constraints]]``
entries (a term held within bounds)::

    [[control.constraints]]
    term = "effort"                  # any objective term, with its direction / target / window
    label = "effort budget"          # optional (default the term's name); unique
    upper = 1e-6                     # upper and/or lower, finite, in the term's units
    scale = 1e-6                     # optional: the term's size, default the largest |bound|

A constraint holds when its value lies within its bounds to :data:`FEASIBILITY_TOLERANCE` of its
`scale`; the optimizers see it divided by that scale, so that a budget of 1e-6 N²·m²·s and a
heading of 0.1 rad weigh alike.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from numbers import Real

from ..config import NUMBER, REQUIRED, TEXT, ConfigError, checked, matches

TERMS = ("com_displacement", "distance_to_target", "heading", "effort", "mean_speed", "friction_dissipation")
TERM_KEYS = {"term": (TEXT, REQUIRED), "direction": ("a list of two numbers", None),
             "target": ("a list of two numbers", None), "window": (NUMBER, None)}
OBJECTIVE = {**TERM_KEYS, "weight": (NUMBER, 1.0)}
CONSTRAINT = {**TERM_KEYS, "label": (TEXT, None), "lower": ("a value", None), "upper": ("a value", None),
              "scale": ("a value", None)}

#: A constraint holds when its violation is at most this fraction of its scale (0.1 % over an
#: effort budget; SLSQP's last iterates sit within ~1e-4 of an active bound).
FEASIBILITY_TOLERANCE = 1e-3


@dataclass(frozen=True)
class Constraint:
    """A term of the run held within bounds: ``lower <= value <= upper`` (either may be None).

    Attributes
    ----------
    label : str
        Its name in results, the history's columns and summaries.
    term : tuple
        The core's term (name, weight 0, (X, Z) vector, window).
    lower, upper : float or None
    scale : float
        The term's size in its units: the violation is measured in it, the optimizers see the
        constraint divided by it.
    """

    label: str
    term: tuple
    lower: float | None
    upper: float | None
    scale: float

    def violation(self, value: float) -> float:
        """How far `value` lies outside the bounds, in units of :attr:`scale` (0 inside)."""
        below = 0.0 if self.lower is None else self.lower - value
        above = 0.0 if self.upper is None else value - self.upper
        return max(0.0, below, above) / self.scale if math.isfinite(value) else math.inf


def objective_term(entry: dict, where: str) -> tuple[str, float, tuple[float, float], float]:
    """An ``[[control.objective]]`` entry as the core's term (name, weight, vector, window)."""
    p = checked(entry, OBJECTIVE, where)
    name, vector, window = _term(p, where)
    return name, float(p["weight"]), vector, window


def constraint(entry: dict, where: str) -> Constraint:
    """A ``[[control.constraints]]`` entry; ConfigError naming the key for unknown keys, a bad term,
    no bound, non-finite bounds, lower > upper or a scale that is not > 0."""
    p = checked(entry, CONSTRAINT, where)
    name, vector, window = _term(p, where)
    lower, upper = (_bound(p[key], f"{where}.{key}") for key in ("lower", "upper"))
    if lower is None and upper is None:
        raise ConfigError(f"{where}: a constraint needs 'lower' and/or 'upper' (the bounds on term {name!r})")
    if lower is not None and upper is not None and lower > upper:
        raise ConfigError(f"{where}: the lower bound {lower!r} exceeds the upper bound {upper!r}")
    scale = max(abs(b) for b in (lower, upper) if b is not None)
    if p["scale"] is not None:
        scale = _bound(p["scale"], f"{where}.scale")
        if not scale > 0:
            raise ConfigError(f"{where}.scale must be > 0 (the term's size in its units), got {p['scale']!r}")
    elif scale == 0:
        raise ConfigError(f"{where}: the bounds are 0, so give scale = the term's size in its units "
                          f"(the violation is measured in it)")
    # Weight 0: a term of the core's list that J leaves out (Problem._build).
    return Constraint(p["label"] or name, (name, 0.0, vector, window), lower, upper, float(scale))


def _bound(value, where: str) -> float | None:
    if value is None:
        return None
    if not isinstance(value, Real) or isinstance(value, bool) or not math.isfinite(value):
        raise ConfigError(f"{where} must be a finite number (leave it out for no bound), got {value!r}")
    return float(value)


def number_pair(value, where: str) -> tuple[float, float]:
    """A list of two finite numbers (a direction, a point, bounds); ConfigError otherwise."""
    if not (isinstance(value, list) and len(value) == 2 and all(matches(v, NUMBER) for v in value)):
        raise ConfigError(f"{where} must be a list of two numbers, got {value!r}")
    return float(value[0]), float(value[1])


def _term(p: dict, where: str) -> tuple[str, tuple[float, float], float]:
    name = p["term"]
    if name not in TERMS:
        raise ConfigError(f"{where}.term must be one of {', '.join(TERMS)}, got {name!r}")
    vector, window = (0.0, 0.0), 0.0
    if name == "mean_speed":
        if p["window"] is None or not p["window"] > 0:
            raise ConfigError(f"{where}: term 'mean_speed' needs window > 0 [s] (the averaging time before t_end), "
                              f"got {p['window']!r}")
        window = float(p["window"])
    if name in ("com_displacement", "mean_speed"):
        if p["direction"] is None:
            raise ConfigError(f"{where}: term {name!r} needs direction = [X, Z]")
        vector = number_pair(p["direction"], f"{where}.direction")
        if vector == (0.0, 0.0):
            raise ConfigError(f"{where}.direction must not be zero")
    elif name == "distance_to_target":
        if p["target"] is None:
            raise ConfigError(f"{where}: term 'distance_to_target' needs target = [X, Z] [m]")
        vector = number_pair(p["target"], f"{where}.target")
    return name, vector, window
