"""Time programs: exact values at known instants, composition, and bad parameters."""

import math

import pytest

import elastoslide as es
from elastoslide import programs as pg


def test_trapezoid_pulse_train_and_sine_values():
    p = pg.Trapezoid(rise=0.1, hold=0.2, fall=0.1, start=0.5, amplitude=2e-3)
    assert p(0.5) == 0.0 and p(0.55) == pytest.approx(1e-3) and p(0.7) == 2e-3 and p(1.0) == 0.0
    train = pg.PulseTrain(pg.Trapezoid(0.1, 0.1, 0.1), period=0.5, count=2)
    assert train(0.15) == 1.0 and train(0.65) == 1.0 and train(1.15) == 0.0
    s = pg.Sine(amplitude=2.0, period=0.5)
    assert s(0.125) == pytest.approx(2.0, rel=1e-15)


def test_programs_compose():
    s = pg.Sine(1.0, 1.0)
    combined = 2.0 * s + 1.0
    assert combined(0.25) == pytest.approx(3.0, rel=1e-15)
    assert (-s).shift(0.25)(0.5) == pytest.approx(-1.0, rel=1e-15)
    assert pg.Sum(s, s, 0.5)(0.25) == pytest.approx(2.5, rel=1e-15)


@pytest.mark.parametrize("make,word", [
    (lambda: pg.Trapezoid(rise=-0.1, hold=0.1, fall=0.1), "rise"),
    (lambda: pg.Trapezoid(rise=0.1, hold=math.nan, fall=0.1), "hold"),
    (lambda: pg.Sine(1.0, period=0.0), "period"),
    (lambda: pg.PulseTrain(pg.Sine(1.0, 1.0), period=-1.0), "period"),
    (lambda: pg.PulseTrain(pg.Sine(1.0, 1.0), period=1.0, count=-2), "count"),
    (lambda: pg.PiecewiseLinear([0.0, 1.0], [0.0, math.nan]), "non-finite"),
    (lambda: pg.as_program("fast"), "a number, an elastoslide.programs program or a callable"),
])
def test_bad_parameters_are_named(make, word):
    with pytest.raises(ValueError, match=word):
        make()


def test_a_program_drives_a_torque():
    torque = es.EndTorque("tail", pg.Trapezoid(0.01, 0.02, 0.01, amplitude=1e-3))
    assert torque.program(0.02) == 1e-3
