"""elastoslide: planar frictional motion of highly elastic beam-like bodies.

Finite-strain total Lagrangian hex8 finite elements with a C++ core. Coordinates:
X lateral (width), Y vertical (height, the plane is Y = 0), Z longitudinal
(length); the tail is the section Z = 0, the head Z = l; torques act about +Y.
"""

from . import programs
from ._core import NeoHookean, SolverError, StVenantKirchhoff
from .floor import RoughPlane
from .loads import ActiveMoment, EndTorque, NodalForce, SectionTorque
from .mesh import Beam, HexMesh
from .results import Results
from .simulation import Simulation
from .statics import StaticResult, solve_static

__version__ = "0.1.0"

__all__ = [
    "ActiveMoment",
    "Beam",
    "EndTorque",
    "HexMesh",
    "NeoHookean",
    "NodalForce",
    "Results",
    "RoughPlane",
    "SectionTorque",
    "Simulation",
    "SolverError",
    "StVenantKirchhoff",
    "StaticResult",
    "programs",
    "solve_static",
]
