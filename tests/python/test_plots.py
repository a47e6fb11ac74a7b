"""Figures and the top-view animation: files are valid images, axes are labelled with
units, and what is drawn is the data (hand-made arrays with known answers, and a short run)."""

import dataclasses
import math
import re

import numpy as np
import pytest
from matplotlib.image import imread
from PIL import Image

import elastoslide as es
from elastoslide.output import plots
from elastoslide.output.animation import animate_top_view

WIDTH, LENGTH = 0.005, 0.1


def hand_made_results():
    """Three outputs (t = 0, 0.25, 0.5 s) of a beam of 12 nodes: the bottom face (Y = 0)
    has 2 nodes across X at each of Z = 0, l/2, l, listed out of order as contact points.

    u_x grows linearly along Z (a shear, which keeps the outline's area) and u_z is uniform;
    the sliding velocities give known mean speeds per section (table in the test).
    """
    reference = np.array([(x, y, z) for y in (0.0, WIDTH) for z in (0.0, LENGTH / 2, LENGTH)
                          for x in (-WIDTH / 2, WIDTH / 2)])
    contact = np.array([5, 0, 3, 2, 4, 1])
    k = np.arange(3)[:, None]
    u = np.zeros((3, 12, 3))
    u[:, :, 0] = 1e-3 * k * reference[None, :, 2] / LENGTH
    u[:, :, 2] = 5e-4 * k
    # Node id -> (v_X, v_Z) [m/s] at t = 0.25 s; at t = 0.5 s every point slides at (0, 0.2).
    sliding_at_quarter = {0: (0.3, 0.4), 1: (0.0, -0.1), 2: (0.06, 0.08), 3: (-0.06, 0.08),
                          4: (0.0, 0.0), 5: (0.2, 0.0)}
    sliding = np.zeros((3, 6, 2))
    sliding[1] = [sliding_at_quarter[n] for n in contact]
    sliding[2] = (0.0, 0.2)
    com = np.stack([0.01 + 2e-3 * k[:, 0], np.full(3, WIDTH / 2), 0.05 - 1e-3 * k[:, 0] ** 2], axis=1)
    keys = ("kinetic", "strain", "external_work", "active_work", "friction_dissipation", "numerical")
    energy = {key: (i + 1) * np.array([0.0, 1e-4, 3e-4]) for i, key in enumerate(keys)}
    return es.Results(time=np.array([0.0, 0.25, 0.5]), positions=reference + u, displacements=u,
                      velocities=np.zeros_like(u), com=com, com_velocity=np.zeros((3, 3)),
                      angular_momentum=np.zeros((3, 3)), rotation=np.zeros(3), contact_nodes=contact,
                      sliding_velocity=sliding,
                      friction_traction=np.zeros_like(sliding), normal_force=np.zeros((3, 6)), energy=energy)


# Mean |v_T| of the two points of each section (rows Z = 0, l/2, l) at t = 0, 0.25, 0.5 s.
SECTION_SPEEDS = np.array([[0.0, (0.5 + 0.1) / 2, 0.2],
                           [0.0, (0.1 + 0.1) / 2, 0.2],
                           [0.0, (0.0 + 0.2) / 2, 0.2]])


def first_outputs(results, count):
    """`results` cut to its first `count` outputs."""
    series = {f.name: getattr(results, f.name)[:count] for f in dataclasses.fields(results)
              if f.name not in ("contact_nodes", "elements", "energy", "timings", "step_time", "step_dt", "newton_iterations",
                                "state", "message")}
    return dataclasses.replace(results, energy={k: v[:count] for k, v in results.energy.items()}, **series)


def floating(results):
    """`results` as if no floor: no contact points."""
    return dataclasses.replace(results, contact_nodes=np.zeros(0, dtype=np.int64),
                               sliding_velocity=np.zeros((len(results.time), 0, 2)),
                               friction_traction=np.zeros((len(results.time), 0, 2)),
                               normal_force=np.zeros((len(results.time), 0)))


