"""3D views: the boundary surface from the core, PNGs of the requested size that show the
body, GIFs with the requested frames, colours that are the data, and clear errors for bad
arguments and for results that cannot be drawn."""

import dataclasses

import numpy as np
import pytest
from matplotlib import colormaps
from matplotlib.colors import to_rgba
from PIL import Image

import elastoslide as es
from elastoslide.output import view_3d
from elastoslide.output.plots import CONTACT_STATE_COLOURS, save_figure
from elastoslide.output.results import ObstacleContacts
from elastoslide.output.view_3d import animate_3d, plot_3d

from test_plots import run  # noqa: F401 (the fixture: 11 outputs of a wriggling 10 × 1 × 1 beam on the floor)

BODY = es.Beam(length=0.1, width=0.005, height=0.005, divisions=(10, 1, 1))  # the run's


def body_collection(figure):
    """The body's Poly3DCollection (zorder 2) in a 3D view."""
    (body,) = [c for c in figure.axes[0].collections if c.get_zorder() == 2]
    return body


def rows_sorted(colours):
    """RGBA rows in lexicographic order: mplot3d keeps a collection's colours in drawing
    (depth) order, so colours compare as a multiset."""
    colours = np.asarray(colours)
    return colours[np.lexsort(colours.T[::-1])]


def test_boundary_faces_of_a_beam_are_its_skin_facing_out():
    # A 4 × 2 × 3 box: 2(4·2 + 2·3 + 3·4) = 52 faces, each normal pointing away from the centre.
    beam = es.Beam(length=0.1, width=0.02, height=0.03, divisions=(4, 2, 3))
    faces = beam.boundary_faces()
    assert faces.shape == (52, 4)
    x = beam.nodes[faces]
    normals = np.cross(x[:, 2] - x[:, 0], x[:, 3] - x[:, 1])
    outward = np.einsum("fk,fk->f", normals, x.mean(axis=1) - beam.nodes.mean(axis=0))
    assert (outward > 0).all()
    # Each face's element holds its 4 nodes.
    elements = beam.elements[beam.boundary_face_elements()]
    assert all(set(face) <= set(element) for face, element in zip(faces, elements))


def test_png_has_the_requested_size_and_shows_the_body(run, tmp_path):
    path = save_figure(plot_3d(run, color_by="none", size=(640, 480)), tmp_path / "body.png")
    with Image.open(path) as image:
        assert image.size == (640, 480)
        pixels = np.asarray(image.convert("RGB"), dtype=float)
    assert pixels.std() > 10  # not blank
    # The body's faces are drawn in its flat colour: hundreds of pixels of exactly it.
    body = np.array(to_rgba(view_3d.BODY_COLOUR)[:3]) * 255
    assert (np.abs(pixels - body).max(axis=2) <= 2).sum() > 200


def test_speed_colours_are_the_faces_mean_node_speeds(run):
    k = 3
    figure = plot_3d(run, time=run.time[k], color_by="speed")
    faces = BODY.boundary_faces()
    speed = np.linalg.norm(run.velocities[k], axis=1)[faces].mean(axis=1)
    assert speed.max() > 0
    # One scale from 0 to the fastest node of the output (the colour bar's).
    expected = colormaps[view_3d.SPEED_COLOURS](speed / np.linalg.norm(run.velocities[k], axis=1).max())
    np.testing.assert_allclose(rows_sorted(body_collection(figure).get_facecolor()), rows_sorted(expected), atol=1e-12)


def test_contact_points_are_coloured_by_their_state(run):
    figure = plot_3d(run, time=run.time[-1], color_by="contact_state")
    figure.canvas.draw()  # mplot3d reports a scatter's colours once it has projected them
    (points,) = [c for c in figure.axes[0].collections if c.get_zorder() == 3]
    states = run.contact_state[-1]
    assert set(np.unique(states)) <= {1, 2}  # on the floor, sticking or slipping
    expected = [to_rgba(CONTACT_STATE_COLOURS[s]) for s in states]
    np.testing.assert_allclose(rows_sorted(points.get_facecolor()), rows_sorted(expected), atol=1e-12)


def test_an_obstacles_closed_points_are_drawn_beside_the_floors(run):
    # An obstacle touching the head's nodes at the last output, two of them closed (stick, slip):
    # they are drawn with the floor's points; its open points are not.
    head = BODY.node_set("head")
    states = np.zeros((len(run.time), len(head)), np.int8)
    states[-1, :2] = (1, 2)
    zeros = np.zeros(states.shape)
    touched = dataclasses.replace(run, obstacles=[ObstacleContacts(
        nodes=head, gap=zeros, normal_force=zeros, force=np.zeros(states.shape + (3,)), contact_state=states)])
    figure = plot_3d(touched, time=run.time[-1], color_by="contact_state")
    figure.canvas.draw()
    (points,) = [c for c in figure.axes[0].collections if c.get_zorder() == 3]
    expected = [to_rgba(CONTACT_STATE_COLOURS[s]) for s in np.concatenate([run.contact_state[-1], [1, 2]])]
    np.testing.assert_allclose(rows_sorted(points.get_facecolor()), rows_sorted(expected), atol=1e-12)


def test_time_picks_the_nearest_output(run):
    figure = plot_3d(run, time=run.time[2] + 1e-4)
    assert "t = 0.01 s" in [text.get_text() for text in figure.axes[0].texts]


