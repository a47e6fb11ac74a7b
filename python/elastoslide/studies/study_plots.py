"""Figures of a design study, from its table: for one varied parameter a line plot of
each output; for two varied on a grid a heat map of each output with the failed points
marked; otherwise a scatter matrix of the parameters and outputs. Built like
:mod:`elastoslide.output.plots` (Agg canvas, no pyplot)."""

from __future__ import annotations

import re
from numbers import Real
from pathlib import Path

import numpy as np

from ..output.plots import house_style, new_figure, save_figure

FAILED = {"marker": "x", "color": "C3", "linestyle": "none"}


def save_study_figures(study, table, directory) -> list:
    """Write the study's figures as PNG into `directory`: ``lines.png`` (one parameter),
    ``heat_map_<output>.png`` (two on a grid), ``scatter_matrix.png`` (otherwise).
    Nothing is drawn before a run succeeded. Returns the paths written."""
    if not (table["status"] == "ok").any():
        return []
    directory = Path(directory)
    parameters, outputs = study.parameter_columns, study.output_columns
    if len(parameters) == 1:
        return [save_figure(plot_lines(table, parameters[0], outputs), directory / "lines.png")]
    if len(parameters) == 2 and study.design == "grid":
        rows, columns = (p.values for p in study.parameters)
        return [save_figure(plot_heat_map(table, parameters, rows, columns, name),
                            directory / f"heat_map_{re.sub(r'[^A-Za-z0-9_.-]+', '_', name)}.png")
                for name in outputs]
    return [save_figure(plot_scatter_matrix(table, parameters + outputs), directory / "scatter_matrix.png")]


def positions(values) -> tuple:
    """Axis positions of parameter values and their tick labels: the numbers themselves
    (labels None), or 0, 1, ... labelled with the values when they are not all numbers."""
    values = list(values)
    if all(isinstance(v, Real) and not isinstance(v, bool) for v in values):
        return np.asarray(values, dtype=float), None
    labels = list(dict.fromkeys(map(str, values)))
    return np.array([labels.index(str(v)) for v in values], dtype=float), labels


@house_style
def plot_lines(table, parameter: str, outputs: list):
    """Each output against the one varied parameter; the failed points as red crosses on the axis."""
    figure = new_figure((6.5, 2.6 * len(outputs) + 0.6))
    axes = np.atleast_1d(figure.subplots(len(outputs), 1, sharex=True, squeeze=False)[:, 0])
    x, labels = positions(table[parameter])
    ok = (table["status"] == "ok").to_numpy()
    order = np.argsort(x[ok], kind="stable")
    for ax, name in zip(axes, outputs):
        ax.plot(x[ok][order], table[name].to_numpy(dtype=float)[ok][order], "o-", color="C0")
        if (~ok).any():
            ax.plot(x[~ok], np.zeros((~ok).sum()), **FAILED, transform=ax.get_xaxis_transform(), clip_on=False,
                    label="failed")
            ax.legend()
        ax.set(ylabel=name)
    if labels is not None:
        axes[-1].set_xticks(range(len(labels)), labels)
    axes[-1].set_xlabel(parameter)
    figure.suptitle(f"{len(table)} runs")
    return figure


@house_style
def plot_heat_map(table, parameters: list, rows: list, columns: list, output: str):
    """`output` on the grid of the two parameters (the first along the vertical axis);
    failed points crossed, points without a row blank."""
    grid = np.full((len(rows), len(columns)), np.nan)
    failed = []
    for index, status, value in zip(table["index"], table["status"], table[output].to_numpy(dtype=float)):
        i, j = divmod(int(index), len(columns))  # the grid's points in itertools.product order
        if status == "ok":
            grid[i, j] = value
        else:
            failed.append((j, i))
    figure = new_figure((6.5, 5))
    ax = figure.add_subplot()
    image = ax.imshow(grid, origin="lower", aspect="auto", cmap="viridis")
    figure.colorbar(image, ax=ax, label=output)
    if failed:
        ax.plot(*np.transpose(failed), **FAILED, markersize=12, markeredgewidth=2, label="failed")
        ax.legend(loc="upper left", bbox_to_anchor=(0, 1.12), fontsize="small")
    ax.set_xticks(range(len(columns)), [tick(v) for v in columns])
    ax.set_yticks(range(len(rows)), [tick(v) for v in rows])
    ax.set(xlabel=parameters[1], ylabel=parameters[0], title=output)
    return figure


def tick(value) -> str:
    return f"{value:.3g}" if isinstance(value, Real) and not isinstance(value, bool) else str(value)


@house_style
def plot_scatter_matrix(table, columns: list):
    """Every pair of the numeric columns (parameters and outputs) of the successful runs
    against each other, histograms on the diagonal; failed points crossed where both
    coordinates are parameters."""
    columns = [c for c in columns if positions(table[c])[1] is None]
    ok = (table["status"] == "ok").to_numpy()
    count = len(columns)
    figure = new_figure((2.2 * count + 0.5, 2.2 * count))
    axes = figure.subplots(count, count, squeeze=False)
    for i, y in enumerate(columns):
        for j, x in enumerate(columns):
            ax = axes[i, j]
            xs, ys = table[x].to_numpy(dtype=float), table[y].to_numpy(dtype=float)
            if i == j:
                ax.hist(xs[ok], bins="auto", color="C0")
            else:
                ax.plot(xs[ok], ys[ok], ".", color="C0")
                if (~ok).any() and np.isfinite(xs[~ok]).all() and np.isfinite(ys[~ok]).all():
                    ax.plot(xs[~ok], ys[~ok], **FAILED)
            ax.set(xlabel=x if i == count - 1 else "", ylabel=y if j == 0 else "")
    figure.suptitle(f"{len(table)} runs ({int((~ok).sum())} failed, crossed)")
    return figure
