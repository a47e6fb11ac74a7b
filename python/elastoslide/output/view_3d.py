"""3D views of a run: the deformed body's boundary surface over the floor Y = 0 (and any other
world surfaces: terrain, obstacles), coloured by a field, as a figure or an animated GIF.

Drawn with matplotlib's mplot3d on the Agg canvas, headless like the other figures. pyvista
(VTK 9) renders off-screen too, but only through the system's Mesa EGL/GL libraries, which
the Makefile does not install; so there is one renderer, the one that always works.

The plot's axes are the world's (Z, X, Y): Z along the body to the right, X lateral into the
picture, Y up. The surface comes from the core (:meth:`elastoslide.HexMesh.boundary_faces`),
and so does the stress a view can be coloured by: results hold no stress, so the core computes
each element's von Mises stress from the displacements and the material (as
:meth:`Results.to_vtk` computes the Cauchy stress for ParaView).
"""

from __future__ import annotations

from numbers import Integral, Real
from pathlib import Path

import numpy as np
from matplotlib import colormaps
from matplotlib.cm import ScalarMappable
from matplotlib.colors import Normalize, to_rgba
from matplotlib.lines import Line2D
from matplotlib.ticker import MaxNLocator
from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection

from .. import _core
from ..model.mesh import HexMesh
from .animation import GIF_DPI, frame_indices, gif_writer
from .plots import (CONTACT_STATE_COLOURS, DPI, check_magnify, check_results, house_style, new_figure,
                    output_indices, time_label)
from .results import CONTACT_STATES

# What a 3D view can be coloured by: node speed |v|, the elements' von Mises stress, the
# contact points' states, or nothing; the first two with a colour bar of this label.
SCALAR_FIELDS = {"speed": "speed $|v|$ [m/s]", "stress": "von Mises stress [Pa]"}
COLOR_FIELDS = (*SCALAR_FIELDS, "contact_state", "none")
BODY_COLOUR = "#5b8fc7"
FLOOR_COLOUR = "0.8"
SURFACE_COLOUR = "#b9a88f"
GRID_LINES = 12  # across the longer side of the floor
MARGIN = 0.1  # of the largest extent, around the body's whole motion
FLAT = 0.05  # a view less tall than this fraction of its largest side has no vertical ticks
SPEED_COLOURS = "viridis"


def check_color_by(color_by) -> str:
    """`color_by` if it names a field of COLOR_FIELDS; ValueError listing them otherwise."""
    if color_by not in COLOR_FIELDS:
        raise ValueError(f"color_by must be one of {', '.join(map(repr, COLOR_FIELDS))}, got {color_by!r}")
    return color_by


def check_size(size) -> tuple[int, int]:
    """`size` as (width, height) in pixels; ValueError unless two integers >= 100."""
    try:
        width, height = size
    except (TypeError, ValueError):
        width = height = None
    if not all(isinstance(s, Integral) and s >= 100 for s in (width, height)):
        raise ValueError(f"size must be (width, height) in pixels, two integers >= 100, got {size!r}")
    return int(width), int(height)


class BodySurface:
    """The deformed body's boundary quads at each output, x = X + magnify·u [m].

    Attributes
    ----------
    faces : (F, 4) ndarray of int
        Node ids of the boundary faces, counter-clockwise seen from outside (from the core).
    face_elements : (F,) ndarray of int
        The element of each face.
    nodes : (T, N, 3) ndarray
        Magnified node positions [m] at each output, world axes (X, Y, Z).
    """

    def __init__(self, results, magnify: float = 1.0):
        check_results(results)
        elements = np.asarray(results.elements)
        if elements.size == 0:
            raise ValueError("results hold no mesh connectivity (Results.elements is empty): a 3D view needs "
                             "the results of a run or its results.h5, which store the elements")
        reference = results.positions[0] - results.displacements[0]
        self.mesh = HexMesh(reference, elements)
        self.faces, self.face_elements = self.mesh.boundary_faces(), self.mesh.boundary_face_elements()
        self.nodes = reference[None] + check_magnify(magnify) * np.asarray(results.displacements)

    def quads(self, k: int) -> np.ndarray:
        """(F, 4, 3) corners of the faces at output `k`, plot axes (Z, X, Y)."""
        return plot_axes(self.nodes[k])[self.faces]


def plot_axes(points) -> np.ndarray:
    """World (X, Y, Z) points as the plot's (Z, X, Y): Y is drawn up."""
    return np.asarray(points)[..., [2, 0, 1]]


