"""A design study: a base run configuration, the parameters varied at their config
paths (a grid, a list or seeded random samples) and the outputs recorded for each run.
Built in Python (:class:`Study`, :class:`Parameter`) or read from a study file
(:func:`elastoslide.studies.study_file.load_study`, which gives the layout); run by
:func:`elastoslide.studies.sweep.run_study`.
"""

from __future__ import annotations

import copy
import itertools
import math
from dataclasses import dataclass, field

import numpy as np

from ..config import NUMBER, ConfigError, UnknownKey, matches, parse_config
from ..config_paths import UnknownPath, get_path, set_path
from .derived import check_quantity
from ..output.summary import SCALARS

DESIGNS = ("grid", "list", "random")
# Columns of a study table besides the parameters and outputs.
ROW_COLUMNS = ("index", "status", "error", "wall_seconds", "cpu_seconds", "worker")


class StudyError(ConfigError):
    """A study that cannot be run; the message names the key, path or output."""


@dataclass
class Parameter:
    """One varied parameter of a study.

    Parameters
    ----------
    path : str or sequence of str
        Config path(s) of the value, e.g. ``"material.young"``; several paths are set
        together (to the value times their `factor`).
    values : sequence, optional
        The values (designs "grid" and "list"): numbers, or any value the config key takes.
    name : str, optional
        Its column in the study table (default: the first path).
    factor : sequence of float, optional
        One per path (default 1): the value written at a path is value × factor.
    low, high : float, optional
        Bounds of the samples (design "random"), drawn uniformly, or log-uniformly with
        ``log=True``.
    """

    path: str | list
    values: list | None = None
    name: str | None = None
    factor: list | None = None
    low: float | None = None
    high: float | None = None
    log: bool = False

    @property
    def paths(self) -> list:
        return [self.path] if isinstance(self.path, str) else list(self.path)

    @property
    def column(self) -> str:
        return self.name if self.name is not None else self.paths[0]

    def writes(self, value) -> list:
        """(path, value written) for each of the parameter's paths."""
        factors = self.factor if self.factor is not None else [1.0] * len(self.paths)
        return [(path, value if factor == 1 else value * factor) for path, factor in zip(self.paths, factors)]

    def to_dict(self) -> dict:
        keys = {"name": self.name, "path": self.paths, "factor": self.factor, "values": self.values,
                "low": self.low, "high": self.high, "log": self.log}
        return {key: value for key, value in keys.items() if value is not None}


