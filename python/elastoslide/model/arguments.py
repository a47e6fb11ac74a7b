"""Plain arguments checked at the API's boundary: a value of the wrong type is a
ValueError naming the parameter (the core then checks ranges and finiteness)."""

from __future__ import annotations

from numbers import Integral, Real


def real(value, name: str) -> float:
    """`value` as a float; ValueError naming `name` unless it is a real number (not a bool)."""
    if isinstance(value, Real) and not isinstance(value, bool):
        return float(value)
    raise ValueError(f"{name} must be a number, got {value!r}")


def whole(value, name: str) -> int:
    """`value` as an int; ValueError naming `name` unless it is an integer (not a bool)."""
    if isinstance(value, Integral) and not isinstance(value, bool):
        return int(value)
    raise ValueError(f"{name} must be an integer, got {value!r}")


def word(value, name: str) -> str:
    """`value` itself; ValueError naming `name` unless it is a string."""
    if isinstance(value, str):
        return value
    raise ValueError(f"{name} must be a string, got {value!r}")
