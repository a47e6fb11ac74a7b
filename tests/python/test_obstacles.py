"""Rigid obstacles against references: a block on an incline below and above tan θ = μ
(Coulomb: at rest, resp. a = g (sin θ − μ cos θ)), a block dropped onto a frictionless
slope (no tunnelling; momentum along the slope conserved), a cantilever propped by a peg
(the reaction of a propped cantilever under a mid-span load, 5F/16), and the named errors
of bad obstacles."""

from pathlib import Path

import numpy as np
import pytest

import elastoslide as es
from elastoslide.config import load_config

G = 9.81
EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def block_on(angle, length=0.02, width=0.01, height=0.005, divisions=(4, 2, 1)):
    """A beam rotated about X by `angle` so that its bottom lies on the incline Y = Z tan θ."""
    beam = es.Beam(length=length, width=width, height=height, divisions=divisions)
    c, s = np.cos(angle), np.sin(angle)
    rotation = np.array([[1, 0, 0], [0, c, s], [0, -s, c]])
    body = es.HexMesh(beam.nodes @ rotation.T, beam.elements)
    # The bottom (η = −1) faces of the structured beam's lowest element layer.
    nz, nx, ny = divisions
    body.add_face_set("bottom", [(e, 2) for e in range(nz * nx)])
    return body


MATERIAL = es.StVenantKirchhoff(young=1e7, poisson=0.3, density=1e3)


def downhill(results, angle):
    """The CoM's travel along the incline, positive downhill [m]."""
    down = -np.array([0.0, np.sin(angle), np.cos(angle)])
    return (results.com - results.com[0]) @ down


@pytest.mark.validation
@pytest.mark.parametrize("angle, mu", [(np.radians(30), 0.3), (np.radians(10), 0.3)])
def test_a_block_on_an_incline_stays_below_tan_theta_mu_and_slides_above_it(angle, mu, record_validation):
    sim = es.Simulation(block_on(angle), MATERIAL, floor=None, gravity=G,
                        obstacles=[es.Incline(angle, mu=mu, epsilon=1e-4)])
    res = sim.run(t_end=0.2, output_interval=0.005)
    s = downhill(res, angle)
    if np.tan(angle) > mu:
        # Fit s = s0 + v0 t + a t²/2 after the contact's first settling (t ≥ 0.02 s).
        late = res.time >= 0.02
        a = 2 * np.polyfit(res.time[late], s[late], 2)[0]
        record_validation("incline.sliding_acceleration", a, reference=G * (np.sin(angle) - mu * np.cos(angle)),
                          tolerance=0.01, relation="rel", unit="m/s²")
    else:
        # At rest but for the regularized law's creep, v ≈ ε tan θ / μ (< ε).
        speed = np.abs(np.gradient(s, res.time))[res.time >= 0.05].max()
        record_validation("incline.speed_below_threshold", speed, tolerance=1e-4, unit="m/s")
    # The penalty's penetration t_n / k, k = 100 E / h (h = √(face area) = 5 mm): the mean
    # weight's is ρ g H cos θ / k = 2.4e-10 m; the start at zero gap drops the block onto
    # the slope (no preload on obstacles) and rocks it on its contact, which shifts the
    # pressure toward its edges (measured: up to 7 times the mean sliding, 11 at rest, where
    # nothing damps the rocking). Bound: 20 times.
    static = 1e3 * G * 0.005 * np.cos(angle) / (100 * 1e7 / 0.005)
    assert res.obstacles[0].gap.min() > -20 * static


def block_across(angle, length=0.02, width=0.01, height=0.005, divisions=(4, 2, 1)):
    """The block rotated about Z by `angle` so that its bottom lies on the slope Y = −X tan θ,
    its axis (Z) level and across the slope."""
    beam = es.Beam(length=length, width=width, height=height, divisions=divisions)
    c, s = np.cos(angle), np.sin(angle)
    body = es.HexMesh(beam.nodes @ np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]]).T, beam.elements)
    nz, nx, ny = divisions
    body.add_face_set("bottom", [(e, 2) for e in range(nz * nx)])
    return body