@pytest.fixture(scope="module")
def run():
    body = es.Beam(length=0.1, width=0.005, height=0.005, divisions=(10, 1, 1))
    material = es.StVenantKirchhoff(young=1.7e7, poisson=0.3, density=1.7e3)
    floor = es.RoughPlane(mu=1.0, epsilon=1e-4, normal_pressure="weight")
    loads = [es.EndTorque("tail", es.programs.Sine(amplitude=-2e-3, period=0.1)),
             es.EndTorque("head", es.programs.Sine(amplitude=2e-3, period=0.1, phase=np.pi / 2))]
    sim = es.Simulation(body, material, floor, loads, gravity=9.81, integrator="hht", alpha=-0.3)
    return sim.run(t_end=0.05, dt=2e-3, output_interval=5e-3)


def assert_labelled(figure, skip=()):
    """Titled; the outer axes (first column, last row, as shared axes show them) have
    labels with units; an axes with several labelled artists has a legend."""
    axes = [ax for ax in figure.axes if ax not in skip]
    assert figure.get_suptitle() or all(ax.get_title() for ax in axes)
    for ax in axes:
        if ax.get_subplotspec().is_first_col():
            assert re.search(r"\[.+\]", ax.get_ylabel()), ax.get_ylabel()
        if ax.get_subplotspec().is_last_row():
            assert re.search(r"\[.+\]", ax.get_xlabel()), ax.get_xlabel()
        if len(ax.get_legend_handles_labels()[1]) > 1:
            assert ax.get_legend() is not None


def legend_texts(ax):
    return [text.get_text() for text in ax.get_legend().get_texts()]


def shoelace_area(points):
    z, x = points[:, 0], points[:, 1]
    return 0.5 * abs(np.dot(z, np.roll(x, -1)) - np.dot(x, np.roll(z, -1)))


def test_programs_are_sampled_densely_over_the_run():
    sine = es.programs.Sine(amplitude=2e-3, period=0.1)
    figure = plots.plot_programs({"M1 (tail)": sine, "M2 (head)": lambda t: 1e-3 * t}, t_end=0.3)
    assert_labelled(figure)
    ax = figure.axes[0]
    first, second = ax.lines[:2]
    t = first.get_xdata()
    assert len(t) == 2001 and t[0] == 0.0 and t[-1] == 0.3
    np.testing.assert_array_equal(first.get_ydata(), [sine(s) for s in t])
    np.testing.assert_allclose(second.get_ydata(), 1e-3 * t)
    assert legend_texts(ax) == ["M1 (tail)", "M2 (head)"]


def test_snapshot_outline_is_the_magnified_contact_face():
    res = hand_made_results()
    figure = plots.plot_snapshots(res, [0.5], magnify=2.0)
    assert_labelled(figure)
    assert "×2" in figure.get_suptitle()
    (ax,) = figure.axes
    outline = ax.patches[0].get_xy()
    bottom = np.arange(6)
    expected = (res.positions[0, bottom] - res.displacements[0, bottom] + 2.0 * res.displacements[2, bottom])
    assert {tuple(p) for p in np.round(outline, 12)} == {tuple(p) for p in np.round(expected[:, [2, 0]], 12)}
    # A shear keeps the area b·l only if the ring goes round the face without crossing itself.
    assert shoelace_area(outline) == pytest.approx(WIDTH * LENGTH, rel=1e-12)
    assert ax.get_aspect() == 1.0


def test_snapshots_take_the_nearest_outputs_and_label_them():
    figure = plots.plot_snapshots(hand_made_results(), [0.26, 0.49])
    assert "×" not in figure.get_suptitle()
    assert [legend_texts(ax)[-1] for ax in figure.axes] == ["t = 0.25 s", "t = 0.5 s"]


def test_com_panels_are_the_displacement_from_the_start(run):
    figure = plots.plot_com(run)
    assert_labelled(figure)
    lateral, longitudinal = figure.axes
    np.testing.assert_array_equal(lateral.lines[0].get_xdata(), run.time)
    np.testing.assert_array_equal(lateral.lines[0].get_ydata(), run.com[:, 0] - run.com[0, 0])
    np.testing.assert_array_equal(longitudinal.lines[0].get_ydata(), run.com[:, 2] - run.com[0, 2])