@dataclass
class Study:
    """A design study (its file layout, key by key: :mod:`elastoslide.studies.study_file`).

    Parameters
    ----------
    base : dict
        The run configuration (as parsed from its TOML).
    parameters : list of Parameter
    outputs : list of str
        Run-summary scalars to record, by dotted name (``elastoslide.output.summary.SCALARS``).
    derived : dict of str to dict
        Named derived quantities: name -> ``{"quantity": ..., its keys}``.
    design : {"grid", "list", "random"}
    samples, seed : int, optional
        Design "random": number of points and the seed they are drawn with.
    fixed : dict of str to value
        Config path -> value set in every run.
    save_results : bool
        Write each run's Results to its own HDF5 file.

    Raises
    ------
    StudyError
        Naming the problem: an unknown parameter path, an empty grid, a value of the wrong
        type for its key, an unknown output, ...
    """

    base: dict
    parameters: list
    outputs: list = field(default_factory=list)
    derived: dict = field(default_factory=dict)
    design: str = "grid"
    samples: int | None = None
    seed: int | None = None
    fixed: dict = field(default_factory=dict)
    title: str = ""
    save_results: bool = False
    source: str = field(default="study", repr=False)

    def __post_init__(self):
        where = f"{self.source}: "
        if not isinstance(self.base, dict):
            raise StudyError(f"{where}base must be a run configuration (a table or a file name), got {self.base!r}")
        parse_config(self.base, f"{where}base")
        if not isinstance(self.fixed, dict):
            raise StudyError(f"{where}fixed must be a table of config path = value, got {self.fixed!r}")
        self.checked_config(list(self.fixed.items()), f"{where}fixed")
        if self.design not in DESIGNS:
            raise StudyError(f"{where}design must be one of {', '.join(DESIGNS)}, got {self.design!r}")
        if not isinstance(self.parameters, list) or not self.parameters:
            raise StudyError(f"{where}parameters must be a non-empty list of parameters ([[parameters]])")
        for k, parameter in enumerate(self.parameters):
            self.check_parameter(parameter, f"{where}parameters[{k}]")
        if self.design == "list" and len({len(p.values) for p in self.parameters}) > 1:
            raise StudyError(f"{where}design \"list\" takes the i-th values together: every parameter needs as "
                             f"many values, got {', '.join(str(len(p.values)) for p in self.parameters)}")
        if self.design == "random":
            for key in ("samples", "seed"):
                value = getattr(self, key)
                if not (matches(value, NUMBER) and value == int(value) and value >= (key == "samples")):
                    raise StudyError(f"{where}{key} must be a whole number{' >= 1' * (key == 'samples')} "
                                     f"for design \"random\", got {value!r}")
        self.check_outputs(where)

    def check_parameter(self, parameter, where: str) -> None:
        if not isinstance(parameter, Parameter):
            raise StudyError(f"{where} must be an elastoslide Parameter, got {parameter!r}")
        paths, factor = parameter.paths, parameter.factor
        if not paths or not all(isinstance(path, str) for path in paths):
            raise StudyError(f"{where}.path must be a config path or a non-empty list of them, got {parameter.path!r}")
        if factor is not None and not (isinstance(factor, (list, tuple)) and len(factor) == len(paths)
                                       and all(matches(f, NUMBER) for f in factor)):
            raise StudyError(f"{where}.factor must be a list of {len(paths)} numbers (one per path), got {factor!r}")
        tried = self.drawn_range(parameter, where) if self.design == "random" else self.listed_values(parameter, where)
        if factor is not None and any(f != 1 for f in factor):
            for value in tried:
                if not matches(value, NUMBER):
                    raise StudyError(f"{where}: a factor scales numbers; value {value!r} is not one")
        for value in tried:
            self.checked_config(parameter.writes(value), f"{where} = {value!r}")
        names = [p.column for p in self.parameters]
        if names.count(parameter.column) > 1 or parameter.column in ROW_COLUMNS:
            raise StudyError(f"{where}: the column name {parameter.column!r} is taken (give the parameter a name)")

    @staticmethod
    def drawn_range(parameter, where: str) -> list:
        """[low, high] of a parameter of design "random", checked."""
        if parameter.values is not None:
            raise StudyError(f"{where}: design \"random\" draws the values between low and high: no values")
        low, high = parameter.low, parameter.high
        if not (matches(low, NUMBER) and matches(high, NUMBER) and low < high and (low > 0 or not parameter.log)):
            raise StudyError(f"{where}: design \"random\" needs numbers low < high"
                             f"{' (> 0 with log)' * parameter.log}, got low = {low!r}, high = {high!r}")
        return [low, high]

    def listed_values(self, parameter, where: str) -> list:
        """The values of a parameter of design "grid" or "list", checked."""
        if parameter.low is not None or parameter.high is not None:
            raise StudyError(f"{where}: low and high are for design \"random\"; design {self.design!r} takes values")
        if not isinstance(parameter.values, (list, tuple)):
            raise StudyError(f"{where}.values must be a list of values, got {parameter.values!r}")
        if not parameter.values:
            raise StudyError(f"{where}.values is empty: the grid would have no points")
        return list(parameter.values)

    def checked_config(self, writes: list, where: str) -> dict:
        """The base configuration with `fixed` and then `writes` ((path, value) pairs)
        applied, validated; StudyError naming an unknown path or a rejected value."""
        data = copy.deepcopy(self.base)
        for path, value in list(self.fixed.items()) + list(writes):
            try:
                set_path(data, path, value)
            except UnknownPath as error:
                raise StudyError(f"{where}: unknown parameter path: {error}") from None
        try:
            parse_config(data, "base")
        except UnknownKey as error:
            raise StudyError(f"{where}: unknown parameter path: {error}") from None
        except ConfigError as error:
            raise StudyError(f"{where}: {error}") from None
        return data

    def check_outputs(self, where: str) -> None:
        if not (isinstance(self.outputs, list) and all(isinstance(name, str) for name in self.outputs)):
            raise StudyError(f"{where}outputs must be a list of summary names, got {self.outputs!r}")
        for name in self.outputs:
            if name not in SCALARS:
                raise StudyError(f"{where}outputs: unknown output {name!r} (the summary's scalars: "
                                 f"{', '.join(SCALARS)}; or define it under [derived])")
        if not (isinstance(self.derived, dict) and all(isinstance(name, str) for name in self.derived)):
            raise StudyError(f"{where}derived must be a table of name -> quantity, got {self.derived!r}")
        configured = self.checked_config([], f"{where}base")
        self.derived = {name: check_quantity(spec, f"{where}derived.{name}") for name, spec in self.derived.items()}
        for name, spec in self.derived.items():
            period = spec["period"]
            if isinstance(period, str):
                try:
                    get_path(configured, period)
                except UnknownPath as error:
                    raise StudyError(f"{where}derived.{name}: unknown parameter path: {error}") from None
        columns = [p.column for p in self.parameters] + list(ROW_COLUMNS)
        for name in self.output_columns:
            if name in columns or self.output_columns.count(name) > 1:
                raise StudyError(f"{where}output {name!r} appears twice or is a column name already")
        if not self.output_columns:
            raise StudyError(f"{where}the study records nothing: give outputs or [derived] quantities")

    @property
    def output_columns(self) -> list:
        return list(self.outputs) + list(self.derived)

    @property
    def parameter_columns(self) -> list:
        return [p.column for p in self.parameters]

    def points(self) -> list:
        """The study's points in order, each a dict parameter column -> value."""
        names = self.parameter_columns
        if self.design == "grid":
            combos = itertools.product(*(p.values for p in self.parameters))
        elif self.design == "list":
            combos = zip(*(p.values for p in self.parameters))
        else:
            draws = np.random.default_rng(int(self.seed)).random((int(self.samples), len(self.parameters)))
            combos = ([sample(p, u) for p, u in zip(self.parameters, row)] for row in draws)
        return [dict(zip(names, combo)) for combo in combos]

    def config(self, point: dict) -> dict:
        """The run configuration (a plain dict) of one point."""
        data = copy.deepcopy(self.base)
        writes = list(self.fixed.items())
        for parameter in self.parameters:
            writes += parameter.writes(point[parameter.column])
        for path, value in writes:
            set_path(data, path, copy.deepcopy(value))
        return data

    def to_dict(self) -> dict:
        """The study in the layout of a study file, its base inline (``study.json`` of a
        study directory, read back by :func:`elastoslide.studies.study_file.parse_study`)."""
        keys = {"title": self.title, "base": self.base, "design": self.design, "samples": self.samples,
                "seed": self.seed, "outputs": self.outputs, "save_results": self.save_results,
                "fixed": self.fixed, "parameters": [p.to_dict() for p in self.parameters], "derived": self.derived}
        return {key: value for key, value in keys.items() if value is not None}


def sample(parameter: Parameter, u: float) -> float:
    """The value at the fraction `u` ∈ [0, 1) of the parameter's range (uniform or log)."""
    if parameter.log:
        return float(math.exp(math.log(parameter.low) + u * (math.log(parameter.high) - math.log(parameter.low))))
    return float(parameter.low + u * (parameter.high - parameter.low))