@pytest.mark.validation
@pytest.mark.parametrize("across", [False, True], ids=["along", "across"])
def test_body_frame_friction_on_a_slope_takes_the_coefficient_of_the_slide(across, record_validation):
    # Coefficients forward : backward : lateral = 0.1 : 0.2 : 0.3 on a 30° slope. Along: the
    # block's axis points up the slope, it slides tail-ward, a = g (sin θ − μ_backward cos θ);
    # across: its axis is level, it slides sideways, a = g (sin θ − μ_lateral cos θ).
    angle = np.radians(30)
    coefficients = {"forward": 0.1, "backward": 0.2, "lateral": 0.3}
    if across:
        body, down = block_across(angle), np.array([np.cos(angle), -np.sin(angle), 0.0])
        slope = es.HalfSpace(normal=(np.sin(angle), np.cos(angle), 0.0), face_set="bottom", **coefficients)
    else:
        body, down = block_on(angle), -np.array([0.0, np.sin(angle), np.cos(angle)])
        slope = es.Incline(angle, face_set="bottom", **coefficients)
    mu = coefficients["lateral" if across else "backward"]
    res = es.Simulation(body, MATERIAL, floor=None, gravity=G, obstacles=[slope]).run(t_end=0.2,
                                                                                      output_interval=0.005)
    s = (res.com - res.com[0]) @ down
    late = res.time >= 0.02
    a = 2 * np.polyfit(res.time[late], s[late], 2)[0]
    record_validation(f"incline.body_frame_{'lateral' if across else 'backward'}_acceleration", a,
                      reference=G * (np.sin(angle) - mu * np.cos(angle)), tolerance=0.01, relation="rel",
                      unit="m/s²")


@pytest.mark.validation
def test_a_drop_onto_a_frictionless_slope_does_not_tunnel_and_keeps_the_momentum_along_it(record_validation):
    angle = np.radians(20)
    normal = np.array([0.0, np.cos(angle), -np.sin(angle)])
    along = np.array([0.0, np.sin(angle), np.cos(angle)])
    body = block_on(angle)
    lifted = es.HexMesh(body.nodes + 0.002 * normal, body.elements)  # 2 mm above the slope
    lifted.add_face_set("bottom", [(e, 2) for e in range(8)])
    v0 = 0.5
    sim = es.Simulation(lifted, MATERIAL, floor=None, gravity=0.0, obstacles=[es.Incline(angle, mu=0.0)])
    # Falling onto it at 0.5 m/s while sliding up it at 0.1 m/s; outputs every 10 µs to see
    # the impact (about 20 µs long).
    res = sim.run(t_end=0.008, output_interval=1e-5, initial_velocity=-v0 * normal + 0.1 * along)
    gap = res.obstacles[0].gap
    assert gap.min() < 0, "the block reaches the slope"
    # Bound: the penetration of a rigid block of the same mass on the penalty's spring k A
    # (A the bottom's area) at the impact speed, v0 √(m / (k A)); the body's own compliance
    # in series only lowers it.
    mass, area, k = 1e3 * 0.02 * 0.01 * 0.005, 0.02 * 0.01, 100 * 1e7 / 0.005
    record_validation("slope_drop.deepest_penetration", -gap.min() / (v0 * np.sqrt(mass / (k * area))),
                      tolerance=1.0, unit="of the rigid block's")
    # Frictionless: no force along the slope, so the momentum along it stays.
    record_validation("slope_drop.momentum_along_slope", np.abs(res.com_velocity @ along - 0.1).max() / 0.1,
                      tolerance=1e-6, unit="relative")
    assert res.com_velocity[-1] @ normal > 0, "it bounced back off"