def test_trajectory_is_u_z_versus_u_x_with_its_ends_marked():
    res = hand_made_results()
    figure = plots.plot_trajectory(res)
    assert_labelled(figure)
    ax = figure.axes[0]
    path, start, end = ax.lines[:3]
    np.testing.assert_allclose(path.get_xdata(), [0.0, 2e-3, 4e-3], atol=1e-15)
    np.testing.assert_allclose(path.get_ydata(), [0.0, -1e-3, -4e-3], atol=1e-15)
    assert (start.get_xdata()[0], start.get_ydata()[0]) == (0.0, 0.0)
    assert end.get_xdata()[0] == pytest.approx(4e-3) and end.get_ydata()[0] == pytest.approx(-4e-3)
    assert len(legend_texts(ax)) == 3


def test_sliding_speed_map_averages_each_section():
    res = hand_made_results()
    figure = plots.plot_sliding_velocity(res, profile_times=[0.25])
    space_time, profiles = figure.axes[:2]
    mesh = space_time.collections[0]
    assert_labelled(figure, skip=(mesh.colorbar.ax,))
    assert "m/s" in mesh.colorbar.ax.get_xlabel()  # a horizontal bar under the map
    np.testing.assert_allclose(np.asarray(mesh.get_array()).reshape(3, 3), SECTION_SPEEDS, rtol=1e-14)
    np.testing.assert_allclose(profiles.lines[0].get_xdata(), SECTION_SPEEDS[:, 1], rtol=1e-14)
    np.testing.assert_allclose(profiles.lines[0].get_ydata(), [0.0, LENGTH / 2, LENGTH])


def test_sliding_speed_map_of_a_run_has_one_row_a_section(run):
    figure = plots.plot_sliding_velocity(run)
    mesh = figure.axes[0].collections[0]
    speed = np.asarray(mesh.get_array()).reshape(11, len(run.time))  # 10 elements along Z
    tail = run.contact_nodes[(run.positions[0] - run.displacements[0])[run.contact_nodes, 2] == 0.0]
    assert len(tail) == 2
    at_tail = np.linalg.norm(run.sliding_velocity[:, np.isin(run.contact_nodes, tail)], axis=2).mean(axis=1)
    np.testing.assert_allclose(speed[0], at_tail, rtol=1e-12)
    assert speed.max() > 0


def test_energies_are_plotted_as_given():
    res = hand_made_results()
    figure = plots.plot_energies(res)
    assert_labelled(figure)
    ax = figure.axes[0]
    assert len(ax.lines) == len(res.energy)
    for line, values in zip(ax.lines, res.energy.values()):
        np.testing.assert_array_equal(line.get_ydata(), values)
    assert legend_texts(ax) == ["kinetic", "strain", "external work", "active work", "friction dissipation",
                                "numerical remainder"]


def test_save_figures_writes_readable_pngs(run, tmp_path):
    import matplotlib.pyplot as plt

    programs = {"M1": es.programs.Sine(-2e-3, 0.1), "M2": es.programs.Sine(2e-3, 0.1)}
    paths = plots.save_figures(run, tmp_path / "figures", programs=programs, snapshot_times=[0.0, 0.05],
                               magnify=5.0, prefix="I_")
    names = ["programs", "snapshots", "shapes", "com", "trajectory", "sliding_velocity", "contact_state", "energies"]
    assert [p.name for p in paths] == [f"I_{name}.png" for name in names]
    for path in paths:
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        image = imread(path)
        assert image.ndim == 3 and image.shape[0] > 300 and image.shape[1] > 600
        assert image[..., :3].std() > 0  # something is drawn
    assert plt.get_fignums() == []  # nothing left open in pyplot


def test_floating_body_gets_the_figures_without_a_contact_face(tmp_path):
    res = floating(hand_made_results())
    paths = plots.save_figures(res, tmp_path)
    assert [p.name for p in paths] == ["com.png", "trajectory.png", "energies.png"]
    with pytest.raises(ValueError, match="no contact points"):
        plots.plot_snapshots(res, [0.25])


