"""Bodies: the structured beam's counts and sets, profiled and round beams (mass and centre of mass
against the profile's integrals), and mesh validation errors."""

import numpy as np
import pytest

import elastoslide as es
from elastoslide import _core


def test_beam_counts_sets_and_extent():
    body = es.Beam(length=0.1, width=0.005, height=0.004, divisions=(10, 2, 3))
    assert body.num_elements == 10 * 2 * 3
    assert body.num_nodes == 11 * 3 * 4
    x = body.nodes
    np.testing.assert_allclose(x.min(axis=0), [-0.0025, 0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(x.max(axis=0), [0.0025, 0.004, 0.1], atol=1e-15)
    assert np.all(x[body.node_set("tail"), 2] == 0.0)
    assert np.all(x[body.node_set("head"), 2] == 0.1)
    assert np.all(x[body.node_set("bottom"), 1] == 0.0)
    assert len(body.node_set("bottom")) == 11 * 3
    assert {"tail", "head", "bottom", "top"} <= set(body.face_set_names)


@pytest.mark.parametrize("divisions", [(10, 2), (10, 2.5, 2), "abc"])
def test_beam_rejects_bad_divisions(divisions):
    with pytest.raises(ValueError, match="divisions"):
        es.Beam(divisions=divisions)


@pytest.mark.parametrize("name,kwargs", [("length", dict(length=-1.0)), ("width", dict(width=0.0)),
                                         ("height", dict(height=float("nan")))])
def test_beam_rejects_bad_sizes(name, kwargs):
    with pytest.raises(ValueError, match=name):
        es.Beam(**kwargs)


def unit_cube():
    nodes = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0],
                      [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]], dtype=float)
    return nodes, np.arange(8).reshape(1, 8)


def test_hexmesh_accepts_a_valid_element():
    nodes, elements = unit_cube()
    mesh = es.HexMesh(nodes, elements)
    assert mesh.num_elements == 1 and mesh.num_nodes == 8


def test_hexmesh_names_an_inverted_element():
    nodes, elements = unit_cube()
    inverted = elements[:, [4, 5, 6, 7, 0, 1, 2, 3]]
    with pytest.raises(ValueError, match="element 0"):
        es.HexMesh(nodes, inverted)


def test_hexmesh_reports_shapes_and_ranges():
    nodes, elements = unit_cube()
    with pytest.raises(ValueError, match=r"\(8, 2\)"):
        es.HexMesh(nodes[:, :2], elements)
    with pytest.raises(ValueError, match="elements"):
        es.HexMesh(nodes, elements[:, :7])
    with pytest.raises(ValueError, match="integer"):
        es.HexMesh(nodes, elements.astype(float))
    bad = elements.copy()
    bad[0, 3] = 99
    with pytest.raises(ValueError, match="99"):
        es.HexMesh(nodes, bad)
    broken = nodes.copy()
    broken[2, 1] = np.nan
    with pytest.raises(ValueError, match="node 2"):
        es.HexMesh(broken, elements)


def test_missing_set_lists_the_known_ones():
    with pytest.raises(ValueError, match="tail"):
        es.Beam(divisions=(4, 1, 1)).node_set("middle")


# --- profiled and round bodies -------------------------------------------------------------

RHO = 1.7e3


def body_mass_and_com(body):
    """The core's total mass [kg] and centre of mass [m] of the undeformed body: the consistent
    mass's row sums (∫ ρ N_a dV) weight the nodes, so Σ m_a X_a = ∫ ρ X dV."""
    model = _core.Model(body._mesh, es.StVenantKirchhoff(young=1e6, poisson=0.3, density=RHO))
    m = np.asarray(model.nodal_masses)
    return model.total_mass, m @ body.nodes / m.sum()


def simpson(f, z0, z1):
    """∫_{z0}^{z1} f dZ by Simpson's rule: exact for the cubics integrated here."""
    return (z1 - z0) / 6 * (f(z0) + 4 * f(0.5 * (z0 + z1)) + f(z1))


def profile_integrals(stations, area, centroid_y):
    """(∫ A dZ, ∫ Z A dZ, ∫ Ȳ A dZ) of a profile linear between `stations`: on each piece A(Z)
    is quadratic and Z A, Ȳ A cubic, so Simpson's rule per piece is the exact integral."""
    pieces = list(zip(stations, stations[1:]))
    return (sum(simpson(area, *p) for p in pieces),
            sum(simpson(lambda z: z * area(z), *p) for p in pieces),
            sum(simpson(lambda z: centroid_y(z) * area(z), *p) for p in pieces))


# A piecewise-linear taper with a kink at Z = 0.03 (a section of the 20-element mesh): widest
# there, thin at the head.
STATIONS = [0.0, 0.03, 0.1]


def test_tapered_beam_mass_and_com_are_the_profile_integrals():
    widths, heights = [0.004, 0.006, 0.002], [0.003, 0.005, 0.002]
    b = lambda z: np.interp(z, STATIONS, widths)  # noqa: E731
    h = lambda z: np.interp(z, STATIONS, heights)  # noqa: E731
    body = es.Beam(length=0.1, divisions=(20, 2, 3), profile=lambda z: (b(z), h(z)))
    # ρ ∫ b h dZ; centroid Z = ∫ Z b h / ∫ b h, Y = ∫ (h/2) b h / ∫ b h, X = 0 (symmetric).
    volume, first_z, first_y = profile_integrals(STATIONS, lambda z: b(z) * h(z), lambda z: h(z) / 2)
    mass, com = body_mass_and_com(body)
    # The trilinear elements hold the linear pieces exactly, and 2×2×2 Gauss integrates det J
    # (quadratic in ζ) and X det J (cubic) exactly: round-off only.
    assert mass == pytest.approx(RHO * volume, rel=1e-12)
    np.testing.assert_allclose(com[1:], [first_y / volume, first_z / volume], rtol=1e-12)
    assert abs(com[0]) < 1e-12 * 0.1
    np.testing.assert_array_equal(body.nodes[body.node_set("bottom"), 1], 0.0)


