"""The floor's Python API (floor.py): the isotropic plane as before, body-frame
(anisotropic) friction by coefficient, its config keys, named errors, and a stiff bar
that decelerates at the coefficient of the axis it slides along."""

import math

import numpy as np
import pytest

import elastoslide as es
from elastoslide.config import ConfigError, parse_config

G = 9.81
NAN = float("nan")
STIFF = es.StVenantKirchhoff(young=1.7e10, poisson=0.48, density=1.7e3)


def test_the_isotropic_plane_is_unchanged():
    floor = es.RoughPlane(mu=0.8)
    assert floor.mu == 0.8 and not floor.body_frame
    assert (floor.forward, floor.backward, floor.lateral, floor.form) == (0.8, 0.8, 0.8, "direction")
    assert repr(floor) == "RoughPlane(mu=0.8, epsilon=0.0001, normal_pressure='weight', law='paper')"


def test_body_frame_coefficients_default_to_mu():
    floor = es.RoughPlane(mu=1.0, backward=1.5, lateral=2.0)
    assert floor.body_frame and floor.mu is None
    assert (floor.forward, floor.backward, floor.lateral) == (1.0, 1.5, 2.0)
    assert "forward=1.0, backward=1.5, lateral=2.0, form='direction'" in repr(floor)
    # Equal coefficients in the direction form are the isotropic plane; the per-axis form never is.
    assert not es.RoughPlane(forward=0.7, backward=0.7, lateral=0.7, mu=0.7).body_frame
    assert es.RoughPlane(form="per_axis").body_frame


@pytest.mark.parametrize("key, value, message", [
    ("forward", -0.1, "forward friction coefficient must be finite and >= 0"),
    ("backward", NAN, "backward friction coefficient must be finite and >= 0"),
    ("lateral", float("inf"), "lateral friction coefficient must be finite and >= 0"),
    ("lateral", "2", "lateral must be a number"),
    ("form", "rod", "unknown anisotropic friction form 'rod'"),
])
def test_bad_coefficients_are_named(key, value, message):
    with pytest.raises(ValueError, match=message):
        es.RoughPlane(**{key: value})


def config(floor: dict) -> dict:
    return {"body": {"length": 0.04, "width": 0.01, "height": 0.01, "divisions": [4, 1, 1]},
            "material": {"young": 1.7e10, "poisson": 0.48, "density": 1.7e3},
            "floor": floor, "run": {"t_end": 0.01}}


def test_config_floor_keys():
    floor = parse_config(config({"forward": 1.0, "backward": 1.5, "lateral": 2.0, "form": "per_axis"})).floor
    assert (floor.forward, floor.backward, floor.lateral, floor.form) == (1.0, 1.5, 2.0, "per_axis")
    with pytest.raises(ConfigError, match="floor: the backward friction coefficient must be finite and >= 0"):
        parse_config(config({"backward": -1.0}))
    with pytest.raises(ConfigError, match="floor: unknown key 'side'"):
        parse_config(config({"side": 2.0}))


def test_body_frame_friction_is_factored_by_cholesky_as_by_lu():
    # Newton's matrix is the symmetric part of the body-frame tangent on the exact residual:
    # CHOLMOD takes it, and its run ends where UMFPACK's does (1e-9 of the motion).
    bar = es.Beam(length=0.04, width=0.01, height=0.01, divisions=(4, 1, 1))
    ends = [es.Simulation(bar, STIFF, es.RoughPlane(lateral=2.0), gravity=G)
            .run(t_end=5e-3, initial_velocity=(0.1, 0.0, 0.05), linear_solver=solver).displacements[-1]
            for solver in ("cholmod", "umfpack")]
    assert np.abs(ends[0]).max() > 1e-4
    assert np.abs(ends[0] - ends[1]).max() <= 1e-9 * np.abs(ends[0]).max()


