"""Design studies described: config paths, points of each design, the named errors of
bad study files, the run summary's scalars, and the derived quantities against the
analytic motion of a floating body."""

import copy
import tomllib

import numpy as np
import pytest

from elastoslide import cli
from elastoslide.config import ConfigError, parse_config
from elastoslide.config_paths import UnknownPath, get_path, set_path, split_path
from elastoslide.output.summary import SCALARS, run_summary, scalars
from elastoslide.studies.derived import check_quantity, derived_value
from elastoslide.studies.study import Parameter, Study, StudyError
from elastoslide.studies.study_file import load_study, parse_study

BASE = tomllib.loads((cli.PRESETS / "paper_program_II_bending.toml").read_text())
EXAMPLE = cli.PRESETS / "study_program_II.toml"


def study_data(**changes) -> dict:
    """A valid study of the bending preset (inline base), with `changes` to its top level."""
    data = {"base": copy.deepcopy(BASE), "outputs": ["com_displacement_m.x"],
            "parameters": [{"path": "material.young", "values": [1.7e8, 3.4e8]},
                           {"path": "floor.mu", "values": [0.5, 1.0, 1.5]}]}
    data.update(changes)
    return data


def test_config_paths_address_nested_tables_and_lists():
    data = copy.deepcopy(BASE)
    assert split_path("loads[1].moment.pulse.amplitude") == ["loads", 1, "moment", "pulse", "amplitude"]
    assert get_path(data, "loads[1].moment.pulse.amplitude") == -0.6e-3
    set_path(data, "loads[0].moment.period", 0.4)
    assert data["loads"][0]["moment"]["period"] == 0.4 and data["loads"][1]["moment"]["period"] == 0.5
    set_path(data, "run.element", "plain")  # a key the base leaves at its default
    assert data["run"]["element"] == "plain"
    for path, message in [("loads[2].moment", "has 2 entries, no [2]"), ("bodyy.length", "has no 'bodyy'"),
                          ("floor.mu.x", "'floor.mu' is not a table"), ("loads.0", "not a config path"),
                          ("body[0]", "'body' is not a list")]:
        with pytest.raises(UnknownPath, match=message.replace("[", r"\[").replace("]", r"\]")):
            set_path(data, path, 1.0)


def test_grid_list_and_random_designs():
    grid = parse_study(study_data())
    assert grid.points() == [{"material.young": y, "floor.mu": m} for y in (1.7e8, 3.4e8) for m in (0.5, 1.0, 1.5)]
    listed = parse_study(study_data(design="list", parameters=[
        {"path": "material.young", "values": [1.7e8, 3.4e8]}, {"path": "floor.mu", "values": [0.5, 1.0]}]))
    assert listed.points() == [{"material.young": 1.7e8, "floor.mu": 0.5}, {"material.young": 3.4e8, "floor.mu": 1.0}]
    random = study_data(design="random", samples=200, seed=7, parameters=[
        {"path": "material.young", "low": 1e7, "high": 1e9, "log": True}, {"path": "floor.mu", "low": 0.2, "high": 0.8}])
    points = parse_study(random).points()
    assert points == parse_study(copy.deepcopy(random)).points()  # seeded: the same points again
    young = np.array([p["material.young"] for p in points])
    mu = np.array([p["floor.mu"] for p in points])
    assert young.min() >= 1e7 and young.max() <= 1e9 and mu.min() >= 0.2 and mu.max() <= 0.8
    # log-uniform: half the samples below the geometric mean of the bounds, uniform: below the middle
    assert abs(np.mean(young < 1e8) - 0.5) < 0.1 and abs(np.mean(mu < 0.5) - 0.5) < 0.1
    assert parse_study(dict(random, seed=8)).points() != points


def test_a_point_sets_every_path_of_a_parameter_with_its_factor():
    study = load_study(EXAMPLE)
    assert len(study.points()) == 20 and study.points()[6] == {"amplitude": 0.45e-3, "period": 0.65}
    config = study.config(study.points()[6])
    expected = copy.deepcopy(BASE)
    for k, sign in ((0, 1), (1, -1)):
        expected["loads"][k]["moment"]["pulse"]["amplitude"] = sign * 0.45e-3
        expected["loads"][k]["moment"]["period"] = 0.65
    expected["run"]["t_end"] = 1.3
    assert config == expected
    assert parse_config(config).run["t_end"] == 1.3
    # The study file round-trips through the layout a study directory keeps (study.json).
    assert parse_study(study.to_dict()).points() == study.points()