def disk_equivalent_circumradius(n):
    """ρ / r of the regular n-gon with the disk's second moment (RoundBeam's docstring):
    (n/24) ρ⁴ sin(2π/n) (2 + cos(2π/n)) = π r⁴ / 4."""
    a = 2 * np.pi / n
    return (np.pi / 4 / (n / 24 * np.sin(a) * (2 + np.cos(a)))) ** 0.25


def test_tapered_round_beam_mass_and_com_are_the_profile_integrals():
    radii = [0.002, 0.003, 0.001]
    r = lambda z: np.interp(z, STATIONS, radii)  # noqa: E731
    n = 16
    body = es.RoundBeam(length=0.1, divisions=(20, n, 2), profile=r)
    # The section is the regular n-gon with circumradius ρ = c r(Z): area (n/2) ρ² sin(2π/n),
    # centroid at Y = ρ (the axis).
    c = disk_equivalent_circumradius(n)
    polygon = 0.5 * n * np.sin(2 * np.pi / n) * c**2
    volume, first_z, first_y = profile_integrals(STATIONS, lambda z: polygon * r(z) ** 2, lambda z: c * r(z))
    mass, com = body_mass_and_com(body)
    assert mass == pytest.approx(RHO * volume, rel=1e-12)
    np.testing.assert_allclose(com[1:], [first_y / volume, first_z / volume], rtol=1e-12)
    assert abs(com[0]) < 1e-12 * 0.1


def test_profile_as_a_table_and_a_callable_agree():
    z = 0.1 * (np.arange(11) / 10)  # the section positions, as the core places them
    table = np.column_stack([0.006 - 0.03 * z, np.full(11, 0.004)])
    by_table = es.Beam(length=0.1, divisions=(10, 1, 1), profile=table)
    by_callable = es.Beam(length=0.1, divisions=(10, 1, 1), profile=lambda z: (0.006 - 0.03 * z, 0.004))
    np.testing.assert_array_equal(by_table.nodes, by_callable.nodes)


def test_round_beam_sets_and_extent():
    body = es.RoundBeam(length=0.1, radius=0.002, divisions=(10, 16, 2))
    x = body.nodes
    assert {"tail", "head", "surface", "bottom"} <= set(body.face_set_names)
    assert x[:, 1].min() == 0.0  # the lowest line on the floor
    rho = 0.002 * disk_equivalent_circumradius(16)
    np.testing.assert_allclose(x.max(axis=0), [rho, 2 * rho, 0.1], rtol=1e-14)
    surface = x[body.node_set("surface")]
    np.testing.assert_allclose(np.hypot(surface[:, 0], surface[:, 1] - rho), rho, rtol=1e-14)
    assert np.all(x[body.node_set("bottom"), 1] <= rho * (1 + 1e-14))
    assert len(body.face_set("bottom")) == 10 * 16 // 2


@pytest.mark.parametrize("make,match", [
    (lambda: es.Beam(divisions=(4, 1, 1), profile=lambda z: (np.where(z > 0.05, np.nan, 0.005), 0.005)),
     r"width at section 3 \(Z = 0.075 m\).*nan"),
    (lambda: es.Beam(divisions=(4, 1, 1), profile=lambda z: (0.005, 0.004 - 0.1 * z)),
     r"height at section 2 \(Z = 0.05 m\).*-0.001"),
    (lambda: es.Beam(divisions=(4, 1, 1), profile=np.full((4, 2), 0.005)), r"shape \(5, 2\)"),
    (lambda: es.Beam(divisions=(4, 1, 1), profile=lambda z: 0.005), r"must return \(width, height\)"),
    (lambda: es.Beam(width=0.005, divisions=(4, 1, 1), profile=lambda z: (0.005, 0.005)), "not both"),
    (lambda: es.RoundBeam(divisions=(4, 16, 2), profile=[0.002, 0.002, -0.001, 0.002, 0.002]),
     r"radius at section 2"),
    (lambda: es.RoundBeam(divisions=(4, 16, 2), profile=lambda z: np.full(5, np.inf)), r"radius at section 0"),
    (lambda: es.RoundBeam(divisions=(4, 6, 2)), "n_around.*multiple of 4.*got 6"),
    (lambda: es.RoundBeam(divisions=(4, 0, 2)), "divisions"),
    (lambda: es.RoundBeam(divisions=(4, 16, 1), radius=0.0), "radius"),
])
def test_bad_bodies_are_named_errors(make, match):
    with pytest.raises(ValueError, match=match):
        make()


def test_empty_sets_are_refused_by_name():
    body = es.Beam(divisions=(4, 1, 1))
    with pytest.raises(ValueError, match="'contact'.*empty"):
        body.add_face_set("contact", [])
    with pytest.raises(ValueError, match="'clamp'.*empty"):
        body.add_node_set("clamp", [])


def test_bilateral_floor_refuses_a_round_body():
    body = es.RoundBeam(divisions=(10, 8, 1))
    material = es.StVenantKirchhoff(young=1.7e8, poisson=0.48, density=1.7e3)
    with pytest.raises(ValueError, match="bilateral.*'bottom'.*unilateral"):
        es.Simulation(body, material, es.RoughPlane(mu=1.0))
    es.Simulation(body, material, es.RoughPlane(mu=1.0, contact="unilateral"))  # builds