@pytest.mark.validation
@pytest.mark.parametrize("direction, velocity, mu", [("headward", (0.0, 0.0, 0.1), 1.0),
                                                     ("tailward", (0.0, 0.0, -0.1), 1.5),
                                                     ("across", (0.1, 0.0, 0.0), 2.0)])
def test_a_stiff_bar_stops_after_v0_over_mu_g(direction, velocity, mu, record_validation):
    # Head-ward, tail-ward, across: the forward, backward, lateral coefficient (1 %).
    bar = es.Beam(length=0.04, width=0.01, height=0.01, divisions=(4, 1, 1))
    floor = es.RoughPlane(forward=1.0, backward=1.5, lateral=2.0)
    v0 = 0.1
    res = es.Simulation(bar, STIFF, floor, gravity=G).run(t_end=1.2 * v0 / (mu * G), dt=1e-4, output_interval=1e-4,
                                                         initial_velocity=velocity)
    speed = np.abs(res.com_velocity[:, 0] + res.com_velocity[:, 2])
    stop = res.time[np.argmax(speed < 1e-3 * v0)]
    record_validation(f"body_frame_bar.stop_time_{direction}", stop, reference=v0 / (mu * G), tolerance=0.01,
                      relation="rel", unit="s")


def test_unilateral_contact_api_and_errors():
    floor = es.RoughPlane(contact="unilateral", contact_stiffness=1e12)
    assert (floor.contact, floor.contact_stiffness, floor.mu) == ("unilateral", 1e12, 1.0)
    assert repr(floor).endswith("contact='unilateral', contact_stiffness=1000000000000.0)")
    assert es.RoughPlane().contact == "bilateral"
    with pytest.raises(ValueError, match="unknown contact 'sticky'"):
        es.RoughPlane(contact="sticky")
    with pytest.raises(ValueError, match="contact stiffness must be finite and >= 0"):
        es.RoughPlane(contact="unilateral", contact_stiffness=NAN)
    with pytest.raises(ValueError, match="unilateral contact computes the normal pressure itself"):
        es.RoughPlane(contact="unilateral", normal_pressure="reaction")
    assert parse_config(config({"contact": "unilateral"})).floor.contact == "unilateral"


def test_a_block_on_unilateral_contact_rests_on_its_weight():
    # At rest the normal forces carry the weight (1e-9, Newton's tolerance here) and every
    # bottom node is closed.
    block = es.Beam(length=0.02, width=0.02, height=0.01, divisions=(4, 4, 2))
    res = es.Simulation(block, STIFF, es.RoughPlane(contact="unilateral"), gravity=G).run(t_end=0.01,
                                                                                          newton_tolerance=1e-9)
    weight = 1.7e3 * 0.02 * 0.02 * 0.01 * G
    np.testing.assert_allclose(res.normal_force.sum(axis=1), weight, rtol=1e-9)
    assert (res.normal_force > 0).all()


