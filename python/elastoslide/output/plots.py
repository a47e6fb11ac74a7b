"""Figures of a run (the paper's Figs 2-10): each function takes data and returns a
matplotlib Figure; :func:`save_figures` writes them all as PNG.

Figures are built on the Agg canvas without pyplot, so nothing opens a window and no
figure is kept alive by pyplot's registry: a figure is freed as soon as it is dropped.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from matplotlib import colormaps, rc_context
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

DPI = 150
PROGRAM_SAMPLES = 2001
SNAPSHOT_COUNT = 6
PROFILE_COUNT = 4
LINE_STYLES = ("-", "--", ":", "-.")
# Legend of the energy terms; a term not listed is named after its key.
# Colours of the contact states (Results.contact_state's codes; -1: the results hold none).
CONTACT_STATE_COLOURS = {-1: "#dddddd", 0: "#f0f0f0", 1: "#3b75af", 2: "#ef8636"}
ENERGY_LABELS = {"external_work": "external work", "active_work": "active work",
                 "friction_dissipation": "friction dissipation", "numerical": "numerical remainder"}


# Values below 0.01 tick as "1.5" under a "×10⁻³" offset: plain ticks like -0.00175 overlap.
house_style = rc_context({"axes.formatter.limits": (-2, 4), "axes.formatter.use_mathtext": True})


def new_figure(figsize) -> Figure:
    """An empty Figure on the Agg canvas with constrained layout."""
    figure = Figure(figsize=figsize, layout="constrained")
    FigureCanvasAgg(figure)
    return figure


def check_results(results, minimum: int = 1) -> None:
    """ValueError unless `results` holds at least `minimum` output times."""
    count = len(results.time)
    if count < minimum:
        raise ValueError(f"results hold {count} output times; this figure needs at least {minimum}")


def check_magnify(magnify) -> float:
    """`magnify` as a float; ValueError unless finite and positive."""
    value = float(magnify)
    if not (math.isfinite(value) and value > 0):
        raise ValueError(f"magnify must be a finite positive factor, got {magnify!r}")
    return value


def contact_sections(results):
    """Cross-sections of the contact face: the bottom-face nodes grouped by reference Z.

    Returns
    -------
    levels : (S,) ndarray
        Reference Z of each section [m], increasing.
    section : (C,) ndarray of int
        Section of each contact point (index into `levels`).
    """
    check_results(results)
    if len(results.contact_nodes) == 0:
        raise ValueError("results have no contact points (a floating body): no contact face to draw")
    reference = results.positions[0] - results.displacements[0]
    z = reference[results.contact_nodes, 2]
    order = np.argsort(z, kind="stable")
    # Nodes of one section share Z up to round-off; a relative gap separates sections.
    starts = np.diff(z[order]) > 1e-9 * np.ptp(z)
    section = np.empty(len(z), dtype=int)
    section[order] = np.concatenate([[0], np.cumsum(starts)])
    levels = np.array([z[section == k].mean() for k in range(section.max() + 1)])
    return levels, section


def top_view_outlines(results, magnify: float = 1.0) -> np.ndarray:
    """Outline of the contact face seen from above at every output, x = X + magnify·u.

    The closed polygon runs along the edge of least reference X from tail to head, across
    the head section, back along the edge of greatest X, and across the tail section.

    Returns
    -------
    (T, P, 2) ndarray
        (z, x) of the polygon's P points [m] at each output.
    """
    magnify = check_magnify(magnify)
    levels, section = contact_sections(results)
    reference = results.positions[0] - results.displacements[0]
    lateral = reference[results.contact_nodes, 0]
    rows = [np.flatnonzero(section == k) for k in range(len(levels))]
    rows = [row[np.argsort(lateral[row], kind="stable")] for row in rows]
    ring = np.concatenate([[row[0] for row in rows], rows[-1], [row[-1] for row in rows[::-1]],
                           rows[0][::-1], rows[0][:1]])
    nodes = results.contact_nodes[ring]
    x = reference[None, nodes] + magnify * results.displacements[:, nodes]
    return x[:, :, [2, 0]]


@house_style
def plot_programs(programs, t_end: float, title: str = "Torque programs") -> Figure:
    """Torque programs M(t) [N·m] on [0, t_end] (the paper's Figs 2 and 7).

    Parameters
    ----------
    programs : dict of str to callable
        Legend label -> program p(t) [N·m] (elastoslide programs or plain callables).
    t_end : float
        End of the plotted interval [s].
    """
    if not programs:
        raise ValueError("programs is empty: give at least one label -> program")
    for label, program in programs.items():
        if not callable(program):
            raise ValueError(f"program {label!r} is not callable: {program!r}")
    t_end = float(t_end)
    if not (math.isfinite(t_end) and t_end > 0):
        raise ValueError(f"t_end must be a finite positive time [s], got {t_end!r}")
    t = np.linspace(0.0, t_end, PROGRAM_SAMPLES)
    figure = new_figure((7, 3.5))
    ax = figure.add_subplot()
    for label, program in programs.items():
        # Dash the later lines: equal programs (M1 = M2) would hide each other.
        ax.plot(t, [float(program(s)) for s in t], label=label, linestyle=LINE_STYLES[len(ax.lines) % 4])
    ax.axhline(0.0, color="0.7", linewidth=0.8, zorder=0)
    ax.set_xlim(0.0, t_end)
    ax.set(xlabel="t [s]", ylabel="torque $M$ [N·m]", title=title)
    ax.legend()
    return figure


def output_indices(results, times) -> np.ndarray:
    """Indices of the outputs nearest to `times` [s] (sorted, without repeats);
    ValueError for a time outside the run."""
    check_results(results)
    start, end = results.time[0], results.time[-1]
    slack = 1e-9 * max(end - start, 1.0)
    times = np.atleast_1d(np.asarray(times, dtype=float))
    if times.size == 0:
        raise ValueError("times is empty: give at least one instant [s]")
    outside = times[~((times >= start - slack) & (times <= end + slack))]
    if outside.size:
        raise ValueError(f"times {outside.tolist()} lie outside the run [{start:g}, {end:g}] s")
    return np.unique(np.abs(results.time[None, :] - times[:, None]).argmin(axis=1))


def time_label(t: float) -> str:
    """Legend text of an instant, "t = 0.25 s"."""
    return f"t = {t:.3g} s"


def start_label(results) -> str:
    """Legend text of the first output."""
    return f"start, {time_label(results.time[0])}"


def top_view_figure(points, title: str, panels: int = 1):
    """A Figure of `panels` stacked top views (z horizontal, x vertical, equal scales),
    all with the same limits covering `points` ((P, 2) of (z, x) [m]): draw nothing
    outside them.

    Returns
    -------
    figure : Figure
    axes : list of Axes
        Top to bottom; only the last one labels z.
    """
    low, high = points.min(axis=0), points.max(axis=0)
    # A slender body would give a hairline panel: keep panels readable; the equal scales
    # then widen the lateral range (adjustable "datalim").
    height = float(np.clip(6.5 * (high[1] - low[1]) / (high[0] - low[0]), 0.8, 2.5))
    figure = new_figure((8.7, panels * (height + 0.3) + 0.9))
    axes = list(np.atleast_1d(figure.subplots(panels, 1)))
    for ax in axes:
        ax.update_datalim(points)
        ax.set_aspect("equal", adjustable="datalim")
        ax.ticklabel_format(style="plain", useOffset=False)  # one scale on both axes, as drawn
        ax.set_ylabel("x [m]")
        ax.tick_params(labelbottom=ax is axes[-1])
    axes[-1].set_xlabel("z [m]")
    figure.suptitle(title)
    return figure, axes


@house_style
def plot_snapshots(results, times, magnify: float = 1.0,
                   title: str = "Deformed body, top view") -> Figure:
    """Top view of the contact face at the outputs nearest to `times` (Figs 3, 8, 9):
    one panel an instant, on common axes, over the outline at the start (dashed).

    Parameters
    ----------
    results : Results
    times : array_like of float
        Instants [s] within the run.
    magnify : float
        Displacement scale, x = X + magnify·u (> 1 exaggerates; the title says so).
    """
    magnify = check_magnify(magnify)
    outlines = top_view_outlines(results, magnify)
    indices = output_indices(results, times)
    if magnify != 1:
        title = f"{title} (displacements ×{magnify:g})"
    shown = outlines[np.append(indices, 0)].reshape(-1, 2)
    figure, axes = top_view_figure(shown, title, panels=len(indices))
    for ax, colour, k in zip(axes, _sequence_colours(len(indices)), indices):
        ax.plot(*outlines[0].T, color="0.5", linestyle="--", linewidth=0.8, label=start_label(results))
        ax.fill(*outlines[k].T, facecolor=(*colour[:3], 0.3), edgecolor=colour, linewidth=1.2,
                label=time_label(results.time[k]))
        ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize="small")
    return figure


def _sequence_colours(count: int):
    # viridis without its pale yellow end, which vanishes on white.
    return colormaps["viridis"](np.linspace(0.0, 0.85, count))


def com_displacement(results) -> np.ndarray:
    """(T, 3) displacement of the centre of mass, com(t) - com(0) [m]."""
    check_results(results)
    return results.com - results.com[0]


@house_style
def plot_com(results, title: str = "Centre of mass") -> Figure:
    """Lateral u_x(t) and longitudinal u_z(t) of the centre of mass (Figs 4, 5)."""
    check_results(results, 2)
    u = com_displacement(results)
    figure = new_figure((7, 5.5))
    lateral, longitudinal = figure.subplots(2, 1, sharex=True)
    lateral.plot(results.time, u[:, 0])
    lateral.set(ylabel="$u_x$ [m]", title="Lateral displacement")
    longitudinal.plot(results.time, u[:, 2])
    longitudinal.set(xlabel="t [s]", ylabel="$u_z$ [m]", title="Longitudinal displacement")
    for ax in (lateral, longitudinal):
        ax.axhline(0.0, color="0.7", linewidth=0.8, zorder=0)
        ax.set_xlim(results.time[0], results.time[-1])
    figure.suptitle(title)
    return figure


@house_style
def plot_trajectory(results, title: str = "Trajectory of the centre of mass") -> Figure:
    """Path of the centre of mass, u_z versus u_x (Fig 6), start and end marked."""
    check_results(results, 2)
    u = com_displacement(results)
    figure = new_figure((6, 5))
    ax = figure.add_subplot()
    ax.plot(u[:, 0], u[:, 2], color="C0", label="centre of mass")
    ax.plot(u[0, 0], u[0, 2], "o", color="C2", label=start_label(results))
    ax.plot(u[-1, 0], u[-1, 2], "s", color="C3", label=f"end, {time_label(results.time[-1])}")
    ax.set(xlabel="lateral $u_x$ [m]", ylabel="longitudinal $u_z$ [m]", title=title)
    ax.legend()
    return figure


def section_sliding_speed(results):
    """Sliding speed |v_T| averaged over the contact points of each cross-section.

    Returns
    -------
    levels : (S,) ndarray
        Reference Z of the sections [m].
    speed : (T, S) ndarray
        Mean |v_T| of each section's contact points at each output [m/s].
    """
    levels, section = contact_sections(results)
    members = np.eye(len(levels))[section]  # (C, S): 1 where a point belongs to a section
    speed = np.linalg.norm(results.sliding_velocity, axis=2)
    return levels, speed @ members / members.sum(axis=0)


@house_style
def plot_sliding_velocity(results, profile_times=None,
                          title: str = "Sliding velocity along the body") -> Figure:
    """Sliding speed along the body over time (Fig 10): a space-time map (left) and
    profiles at a few instants (right), each cross-section's mean ``|v_T|``.

    Parameters
    ----------
    results : Results
    profile_times : array_like of float, optional
        Instants of the profiles [s] (default: 4 evenly spread after the start).
    """
    check_results(results, 2)
    if profile_times is None:
        profile_times = np.linspace(results.time[0], results.time[-1], PROFILE_COUNT + 1)[1:]
    indices = output_indices(results, profile_times)
    levels, speed = section_sliding_speed(results)
    figure = new_figure((10, 4.5))
    space_time, profiles = figure.subplots(1, 2, sharey=True, width_ratios=(3, 2))
    mesh = space_time.pcolormesh(results.time, levels, speed.T, shading="nearest", cmap="viridis",
                                 vmin=0.0)
    # Below the map: to its right the bar's label would read as the profiles' axis label.
    figure.colorbar(mesh, ax=space_time, location="bottom", label="sliding speed $|v_T|$ [m/s]")
    space_time.set(xlabel="t [s]", ylabel="reference $Z$ [m] (tail 0, head $l$)", title="Space-time map")
    for colour, k in zip(_sequence_colours(len(indices)), indices):
        profiles.plot(speed[k], levels, color=colour, label=time_label(results.time[k]))
    profiles.set_xlim(left=0.0)
    profiles.set(xlabel="sliding speed $|v_T|$ [m/s]", title="Profiles")
    profiles.legend(loc="best", fontsize="small")
    figure.suptitle(title)
    return figure


@house_style
def plot_energies(results, title: str = "Energy balance") -> Figure:
    """Every term of ``results.energy`` [J] over time: kinetic and strain energy, work of
    the loads, friction dissipation, the integrator's numerical remainder, ..."""
    check_results(results, 2)
    if not results.energy:
        raise ValueError("results hold no energies")
    figure = new_figure((7, 4))
    ax = figure.add_subplot()
    for key, values in results.energy.items():
        ax.plot(results.time, values, label=ENERGY_LABELS.get(key, key.replace("_", " ")))
    ax.set_xlim(results.time[0], results.time[-1])
    ax.set(xlabel="t [s]", ylabel="energy [J]", title=title)
    ax.legend()
    return figure


def centreline_deflection(results):
    """Lateral deflection w(Z) of the body's centreline from its tail–head chord.

    The centreline is the centroid of each contact-face cross-section; w is its distance
    from the straight line through the end centroids, positive on the chord's left
    (toward +X when the body points along +Z). Rigid motion drops out, so w shows the
    shape alone: one sign (a C) or a sign change (an S).

    Returns
    -------
    levels : (S,) ndarray
        Reference Z of the sections [m].
    w : (T, S) ndarray
        Deflection at each output [m].
    """
    levels, section = contact_sections(results)
    x = results.positions[:, results.contact_nodes][:, :, [0, 2]]
    centre = np.stack([x[:, section == k].mean(axis=1) for k in range(len(levels))], axis=1)
    chord = centre[:, -1] - centre[:, 0]
    chord /= np.linalg.norm(chord, axis=1, keepdims=True)
    normal = np.stack([chord[:, 1], -chord[:, 0]], axis=1)  # e_Y × chord in the (x, z) plane
    return levels, np.einsum("tsk,tk->ts", centre - centre[:, :1], normal)


@house_style
def plot_shapes(runs, times, title: str = "Body shape: centreline deflection from the chord") -> Figure:
    """w(Z) of :func:`centreline_deflection` at the outputs nearest to `times`, one panel
    per run (`runs`: label -> Results), for comparing shapes (Figs 8, 9; the M1 = M2
    sign study)."""
    if not runs:
        raise ValueError("plot_shapes needs at least one run")
    figure = new_figure((7, 2.6 * len(runs) + 0.6))
    axes = np.atleast_1d(figure.subplots(len(runs), 1, sharex=True, squeeze=False)[:, 0])
    for ax, (label, results) in zip(axes, runs.items()):
        levels, w = centreline_deflection(results)
        indices = output_indices(results, times)
        for colour, k in zip(_sequence_colours(len(indices)), indices):
            ax.plot(levels, w[k], color=colour, label=time_label(results.time[k]))
        ax.axhline(0.0, color="0.7", linewidth=0.8, zorder=0)
        ax.set(ylabel="w [m]", title=label)
        ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize="small")
    axes[-1].set_xlabel("Z [m] (tail at 0)")
    figure.suptitle(title)
    return figure