def test_gif_has_the_requested_frames_and_size(run, tmp_path):
    path = animate_3d(run, tmp_path / "body.gif", frames=3, fps=5, size=(400, 300), color_by="contact_state")
    with Image.open(path) as gif:
        assert gif.format == "GIF" and gif.n_frames == 3 and gif.size == (400, 300)
    with Image.open(animate_3d(run, tmp_path / "all.gif", frames=100, size=(400, 300))) as gif:
        assert gif.n_frames == len(run.time)  # at most one frame an output


class Ramp:
    """A plane rising along Z over the view's ground area, recording the extent it was asked for."""

    def world_surface(self, extent):
        self.extent = extent
        (x0, x1), (z0, z1) = extent
        vertices = [(x0, 0.0, z0), (x1, 0.0, z0), (x1, 0.01, z1), (x0, 0.01, z1)]
        return np.array(vertices), np.array([[0, 1, 2], [0, 2, 3]])


def test_extra_surfaces_are_drawn_over_the_ground_the_view_covers(run):
    ramp = Ramp()
    figure = plot_3d(run, surfaces=[ramp])
    (x0, x1), (z0, z1) = ramp.extent
    x = run.positions[-1]
    assert x0 < x[:, 0].min() and x[:, 0].max() < x1 and z0 < x[:, 2].min() and x[:, 2].max() < z1
    (surface,) = [c for c in figure.axes[0].collections if c.get_zorder() == 1]
    assert len(surface.get_facecolor()) in (1, 2)
    assert figure.axes[0].get_zlim()[1] >= 0.01  # the view is tall enough for the ramp


@pytest.mark.parametrize("surface, message", [
    (object(), "surfaces[0]"),
    (type("Flat", (), {"world_surface": lambda self, extent: (np.zeros((3, 2)), np.array([[0, 1, 2]]))})(),
     "vertices of shape (3, 2)"),
])
def test_a_bad_surface_is_a_value_error_naming_it(run, surface, message):
    with pytest.raises(ValueError) as error:
        plot_3d(run, surfaces=[surface])
    assert message in str(error.value)


@pytest.mark.parametrize("arguments, message", [
    ({"color_by": "strain"}, "color_by must be one of 'speed', 'stress', 'contact_state', 'none', got 'strain'"),
    ({"time": 0.7}, "times [0.7] lie outside the run [0, 0.05] s"),
    ({"time": "end"}, "time must be an instant [s] within the run, got 'end'"),
    ({"size": (640, 10)}, "size must be (width, height) in pixels"),
    ({"magnify": 0}, "magnify must be a finite positive factor"),
])
def test_bad_arguments_are_value_errors_naming_them(run, arguments, message):
    with pytest.raises(ValueError) as error:
        plot_3d(run, **arguments)
    assert message in str(error.value)


def test_bad_animation_arguments_are_value_errors(run, tmp_path):
    with pytest.raises(ValueError, match="frames must be an integer >= 2"):
        animate_3d(run, tmp_path / "x.gif", frames=1)
    with pytest.raises(ValueError, match="color_by must be one of"):
        animate_3d(run, tmp_path / "x.gif", color_by="pressure")
    assert not (tmp_path / "x.gif").exists()


def test_loaded_results_keep_the_mesh_and_draw(run, tmp_path):
    run.save(tmp_path / "run.h5")
    back = es.Results.load(tmp_path / "run.h5")
    np.testing.assert_array_equal(back.elements, BODY.elements)
    np.testing.assert_array_equal(rows_sorted(body_collection(plot_3d(back)).get_facecolor()),
                                  rows_sorted(body_collection(plot_3d(run)).get_facecolor()))


def test_results_that_cannot_be_drawn_say_why(run):
    with pytest.raises(ValueError, match="results hold no mesh connectivity"):
        plot_3d(dataclasses.replace(run, elements=np.zeros((0, 8), np.int64)))
    empty = dataclasses.replace(run, time=np.zeros(0), positions=np.zeros((0, BODY.num_nodes, 3)))
    with pytest.raises(ValueError, match="results hold 0 output times"):
        plot_3d(empty)
    floating = dataclasses.replace(run, contact_nodes=np.zeros(0, np.int64))
    with pytest.raises(ValueError, match="no contact points"):
        plot_3d(floating, color_by="contact_state")


def test_stress_colours_are_the_elements_von_mises_stress_from_the_core(run):
    # A face's colour is its element's √(3 J₂) of the Cauchy stress the core gives ParaView
    # (element_strain_stress), through the colour bar's scale.
    material = es.StVenantKirchhoff(young=1.7e8, poisson=0.48, density=1.7e3)  # the run's
    k = len(run.time) - 1
    figure = plot_3d(run, color_by="stress", material=material)
    _, cauchy = es._core.Model(BODY._mesh, material, "stabilized", [], []).element_strain_stress(run.displacements[k])
    s = np.asarray(cauchy)
    von_mises = np.sqrt(0.5 * ((s[:, 0] - s[:, 1])**2 + (s[:, 1] - s[:, 2])**2 + (s[:, 2] - s[:, 0])**2)
                        + 3 * (s[:, 3:]**2).sum(axis=1))
    per_face = von_mises[BODY.boundary_face_elements()]
    assert per_face.max() > 0
    expected = colormaps[view_3d.SPEED_COLOURS](per_face / per_face.max())
    np.testing.assert_allclose(rows_sorted(body_collection(figure).get_facecolor()), rows_sorted(expected), atol=1e-12)
    with pytest.raises(ValueError, match="material"):
        plot_3d(run, color_by="stress")
