"""A small, domain-free MILP engine for reading, teaching and auditing.

- :mod:`milp.model`: columns with names and descriptions, rows with labels and
  provenance, array exports (sparse A, b, g, Q, bounds, integrality).
- :mod:`milp.rules`: the big-M rules (1, 4, 19a, 19b) and the piecewise-linear
  approximation built from them, with m and M from interval arithmetic.
- :mod:`milp.bnb`: branch-and-bound over LP (scipy/HiGHS) or QP (OSQP) relaxations.
- :mod:`milp.oracle`: the same model through ``scipy.optimize.milp``.
- :mod:`milp.mps`, :mod:`milp.lpformat`, :mod:`milp.npzformat`: MPS input and output, CPLEX LP and
  ``.npz`` output.
- :mod:`milp.polish`, :mod:`milp.iis`, :mod:`milp.stats`: exact objectives of integer points,
  irreducible infeasible subsets, matrix statistics; :mod:`milp.cli` is ``python -m milp``.
- :mod:`milp.feasibility`: what a feasible point is, for every part of the engine.

Tolerances (:mod:`milp.feasibility` has the full table beside HiGHS's):

======================  ======  ===========================================  =================
name                    value   meaning                                      HiGHS
======================  ======  ===========================================  =================
``FEAS_TOL``            1e-6    a row's activity ``a·x`` and a column's      ``mip_feasibility
(``feas_tol``)                  value may leave their bounds by this much,   _tolerance`` 1e-6,
                                absolutely (never scaled by ``|rhs|``)       absolute
``INT_TOL``             1e-6    an integer column's distance to an integer   the same
(``int_tol``)
``obj_tol``             1e-9    a node bound this close (relative) to the    ``mip_rel_gap``
                                incumbent cannot improve it                  1e-4 (0 in the
                                                                             oracle)
======================  ======  ===========================================  =================

This package never imports :mod:`multicopter`.
"""

from .errors import (
    MilpError,
    ModelError,
    MpsFormatError,
    SolutionViolationError,
    SolverError,
    UnboundedExpressionError,
)
from .model import INF, Column, Kind, LinExpr, MatrixForm, MixedForm, Model, PureForm, Row, Var
from .result import SolveResult, relative_gap

__all__ = [
    "INF",
    "Column",
    "Kind",
    "LinExpr",
    "MatrixForm",
    "MilpError",
    "MixedForm",
    "Model",
    "ModelError",
    "MpsFormatError",
    "PureForm",
    "Row",
    "SolutionViolationError",
    "SolveResult",
    "SolverError",
    "UnboundedExpressionError",
    "Var",
    "relative_gap",
]