def section_contact_state(results):
    """The contact state of each cross-section: open when all its points have left the
    floor, else the state most of its touching points are in (ties go to stick). A soft
    body bent in the plane stands on one edge of its bottom face where it curves (the
    anticlastic tilt ν κ H/2 of the section: 70 µm at the snake gaits' curvature), so a
    section counts as lifted only when it is off the floor entirely.

    Returns
    -------
    levels : (S,) ndarray
        Reference Z of the sections [m].
    state : (T, S) ndarray of int
        0 open, 1 stick, 2 slip (``Results.contact_state``'s codes); −1 where the results
        hold no states (files before layout 4).
    """
    levels, section = contact_sections(results)
    members = np.eye(len(levels))[section]  # (C, S)
    codes = np.asarray(results.contact_state)
    counts = np.stack([(codes == k).astype(float) @ members for k in range(3)])  # (3, T, S)
    state = np.where(counts[2] > counts[1], 2, 1)
    state[counts[1] + counts[2] == 0] = 0
    state[counts.sum(axis=0) == 0] = -1
    return levels, state


@house_style
def plot_contact_state(results, title: str = "Contact state along the body") -> Figure:
    """Space-time map of the contact state (open / stick / slip) of each cross-section
    (:func:`section_contact_state`), tail at the bottom, head at the top."""
    check_results(results, 2)
    from matplotlib.colors import BoundaryNorm, ListedColormap

    levels, state = section_contact_state(results)
    figure = new_figure((8, 4))
    axes = figure.subplots()
    colours = ListedColormap([CONTACT_STATE_COLOURS[k] for k in (-1, 0, 1, 2)])
    mesh = axes.pcolormesh(results.time, levels, state.T, shading="nearest", cmap=colours,
                           norm=BoundaryNorm([-1.5, -0.5, 0.5, 1.5, 2.5], colours.N))
    bar = figure.colorbar(mesh, ax=axes, ticks=[-1, 0, 1, 2])
    bar.ax.set_yticklabels(["no data", "open", "stick", "slip"])
    axes.set(xlabel="t [s]", ylabel="reference $Z$ [m] (tail 0, head $l$)", title=title)
    return figure


