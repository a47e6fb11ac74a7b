"""Obstacle-aided locomotion (examples/peg_array.toml): on a near-frictionless floor
(μ = 0.05) a muscle wave moves the body through gates of pegs, one every half wavelength,
at the wave speed λ/T; without the pegs the same wave on the same floor barely moves it."""

from pathlib import Path

import numpy as np
import pytest

from elastoslide.config import load_config

PRESET = Path(__file__).resolve().parents[2] / "examples" / "peg_array.toml"


def run(config, t_end):
    return config.simulation_object().run(**dict(config.run, t_end=t_end))


def head_ward_speed(res, start):
    """The slope of the CoM's Z over t ≥ `start` [m/s]."""
    late = res.time >= start - 1e-9
    return np.polyfit(res.time[late], res.com[late, 2], 1)[0]


@pytest.mark.validation
def test_pegs_let_a_muscle_wave_move_the_body_on_a_near_frictionless_floor(record_validation):
    # The preset to t = 1 s (its t_end is 1.5 s): the gates pin the body's inflection points,
    # so that its bends travel tail-ward along it only as fast as it slides head-ward through
    # them. From the end of the envelope's ramp (0.25 s) the body locks onto the wave; over
    # t = 0.7–1.0 s it moves at λ/T = 0.1 m/s (measured 0.096; the preset's 0.1001 over
    # t = 0.5–1.5 s). The window is late enough to be robust: moving the pegs by 1e-6 of
    # their X gives 0.097 and 0.103, where an earlier window (0.45–0.7 s, before every
    # start locks on) gave 0.104 and −0.023. Bound: half of λ/T.
    config = load_config(PRESET)
    wave = config.source["loads"][0]["moment"]
    wave_speed = abs(wave["wavelength"]) / wave["period"]
    res = run(config, t_end=1.0)
    with_pegs = head_ward_speed(res, 0.7)
    record_validation("peg_array.speed_with_pegs", with_pegs, tolerance=0.5 * wave_speed, relation="above",
                      unit="m/s")
    # No peg lets the body through: the deepest penetration stays below a hundredth of the
    # clearance (0.75 mm; measured 0.3 µm).
    assert min(peg.gap.min() for peg in res.obstacles) > -7.5e-6
    # It stays in the corridor: its CoM within 1 mm of the axis (measured 0.4 mm).
    assert np.abs(res.com[:, 0]).max() < 1e-3
    # Without the pegs: the same wave on the same floor, over the same interval (the preset
    # without pegs: −0.8 mm/s over 0.5–1.5 s, 0.8 % of the speed with them).
    config.obstacles = []
    without_pegs = head_ward_speed(run(config, t_end=1.0), 0.7)
    record_validation("peg_array.speed_ratio_without_pegs", abs(without_pegs) / with_pegs, tolerance=0.1,
                      unit="of the speed with the pegs")
