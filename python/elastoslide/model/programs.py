"""Time programs f(t) of loads, evaluated by the core once per step, and the
travelling-wave field M(Z, t) of an active moment.

Every program is callable (``p(t)``) and composes: ``p + q``, ``2.0 * p``, ``p.shift(0.1)``.
A plain Python callable ``f(t) -> float`` is accepted wherever a program is: the core
calls it once per step (with the GIL), never per element.
"""

from __future__ import annotations

import math
from numbers import Real

import numpy as np

from .. import _core
from .arguments import real, whole


def PiecewiseLinear(times, values) -> _core.PiecewiseLinear:
    """Linear interpolation in a table (t_i, f_i), constant beyond its ends.

    Parameters
    ----------
    times : array_like, shape (K,)
        Strictly increasing times [s].
    values : array_like, shape (K,)
        Values at those times (units of the load they drive).
    """
    t = np.asarray(times, dtype=float).ravel()
    v = np.asarray(values, dtype=float).ravel()
    return _core.PiecewiseLinear(t.tolist(), v.tolist())


def Trapezoid(rise: float, hold: float, fall: float, start: float = 0.0, amplitude: float = 1.0):
    """0 until `start`, a linear rise to `amplitude` over `rise` [s], held for `hold` [s],
    a linear fall over `fall` [s], then 0."""
    return _core.Trapezoid(real(rise, "rise"), real(hold, "hold"), real(fall, "fall"), real(start, "start"),
                           real(amplitude, "amplitude"))


def PulseTrain(pulse, period: float, count: int = 0):
    """`count` repetitions (0: forever) of the program `pulse` every `period` [s]."""
    return _core.PulseTrain(as_program(pulse, "pulse"), real(period, "period"), whole(count, "count"))


def Sine(amplitude: float, period: float, phase: float = 0.0):
    """A sin(2π t / T + φ): amplitude A, period T [s], phase φ [rad]."""
    return _core.Sine(real(amplitude, "amplitude"), real(period, "period"), real(phase, "phase"))


def Sum(*programs):
    """Σ of programs (or numbers, taken as constants)."""
    return _core.SumProgram([as_program(p, "term") for p in programs])


def Scaled(program, factor: float = 1.0, shift: float = 0.0):
    """factor · f(t − shift)."""
    return _core.ScaledShifted(as_program(program, "program"), real(factor, "factor"), real(shift, "shift"))


def TravellingWave(amplitude: float, period: float, wavelength: float, phase: float = 0.0, envelope=1.0):
    """The serpenoid field M(Z, t) = e(t) A sin(2π (t/T − Z/λ) + φ) of an active moment.

    Parameters
    ----------
    amplitude : float
        A [N·m].
    period : float
        T [s], > 0.
    wavelength : float
        λ [m], non-zero; λ > 0 runs the wave from tail (Z = 0) to head at speed λ/T.
    phase : float
        φ [rad].
    envelope : float or program
        e(t), e.g. ``PiecewiseLinear([0, 0.1], [0, 1])`` to ramp the gait in from rest.
    """
    return _core.TravellingWave(real(amplitude, "amplitude"), real(period, "period"), real(wavelength, "wavelength"),
                                real(phase, "phase"), as_program(envelope, "envelope"))


def as_program(value, name: str = "value") -> _core.TimeProgram:
    """A program from a number (constant in time), a program or a callable f(t);
    ValueError otherwise."""
    if isinstance(value, _core.TimeProgram):
        return value
    if isinstance(value, Real) and not isinstance(value, bool):
        if not math.isfinite(value):
            raise ValueError(f"{name} must be finite, got {value!r}")
        return _core.ConstantProgram(float(value))
    if callable(value) and not isinstance(value, _core.MomentField):
        return _core.CallableProgram(value)
    raise ValueError(f"{name} must be a number, an elastoslide.programs program or a callable f(t), got {value!r}")


__all__ = ["PiecewiseLinear", "PulseTrain", "Scaled", "Sine", "Sum", "Trapezoid", "TravellingWave", "as_program"]
