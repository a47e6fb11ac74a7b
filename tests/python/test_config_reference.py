"""The configuration reference (docs/cli.md includes the page docs/_ext/config_reference.py
renders from the parsers' schemas) lists exactly the keys each parser accepts.

The accepted keys are read from the parsers' behaviour, not from the schemas the page is
rendered from: each table of a valid example gets an unknown key, and the parser's error names
the keys it knows ("unknown key 'zz_not_a_key' (known: ...)").
"""

import copy
import re
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "docs/_ext"))

import config_reference  # noqa: E402

from elastoslide.config import ConfigError, parse_config, read_toml  # noqa: E402
from elastoslide.control import Problem  # noqa: E402
from elastoslide.studies.study_file import parse_study  # noqa: E402

EXAMPLES = ROOT / "examples"
UNKNOWN = "zz_not_a_key"


def known_keys(parse, data, edit) -> set:
    """The keys the parser names as known when `edit(data)` adds an unknown key to one table."""
    data = copy.deepcopy(data)
    edit(data)
    with pytest.raises(ConfigError) as error:
        parse(data)
    match = re.search(rf"unknown key '{UNKNOWN}' \(known: ([^)]*)\)", str(error.value))
    assert match, f"the parser did not name the unknown key: {error.value}"
    return set(match.group(1).split(", "))


def put(*where):
    """An edit that sets the unknown key in the table at `where` (keys and list indices)."""

    def edit(data):
        table = data
        for step in where:
            table = table[step]
        table[UNKNOWN] = 1

    return edit


def with_load(load):
    def edit(data):
        data["loads"] = [dict(load, **{UNKNOWN: 1})]

    return edit


def with_moment(program):
    def edit(data):
        data["loads"] = [{"type": "end_torque", "end": "head", "moment": dict(program, **{UNKNOWN: 1})}]

    return edit


RUN = read_toml(EXAMPLES / "paper_program_I.toml")
PROBLEM = read_toml(EXAMPLES / "control_lateral.toml")
STUDY = read_toml(EXAMPLES / "study_program_II.toml")
run = parse_config
problem = Problem
study = lambda data: parse_study(data, directory=EXAMPLES)  # noqa: E731

TRAPEZOID = {"type": "trapezoid", "rise": 0.1, "hold": 0.1, "fall": 0.1}
BASES = {"bspline": {"type": "bspline", "breakpoints": [0.0, 0.5, 1.0]},
         "piecewise_linear": {"type": "piecewise_linear", "knots": [0.0, 0.5, 1.0]},
         "fourier": {"type": "fourier", "period": 1.0, "harmonics": 1}}
WAVE_PARAMETER = {"initial": 0.1, "bounds": [0.05, 0.2]}
WAVE = {"amplitude": {"initial": 1e-3, "bounds": [0.0, 2e-3]}, "period": WAVE_PARAMETER,
        "wavelength": WAVE_PARAMETER, "phase": {"initial": 0.0, "bounds": [0.0, 1.0]}}


def problem_with(key, entry):
    def edit(data):
        data["control"][key] = [entry]

    return edit


def basis_edit(kind):
    def edit(data):
        data["control"]["torques"][0]["basis"] = dict(BASES[kind], **{UNKNOWN: 1})

    return edit


def wave_edit(data):
    data["control"]["waves"] = [dict(WAVE, **{UNKNOWN: 1})]


def wave_parameter_edit(data):
    data["control"]["waves"] = [dict(WAVE, period=dict(WAVE_PARAMETER, **{UNKNOWN: 1}))]


def profile_edit(data):
    body = data["body"]
    del body["width"], body["height"]  # the profile replaces them
    body["profile"] = {"z": [0.0], "width": [0.005], "height": [0.005], UNKNOWN: 1}


def derived_edit(kind):
    def edit(data):
        data["derived"] = {"d": {"quantity": kind, "period": 0.5, UNKNOWN: 1}}

    return edit


PROGRAM_EXAMPLES = {"constant": {"value": 1e-3}, "piecewise_linear": {"times": [0.0, 1.0], "values": [0.0, 1e-3]},
                    "trapezoid": TRAPEZOID, "pulse_train": {"pulse": TRAPEZOID, "period": 0.5},
                    "sine": {"amplitude": 1e-3, "period": 0.5}, "sum": {"terms": [1e-3]},
                    "scaled": {"program": 1e-3}}
LOAD_EXAMPLES = {"end_torque": {"end": "head", "moment": 1e-3}, "section_torque": {"z": 0.05, "moment": 1e-3},
                 "nodal_force": {"nodes": "head", "force": [0.0, 0.0, 1e-3]}, "active_moment": {"moment": 1e-3}}