def test_contact_outputs_of_a_strip_lifted_at_its_head(tmp_path):
    # A strip lifted at its head (a = 2P/q = 43.8 mm): the points beyond the lift-off are
    # open (gap > 0, no pressure), those before it stick (at rest); the outputs round-trip
    # through HDF5 and VTK, and the contact-state map draws them.
    import meshio

    from elastoslide.output import plots
    from elastoslide.output.results import CONTACT_STATES

    strip = es.Beam(length=0.1, width=0.005, height=0.001, divisions=(20, 2, 1))
    q = 1.7e3 * G * 0.005 * 0.001
    lift = es.NodalForce("head", [0.0, q * 0.0219 / len(strip.node_set("head")), 0.0])
    material = es.StVenantKirchhoff(young=1.7e8, poisson=0.48, density=1.7e3)
    res = es.Simulation(strip, material, es.RoughPlane(contact="unilateral"), [lift], gravity=G).run(
        t_end=2e-3, output_interval=1e-3, out=tmp_path / "run.h5")
    z = strip.nodes[res.contact_nodes, 2]
    state = res.contact_state[-1]
    assert set(np.unique(state)) == {0, 1} and CONTACT_STATES[0] == "open"
    assert (res.gap[-1][state == 0] > 0).all() and (res.normal_force[-1][state == 0] == 0).all()
    # Within an element of the lift-off (two on the floor side: beside the touch-down node,
    # which carries the touch-down reaction, a node may stand off by round-off).
    assert z[state == 0].min() >= 0.1 - 0.0438 - 0.01 and z[state == 1].max() <= 0.1 - 0.0438 + 0.005
    back = es.Results.load(tmp_path / "run.h5")
    for name in ("normal_pressure", "gap", "contact_state"):
        np.testing.assert_array_equal(getattr(back, name), getattr(res, name))
    res.to_vtk(tmp_path / "vtk", strip, material)
    points = meshio.read(tmp_path / "vtk" / "results_0002.vtu").point_data
    np.testing.assert_array_equal(points["contact_state"][res.contact_nodes], state)
    assert (np.delete(points["contact_state"], res.contact_nodes) == -1).all()
    levels, sections = plots.section_contact_state(res)
    assert sections.shape == (len(res.time), 21) and sections[-1, -1] == 0 and sections[-1, 0] == 1
    plots.save_figure(plots.plot_contact_state(res), tmp_path / "contact_state.png")


@pytest.mark.validation
def test_snake_example_moves_headward_on_anisotropic_friction(record_validation):
    # examples/snake_anisotropic.toml on a coarse mesh (20×1×1) for two periods: the wave
    # travels head to tail and the body moves head-ward (+Z), several times faster than on
    # the isotropic floor (README, "Snake gaits": 0.023 vs 0.0011 body lengths a period
    # on the 40×2×2 mesh).
    from elastoslide.cli import PRESETS
    from elastoslide.config import load_config

    cfg = load_config(PRESETS / "snake_anisotropic.toml")
    assert cfg.floor.body_frame and (cfg.floor.forward, cfg.floor.backward, cfg.floor.lateral) == (1.0, 1.5, 2.0)
    body = es.Beam(length=0.1, width=0.005, height=0.005, divisions=(20, 1, 1))

    def advance(floor):
        res = es.Simulation(body, cfg.material, floor, cfg.loads, gravity=G).run(t_end=1.0, output_interval=0.05)
        return res.com[-1, 2] - res.com[0, 2]

    snake, isotropic = advance(cfg.floor), advance(es.RoughPlane(mu=1.0))
    record_validation("snake_preset.headward_advance", snake / 0.1, tolerance=1e-3, relation="above")
    record_validation("snake_preset.over_isotropic", snake / abs(isotropic), tolerance=5, relation="above")


@pytest.mark.validation
def test_lifting_example_sidewinds_on_unilateral_contact(record_validation):
    # examples/snake_lifting.toml on a coarse mesh (20×1×1) for two periods: the lift wave a
    # quarter period ahead of the in-plane wave raises parts of the body off the floor (gaps
    # of 0.56 mm, a tenth of the height) and turns the head-ward slither into a sideways
    # motion, sidewinding (README, "Snake gaits": 0.21 body lengths a period across on
    # 40×2×2). Measured here: 47.8 mm across with the lift wave, 0.25 mm without, and the
    # contact never opens without it.
    from elastoslide.cli import PRESETS
    from elastoslide.config import load_config

    cfg = load_config(PRESETS / "snake_lifting.toml")
    assert cfg.floor.contact == "unilateral" and [load.axis for load in cfg.loads] == ["Y", "X"]
    body = es.Beam(length=0.1, width=0.005, height=0.005, divisions=(20, 1, 1))

    def run(loads):
        return es.Simulation(body, cfg.material, cfg.floor, loads, gravity=G).run(t_end=1.0, output_interval=0.05)

    lifting, flat = run(cfg.loads), run(cfg.loads[:1])
    across = lifting.com[-1, 0] - lifting.com[0, 0]
    record_validation("lifting_preset.across", abs(across) / 0.1, tolerance=0.1, relation="above")
    record_validation("lifting_preset.over_flat", abs(across) / abs(flat.com[-1, 0] - flat.com[0, 0]), tolerance=20,
                      relation="above")
    assert lifting.gap.max() > 1e-4 and (lifting.contact_state == 0).any()
    assert flat.gap.max() <= 0 and not (flat.contact_state[1:] == 0).any()