@pytest.mark.parametrize("edit, message", [
    (lambda d: d["parameters"][0].update(path="material.yung"), "unknown parameter path: base: material: unknown key 'yung'"),
    (lambda d: d["parameters"][0].update(path="loads[3].moment.amplitude"), "unknown parameter path: 'loads[3].moment"),
    (lambda d: d["parameters"][1].update(values=[]), "parameters[1].values is empty"),
    (lambda d: d["parameters"][0].update(values=[1.7e8, "stiff"]), "material: young must be a number, got 'stiff'"),
    (lambda d: d["parameters"][0].update(values=[-1.0]), "parameters[0] = -1.0: base: material"),
    (lambda d: d["parameters"][0].update(colour="red"), "parameters[0]: unknown key 'colour'"),
    (lambda d: d["parameters"][0].update(factor=[1.0, 2.0]), "factor must be a list of 1 numbers"),
    (lambda d: d.update(parameters=[]), "parameters must be a non-empty list"),
    (lambda d: d.update(outputs=["com_speed"]), "unknown output 'com_speed'"),
    (lambda d: d.update(outputs=[]), "the study records nothing"),
    (lambda d: d.update(design="sobol"), "design must be one of grid, list, random"),
    (lambda d: d.update(design="list"), "design \"list\" takes the i-th values together"),
    (lambda d: d.update(design="random"), "design \"random\" draws the values between low and high"),
    (lambda d: d["parameters"][0].update(low=1.0), "low and high are for design \"random\""),
    (lambda d: d.update(fixed={"run.tend": 1.0}), "fixed: unknown parameter path"),
    (lambda d: d.update(derived={"step": {"quantity": "com_step_per_period", "period": "loads[0].moment.periode"}}),
     "derived.step: unknown parameter path"),
    (lambda d: d.update(derived={"step": {"quantity": "speed"}}), "derived.step.quantity must be one of"),
])
def test_bad_studies_name_the_problem(edit, message):
    data = study_data()
    edit(data)
    with pytest.raises(ConfigError) as error:  # StudyError, or ConfigError for the layout's keys
        parse_study(data, "s.toml")
    assert message in str(error.value) and str(error.value).startswith("s.toml")


def test_python_api_and_file_layout_agree():
    study = Study(base=copy.deepcopy(BASE), parameters=[Parameter("material.young", [1.7e8, 3.4e8]),
                                                        Parameter("floor.mu", [0.5, 1.0, 1.5])],
                  outputs=["com_displacement_m.x"])
    assert study.points() == parse_study(study_data()).points()
    with pytest.raises(StudyError, match="base must be a run configuration"):
        Study(base="nowhere.toml", parameters=[Parameter("floor.mu", [1.0])], outputs=["steps"])


def floating_body(period: float, t_end: float) -> dict:
    return {"body": {"length": 0.1, "width": 0.005, "height": 0.005, "divisions": [10, 1, 1]},
            "material": {"young": 1.7e8, "poisson": 0.3, "density": 1.7e3},
            "run": {"t_end": t_end, "dt": 1e-3, "output_interval": period / 2, "gravity": 0.0},
            "loads": [{"type": "nodal_force", "nodes": "tail", "force": [0.0, 0.0, 1e-3]}]}


def test_summary_scalars_and_derived_quantities_of_a_floating_body():
    # A floating body pushed by a constant force F on its tail: its centre of mass moves
    # by F t²/(2m) whatever the body does, so over n periods T it steps F (nT)²/(2m n) a
    # period and moves at F (t_end² - (t_end - T)²)/(2 m T) over the last one.
    period, t_end = 0.01, 0.025
    data = floating_body(period, t_end)
    config = parse_config(data)
    results = config.run_simulation()
    force = 1e-3 * len(config.body.node_set("tail"))
    mass = 1.7e3 * 0.1 * 0.005 * 0.005
    assert set(scalars(run_summary(config, results, 1.0))) == set(SCALARS)
    step = check_quantity({"quantity": "com_step_per_period", "period": "run.output_interval", "axis": "z"}, "d")
    assert step["period"] == "run.output_interval"
    data["run"]["output_interval"] = period  # the path is read from the run's configuration
    assert derived_value(step, data, results) == pytest.approx(force * (2 * period) ** 2 / (2 * mass) / 2, rel=1e-6)
    speed = check_quantity({"quantity": "mean_com_speed", "period": period, "last": 1}, "d")
    expected = force * (t_end ** 2 - (t_end - period) ** 2) / (2 * mass * period)
    assert derived_value(speed, data, results) == pytest.approx(expected, rel=1e-6)
    lateral = check_quantity({"quantity": "com_step_per_period", "period": period, "axis": "x"}, "d")
    assert abs(derived_value(lateral, data, results)) < 1e-12
    with pytest.raises(ValueError, match="no whole period"):
        derived_value(dict(step, skip=3), data, results)


def test_the_example_study_is_shipped_and_valid():
    study = load_study(EXAMPLE)
    assert study.parameter_columns == ["amplitude", "period"]
    assert "lateral_step_per_period" in study.output_columns