def save_figure(figure: Figure, path) -> Path:
    """Write `figure` as PNG at `path` (dpi 150)."""
    path = Path(path)
    figure.savefig(path, dpi=DPI)
    return path


def save_figures(results, directory, programs=None, snapshot_times=None, magnify: float = 1.0,
                 prefix: str = "") -> list[Path]:
    """Write every figure of a run as PNG into `directory` (created if missing).

    Files: ``programs.png`` (only with `programs`), ``snapshots.png``, ``shapes.png``,
    ``com.png``, ``trajectory.png``, ``sliding_velocity.png``, ``contact_state.png``,
    ``energies.png``, each name preceded by `prefix`; a floating body (no contact points)
    has no snapshots, shapes, sliding velocity or contact state.

    Parameters
    ----------
    programs : dict of str to callable, optional
        Torque programs, plotted over the run.
    snapshot_times : array_like of float, optional
        Instants of the snapshots [s] (default: 6 evenly spread over the run).
    magnify : float
        Displacement scale of the snapshots.

    Returns
    -------
    list of Path
        The files written, in the order above.
    """
    check_results(results, 2)
    check_magnify(magnify)
    if snapshot_times is None:
        snapshot_times = np.linspace(results.time[0], results.time[-1], SNAPSHOT_COUNT)
    floor = len(results.contact_nodes) > 0
    if floor:
        output_indices(results, snapshot_times)  # bad times fail before any file is written
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    # name -> how to make it, or False when the run has nothing to show in it.
    figures = {
        "programs": programs is not None and (lambda: plot_programs(programs, results.time[-1])),
        "snapshots": floor and (lambda: plot_snapshots(results, snapshot_times, magnify)),
        "shapes": floor and (lambda: plot_shapes({"w(Z) at the snapshot instants": results}, snapshot_times)),
        "com": lambda: plot_com(results),
        "trajectory": lambda: plot_trajectory(results),
        "sliding_velocity": floor and (lambda: plot_sliding_velocity(results, snapshot_times[:PROFILE_COUNT])),
        "contact_state": floor and (lambda: plot_contact_state(results)),
        "energies": lambda: plot_energies(results),
    }
    # One figure at a time: each is built, written and dropped (no pyplot registry
    # holds it) before the next.
    return [save_figure(make(), directory / f"{prefix}{name}.png") for name, make in figures.items() if make]


__all__ = ["centreline_deflection", "com_displacement", "contact_sections", "plot_com", "plot_contact_state",
           "plot_energies", "plot_programs", "plot_shapes", "plot_sliding_velocity", "plot_snapshots", "plot_trajectory",
           "save_figure", "save_figures", "section_contact_state", "section_sliding_speed", "top_view_outlines"]
