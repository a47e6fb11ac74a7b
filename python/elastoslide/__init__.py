"""elastoslide: planar frictional motion of highly elastic beam-like bodies.

Finite-strain total Lagrangian hex8 finite elements with a C++ core. Coordinates:
X lateral (width), Y vertical (height, the plane is Y = 0), Z longitudinal
(length); the tail is the section Z = 0, the head Z = l; torques act about +Y.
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

from . import programs
from ._core import NeoHookean, SolverError, StVenantKirchhoff, __version__, build_info
from .floor import RoughPlane
from .loads import ActiveMoment, EndTorque, NodalForce, SectionTorque
from .mesh import Beam, HexMesh
from .results import Results
from .simulation import Simulation
from .specification import CheckpointMismatch, NothingToResume
from .statics import StaticResult, solve_static
from .study import Parameter, Study
from .study_file import load_study
from .control import Problem as ControlProblem
from .optimizers import optimize

__all__ = [
    "ActiveMoment",
    "Beam",
    "CheckpointMismatch",
    "ControlProblem",
    "EndTorque",
    "HexMesh",
    "NeoHookean",
    "NodalForce",
    "NothingToResume",
    "Parameter",
    "Results",
    "RoughPlane",
    "SectionTorque",
    "Simulation",
    "SolverError",
    "StVenantKirchhoff",
    "StaticResult",
    "Study",
    "build_info",
    "load_study",
    "optimize",
    "programs",
    "solve_static",
]
