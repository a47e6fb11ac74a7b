"""elastoslide: planar frictional motion of highly elastic beam-like bodies.

Finite-strain total Lagrangian hex8 finite elements with a C++ core. Coordinates:
X lateral (width), Y vertical (height, the plane is Y = 0), Z longitudinal
(length); the tail is the section Z = 0, the head Z = l; torques act about +Y.

The package is grouped as the core and the documentation are: :mod:`elastoslide.model` (the
body, material, floor, loads and programs, and runs of it), :mod:`elastoslide.output`
(results, files and figures), :mod:`elastoslide.control` (control problems and their
optimizers) and :mod:`elastoslide.studies` (design studies and populations on Dask), with the
command line (:mod:`elastoslide.cli`) and its file formats (:mod:`elastoslide.config`) at the top.
"""

import os

# The core's assembly threads (OpenMP) and CHOLMOD's BLAS threads (OpenBLAS) share the
# cores, and by default each pool's idle threads spin after their work (OpenBLAS's for
# 2^28 cycles, ~0.1 s), slowing the other: at 160x8x8 an assembly after a factorization
# took twice as long. Both libraries read these once, when they load, so they are set
# before the core (and numpy's OpenBLAS) is imported; a value the user set is kept. The
# benchmark (bench/bench.cpp, exec_with_thread_environment) sets the same.
os.environ.setdefault("OMP_WAIT_POLICY", "passive")
os.environ.setdefault("OPENBLAS_THREAD_TIMEOUT", "20")  # 2^20 cycles, ~0.4 ms

from . import _former_paths

_former_paths.install()  # the module paths of before the areas (elastoslide.sweep, es.simulation, ...)
__getattr__ = _former_paths.former_module

from ._core import NeoHookean, SolverError, StVenantKirchhoff, __version__, build_info
from .model import programs
from .model.floor import RoughPlane
from .model.loads import ActiveMoment, EndTorque, NodalForce, SectionTorque
from .model.mesh import Beam, HexMesh, RoundBeam
from .model.mesh_file import read_mesh
from .model.obstacles import Box, HalfSpace, Incline, Peg, Terrain
from .model.simulation import Simulation
from .model.specification import CheckpointMismatch, NothingToResume
from .model.statics import StaticResult, solve_static
from .output.results import Results
from .studies.study import Parameter, Study
from .studies.study_file import load_study
from .control import Problem as ControlProblem
from .control.optimizers import optimize

__all__ = [
    "ActiveMoment",
    "Beam",
    "Box",
    "CheckpointMismatch",
    "ControlProblem",
    "EndTorque",
    "HalfSpace",
    "HexMesh",
    "Incline",
    "NeoHookean",
    "NodalForce",
    "NothingToResume",
    "Parameter",
    "Peg",
    "Results",
    "RoughPlane",
    "RoundBeam",
    "SectionTorque",
    "Simulation",
    "SolverError",
    "StVenantKirchhoff",
    "StaticResult",
    "Study",
    "Terrain",
    "build_info",
    "load_study",
    "optimize",
    "programs",
    "read_mesh",
    "solve_static",
]
