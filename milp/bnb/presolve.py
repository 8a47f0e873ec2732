"""The root presolve: fix what the rows prove, then drop the rows that can no longer bind.

Every step is a *primal* reduction: it removes no feasible point of the model (up to
the feasibility tolerance), so the optimum, an infeasibility verdict and the ties a
solution pool collects are all unchanged. There is no dual argument (nothing is fixed
because the objective would prefer it).

0. **Integer rows** (:mod:`milp.bnb.lattice`). The sides of every row of integer columns
   with integer (or small-denominator) coefficients are rounded to the lattice of its
   activity (its coefficients' gcd); sides that cross prove the model infeasible
   (``2x + 2y = 3000001``), which no branching would show. Each such equality also gives
   congruences ``x_k ≡ r_k (mod m_k)`` on its columns (``4x + 4y + 12z + 7w = b`` gives
   ``w ≡ 3b (mod 4)``); their bounds are rounded to the class, here and at every node
   (:attr:`Problem.congruences`). The step runs again on the reduced problem after step 3
   (fixed columns leave rows of integer columns behind, with new gcds), and for quadratic
   objectives too (it changes bounds only).
1. **Propagation.** Activity-based bound tightening over every row from the root
   bounds (:class:`milp.bnb.propagate.Propagator`).
2. **One-hot probing.** For each one-hot group ``Σ_{i∈G} δ_i = 1`` of at most
   :data:`PROBE_GROUP_MAX` members, each member in turn is set to 1 and the rows
   propagated. A member whose propagation is infeasible is fixed to 0. Since exactly
   one member is 1, every column lies within the *hull* of its propagated bounds over
   the members left (disjunctive bound tightening): a region boolean that no choice
   of the group leaves free is fixed to 0. On the paper's models these are the
   propeller, motor and battery selections (4, 3 and 4 members), whose choice
   decides most of the region booleans of the piecewise-linear approximations.
3. **Removal.** An integer column whose bounds meet is fixed, and so is a continuous
   column that propagation pins to one of its own bounds (a big-M row with its
   boolean at 0); fixed columns leave the problem, their values moving into the row
   bounds and the objective constant. A row whose activity over the box left cannot
   leave its bounds is dropped.

4. **Coefficient tightening** (:mod:`milp.bnb.coefficients`). In a one-sided row with a
   continuous column, a binary's coefficient is shrunk to what the rest of the row can
   reach over the root's propagated box (a big-M ``x <= M·y`` to x's implied bound): the
   same integer points, a tighter LP. Rows of integers alone are left as written.

The box used for step 3's redundancy test is the propagated one for the integer
columns and the model's own bounds for the continuous ones, so the reduced problem
hands the LP no bound computed by floating-point sums on a continuous column (see
:mod:`milp.bnb.propagate` on why). The tightened integer bounds become the reduced
problem's own bounds: a row dropped may rely on them.

Steps 1–3 leave a quadratic objective alone.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ..relax import LPData
from .coefficients import WIDENING, tighten_coefficients
from .lattice import integer_rows, merge_congruences
from .problem import Congruences, Problem, one_hot_groups
from .propagate import Propagator

#: One-hot groups of at most this many members are probed (one propagation per member).
PROBE_GROUP_MAX = 16
#: A row is redundant when its activity range lies within its bounds widened by this
#: share of ``max(1, |bound|)``, and by no more than :data:`REDUNDANCY_SHARE` of the
#: (absolute) feasibility tolerance: a point of the reduced problem then meets every row
#: dropped within the tolerance the model checks it with.
REDUNDANCY_TOL = 1e-9
#: See :data:`REDUNDANCY_TOL`.
REDUNDANCY_SHARE = 0.1


@dataclass
class Presolved:
    """A reduced problem and the way back to the original columns.

    Attributes
    ----------
    problem : Problem
        The reduced problem (its ``c0`` includes the fixed columns' objective).
    columns : numpy.ndarray
        For each column of the reduced problem, its index in the original.
    rows : numpy.ndarray
        For each row of the reduced problem, its index in the original.
    x_fixed : numpy.ndarray
        A point of the original's length holding the removed columns' values.
    probing_fixings : int
        Integer columns fixed by step 2 beyond what step 1 fixed.
    integer_rows_tightened : int
        Row bounds step 0 moved (an equality counts once per side).
    coefficients_tightened : int
        Binary coefficients step 4 shrank (:mod:`milp.bnb.coefficients`).
    infeasible : str
        Empty, or why the model has no integer point (step 0's proof; the problem is then
        the unreduced one, and nothing is left to search).
    """

    problem: Problem
    columns: np.ndarray
    rows: np.ndarray
    x_fixed: np.ndarray
    probing_fixings: int
    integer_rows_tightened: int = 0
    infeasible: str = ""
    coefficients_tightened: int = 0

    def expand(self, x: np.ndarray | None) -> np.ndarray | None:
        """A point of the reduced problem as a point of the original."""
        if x is None:
            return None
        full = self.x_fixed.copy()
        full[self.columns] = x
        return full

    def stats(self, original: Problem) -> dict[str, int]:
        """What the presolve removed, for ``SolveResult.stats``."""
        return {
            "presolve_removed_columns": original.n - self.columns.size,
            "presolve_removed_rows": original.data.m - self.rows.size,
            "presolve_probing_fixings": self.probing_fixings,
            "presolve_integer_rows_tightened": self.integer_rows_tightened,
            "presolve_coefficients_tightened": self.coefficients_tightened,
        }


def presolve(problem: Problem, feas_tol: float) -> Presolved | None:
    """Reduce ``problem`` (steps in the module docstring).

    Returns None when there is nothing to do: no side to round and no congruence (step 0)
    and nothing to remove, or steps 1–3 give up (a quadratic objective, propagation proves
    the root infeasible, the search then proves it as before, or no column or no row would
    be left). A result whose ``infeasible`` is set proves the model has no integer point.
    """
    if problem.n == 0 or problem.data.m == 0:
        return None
    lattice = integer_rows(problem, feas_tol)
    if lattice.infeasible:
        return _identity(problem, lattice.tightened, lattice.infeasible)
    changed = lattice.tightened > 0 or len(lattice.congruences) > 0
    if changed:
        problem = _with_lattice(problem, lattice.lower, lattice.upper, lattice.congruences)
    reduced = _reduce(problem, feas_tol)
    if reduced is None:
        tightened = _with_coefficients_tightened(problem, feas_tol)
        if tightened is not None:
            out = _identity(tightened[0], lattice.tightened)
            out.coefficients_tightened = tightened[1]
            return out
        return _identity(problem, lattice.tightened) if changed else None
    new_index = np.full(problem.n, -1, dtype=np.int64)
    new_index[reduced.columns] = np.arange(reduced.columns.size)
    kept = (problem.congruences.remapped(new_index)
            if problem.congruences is not None else None)
    row_names = problem.model.matrix().row_names
    again = integer_rows(reduced.problem, feas_tol, [row_names[i] for i in reduced.rows])
    reduced.integer_rows_tightened = lattice.tightened + again.tightened
    merged = merge_congruences(kept, again.congruences, reduced.problem.names)
    if again.infeasible or isinstance(merged, str):
        return _identity(problem, reduced.integer_rows_tightened,
                         again.infeasible or str(merged))
    reduced.problem = _with_lattice(reduced.problem, again.lower, again.upper, merged)
    tightened = _with_coefficients_tightened(reduced.problem, feas_tol)
    if tightened is not None:
        reduced.problem, reduced.coefficients_tightened = tightened
    return reduced


def _with_coefficients_tightened(problem: Problem, feas_tol: float) -> tuple[Problem, int] | None:
    """Step 4 (:mod:`milp.bnb.coefficients`) over the root's propagated box: the problem
    with its rows' binary coefficients tightened and how many moved, or None if none did
    (or the root's propagation proves it infeasible: the search then says so)."""
    if problem.is_quadratic:
        return None
    # (without the implications, which are not yet in the reduced problem's columns)
    root = Propagator(dataclasses.replace(problem, implied=None), feas_tol).run(
        problem.lower, problem.upper)
    if root.infeasible or root.box is None:
        return None
    d = problem.data
    is_int = np.zeros(problem.n, dtype=bool)
    is_int[problem.int_idx] = True
    lo, hi = root.box
    # The box becomes the bounds of the columns the new rows rely on: a continuous bound
    # found by floating-point sums widened first.
    widen_lo = WIDENING * np.maximum(1.0, np.abs(np.where(np.isfinite(lo), lo, 0.0)))
    widen_hi = WIDENING * np.maximum(1.0, np.abs(np.where(np.isfinite(hi), hi, 0.0)))
    lo = np.where(is_int, lo, np.maximum(problem.lower, lo - widen_lo))
    hi = np.where(is_int, hi, np.minimum(problem.upper, hi + widen_hi))
    A, rl, ru, count, cols = tighten_coefficients(
        d.A, d.row_lower, d.row_upper, lo, hi, is_int & (lo == 0.0) & (hi == 1.0), feas_tol,
        continuous=~is_int)
    if count == 0:
        return None
    bounds = []
    for own, box, pick in ((problem.lower, lo, np.maximum), (problem.upper, hi, np.minimum),
                           (problem.model_lower, lo, np.maximum),
                           (problem.model_upper, hi, np.minimum)):
        new = own.astype(float).copy()
        new[cols] = pick(own[cols], box[cols])
        bounds.append(new)
    data = dataclasses.replace(d, A=A, row_lower=rl, row_upper=ru, col_lower=bounds[0].copy(),
                               col_upper=bounds[1].copy())
    return dataclasses.replace(problem, data=data, lower=bounds[0], upper=bounds[1],
                               model_lower=bounds[2], model_upper=bounds[3]), count


def _with_lattice(
    problem: Problem, lower: np.ndarray, upper: np.ndarray, congruences: Congruences | None
) -> Problem:
    """``problem`` with other row sides and congruences, its integer columns' bounds rounded
    to their classes (the same rows, columns and objective)."""
    col_lower, col_upper = problem.lower.copy(), problem.upper.copy()
    if congruences is not None and len(congruences):
        congruences.round_bounds(col_lower, col_upper)
    else:
        congruences = None
    data = dataclasses.replace(problem.data, row_lower=lower, row_upper=upper,
                               col_lower=col_lower, col_upper=col_upper)
    return dataclasses.replace(problem, data=data, lower=col_lower.copy(),
                               upper=col_upper.copy(), congruences=congruences)


def _identity(problem: Problem, tightened: int, infeasible: str = "") -> Presolved:
    """A Presolved that removes nothing (row bounds rounded, or a proof of infeasibility)."""
    return Presolved(problem, np.arange(problem.n), np.arange(problem.data.m),
                     np.zeros(problem.n), 0, tightened, infeasible)


def _reduce(problem: Problem, feas_tol: float) -> Presolved | None:
    """Steps 1–3; None when they remove nothing or give up (see :func:`presolve`)."""
    if problem.is_quadratic:
        return None
    is_int = np.zeros(problem.n, dtype=bool)
    is_int[problem.int_idx] = True
    box = _propagated_and_probed(problem, feas_tol, is_int)
    if box is None:
        return None
    lo, hi, probing_fixings = box
    new_lo, new_hi, x_fixed, fixed = _fixed_columns(problem, is_int, lo, hi)
    data = problem.data
    A = data.A.tocsr()
    keep_rows = ~_redundant(A, data.row_lower, data.row_upper, new_lo, new_hi,
                            REDUNDANCY_SHARE * feas_tol)
    keep_cols = ~fixed
    if not keep_cols.any() or not keep_rows.any():
        return None
    if keep_cols.all() and keep_rows.all():
        return None
    columns = np.flatnonzero(keep_cols)
    rows = np.flatnonzero(keep_rows)
    A_rows = A[rows]
    shift = A_rows[:, np.flatnonzero(fixed)] @ x_fixed[fixed]
    reduced = LPData(
        sp.csr_matrix(A_rows[:, columns]),
        data.row_lower[rows] - shift,
        data.row_upper[rows] - shift,
        data.cost[columns].copy(),
        new_lo[columns].copy(),
        new_hi[columns].copy(),
        None,
    )
    c0 = problem.c0 + float(data.cost[fixed] @ x_fixed[fixed])
    reduced_problem = _reduced_problem(problem, reduced, c0, columns, rows, is_int, new_lo,
                                       new_hi)
    return Presolved(reduced_problem, columns, rows, x_fixed, probing_fixings)


def _propagated_and_probed(
    problem: Problem, feas_tol: float, is_int: np.ndarray
) -> tuple[np.ndarray, np.ndarray, int] | None:
    """Steps 1 and 2: the root's box propagated, then probed on its one-hot groups, and how
    many integer columns the probing fixed beyond the propagation; None when either proves
    the root infeasible (the search then proves it as before)."""
    propagator = Propagator(problem, feas_tol)
    root = propagator.run(problem.lower, problem.upper)
    if root.infeasible or root.box is None:
        return None
    lo, hi = root.box
    fixed_before = int(np.count_nonzero(is_int & (lo == hi)))
    probed = _probe_one_hot(problem, propagator, lo, hi)
    if probed is None:
        return None
    lo, hi = probed
    return lo, hi, int(np.count_nonzero(is_int & (lo == hi))) - fixed_before


def _fixed_columns(
    problem: Problem, is_int: np.ndarray, lo: np.ndarray, hi: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Step 3's fixings over the propagated box (lo, hi): the new bounds (the box's for the
    integer columns, the model's own for the continuous ones, fixed columns at their
    value), the fixed columns' values and which columns are fixed."""
    own_lo, own_hi = problem.lower, problem.upper
    new_lo = np.where(is_int, lo, own_lo)
    new_hi = np.where(is_int, hi, own_hi)
    x_fixed = np.zeros(problem.n)
    fixed = is_int & (new_lo == new_hi)
    x_fixed[fixed] = new_lo[fixed]
    # A continuous column pinned to one of its own bounds (x <= M·δ with δ = 0, x >= 0).
    at_lower = ~is_int & np.isfinite(own_lo) & (hi <= own_lo)
    at_upper = ~is_int & np.isfinite(own_hi) & (lo >= own_hi) & ~at_lower
    x_fixed[at_lower] = own_lo[at_lower]
    x_fixed[at_upper] = own_hi[at_upper]
    fixed |= at_lower | at_upper | (own_lo == own_hi)
    x_fixed[own_lo == own_hi] = own_lo[own_lo == own_hi]
    new_lo[fixed] = new_hi[fixed] = x_fixed[fixed]
    return new_lo, new_hi, x_fixed, fixed


def _reduced_problem(
    problem: Problem, reduced: LPData, c0: float, columns: np.ndarray, rows: np.ndarray,
    is_int: np.ndarray, new_lo: np.ndarray, new_hi: np.ndarray,
) -> Problem:
    """The problem over the kept ``columns`` and ``rows`` (their data ``reduced``, the
    objective constant ``c0`` with the fixed columns' part): its integer columns, one-hot
    groups, objective integrality, bounds and structures in the new indices."""
    new_index = np.full(problem.n, -1, dtype=np.int64)
    new_index[columns] = np.arange(columns.size)
    int_idx = new_index[problem.int_idx]
    int_idx = int_idx[int_idx >= 0]
    red_is_int = is_int[columns]
    groups, group_of = _reduced_groups(problem, reduced, rows, red_is_int)
    cost = reduced.cost
    integral = bool(not np.any(cost[~red_is_int] != 0.0)
                    and np.all(cost[red_is_int] == np.round(cost[red_is_int])))
    return dataclasses.replace(
        problem,
        data=reduced,
        c0=c0,
        lower=reduced.col_lower.copy(),
        upper=reduced.col_upper.copy(),
        int_idx=int_idx,
        names=[problem.names[j] for j in columns],
        groups=groups,
        group_of=group_of,
        integral_objective=integral,
        model_lower=np.where(is_int, new_lo, problem.model_lower)[columns],
        model_upper=np.where(is_int, new_hi, problem.model_upper)[columns],
        priority=None if problem.priority is None else problem.priority[columns],
        propagated_rows=None,
        model_rows=rows.size,
        structures=[_remapped(st, new_index) for st in problem.structures],
    )


def _reduced_groups(
    problem: Problem, reduced: LPData, rows: np.ndarray, red_is_int: np.ndarray
) -> tuple[list, np.ndarray]:
    """The one-hot groups of the reduced rows and each column's group (−1: none)."""
    row_names = problem.model.matrix().row_names
    return one_hot_groups(reduced.A, reduced.row_lower, reduced.row_upper, red_is_int,
                          reduced.col_lower, reduced.col_upper, [row_names[i] for i in rows])


def _probe_one_hot(
    problem: Problem, propagator: Propagator, lo: np.ndarray, hi: np.ndarray
) -> tuple[np.ndarray, np.ndarray] | None:
    """Step 2 on the box (lo, hi); None if a group has no feasible member left."""
    lo, hi = lo.copy(), hi.copy()
    for group in problem.groups:
        members = group.members[hi[group.members] > 0.5]
        if members.size < 2 or group.members.size > PROBE_GROUP_MAX:
            continue
        propagated = (lo.copy(), hi.copy())  # the box the rows were last propagated over
        hull_lo = np.full(problem.n, np.inf)
        hull_hi = np.full(problem.n, -np.inf)
        feasible_members = 0
        for j in members:
            trial_lo = lo.copy()
            trial_lo[j] = 1.0
            out = propagator.run(trial_lo, hi, start=propagated)
            if out.infeasible or out.box is None:
                hi[j] = 0.0
                continue
            feasible_members += 1
            np.minimum(hull_lo, out.box[0], out=hull_lo)
            np.maximum(hull_hi, out.box[1], out=hull_hi)
        if feasible_members == 0:
            return None  # every member infeasible: the search will prove it
        lo = np.maximum(lo, hull_lo)
        hi = np.minimum(hi, hull_hi)
        # From the box before the hull, so that the rows of every column it moved are
        # propagated again (``start`` marks the rows to revisit by what moved from it).
        again = propagator.run(lo, hi, start=propagated)
        if again.infeasible or again.box is None:
            return None
        lo, hi = again.box
    return lo, hi


def _redundant(
    A: sp.csr_matrix, row_lower: np.ndarray, row_upper: np.ndarray,
    lo: np.ndarray, hi: np.ndarray, max_slack: float,
) -> np.ndarray:
    """Rows whose least and greatest activity over the box lie within their bounds (widened
    by ``REDUNDANCY_TOL · max(1, |bound|)``, at most ``max_slack``)."""
    least = _extreme_activity(A, lo, hi, least=True)
    most = _extreme_activity(A, lo, hi, least=False)

    def slack(bound: np.ndarray) -> np.ndarray:
        relative = REDUNDANCY_TOL * np.maximum(
            1.0, np.abs(np.where(np.isfinite(bound), bound, 0.0)))
        return np.minimum(relative, max_slack)

    with np.errstate(invalid="ignore"):
        return (most <= row_upper + slack(row_upper)) & (least >= row_lower - slack(row_lower))


def _extreme_activity(
    A: sp.csr_matrix, lo: np.ndarray, hi: np.ndarray, *, least: bool
) -> np.ndarray:
    """Each row's least (or greatest) ``A_i x`` over the box; ±inf where unbounded."""
    A = sp.csr_matrix(A)
    col = A.indices
    pos = A.data > 0
    at = np.where(pos == least, lo[col], hi[col])
    with np.errstate(invalid="ignore"):
        terms = A.data * at
    infinite = np.isinf(terms)
    rows = np.repeat(np.arange(A.shape[0]), np.diff(A.indptr))
    total = np.bincount(rows, np.where(infinite, 0.0, terms), A.shape[0])
    unbounded = np.bincount(rows, infinite, A.shape[0]) > 0
    total[unbounded] = -np.inf if least else np.inf
    return total


def _remapped(structure: dict, new_index: np.ndarray) -> dict:
    """A structure's column indices in the reduced problem (−1: removed)."""
    out = dict(structure)
    for key in ("x", "y"):
        if key in out:
            out[key] = int(new_index[int(out[key])])
    if "deltas" in out:
        out["deltas"] = [int(new_index[int(j)]) for j in out["deltas"]]
    return out