def world_surfaces(surfaces, extent) -> list[np.ndarray]:
    """The triangles of each extra world surface over `extent`, plot axes.

    Each surface is an object with a method ``world_surface(extent)`` returning
    ``(vertices, triangles)``: (V, 3) world points [m] and (T, 3) vertex ids, covering at
    least the ground area ``extent = ((x_min, x_max), (z_min, z_max))`` [m] where it lies
    in it. ValueError naming the surface if it has no such method or returns other shapes.

    Returns
    -------
    list of (T, 3, 3) ndarray
        Triangle corners, plot axes (Z, X, Y).
    """
    out = []
    for k, surface in enumerate(surfaces):
        method = getattr(surface, "world_surface", None)
        if not callable(method):
            raise ValueError(f"surfaces[{k}] ({surface!r}) has no method world_surface(extent) "
                             "returning (vertices (V, 3), triangles (T, 3))")
        vertices, triangles = method(extent)
        vertices, triangles = np.asarray(vertices, dtype=float), np.asarray(triangles)
        if (vertices.ndim != 2 or vertices.shape[1] != 3 or triangles.ndim != 2 or triangles.shape[1] != 3
                or not np.issubdtype(triangles.dtype, np.integer)
                or (triangles.size and not 0 <= triangles.min() <= triangles.max() < len(vertices))):
            raise ValueError(f"surfaces[{k}] ({surface!r}).world_surface returned vertices of shape "
                             f"{vertices.shape} and triangles of shape {triangles.shape} {triangles.dtype}; "
                             "expected (V, 3) floats and (T, 3) integer ids below V")
        out.append(plot_axes(vertices)[triangles])
    return out


class View3D:
    """One 3D axes with the floor, the extra surfaces and the body drawn at an output;
    :meth:`show` moves the body to another output (the animation's frames)."""

    def __init__(self, results, indices, color_by, surfaces, floor, magnify, size, dpi,
                 elevation, azimuth, title, material=None, element="stabilized"):
        self.results, self.color_by = results, check_color_by(color_by)
        if color_by == "stress" and material is None:
            raise ValueError("color_by='stress' needs the body's material (material=...): results hold no stress, "
                             "the core computes it from the displacements")
        width, height = check_size(size)
        if color_by == "contact_state" and len(results.contact_nodes) == 0 and not results.obstacles:
            raise ValueError("color_by='contact_state': the results have no contact points (a floating body)")
        self.surface = BodySurface(results, magnify)
        figure = new_figure((width / dpi, height / dpi))
        ax = figure.add_subplot(projection="3d", computed_zorder=False)
        ax.view_init(elev=float(elevation), azim=float(azimuth))
        # The view covers every shown output, so an animation's view never jumps.
        shown = plot_axes(self.surface.nodes[indices]).reshape(-1, 3)
        low, high = shown.min(axis=0), shown.max(axis=0)
        pad = MARGIN * (high - low).max()
        low[:2], high[:2] = low[:2] - pad, high[:2] + pad
        extent = ((low[1], high[1]), (low[0], high[0]))  # world ((x_min, x_max), (z_min, z_max))
        triangles = world_surfaces(surfaces, extent)
        if floor:
            low[2] = min(low[2], 0.0)
            ax.add_collection3d(floor_grid(low, high))
        for corners in triangles:
            ax.add_collection3d(Poly3DCollection(corners, facecolor=SURFACE_COLOUR, edgecolor="0.45",
                                                 linewidth=0.2, alpha=0.7, zorder=1))
            points = corners.reshape(-1, 3)
            low, high = np.minimum(low, points.min(axis=0)), np.maximum(high, points.max(axis=0))
        high[2] = max(high[2], low[2] + 1e-9 * (high - low).max())
        ax.set(xlim=(low[0], high[0]), ylim=(low[1], high[1]), zlim=(low[2], high[2]),
               xlabel="Z [m]", ylabel="X [m]", zlabel="Y [m]")
        ax.set_box_aspect(tuple(high - low), zoom=1.2)  # equal scales: the body as it is
        # Plain ticks (an offset's "×10⁻³" lands on the axis labels), few enough not to
        # overlap, none up a vertical axis too short to hold them, and no axis grid or
        # walls: the floor grid is the only grid.
        ax.ticklabel_format(style="plain", useOffset=False)
        ax.xaxis.set_major_locator(MaxNLocator(5))
        ax.yaxis.set_major_locator(MaxNLocator(4))
        ax.zaxis.set_major_locator(MaxNLocator(2))
        if high[2] - low[2] < FLAT * (high - low).max():
            ax.set_zticks([])
        ax.tick_params(labelsize="small")
        ax.grid(False)
        for wall in (ax.xaxis, ax.yaxis):
            wall.set_pane_color((1.0, 1.0, 1.0, 0.0))
        self.body = Poly3DCollection(self.surface.quads(indices[0]), edgecolor="0.2", linewidth=0.25, zorder=2)
        ax.add_collection3d(self.body)
        self.points = None
        if self.color_by in SCALAR_FIELDS:
            self.values, top = face_values(results, self.surface, indices, self.color_by, material, element)
            self.norm = Normalize(0.0, max(top, 1e-300))
            self.colours = colormaps[SPEED_COLOURS]
            bar = figure.colorbar(ScalarMappable(self.norm, self.colours), ax=ax, shrink=0.6, pad=0.08)
            bar.set_label(SCALAR_FIELDS[self.color_by])
        else:
            self.body.set_facecolor(to_rgba(BODY_COLOUR, 0.35 if self.color_by == "contact_state" else 1.0))
        if self.color_by == "contact_state":
            ax.legend(handles=[Line2D([], [], linestyle="", marker="o", markersize=6, label=name,
                                      **_state_style(code)) for code, name in CONTACT_STATES.items()],
                      loc="upper left", fontsize="small", title="contact")
        self.clock = ax.text2D(0.01, 0.01, "", transform=ax.transAxes, va="bottom")
        ax.set_title(title)
        self.figure, self.ax = figure, ax

    def show(self, k: int) -> None:
        """Draw the body at output `k`."""
        self.body.set_verts(self.surface.quads(k))
        if self.color_by in SCALAR_FIELDS:
            self.body.set_facecolor(self.colours(self.norm(self.values[k])))
        if self.color_by == "contact_state":
            # Drawn over the (translucent) body, the contact points being on its underside;
            # new each frame (mplot3d has no public setter of a scatter's 3D positions).
            if self.points is not None:
                self.points.remove()
            nodes, states = contact_points(self.results, k)
            styles = [_state_style(code) for code in states]
            self.points = self.ax.scatter(*plot_axes(self.surface.nodes[k, nodes]).T,
                                          s=14, linewidths=0.8, depthshade=False, zorder=3,
                                          facecolors=[s["markerfacecolor"] for s in styles],
                                          edgecolors=[s["markeredgecolor"] for s in styles])
        self.clock.set_text(time_label(self.results.time[k]))


