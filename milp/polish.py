"""Polish a MILP solution: fix its integer columns and re-solve the LP.

A MILP solver accepts an integer column within its integrality tolerance (1e-6
in HiGHS and :mod:`milp.bnb`): δ = 1 − 10⁻⁶ passes. Through a big-M row that
loosens the row by 10⁻⁶·M, and with M in the thousands or millions (the
multicopter model's n³ reaches 10⁶) the objective can then sit a relative
10⁻⁶…10⁻⁵ below the value the integer assignment really has. Fixing every
integer column at its rounded value and re-solving the LP over the continuous
columns gives the exact objective of that assignment (up to the LP's own
tolerance, ~1e-9 relative).

The polished point must be a point of the model by the rule every solver answer is held to
(:mod:`milp.feasibility`: rows and bounds within an absolute 1e-6, integer columns
integral). HiGHS's LP meets its tolerance in its own scaled space, which on a row with
large coefficients can miss that by more; such a point is re-solved once without presolve
at a primal tolerance of 1e-10, and if that fails too, polishing gives up (the caller keeps
the point it had, which its own solver checked).
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import linprog

from .model import Model

#: The second, strict LP solve (see the module docstring).
STRICT_OPTIONS = {"presolve": False, "primal_feasibility_tolerance": 1e-10}


def polish(model: Model, x: np.ndarray) -> tuple[np.ndarray, float] | None:
    """The LP optimum with every integer column fixed at ``round(x_j)``.

    Parameters
    ----------
    model : Model
        A model with a linear objective.
    x : numpy.ndarray
        A point whose integer columns are integral within tolerance.

    Returns
    -------
    (x, objective) or None
        The polished point and its objective (in the model's own sense), or None
        when the LP with the integers fixed is not solved to optimality, or its point is
        not a point of the model (:meth:`milp.model.Model.violations`; the caller keeps
        its point).
    """
    if model.is_quadratic:
        return None
    mf = model.matrix()
    x = np.asarray(x, dtype=float)
    lower, upper = mf.col_lower.copy(), mf.col_upper.copy()
    ints = mf.integrality == 1
    fixed = np.round(x[ints])
    lower[ints] = upper[ints] = fixed
    c, c0, _ = mf.minimization()
    mx = model.mixed_form()
    for options in ({}, STRICT_OPTIONS):
        res = linprog(
            c,
            A_ub=mx.A_ub if mx.A_ub.shape[0] else None,
            b_ub=mx.b_ub if mx.A_ub.shape[0] else None,
            A_eq=mx.A_eq if mx.A_eq.shape[0] else None,
            b_eq=mx.b_eq if mx.A_eq.shape[0] else None,
            bounds=np.column_stack([lower, upper]),
            method="highs",
            options=options,
        )
        if res.status != 0:
            return None
        point = np.asarray(res.x, dtype=float)
        point[ints] = fixed
        if not model.violations(point):
            value = float(res.fun) + c0
            return point, (-value if mf.maximize else value)
    return None