@pytest.mark.validation
def test_round_snake_example_moves_headward_on_unilateral_contact(record_validation):
    # examples/round_snake.toml (round, tapered, unilateral, friction 0.1 : 0.15 : 0.2) on a
    # coarse mesh (10 along × 8 around × 1, 6 s on a loaded machine) for two periods: the wave
    # travels head to tail and the body moves head-ward (measured 0.81 mm, 0.008 l; the preset's
    # 40 × 8 × 1 over 2 s: 2.9 mm, 1.6 mm/s after the first period). On the isotropic floor
    # (μ = 0.15) the same wave moves it tail-ward (−1.7 mm): the advance is the anisotropy's.
    from elastoslide.cli import PRESETS
    from elastoslide.config import load_config

    cfg = load_config(PRESETS / "round_snake.toml")
    assert isinstance(cfg.body, es.RoundBeam) and cfg.floor.contact == "unilateral"
    assert cfg.body.radii.min() < cfg.body.radii.max()  # tapered
    body = es.RoundBeam(length=cfg.body.length, divisions=(10, 8, 1), profile=cfg.body.profile)

    def advance(floor):
        res = es.Simulation(body, cfg.material, floor, cfg.loads, gravity=G).run(t_end=1.0, output_interval=0.05)
        return res.com[-1, 2] - res.com[0, 2]

    snake, isotropic = advance(cfg.floor), advance(es.RoughPlane(mu=0.15, contact="unilateral"))
    record_validation("round_snake_preset.headward_advance", snake / 0.1, tolerance=5e-3, relation="above")
    assert isotropic < 0 < snake


def preset_speed(name, divisions, floor=None, loads=None, tolerance_factor=1.0):
    """The CoM speed of a snake preset over its third and fourth periods (t = 1–2 s), along
    (X, Z), in body lengths a period, on a coarse mesh: the run of `name` with its floor and
    loads (or these), at `tolerance_factor` × the default step tolerance."""
    from elastoslide.cli import PRESETS
    from elastoslide.config import load_config

    cfg = load_config(PRESETS / f"{name}.toml")
    body = es.Beam(length=0.1, width=0.005, height=0.005, divisions=divisions)
    res = es.Simulation(body, cfg.material, floor or cfg.floor, loads or cfg.loads, gravity=G).run(
        t_end=2.0, output_interval=0.5, tolerance=es.model.simulation.DEFAULTS.tolerance * tolerance_factor)
    assert res.time[2] == pytest.approx(1.0) and res.time[4] == pytest.approx(2.0)
    moved = res.com[4] - res.com[2]
    return np.array([moved[0], moved[2]]) / 0.1 / 2


def test_snake_preset_speed_is_step_converged_on_a_coarse_mesh():
    # examples/snake_anisotropic.toml on 20×1×1 (9 s on an idle machine): its head-ward speed over t = 1–2 s
    # with the default step control against the same coarse case at 1/100 of the step
    # tolerance (4.4 times the steps), within 2 % (measured 0.1 %: 0.0402 against 0.0401
    # body lengths a period). The isotropic floor (μ = 1) moves the body more than 5 times
    # slower (measured 0.0065, 6.2 times; on 40×2×2 the README's 0.023 against 0.0011).
    snake, reference = preset_speed("snake_anisotropic", (20, 1, 1)), preset_speed(
        "snake_anisotropic", (20, 1, 1), tolerance_factor=0.01)
    assert reference[1] > 0.01 and abs(snake[1] - reference[1]) < 0.02 * reference[1]
    isotropic = preset_speed("snake_anisotropic", (20, 1, 1), floor=es.RoughPlane(mu=1.0), tolerance_factor=0.01)
    assert reference[1] > 5 * abs(isotropic[1])


