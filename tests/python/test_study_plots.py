"""The figures of a study table: a line plot for one parameter, heat maps for two on a
grid (failed points crossed, missing ones blank), a scatter matrix otherwise."""

import copy
import tomllib

import numpy as np
import pandas as pd
from matplotlib.image import imread

from elastoslide import cli
from elastoslide.studies.study import Parameter, Study
from elastoslide.studies.study_plots import plot_heat_map, save_study_figures

BASE = tomllib.loads((cli.PRESETS / "paper_program_II_bending.toml").read_text())


def table_of(study: Study, failed=(), missing=()) -> pd.DataFrame:
    rows = []
    for index, point in enumerate(study.points()):
        if index in missing:
            continue
        ok = index not in failed
        value = sum(v for v in point.values()) if ok else np.nan
        rows.append({"index": index, **point, "steps": value, "status": "ok" if ok else "failed",
                     "error": "" if ok else "SolverError: x", "wall_seconds": 1.0, "cpu_seconds": 1.0, "worker": "w"})
    return pd.DataFrame(rows)


def study_of(parameters, design="grid", **keys) -> Study:
    return Study(base=copy.deepcopy(BASE), parameters=parameters, outputs=["steps"], design=design, **keys)


def test_each_study_shape_has_its_figure(tmp_path):
    one = study_of([Parameter("floor.mu", [0.5, 1.0, 1.5, 2.0])])
    assert [p.name for p in save_study_figures(one, table_of(one, failed=[2]), tmp_path)] == ["lines.png"]
    two = study_of([Parameter("floor.mu", [0.5, 1.0, 1.5]), Parameter("material.young", [1.7e8, 3.4e8])])
    assert [p.name for p in save_study_figures(two, table_of(two, failed=[1]), tmp_path)] == ["heat_map_steps.png"]
    three = study_of([Parameter("floor.mu", low=0.5, high=1.5), Parameter("material.young", low=1e8, high=2e8),
                      Parameter("floor.epsilon", low=1e-5, high=1e-3, log=True)], design="random", samples=12, seed=1)
    assert [p.name for p in save_study_figures(three, table_of(three, failed=[4]), tmp_path)] == ["scatter_matrix.png"]
    for name in ("lines", "heat_map_steps", "scatter_matrix"):
        image = imread(tmp_path / f"{name}.png")
        assert image.shape[0] > 100 and image.std() > 0
    assert save_study_figures(one, table_of(one, failed=[0, 1, 2, 3]), tmp_path / "none") == []


def test_the_heat_map_places_each_point_in_its_cell():
    two = study_of([Parameter("floor.mu", [0.5, 1.0, 1.5]), Parameter("material.young", [1.7e8, 3.4e8])])
    figure = plot_heat_map(table_of(two, failed=[1], missing=[4]), two.parameter_columns,
                           [0.5, 1.0, 1.5], [1.7e8, 3.4e8], "steps")
    ax = figure.axes[0]
    grid = ax.images[0].get_array()
    assert grid[0, 0] == 0.5 + 1.7e8 and grid[2, 1] == 1.5 + 3.4e8 and grid.mask[0, 1] and grid.mask[2, 0]
    crosses = ax.lines[0].get_xydata()
    np.testing.assert_array_equal(crosses, [[1, 0]])  # point 1: mu 0.5 (row 0), young 3.4e8 (column 1)