def test_animation_is_a_gif_of_subsampled_outputs(run, tmp_path):
    path = animate_top_view(run, tmp_path / "top.gif", frames=4, fps=10)
    with Image.open(path) as gif:
        assert gif.format == "GIF" and gif.n_frames == 4 and gif.size[0] > 0
    with Image.open(animate_top_view(first_outputs(run, 5), tmp_path / "all.gif", magnify=3.0)) as gif:
        assert gif.n_frames == 5


@pytest.mark.parametrize("call,message", [
    (lambda r, d: plots.plot_snapshots(r, [0.6]), r"times \[0.6\] lie outside the run \[0, 0.5\] s"),
    (lambda r, d: plots.plot_snapshots(r, [-0.1, 0.2]), "outside the run"),
    (lambda r, d: plots.plot_snapshots(r, []), "times is empty"),
    (lambda r, d: plots.plot_snapshots(r, [0.25], magnify=-1.0), "magnify"),
    (lambda r, d: plots.save_figures(r, d, magnify=0.0), "magnify"),
    (lambda r, d: plots.save_figures(r, d, snapshot_times=[9.0]), "outside the run"),
    (lambda r, d: plots.plot_sliding_velocity(r, profile_times=[1.0]), "outside the run"),
    (lambda r, d: animate_top_view(r, d / "a.gif", magnify=float("nan")), "magnify"),
    (lambda r, d: animate_top_view(r, d / "a.gif", frames=1), "frames"),
    (lambda r, d: animate_top_view(r, d / "a.gif", fps=0), "fps"),
    (lambda r, d: plots.plot_com(first_outputs(r, 0)), "0 output times"),
    (lambda r, d: plots.plot_snapshots(first_outputs(r, 0), [0.0]), "0 output times"),
    (lambda r, d: plots.save_figures(first_outputs(r, 1), d), "1 output times"),
    (lambda r, d: plots.plot_programs({}, 1.0), "programs is empty"),
    (lambda r, d: plots.plot_programs({"M": 2e-3}, 1.0), "not callable"),
    (lambda r, d: plots.plot_programs({"M": abs}, -1.0), "t_end"),
    (lambda r, d: plots.plot_energies(dataclasses.replace(r, energy={})), "no energies"),
])
def test_bad_input_is_named(call, message, tmp_path):
    with pytest.raises(ValueError, match=message):
        call(hand_made_results(), tmp_path)
    assert not list(tmp_path.iterdir())  # failed before writing anything


def test_centreline_deflection_is_the_shape_without_the_rigid_motion():
    # The hand-made beam bent into a parabola w = a 4 Z (l - Z) / l² toward +X, then
    # turned by 30° about +Y and shifted: w must come back exactly, in both panels.
    res = hand_made_results()
    reference = res.positions[0] - res.displacements[0]
    a, angle = 2e-3, math.radians(30)
    bent = reference.copy()
    bent[:, 0] += a * 4 * reference[:, 2] * (LENGTH - reference[:, 2]) / LENGTH**2
    rotation = np.array([[math.cos(angle), 0, math.sin(angle)], [0, 1, 0], [-math.sin(angle), 0, math.cos(angle)]])
    moved = bent @ rotation.T + np.array([0.03, 0.0, -0.01])
    res = dataclasses.replace(res, positions=np.stack([reference, reference, moved]),
                              displacements=np.stack([0 * reference, 0 * reference, moved - reference]))
    levels, w = plots.centreline_deflection(res)
    np.testing.assert_allclose(levels, [0.0, LENGTH / 2, LENGTH])
    np.testing.assert_allclose(w[2], a * 4 * levels * (LENGTH - levels) / LENGTH**2, atol=1e-15)
    np.testing.assert_allclose(w[0], 0.0, atol=1e-15)
    figure = plots.plot_shapes({"bent": res, "again": res}, [0.5])
    assert_labelled(figure)
    assert [ax.get_title() for ax in figure.axes] == ["bent", "again"]
    np.testing.assert_allclose(figure.axes[0].lines[0].get_ydata(), w[2])