@pytest.mark.slow
def test_lifting_preset_speed_is_step_converged_on_a_coarse_mesh():
    # examples/snake_lifting.toml on 10×1×1 (29 s on an idle machine, 50 s loaded): its sideways (sidewinding) speed over
    # t = 1–2 s with the default step control against the same coarse case at 1/100 of the
    # step tolerance (15 times the steps), within 2 % (measured 0.13 %: 0.2455 against
    # 0.2452 body lengths a period; 40×2×2 with the defaults: the README's 0.205); it moves
    # more than 5 times faster across than along its axis (measured 0.009 head-ward).
    lifting, reference = preset_speed("snake_lifting", (10, 1, 1)), preset_speed(
        "snake_lifting", (10, 1, 1), tolerance_factor=0.01)
    assert abs(reference[0]) > 0.1 and abs(lifting[0] - reference[0]) < 0.02 * abs(reference[0])
    assert abs(reference[0]) > 5 * abs(reference[1])


def test_friction_patches_api_config_and_errors():
    floor = es.RoughPlane(mu=1.0, patches=[{"x": (-0.1, 0.1), "z": (0.0, 0.2), "mu": 0.4},
                                           {"x": (-0.1, 0.1), "z": (0.2, 0.3), "lateral": 2.0, "mu": 1.0}])
    assert floor.patches[0] == {"x": (-0.1, 0.1), "z": (0.0, 0.2), "forward": 0.4, "backward": 0.4, "lateral": 0.4}
    assert floor.body_frame  # the second patch is anisotropic
    for patches, message in [([{"x": (0, 1), "z": (0, 1), "mu": 1}, {"x": (0.5, 2), "z": (0.5, 2), "mu": 1}],
                              "friction patch 1: overlaps friction patch 0"),
                             ([{"x": (0, 1), "z": (0, 1), "mu": NAN}], "friction patch 0: the forward friction"),
                             ([{"x": (0, 1), "z": (0, 1)}], "friction patch 0 needs mu"),
                             ([{"x": (0, 1), "z": (1, 0), "mu": 1}], "x_min < x_max and z_min < z_max"),
                             ([{"x": 1, "z": (0, 1), "mu": 1}], "x must be a pair"),
                             ([{"x": (0, 1), "z": (0, 1), "mu": 1, "friction": 2}], "unknown key 'friction'")]:
        with pytest.raises(ValueError, match=message):
            es.RoughPlane(patches=patches)
    cfg = parse_config(config({"patches": [{"x": [-0.1, 0.1], "z": [0.0, 0.2], "mu": 0.4}]}))
    assert cfg.floor.patches[0]["lateral"] == 0.4
    with pytest.raises(ConfigError, match="floor: friction patch 0: overlaps|floor: friction patch 1: overlaps"):
        parse_config(config({"patches": [{"x": [0, 1], "z": [0, 1], "mu": 1}, {"x": [0, 1], "z": [0, 1], "mu": 1}]}))


def test_a_stiff_bar_on_a_patch_stops_at_its_coefficient():
    bar = es.Beam(length=0.04, width=0.01, height=0.01, divisions=(4, 1, 1))
    floor = es.RoughPlane(mu=1.0, patches=[{"x": (-0.1, 0.1), "z": (-0.1, 0.2), "mu": 0.4}])
    res = es.Simulation(bar, STIFF, floor, gravity=G).run(t_end=0.03, dt=1e-4, output_interval=1e-4,
                                                         initial_velocity=(0.0, 0.0, 0.1))
    stop = res.time[np.argmax(res.com_velocity[:, 2] < 1e-4)]
    assert stop == pytest.approx(0.1 / (0.4 * G), rel=0.01, abs=1e-4)