@pytest.mark.validation
def test_a_peg_props_a_cantilever_with_the_reaction_5F_over_16(record_validation):
    # Cantilever clamped at Z = 0, a peg touching its side at the tip, a lateral force F
    # at mid-span toward the peg, ramped over 20 first-bending periods: the peg holds the tip
    # back by the free cantilever's tip deflection δ = 5 F L³ / (48 E I), so it presses with
    # 3 E I δ / L³ (the propped cantilever's R = 5F/16; Euler–Bernoulli, small deflection;
    # the 40×2×2 mesh and 3D effects: < 1 %).
    length, side = 0.1, 0.005
    beam = es.Beam(length=length, width=side, height=side, divisions=(40, 2, 2))
    beam.add_face_set("side", [(e, 3) for e in range(beam.num_elements) if e % 2 == 1])  # ξ = +1 at X = +b/2
    material = es.StVenantKirchhoff(young=1e8, poisson=0.3, density=1e3)
    radius = 0.002
    peg = es.Peg(x=side / 2 + radius, z=length, radius=radius, face_set="side")
    mid = [n for n in beam.node_set("top") if abs(beam.nodes[n, 2] - length / 2) < 1e-9]
    force = 0.01  # [N], deflecting the free cantilever's tip 2·10⁻⁴ L
    load = es.NodalForce(mid, (force / len(mid), 0.0, 0.0), factor=es.programs.Trapezoid(rise=0.2, hold=1.0, fall=0.1))
    sim = es.Simulation(beam, material, floor=None, loads=[load], gravity=0.0, clamp="tail", obstacles=[peg])
    res = sim.run(t_end=0.3, output_interval=0.002)
    hold = res.time >= 0.25
    reaction = -res.obstacles[0].force[hold, :, 0].sum(axis=1).mean()
    inertia = side**4 / 12
    delta = 5 * force * length**3 / (48 * material.young * inertia)
    record_validation("peg_cantilever.reaction", reaction, reference=3 * material.young * inertia * delta / length**3,
                      tolerance=0.02, relation="rel", unit="N")
    # No node inside the peg deeper than the penalty's t_n / k at the peak nodal force.
    assert res.obstacles[0].gap.min() > -1e-3 * side


@pytest.mark.parametrize("make, message", [
    (lambda: es.Peg(x=0.0, z=0.05, radius=0.003), "obstacle 0: the peg .* overlaps the body at t = 0: node"),
    (lambda: es.Box(lower=(-1, -1, 0.015), upper=(1, 0.001, 0.035)), "overlaps the body at t = 0"),
    (lambda: es.Peg(x=0.1, z=0.05, radius=-1.0), "radius"),
    (lambda: es.Incline(0.2, mu=-0.1), "mu"),
    (lambda: es.Incline(2.0), "angle"),
    (lambda: es.Peg(x=0.1, z=0.05, radius=0.01, face_set="nowhere"), "nowhere"),
    (lambda: es.Terrain([0, 1], [0, 1], lambda x, z: np.nan), "not a finite number"),
    (lambda: es.Terrain([0, 1], [0, 1], lambda x, z: 1 / 0), "the terrain callable failed"),
    (lambda: es.Terrain([0, 1], [0, 1], np.zeros((3, 2))), "shape"),
    (lambda: es.HalfSpace(normal=(0, 0)), "normal"),
    (lambda: es.Incline(0.2, lateral=-0.5), "lateral"),
    (lambda: es.Incline(0.2, forward=0.3, form="sideways"), "sideways"),
])
def test_bad_obstacles_are_named_errors_before_the_state_moves(make, message):
    beam = es.Beam(length=0.1, width=0.005, height=0.005, divisions=(10, 1, 1))
    with pytest.raises(ValueError, match=message):
        es.Simulation(beam, MATERIAL, floor=None, obstacles=[make()])


@pytest.mark.parametrize("obstacle", [
    es.Incline(np.radians(20), point=(0.0, 0.01, 0.0)),
    es.HalfSpace(point=(0.02, 0.0, 0.0), normal=(-1.0, 0.0, 0.2)),
    es.Peg(x=0.01, z=0.05, radius=0.003),
    es.Box(lower=(0.01, 0.0, 0.02), upper=(0.03, 0.004, 0.05)),
], ids=["incline", "wall", "peg", "box"])
def test_the_drawn_surface_lies_on_the_obstacle(obstacle):
    # Every vertex the 3D views draw is on the surface the core's distance describes (d = 0
    # to rounding).
    vertices, triangles = obstacle.world_surface(((-0.05, 0.05), (0.0, 0.1)))
    assert triangles.min() >= 0 and triangles.max() < len(vertices)
    distances = np.array([obstacle.distance(v) for v in vertices])
    assert np.abs(distances).max() <= 1e-12