def face_values(results, surface, indices, field, material, element) -> tuple[dict, float]:
    """Output index -> (F,) value of `field` on each boundary face: the mean speed of its 4
    nodes [m/s], or its element's von Mises stress [Pa] (the core's, at the displacements);
    and the colour scale's top: the fastest node's speed, resp. the largest face value."""
    if field == "speed":
        speeds = np.linalg.norm(np.asarray(results.velocities), axis=2)
        return {k: speeds[k][surface.faces].mean(axis=1) for k in indices}, float(speeds[indices].max())
    model = _core.Model(surface.mesh._mesh, material, element, [], [])
    values = {k: np.asarray(model.element_von_mises(results.displacements[k]))[surface.face_elements]
              for k in indices}
    return values, max(float(v.max()) for v in values.values())


def contact_points(results, k: int) -> tuple[np.ndarray, np.ndarray]:
    """Node ids and contact states at output `k` of the floor's contact points and of the
    obstacles' closed ones (an obstacle's face set may be the whole surface: its open
    points would hide the body)."""
    nodes, states = [results.contact_nodes], [np.asarray(results.contact_state[k])]
    for contact in results.obstacles:
        closed = contact.contact_state[k] != 0
        nodes.append(contact.nodes[closed])
        states.append(contact.contact_state[k][closed])
    return np.concatenate(nodes).astype(np.int64), np.concatenate(states)


def _state_style(code) -> dict:
    # Open points hollow (off the floor), stick and slip filled in plot_contact_state's colours.
    code = int(code)
    if code == 0:
        return {"markerfacecolor": "none", "markeredgecolor": "0.3"}
    colour = CONTACT_STATE_COLOURS.get(code, CONTACT_STATE_COLOURS[-1])
    return {"markerfacecolor": colour, "markeredgecolor": colour}


def floor_grid(low, high) -> Line3DCollection:
    """Light grid lines on the floor Y = 0 over the plot box [low, high] (plot axes)."""
    spacing = (high[:2] - low[:2]).max() / GRID_LINES
    z_lines = np.arange(np.ceil(low[0] / spacing), np.floor(high[0] / spacing) + 1) * spacing
    x_lines = np.arange(np.ceil(low[1] / spacing), np.floor(high[1] / spacing) + 1) * spacing
    segments = [((z, low[1], 0.0), (z, high[1], 0.0)) for z in z_lines]
    segments += [((low[0], x, 0.0), (high[0], x, 0.0)) for x in x_lines]
    return Line3DCollection(segments, colors=FLOOR_COLOUR, linewidths=0.6, zorder=0)


