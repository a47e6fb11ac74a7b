"""The module paths the package had before it was grouped by area (issue 26), kept: code and
files that import ``elastoslide.sweep`` or reach ``es.simulation.DEFAULTS`` get the module as
it is now, ``elastoslide.studies.sweep`` — one module under two names, not a copy.

The import system finds a former path through :class:`FormerPathFinder` (on ``sys.meta_path``);
``es.<former name>`` without an import goes through :func:`former_module`, the package's
module ``__getattr__``. ``elastoslide.control`` is the control subpackage itself, which
exports the former module's names.
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.util
import sys

PACKAGE = __name__.rpartition(".")[0]

# elastoslide.<former name> -> elastoslide.<module now>
FORMER_PATHS = {
    "arguments": "model.arguments",
    "floor": "model.floor",
    "loads": "model.loads",
    "mesh": "model.mesh",
    "programs": "model.programs",
    "simulation": "model.simulation",
    "specification": "model.specification",
    "statics": "model.statics",
    "animation": "output.animation",
    "plots": "output.plots",
    "provenance": "output.provenance",
    "results": "output.results",
    "summary": "output.summary",
    "vtk": "output.vtk",
    "control_terms": "control.terms",
    "optimization_case": "control.optimization_case",
    "optimizers": "control.optimizers",
    "derived": "studies.derived",
    "distributed": "studies.distributed",
    "population": "studies.population",
    "study": "studies.study",
    "study_file": "studies.study_file",
    "study_plots": "studies.study_plots",
    "study_task": "studies.study_task",
    "sweep": "studies.sweep",
}


class FormerPathFinder(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """Imports ``elastoslide.<former name>`` as the module now at its place in the tree."""

    def find_spec(self, fullname, path=None, target=None):
        package, _, name = fullname.rpartition(".")
        if package != PACKAGE or name not in FORMER_PATHS:
            return None
        return importlib.util.spec_from_loader(fullname, self)

    def create_module(self, spec):
        module = importlib.import_module(f"{PACKAGE}.{FORMER_PATHS[spec.name.rpartition('.')[2]]}")
        spec.loader_state = module.__spec__
        return module

    def exec_module(self, module):
        # Loading under the former name set the module's __spec__ to that name's; its own back.
        module.__spec__ = module.__spec__.loader_state


def install() -> None:
    """Put the finder on ``sys.meta_path`` (once)."""
    if not any(isinstance(finder, FormerPathFinder) for finder in sys.meta_path):
        sys.meta_path.insert(0, FormerPathFinder())


def former_module(name: str):
    """``es.<name>`` for a former module name (the package's module ``__getattr__``)."""
    if name in FORMER_PATHS:
        return importlib.import_module(f"{PACKAGE}.{name}")
    raise AttributeError(f"module {PACKAGE!r} has no attribute {name!r}")
