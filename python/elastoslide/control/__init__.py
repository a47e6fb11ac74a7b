"""Control and gait design: a control problem, its objective and exact gradient
(:mod:`~elastoslide.control.problem`), the terms it scores and bounds
(:mod:`~elastoslide.control.terms`), its optimizers (:mod:`~elastoslide.control.optimizers`) and
an optimization into a directory (:mod:`~elastoslide.control.optimization_case`,
``elastoslide optimize``).

``elastoslide.control`` was the problem's module before the package was grouped by area: its
names are kept here.
"""

from .problem import BASES, CONTROL, PARAMETER, TORQUE, WAVE, WAVE_PARAMETERS, Problem  # noqa: F401
