"""Animated GIF of the body seen from above."""

from __future__ import annotations

import math
from numbers import Integral
from pathlib import Path

import numpy as np
from matplotlib.animation import PillowWriter
from matplotlib.patches import Polygon

from .plots import (check_magnify, check_results, house_style, start_label, time_label, top_view_figure,
                    top_view_outlines)

GIF_DPI = 100


def frame_indices(results, frames) -> np.ndarray:
    """Indices of the outputs an animation of at most `frames` frames shows: evenly
    subsampled, first and last kept. ValueError for fewer than two outputs or frames."""
    check_results(results, 2)
    if not (isinstance(frames, Integral) and frames >= 2):
        raise ValueError(f"frames must be an integer >= 2, got {frames!r}")
    count = len(results.time)
    return np.unique(np.linspace(0, count - 1, min(frames, count)).round().astype(int))


def gif_writer(fps) -> PillowWriter:
    """The GIF writer of the animations (pillow) at `fps` frames per second (ValueError
    unless a finite positive rate)."""
    if not (isinstance(fps, (int, float)) and math.isfinite(fps) and fps > 0):
        raise ValueError(f"fps must be a finite positive rate [1/s], got {fps!r}")
    return PillowWriter(fps=fps)


@house_style
def animate_top_view(results, path, frames: int = 100, fps: float = 20.0, magnify: float = 1.0,
                     title: str = "Top view") -> Path:
    """Write the motion of the contact face, seen from above, as an animated GIF.

    Parameters
    ----------
    results : Results
        At least two output times.
    path : str or Path
        The GIF to write.
    frames : int
        Largest number of frames: the outputs are subsampled evenly (first and last kept).
    fps : float
        Frames per second.
    magnify : float
        Displacement scale, x = X + magnify·u (the title says so when not 1).

    Returns
    -------
    Path
        `path`.
    """
    indices = frame_indices(results, frames)
    writer = gif_writer(fps)
    magnify = check_magnify(magnify)
    outlines = top_view_outlines(results, magnify)
    if magnify != 1:
        title = f"{title} (displacements ×{magnify:g})"
    # Limits from every output, so the view never jumps.
    figure, (ax,) = top_view_figure(outlines.reshape(-1, 2), title)
    ax.plot(*outlines[0].T, color="0.5", linestyle="--", linewidth=0.8, label=start_label(results))
    body = ax.add_patch(Polygon(outlines[indices[0]], closed=True, facecolor="C0", edgecolor="C0",
                                alpha=0.6, label="body"))
    ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize="small")
    clock = ax.text(0.01, 0.97, "", transform=ax.transAxes, va="top")
    path = Path(path)
    with writer.saving(figure, path, dpi=GIF_DPI):
        for k in indices:
            body.set_xy(outlines[k])
            clock.set_text(time_label(results.time[k]))
            writer.grab_frame()
    return path


__all__ = ["animate_top_view", "frame_indices", "gif_writer"]