OBSTACLE_EXAMPLES = {"incline": {"angle": 0.1}, "half_space": {"normal": [0.0, 1.0, 0.0]},
                     "peg": {"x": 0.1, "z": 0.05, "radius": 0.01}, "box": {"lower": [1, 0, 0], "upper": [2, 1, 1]},
                     "terrain": {"x": [0, 1], "z": [0, 1], "heights": [[0, 0], [0, 0]]}}


def with_obstacle(obstacle):
    def edit(data):
        data["obstacles"] = [dict(obstacle, **{UNKNOWN: 1})]

    return edit


# The page's heading of each table -> how to ask its parser for the keys it accepts; `also`:
# keys the page lists that the parser takes before the table's own check (type, label, quantity).
PROBES = {
    "top level": (run, RUN, put()),
    "`[body]`": (run, RUN, put("body")),
    "`[body.profile]`": (run, RUN, profile_edit),
    "`[material]`": (run, RUN, put("material")),
    "`[floor]`": (run, RUN, put("floor")),
    "`[[floor.patches]]`": (run, RUN, lambda d: d["floor"].update(patches=[{"x": [0, 1], "z": [0, 1], "mu": 1,
                                                                              UNKNOWN: 1}])),
    "`[run]`": (run, RUN, put("run")),
    "`[output]`": (run, RUN, put("output")),
    **{f'`[[loads]]` `type = "{k}"`': (run, RUN, with_load(dict(v, type=k))) for k, v in LOAD_EXAMPLES.items()},
    **{f'program `type = "{k}"`': (run, RUN, with_moment(dict(v, type=k))) for k, v in PROGRAM_EXAMPLES.items()},
    **{f'`[[obstacles]]` `type = "{k}"`': (run, RUN, with_obstacle(dict(v, type=k)))
       for k, v in OBSTACLE_EXAMPLES.items()},
    'program `type = "travelling_wave"`': (run, RUN, lambda d: d.update(loads=[{"type": "active_moment", "moment": {
        "type": "travelling_wave", "amplitude": 1e-3, "period": 0.5, "wavelength": 0.1, UNKNOWN: 1}}])),
    "`[control]`": (problem, PROBLEM, put("control")),
    "`[[control.torques]]`": (problem, PROBLEM, put("control", "torques", 0)),
    **{f'`basis` `type = "{k}"`': (problem, PROBLEM, basis_edit(k)) for k in BASES},
    "`[[control.waves]]`": (problem, PROBLEM, wave_edit),
    "wave parameter tables": (problem, PROBLEM, wave_parameter_edit),
    "`[[control.objective]]`": (problem, PROBLEM, put("control", "objective", 0)),
    "`[[control.constraints]]`": (problem, PROBLEM, problem_with("constraints", {"term": "effort", "upper": 1.0,
                                                                                 UNKNOWN: 1})),
    "study file": (study, STUDY, put()),
    "`[[parameters]]`": (study, STUDY, put("parameters", 0)),
    **{f'`[derived.NAME]` `quantity = "{k}"`': (study, STUDY, derived_edit(k))
       for k in ("com_step_per_period", "mean_com_speed")},
}
# Tables of keys the parsers take before any table check: listed, not probed.
DISPATCH = {"`[[loads]]`": {"type", "label"},
            "`[[obstacles]]`": {"type", "mu", "epsilon", "law", "contact_stiffness", "face_set", "forward", "backward",
                                "lateral", "form"}, "program tables": {"type"},
            "`[derived.NAME]`": {"quantity"}}


@pytest.fixture(scope="module")
def page():
    return config_reference.listed_keys(config_reference.render())


def test_every_table_of_the_page_is_probed(page):
    assert set(page) == set(PROBES) | set(DISPATCH)


@pytest.mark.parametrize("heading", sorted(PROBES))
def test_the_page_lists_every_key_the_parser_accepts(page, heading):
    parse, data, edit = PROBES[heading]
    assert set(page[heading]) == known_keys(parse, data, edit)


def test_dispatch_keys_are_the_parsers(page):
    for heading, keys in DISPATCH.items():
        assert set(page[heading]) == keys
    # type and label are taken from every load, type from every program table, quantity from a derived one
    with pytest.raises(ConfigError, match="type must be one of end_torque, section_torque"):
        parse_config(dict(RUN, loads=[{"type": "zz"}]))
    with pytest.raises(ConfigError, match="type must be one of constant, piecewise_linear"):
        parse_config(dict(RUN, loads=[{"type": "end_torque", "end": "head", "moment": {"type": "zz"}}]))
    with pytest.raises(ConfigError, match="quantity must be one of com_step_per_period, mean_com_speed"):
        study(dict(STUDY, derived={"d": {"quantity": "zz"}}))


def test_every_key_has_a_description():
    assert config_reference.missing_descriptions() == []