def test_drawn_terrain_is_the_core_interpolant():
    terrain = es.Terrain(np.linspace(0, 0.1, 6), np.linspace(0, 0.2, 9), lambda x, z: 0.01 * np.sin(30 * x + 20 * z))
    vertices, _ = terrain.world_surface(((0.0, 0.1), (0.0, 0.2)))
    heights = np.array([terrain.height(x, z) for x, _, z in vertices])
    assert np.array_equal(vertices[:, 1], heights)


@pytest.mark.validation
def test_the_incline_preset_lands_and_slides_with_coulombs_acceleration(record_validation):
    # examples/incline.toml: released with its head's lower edge on the slope, the beam tips
    # onto it; from t = 0.2 s it slides at a = g (sin θ − μ cos θ) (fit of s(t) to t = 0.5 s).
    config = load_config(EXAMPLES / "incline.toml")
    res = config.simulation_object().run(t_end=config.run["t_end"], output_interval=config.run["output_interval"])
    incline = config.obstacles[0]
    theta, mu = incline.angle, incline.mu
    late = res.time >= 0.2
    a = 2 * np.polyfit(res.time[late], downhill(res, theta)[late], 2)[0]
    record_validation("incline.preset_acceleration", a, reference=G * (np.sin(theta) - mu * np.cos(theta)),
                      tolerance=0.01, relation="rel", unit="m/s²")


def test_paraview_series_holds_each_obstacles_forces_on_its_points(tmp_path):
    import meshio

    # A beam falling onto a frictionless box step: the step's forces, gaps and states in
    # the .vtu files are the results' at its points, zero (−1) elsewhere.
    beam = es.Beam(length=0.1, width=0.005, height=0.005, divisions=(10, 1, 1))
    step = es.Box(lower=(-0.01, -0.01, 0.05), upper=(0.01, -1e-4, 0.11))
    res = es.Simulation(beam, MATERIAL, floor=None, gravity=G, obstacles=[step]).run(t_end=0.01, output_interval=0.005)
    pvd = res.to_vtk(tmp_path / "vtk", beam, MATERIAL)
    assert pvd.exists()
    last = meshio.read(tmp_path / "vtk" / f"results_{len(res.time) - 1:04d}.vtu")
    contact = res.obstacles[0]
    assert contact.normal_force[-1].max() > 0, "the beam rests on the step"
    force = np.zeros((beam.num_nodes, 3))
    force[contact.nodes] = contact.force[-1]
    np.testing.assert_array_equal(last.point_data["obstacle_0_force"], force)
    states = np.full(beam.num_nodes, -1)
    states[contact.nodes] = contact.contact_state[-1]
    np.testing.assert_array_equal(last.point_data["obstacle_0_contact_state"], states)


def test_a_run_on_an_obstacle_resumes_from_its_checkpoint(tmp_path):
    # The block sliding down the 30° incline in steps of 1 ms, stopped at t = 0.02 s and
    # resumed from the file's checkpoint to 0.04 s, against the run through: the obstacle's
    # lagged normals restart from the checkpoint's accepted state, so the two agree to
    # Newton's tolerance, not to round-off (measured 2.4e-10 of the travel; bound 1e-9); a
    # floorless body's file holds its (empty) floor series and the obstacle's outputs.
    def simulation():
        return es.Simulation(block_on(np.radians(30)), MATERIAL, floor=None, gravity=G,
                             obstacles=[es.Incline(np.radians(30), mu=0.3)])

    full = simulation().run(t_end=0.04, dt=1e-3, output_interval=0.005)
    simulation().run(t_end=0.02, dt=1e-3, output_interval=0.005, out=tmp_path / "first.h5")
    rest = simulation().run(t_end=0.04, dt=1e-3, output_interval=0.005, resume=tmp_path / "first.h5")
    assert rest.time[0] == pytest.approx(0.02) and rest.time[-1] == pytest.approx(0.04)
    travel = np.abs(full.displacements[-1]).max()
    assert np.abs(rest.displacements[-1] - full.displacements[-1]).max() < 1e-9 * travel
    assert rest.obstacles[0].gap.shape == (len(rest.time), len(full.obstacles[0].nodes))
