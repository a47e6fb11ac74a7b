"""Study files: a design study in TOML, read into a :class:`elastoslide.studies.study.Study`
(its validation names the problem).

Layout of a study file (``examples/study_program_II.toml``)::

    title = "..."                        # optional
    base = "paper_program_II_bending.toml"  # the run configuration: a path (relative to
                                         # this file) or an inline table
    design = "grid"                      # "grid" (every combination, the default), "list"
                                         # (the i-th values together) or "random"
    samples = 16                         # random: how many points,
    seed = 0                             #   drawn with this seed
    outputs = ["com_displacement_m.x"]   # run-summary scalars (elastoslide.output.summary.SCALARS)
    save_results = false                 # true: each run's Results in runs/run_<index>.h5
    [fixed]                              # the same change in every run, by quoted path:
    "run.dt" = 2e-3                      #   "body.divisions" = [20, 2, 2], ...
    [[parameters]]
    name = "amplitude"                   # the table column (default: the first path)
    path = ["loads[0].moment.pulse.amplitude", "loads[1].moment.pulse.amplitude"]
    factor = [1.0, -1.0]                 # optional, one per path: value × factor is written
    values = [0.3e-3, 0.6e-3]            # grid, list; random: low, high, log = false
    [derived.lateral_step]               # a named derived quantity (elastoslide.studies.derived)
    quantity = "com_step_per_period"
    period = "loads[0].moment.period"
"""

from __future__ import annotations

from pathlib import Path

from ..config import ANY, FLAG, NUMBER, REQUIRED, TABLE, TEXT, checked, load_config, read_toml
from .study import Parameter, Study, StudyError

STUDY = {"title": (TEXT, ""), "base": (ANY, REQUIRED), "design": (TEXT, "grid"), "samples": (NUMBER, None),
         "seed": (NUMBER, None), "outputs": (ANY, []), "save_results": (FLAG, False), "fixed": (TABLE, {}),
         "parameters": (ANY, REQUIRED), "derived": (TABLE, {})}
PARAMETER = {"name": (TEXT, None), "path": (ANY, REQUIRED), "factor": (ANY, None), "values": (ANY, None),
             "low": (NUMBER, None), "high": (NUMBER, None), "log": (FLAG, False)}


def load_study(path) -> Study:
    """Read and validate a study file (StudyError or ConfigError naming the problem)."""
    return parse_study(read_toml(path, "study"), str(path), Path(path).parent)


def parse_study(data: dict, source: str = "study", directory=".") -> Study:
    """A Study from the parsed TOML of a study file; a `base` file name is relative to `directory`."""
    top = checked(data, STUDY, source)
    base = top["base"]
    if isinstance(base, str):
        base = load_config(Path(directory) / base).source
    if not isinstance(top["parameters"], list):
        raise StudyError(f"{source}: parameters must be a list of tables ([[parameters]]), got {top['parameters']!r}")
    parameters = [Parameter(**checked(p, PARAMETER, f"{source}: parameters[{k}]"))
                  for k, p in enumerate(top["parameters"])]
    return Study(base=base, parameters=parameters, outputs=top["outputs"], derived=top["derived"],
                 design=top["design"], samples=top["samples"], seed=top["seed"], fixed=top["fixed"],
                 title=top["title"], save_results=top["save_results"], source=source)
