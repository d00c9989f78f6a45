"""polylub: near-field lubrication between unequal spheres.

Conventions (docs/physics.md): sphere 1 has radius ``a`` and centre ``x1``,
sphere 2 radius ``b`` and centre ``x2``; the normal ``n`` points from 1 to 2;
``xi = 2h/(a+b)``; forces, torques and stresslets are exerted by the fluid on
the particle; the imposed flow is ``v(x) = E.x + Omega x x``.
"""

from . import _omp  # noqa: F401  (first: the OpenMP wait policy, before the engine library loads)
from ._pair import FORMS, ORDERS, PairResult, pair_lubrication, resistance
from .rheology import Rheology, Stress, StressHistory
from .simulation import ConvergenceError, Simulation
from .suspension import Suspension

__version__ = "0.1.0"

__all__ = ["FORMS", "ORDERS", "PairResult", "pair_lubrication", "resistance", "__version__",
           "Suspension", "Simulation", "Stress", "StressHistory", "Rheology", "ConvergenceError"]