def _title(title, color_by, magnify) -> str:
    what = {"speed": "coloured by speed", "stress": "von Mises stress", "contact_state": "contact state",
            "none": ""}[color_by]
    parts = [title] + [what] * bool(what) + [f"displacements ×{magnify:g}"] * (magnify != 1)
    return ", ".join(parts)


@house_style
def plot_3d(results, time=None, color_by: str = "speed", surfaces=(), floor: bool = True, magnify: float = 1.0,
            size=(1200, 800), elevation: float = 25.0, azimuth: float = -60.0, title: str = "Body",
            material=None, element: str = "stabilized"):
    """The deformed body in 3D at one output, over the floor Y = 0, coloured by a field.

    Parameters
    ----------
    results : Results
        With its mesh connectivity (``Results.elements``: a run's results or its file).
    time : float, optional
        Instant [s] within the run: the nearest output is drawn (default: the last).
    color_by : {"speed", "stress", "contact_state", "none"}
        ``"speed"``: each boundary face by the mean node speed ``|v|`` [m/s] of its corners
        (the velocities the results hold), with a colour bar; ``"stress"``: each face by its
        element's von Mises stress [Pa] at its mean deformation gradient (computed by the
        core; needs `material`); ``"contact_state"``: the floor's contact points (on the
        body's underside, drawn over the translucent body) open (hollow), stick or slip, and
        the obstacles' closed points; ``"none"``: one colour.
    surfaces : sequence, optional
        Extra world surfaces (terrain, obstacles): objects with a method
        ``world_surface(extent)`` returning ``(vertices (V, 3), triangles (T, 3))`` in world
        coordinates [m] over the ground area ``extent = ((x_min, x_max), (z_min, z_max))``
        [m] the view covers.
    floor : bool
        Draw the plane Y = 0 as a light grid.
    magnify : float
        Displacement scale, x = X + magnify·u (the title says so when not 1).
    size : (int, int)
        Width and height [pixels] of the PNG :func:`~elastoslide.output.plots.save_figure`
        writes (at its 150 dpi).
    elevation, azimuth : float
        Camera angles [degrees] (matplotlib's ``view_init``).
    material, element
        The body's material and element technology (as for the run), for ``"stress"``.

    Returns
    -------
    Figure

    Raises
    ------
    ValueError
        A `color_by` not listed, a `time` outside the run, results without outputs or mesh
        connectivity, ``"contact_state"`` of a body without contact points, ``"stress"``
        without a material, a bad surface.
    """
    check_results(results)
    if time is None:
        k = len(results.time) - 1
    elif isinstance(time, Real) and not isinstance(time, bool):
        (k,) = output_indices(results, [time])
    else:
        raise ValueError(f"time must be an instant [s] within the run, got {time!r}")
    magnify = check_magnify(magnify)
    view = View3D(results, [k], color_by, surfaces, floor, magnify, size, DPI, elevation, azimuth,
                  _title(title, check_color_by(color_by), magnify), material, element)
    view.show(k)
    return view.figure


@house_style
def animate_3d(results, path, frames: int = 100, fps: float = 20.0, color_by: str = "speed", surfaces=(),
               floor: bool = True, magnify: float = 1.0, size=(800, 500), elevation: float = 25.0,
               azimuth: float = -60.0, title: str = "Body", material=None, element: str = "stabilized") -> Path:
    """The motion of the body in 3D as an animated GIF (pillow), one frame an output.

    Parameters
    ----------
    results : Results
        At least two outputs, with the mesh connectivity.
    path : str or Path
        The GIF to write.
    frames : int
        Largest number of frames: the outputs are subsampled evenly (first and last kept),
        as in :func:`~elastoslide.output.animation.animate_top_view`.
    fps : float
        Frames per second.
    color_by, surfaces, floor, magnify, elevation, azimuth, title, material, element
        As in :func:`plot_3d`; the speed and stress colours share one scale over the frames.
    size : (int, int)
        Width and height of a frame [pixels].

    Returns
    -------
    Path
        The GIF written, `path`.
    """
    indices = frame_indices(results, frames)
    writer = gif_writer(fps)
    magnify = check_magnify(magnify)
    view = View3D(results, indices, color_by, surfaces, floor, magnify, size, GIF_DPI, elevation, azimuth,
                  _title(title, check_color_by(color_by), magnify), material, element)
    path = Path(path)
    with writer.saving(view.figure, path, dpi=GIF_DPI):
        for k in indices:
            view.show(k)
            writer.grab_frame()
    return path


__all__ = ["BodySurface", "COLOR_FIELDS", "animate_3d", "plot_3d", "world_surfaces"]
