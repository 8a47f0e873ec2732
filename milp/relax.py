"""Relaxations for the branch-and-bound: LP backends and a safe QP bound.

A node of the search is a box ``lower <= x <= upper`` inside the model's
polytope ``row_lower <= A x <= row_upper``. Everything here answers one
question about such a box: what is the best objective over it, ignoring
integrality, and (for pruning) what is a *valid* lower bound on it.

Layers
------
:class:`LPData`
    The arrays of a minimisation, built once per model and shared.
:class:`LPBackend` (protocol)
    ``solve(lower, upper, cost=None, warm=None, time_limit=None) -> LPResult``.
    Two implementations: :class:`LinprogBackend` (``scipy.optimize.linprog``
    with ``method="highs"``, a fresh solve each call) and :class:`HighsBackend`
    (one persistent ``highspy.Highs`` object: only the changed column bounds
    are sent, and the dual simplex restarts from the parent's basis).
    :func:`make_lp_backend` picks one by name.
:class:`LPRelaxation` and :class:`QPRelaxation`
    What the search calls: ``solve(lower, upper, warm=None, time_limit=None)
    -> Relaxed`` with a point, a valid bound and a status.

Why the QP bound is safe
------------------------
OSQP is an ADMM method: its point x̂ is approximate, and its objective is not
a certificate (it may lie above the true minimum, or x̂ may be slightly
infeasible). We never prune on it. For a convex f(x) = xᵀQx + cᵀx the
tangent plane at *any* point is a global under-estimator::

    f(x) >= f(x̂) + ∇f(x̂)ᵀ(x − x̂)      for every x,

so ``LB = f(x̂) + min_{x in node} ∇f(x̂)ᵀ(x − x̂) = −x̂ᵀQx̂ + min_{x in node}
(2Qx̂ + c)ᵀx`` is a valid lower bound on the node's QP optimum, whatever the
quality of x̂. The minimum is one LP over the node's polytope solved by HiGHS,
so the bound is exact up to the LP's feasibility tolerance (1e-7), as every
LP bound of the search is. The closer x̂ is to the optimum, the tighter the
bound (the gap is first order in ‖x̂ − x*‖). The same LP settles feasibility:
a node is infeasible only if HiGHS says so, never on OSQP's word alone.
Convexity is checked once (:func:`check_psd`). The bound is ``−inf`` when the
linearised LP is unbounded (a node with a free direction); the search then
branches without pruning that node.
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import os
import sys
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, ClassVar, Protocol

import numpy as np
import scipy.sparse as sp
from scipy.optimize import linprog

from .errors import ModelError, SolverError


@dataclass
class LPData:
    """A minimisation ``min cost·x`` s.t. ``row_lower <= A x <= row_upper``, column bounds.

    Built once per model; backends keep whatever derived arrays they need.
    ``Q`` (the quadratic part ``xᵀQx``, no factor ½) is only read by
    :class:`QPRelaxation`.
    """

    A: sp.csr_matrix
    row_lower: np.ndarray
    row_upper: np.ndarray
    cost: np.ndarray
    col_lower: np.ndarray
    col_upper: np.ndarray
    Q: sp.csr_matrix | None = None

    @property
    def n(self) -> int:
        """Number of columns."""
        return int(self.cost.size)

    @property
    def m(self) -> int:
        """Number of rows."""
        return int(self.A.shape[0])

    def with_cost(self, cost: np.ndarray, Q: sp.csr_matrix | None = None) -> LPData:
        """The same polytope with another objective."""
        return LPData(
            self.A,
            self.row_lower,
            self.row_upper,
            np.asarray(cost, dtype=float),
            self.col_lower,
            self.col_upper,
            Q,
        )


@dataclass
class LPResult:
    """One LP solve.

    Attributes
    ----------
    status : str
        ``optimal``, ``infeasible``, ``unbounded``, ``time_limit`` or ``error``.
    x : numpy.ndarray or None
        The primal point (``optimal`` only).
    objective : float
        ``cost·x`` (``nan`` unless optimal).
    reduced_costs : numpy.ndarray or None
        The reduced costs ``d = c − Aᵀy`` (≥ 0 at a lower bound, ≤ 0 at an upper
        bound, for a minimisation), if the backend gives them.
    warm : object
        An opaque token (a basis) that the same backend accepts back as ``warm``
        to restart a child node from this solution; None if it cannot.
    iterations : int
        Simplex iterations, if known (0 otherwise).
    message : str
        The backend's own words, for an ``error``.
    """

    status: str
    x: np.ndarray | None = None
    objective: float = math.nan
    reduced_costs: np.ndarray | None = None
    warm: Any = None
    iterations: int = 0
    message: str = ""
    ray: np.ndarray | None = None
    """For ``infeasible``: the backend's Farkas multipliers over the rows (``y_i > 0`` on a
    row's lower side, ``< 0`` on its upper side), if it gives them; see
    :func:`proves_infeasible`."""


class LPBackend(Protocol):
    """What the search needs from an LP solver; built once per model from :class:`LPData`."""

    name: str
    data: LPData
    """The LP: the data it was built from, with every row added since."""

    def solve(
        self,
        lower: np.ndarray,
        upper: np.ndarray,
        *,
        cost: np.ndarray | None = None,
        warm: Any = None,
        time_limit: float | None = None,
        presolve: bool = True,
        strict: bool = False,
    ) -> LPResult:
        """Solve the LP over the box ``lower <= x <= upper`` (and the rows).

        ``cost`` replaces the objective for this call only (None: the data's own).
        ``warm`` is a token from an earlier :class:`LPResult` of the same backend.
        ``presolve=False`` asks for a solve without HiGHS's presolve, whose
        "infeasible" verdict is not always right for an unbounded LP (HiGHS 1.16
        via scipy 1.17 calls some unbounded LPs infeasible); the search re-checks
        an infeasible root this way. ``strict=True`` solves cold, without presolve,
        to the primal feasibility tolerance :data:`STRICT_PRIMAL_TOLERANCE`: HiGHS
        measures its default 1e-7 on the *scaled* rows, and a row with a coefficient
        of 6·10⁴ can then be violated by 2·10⁻⁶ unscaled, more than a model's check
        allows (used to clean up a point the search is about to accept).
        """
        ...

    def add_rows(self, rows: sp.csr_matrix, lower: np.ndarray, upper: np.ndarray) -> None:
        """Append rows ``lower <= rows·x <= upper`` (valid cuts) for every later solve.

        Earlier ``warm`` tokens stay usable: the new rows enter with their slack basic.
        """
        ...


def _appended(data: LPData, rows: sp.csr_matrix, lower: np.ndarray, upper: np.ndarray) -> LPData:
    """``data`` with the rows appended."""
    return dataclasses.replace(
        data,
        A=sp.vstack([data.A, rows], format="csr"),
        row_lower=np.concatenate([data.row_lower, lower]),
        row_upper=np.concatenate([data.row_upper, upper]),
    )


#: A Farkas proof (:func:`proves_infeasible`) must clear the float rounding of its sums by
#: this share of their magnitudes (far above the ~1e-16 of one operation, so that the sums
#: over thousands of terms cannot fake a proof).
FARKAS_ROUNDING = 1e-9
#: ... and on a column without the bound the proof needs (``(Aᵀy)_j`` is then rounding
#: noise, ~1e-17, never exactly 0), it must hold for every ``|x_j|`` up to this.
FARKAS_RADIUS = 1e12


def proves_infeasible(
    data: LPData, lower: np.ndarray, upper: np.ndarray, ray: np.ndarray | None
) -> bool:
    """Whether the row multipliers ``ray`` prove that no x in the box meets the rows.

    For any multipliers y, every point with ``row_lower <= A x <= row_upper`` has
    ``yᵀ(A x) >= Σ_{y_i>0} y_i·row_lower_i + Σ_{y_i<0} y_i·row_upper_i`` (the rows' side),
    and every x in the box ``(Aᵀy)·x <= Σ_j max((Aᵀy)_j·lower_j, (Aᵀy)_j·upper_j)`` (the
    box's side). When the box's side stays below the rows' side by more than the rounding
    of the sums (:data:`FARKAS_ROUNDING` of their magnitudes), the LP has no point: exactly,
    not only within a tolerance. A column whose needed bound is infinite is left out of the
    box's side if half the margin covers ``|(Aᵀy)_j|·|x_j|`` for every ``|x_j|`` up to
    :data:`FARKAS_RADIUS`: the proof then holds for every point short of that.

    An LP solver's "infeasible" is a claim of its own arithmetic (a warm-started dual
    simplex on a badly scaled model can make it wrongly); this checks its proof in a few
    array operations. Both signs of ``ray`` are tried, and a multiplier that points at an
    infinite row side (noise, 1e-15 in HiGHS's rays) is set to 0, which leaves a valid y.
    """
    if ray is None or ray.size != data.m or not np.all(np.isfinite(ray)):
        return False
    A = sp.csr_matrix(data.A)
    abs_A = sp.csr_matrix((np.abs(A.data), A.indices, A.indptr), shape=A.shape)
    for y in (ray, -ray):
        y = np.where(((y > 0) & ~np.isfinite(data.row_lower))
                     | ((y < 0) & ~np.isfinite(data.row_upper)), 0.0, y)
        if not np.any(y):
            continue
        side = np.where(y > 0, data.row_lower, data.row_upper)
        terms_rows = np.where(y != 0, y * np.where(y != 0, side, 0.0), 0.0)
        z = A.T @ y
        at = np.where(z > 0, upper, lower)
        bounded = np.isfinite(at)
        at = np.where(bounded & (z != 0), at, 0.0)
        terms_box = z * at
        magnitude = float(np.abs(terms_rows).sum() + (abs_A.T @ np.abs(y)) @ np.abs(at))
        margin = float(terms_rows.sum() - terms_box.sum()) - FARKAS_ROUNDING * magnitude
        if not margin > 0:
            continue
        open_z = float(np.abs(z[~bounded]).sum())
        if open_z * FARKAS_RADIUS <= 0.5 * margin:
            return True
    return False


def least_violation(
    data: LPData, lower: np.ndarray, upper: np.ndarray, *, time_limit: float | None = None
) -> tuple[float, np.ndarray | None]:
    """Phase one: the least total row violation ``Σ_i dist(A_i x, [row_lower_i,
    row_upper_i])`` over the box, and the row multipliers of that LP's optimum (a Farkas
    ray for :func:`proves_infeasible` when the violation is positive: ``|y_i| <= 1``, and
    its margin is the violation).

    Always feasible and bounded, solved cold by ``scipy.optimize.linprog`` on its own:
    the referee when a backend's "infeasible" comes without a proof that holds. Returns
    ``(nan, None)`` when it fails (or runs out of time), ``(0.0, None)`` for an empty row
    set, and ``(inf, None)`` when the box itself is empty.
    """
    m, n = data.m, data.n
    if np.any(lower > upper):
        return math.inf, None
    if m == 0:
        return 0.0, None
    A = sp.csr_matrix(data.A)
    eye = sp.identity(m, format="csr")
    elastic = sp.hstack([A, eye, -eye], format="csr")  # A x + p − q, p, q >= 0
    eq = data.row_lower == data.row_upper
    up = ~eq & np.isfinite(data.row_upper)
    lo = ~eq & np.isfinite(data.row_lower)
    blocks = [elastic[up], -elastic[lo]]
    A_ub = sp.vstack(blocks, format="csr") if (up.any() or lo.any()) else None
    b_ub = np.concatenate([data.row_upper[up], -data.row_lower[lo]])
    cost = np.concatenate([np.zeros(n), np.ones(2 * m)])
    bounds = np.column_stack((np.concatenate([lower, np.zeros(2 * m)]),
                              np.concatenate([upper, np.full(2 * m, np.inf)])))
    options: dict[str, Any] = {"presolve": False}
    if time_limit is not None:
        options["time_limit"] = max(float(time_limit), 1e-3)
    res = linprog(cost, A_ub=A_ub, b_ub=b_ub if A_ub is not None else None,
                  A_eq=elastic[eq] if eq.any() else None,
                  b_eq=data.row_lower[eq] if eq.any() else None,
                  bounds=bounds, method="highs", options=options)
    if res.status != 0:
        return math.nan, None
    y = np.zeros(m)
    if A_ub is not None:
        mu = np.asarray(res.ineqlin.marginals, dtype=float)
        k = int(np.count_nonzero(up))
        y[up] += mu[:k]  # a row's upper side: y <= 0
        y[lo] -= mu[k:]  # its lower side: y >= 0
    if eq.any():
        y[eq] += np.asarray(res.eqlin.marginals, dtype=float)
    return max(float(res.fun), 0.0), y


def _refereed(data: LPData, lower: np.ndarray, upper: np.ndarray, violation: float,
              y: np.ndarray | None) -> bool:
    """Whether phase one's answer (:func:`least_violation`) proves the box empty."""
    return violation == math.inf or (violation > 0 and proves_infeasible(data, lower, upper, y))


def infeasibility_proven(data: LPData, lower: np.ndarray, upper: np.ndarray,
                         ray: np.ndarray | None, *, time_limit: float | None = None) -> bool:
    """Whether an LP solver's "infeasible" over the box is proven: by its ray, else by
    phase one (:func:`least_violation`)."""
    if proves_infeasible(data, lower, upper, ray):
        return True
    violation, y = least_violation(data, lower, upper, time_limit=time_limit)
    return _refereed(data, lower, upper, violation, y)


# ----------------------------------------------------------------------------
# scipy.optimize.linprog
# ----------------------------------------------------------------------------


class LinprogBackend:
    """``scipy.optimize.linprog(method="highs")``: a fresh, cold solve at every call.

    The row forms linprog wants (``A_ub``, ``A_eq``) are split once here, not
    per node. ``warm`` is accepted and ignored.
    """

    name = "linprog"

    def __init__(self, data: LPData):
        self._split(data)

    def add_rows(self, rows: sp.csr_matrix, lower: np.ndarray, upper: np.ndarray) -> None:
        """Append rows (see :meth:`LPBackend.add_rows`)."""
        self._split(_appended(self.data, rows, lower, upper))

    def _split(self, data: LPData) -> None:
        self.data = data
        A = data.A
        eq = data.row_lower == data.row_upper
        up = ~eq & np.isfinite(data.row_upper)
        lo = ~eq & np.isfinite(data.row_lower)
        ub_blocks = [A[up], -A[lo]]
        self._A_ub = sp.vstack(ub_blocks, format="csr") if (up.any() or lo.any()) else None
        self._b_ub = np.concatenate([data.row_upper[up], -data.row_lower[lo]])
        self._A_eq = A[eq] if eq.any() else None
        self._b_eq = data.row_lower[eq]

    def solve(
        self,
        lower: np.ndarray,
        upper: np.ndarray,
        *,
        cost: np.ndarray | None = None,
        warm: Any = None,
        time_limit: float | None = None,
        presolve: bool = True,
        strict: bool = False,
    ) -> LPResult:
        c = self.data.cost if cost is None else cost
        options: dict[str, Any] = {} if presolve and not strict else {"presolve": False}
        if strict:
            options["primal_feasibility_tolerance"] = STRICT_PRIMAL_TOLERANCE
        if time_limit is not None:
            options["time_limit"] = max(float(time_limit), 1e-3)
        res = linprog(
            c,
            A_ub=self._A_ub,
            b_ub=self._b_ub if self._A_ub is not None else None,
            A_eq=self._A_eq,
            b_eq=self._b_eq if self._A_eq is not None else None,
            bounds=np.column_stack((lower, upper)),
            method="highs",
            options=options,
        )
        iters = int(getattr(res, "nit", 0) or 0)
        if res.status == 0:
            rc = None
            if getattr(res, "lower", None) is not None and res.lower.marginals is not None:
                rc = np.asarray(res.lower.marginals) + np.asarray(res.upper.marginals)
            return LPResult("optimal", np.asarray(res.x), float(res.fun), rc, None, iters)
        if res.status == 2:
            return LPResult("infeasible", iterations=iters, message=res.message)
        if res.status == 3:
            return LPResult("unbounded", iterations=iters, message=res.message)
        if res.status == 1 and time_limit is not None:
            return LPResult("time_limit", iterations=iters, message=res.message)
        return LPResult("error", iterations=iters, message=str(res.message))


# ----------------------------------------------------------------------------
# highspy: a persistent HiGHS object, warm-started
# ----------------------------------------------------------------------------

#: HiGHS's ``simplex_strategy`` values: dual (its default here) and primal.
DUAL_SIMPLEX, PRIMAL_SIMPLEX = 1, 4


@contextlib.contextmanager
def _stdout_silenced() -> Any:
    """Silence file descriptor 1 while HiGHS prints its once-per-process banner.

    ``highspy.Highs()`` writes a copyright banner to the C-level stdout before
    any option can be set; a ``--json`` consumer must not see it.
    """
    with contextlib.suppress(AttributeError, OSError, ValueError):
        sys.stdout.flush()
    fd = 1  # the C library's stdout, whatever sys.stdout is now
    try:
        saved = os.dup(fd)
    except OSError:
        yield
        return
    try:
        with open(os.devnull, "w") as devnull:
            os.dup2(devnull.fileno(), fd)
            yield
    finally:
        os.dup2(saved, fd)
        os.close(saved)


#: The highspy backend's dual feasibility tolerance (see HighsBackend.__init__).
DUAL_FEASIBILITY_TOLERANCE = 1e-9
#: HiGHS's dual simplex pricing for the node LPs: 1 = Devex (HiGHS's default chooses dual
#: steepest edge). A node restores its parent's basis and needs a few pivots; with steepest
#: edge HiGHS first recomputes the edge weights of the restored basis, which costs more than
#: those pivots (MIPLIB modglob: ~400 against ~250 µs per node LP). See benchmarks/README.md
#: for what it did to the trees.
DUAL_EDGE_WEIGHT_STRATEGY = 1
#: HiGHS's primal feasibility tolerance, and the one of a ``strict`` solve (LPBackend.solve).
DEFAULT_PRIMAL_TOLERANCE = 1e-7
STRICT_PRIMAL_TOLERANCE = 1e-10
#: A warm basis is dropped for a cold, presolved solve when the node fixes more of its basic
#: columns than this share of columns + rows (the paper's flight-time models: 25 % faster).
COLD_START_SHARE = 0.02
#: ... and also when it fixes at least COLD_START_STALE_MIN of them while at least
#: COLD_START_FIXED_SHARE of all columns are fixed: HiGHS's presolve then removes so much
#: of the LP that a cold solve costs less than the warm pivots (see HighsBackend.solve).
COLD_START_STALE_MIN = 8
COLD_START_FIXED_SHARE = 0.25


class HighsBackend:
    """One persistent ``highspy.Highs`` object per model, warm-started.

    Each call sends only the column bounds that differ from the object's
    current ones, restores the basis given as ``warm`` (the parent node's) if
    it is not the one the object already holds, and re-runs the simplex
    (dual simplex after bound changes), so a child node typically costs a
    handful of pivots instead of a solve from scratch. When the node fixes many of the
    warm basis's basic columns (more than :data:`COLD_START_SHARE` of columns + rows) it
    is solved cold instead, through HiGHS's presolve. ``highspy`` is
    imported lazily: it is a dev dependency.
    """

    name = "highspy"

    def __init__(self, data: LPData):
        try:
            import highspy
        except ImportError as exc:  # pragma: no cover - depends on the environment
            raise SolverError(
                "backend 'highspy' needs the highspy package (pip install highspy)"
            ) from exc
        self._hs = highspy
        self.data = data
        with _stdout_silenced():
            h = highspy.Highs()
        h.setOptionValue("output_flag", False)
        # With big-M rows (coefficients to 10⁶) HiGHS's default 1e-7 let a warm-started dual
        # simplex stop 0.16 % above the LP optimum (a paper model, flight time), which
        # would be an invalid node bound; 1e-9 costs no measurable time there.
        h.setOptionValue("dual_feasibility_tolerance", DUAL_FEASIBILITY_TOLERANCE)
        h.setOptionValue("simplex_dual_edge_weight_strategy", DUAL_EDGE_WEIGHT_STRATEGY)
        lp = highspy.HighsLp()
        lp.num_col_ = data.n
        lp.num_row_ = data.m
        lp.col_cost_ = np.asarray(data.cost, dtype=float)
        lp.col_lower_ = np.asarray(data.col_lower, dtype=float)
        lp.col_upper_ = np.asarray(data.col_upper, dtype=float)
        lp.row_lower_ = np.asarray(data.row_lower, dtype=float)
        lp.row_upper_ = np.asarray(data.row_upper, dtype=float)
        csc = data.A.tocsc()
        csc.sort_indices()
        lp.a_matrix_.format_ = highspy.MatrixFormat.kColwise
        lp.a_matrix_.start_ = csc.indptr.astype(np.int32)
        lp.a_matrix_.index_ = csc.indices.astype(np.int32)
        lp.a_matrix_.value_ = csc.data.astype(float)
        status = h.passModel(lp)
        if status == highspy.HighsStatus.kError:
            raise SolverError("highspy refused the model (passModel returned an error)")
        self._h = h
        self._lower = np.array(data.col_lower, dtype=float)
        self._upper = np.array(data.col_upper, dtype=float)
        self._cost = np.array(data.cost, dtype=float)
        self._cost_is_data = True  # the object's costs are data.cost
        self._current_warm: Any = None
        self._time_limit_set = math.inf
        ms = highspy.HighsModelStatus
        self._status_map = {
            ms.kOptimal: "optimal",
            ms.kInfeasible: "infeasible",
            ms.kUnbounded: "unbounded",
            ms.kTimeLimit: "time_limit",
        }
        self._unb_or_inf = ms.kUnboundedOrInfeasible
        # Our Tableau status for each HiGHS basis status code (see tableau).
        self._tableau_status = _tableau_status_lookup(highspy)

    def solve(
        self,
        lower: np.ndarray,
        upper: np.ndarray,
        *,
        cost: np.ndarray | None = None,
        warm: Any = None,
        time_limit: float | None = None,
        presolve: bool = True,
        strict: bool = False,
    ) -> LPResult:
        """Solve the LP over the box (see :meth:`LPBackend.solve`), warm from ``warm`` when
        the box leaves it worth keeping."""
        cold = not presolve or strict
        self._set_cold_options(cold, strict)
        warm = None if cold else self._unless_stale(warm, lower, upper)
        self._send_bounds(lower, upper)
        want_cost = self._send_cost(cost)
        if warm is not None and warm is not self._current_warm:
            self._h.setBasis(self._fitted(warm))
        self._send_time_limit(time_limit)
        self._h.run()
        self._unset_cold_options(cold, strict)
        status, ms, iters = self._decided_status()
        if status != "optimal":
            self._current_warm = None
            if status is None:
                return LPResult("error", iterations=iters,
                                message=self._h.modelStatusToString(ms))
            return LPResult(status, iterations=iters,
                            ray=self._dual_ray() if status == "infeasible" else None)
        return self._optimum(want_cost, iters)

    def _set_cold_options(self, cold: bool, strict: bool) -> None:
        """Before a ``cold`` solve: no basis and no presolve; for a ``strict`` one, the
        strict primal tolerance too."""
        if cold:
            self._h.clearSolver()
            self._h.setOptionValue("presolve", "off")
        if strict:
            self._h.setOptionValue("primal_feasibility_tolerance", STRICT_PRIMAL_TOLERANCE)

    def _unset_cold_options(self, cold: bool, strict: bool) -> None:
        """After the run: the options :meth:`_set_cold_options` changed set back."""
        if cold:
            self._h.setOptionValue("presolve", "choose")
        if strict:
            self._h.setOptionValue("primal_feasibility_tolerance", DEFAULT_PRIMAL_TOLERANCE)

    def _unless_stale(self, warm: Any, lower: np.ndarray, upper: np.ndarray) -> Any:
        """``warm``, or None (and the object's basis cleared) when the box fixes so many of
        its basic columns that a cold, presolved solve is cheaper (:data:`COLD_START_SHARE`,
        :data:`COLD_START_STALE_MIN`, :data:`COLD_START_FIXED_SHARE`)."""
        if warm is None or warm is self._current_warm:
            return warm
        # Each basic column that this box fixes costs the dual simplex about one pivot
        # from the warm basis; a node that fixes many (a component chosen, hundreds of
        # region booleans with it) is solved faster cold, by HiGHS's presolve, which
        # removes the fixed columns first.
        fixed = lower == upper
        stale = int(np.count_nonzero(fixed[warm.basic_columns(self._hs)]))
        if stale > COLD_START_SHARE * (self.data.n + self.data.m) or (
            stale >= COLD_START_STALE_MIN
            and np.count_nonzero(fixed) >= COLD_START_FIXED_SHARE * self.data.n
        ):
            self._h.clearSolver()
            self._current_warm = None
            return None
        return warm

    def _send_bounds(self, lower: np.ndarray, upper: np.ndarray) -> None:
        """Send HiGHS the bounds of the columns whose bounds changed, and remember them."""
        changed = np.flatnonzero((lower != self._lower) | (upper != self._upper))
        if changed.size:
            self._h.changeColsBounds(
                int(changed.size), changed.astype(np.int32), lower[changed], upper[changed]
            )
            self._lower[changed] = lower[changed]
            self._upper[changed] = upper[changed]

    def _send_cost(self, cost: np.ndarray | None) -> np.ndarray:
        """Send the costs of this solve (``cost``, else the data's) where they differ from
        the object's; return them."""
        want_cost = self.data.cost if cost is None else cost
        if cost is not None or not self._cost_is_data:  # else the object has the model's
            dc = np.flatnonzero(want_cost != self._cost)
            if dc.size:
                self._h.changeColsCost(int(dc.size), dc.astype(np.int32), want_cost[dc])
                self._cost[dc] = want_cost[dc]
            self._cost_is_data = cost is None
        return want_cost

    def _send_time_limit(self, time_limit: float | None) -> None:
        """Set HiGHS's time limit for this run, if it changed."""
        # HiGHS's time_limit counts the object's whole run time, not this call's.
        h = self._h
        tl = math.inf if time_limit is None else h.getRunTime() + max(float(time_limit), 1e-3)
        if tl != self._time_limit_set:
            h.setOptionValue("time_limit", tl)
            self._time_limit_set = tl

    def _decided_status(self) -> tuple[str | None, Any, int]:
        """After the run: our status (None if HiGHS could not decide), HiGHS's model status
        and the simplex iterations, cold re-solves included.

        "Infeasible or unbounded" is decided by a cold primal solve; a status we have no
        name for by a cold solve, then a cold primal solve without presolve.
        """
        ms = self._h.getModelStatus()
        iters = int(self._h.getInfo().simplex_iteration_count)
        if ms == self._unb_or_inf:
            # Dual simplex may stop at "infeasible or unbounded"; decide with a
            # cold primal solve of the same LP, as scipy's wrapper would.
            ms, more = self._cold_solve(PRIMAL_SIMPLEX, "off")
            iters += more
        status = self._status_map.get(ms)
        if status is None:
            # HiGHS gave up ("Unknown", a solve that lost feasibility in its tolerances): a
            # warm start from a far basis can end there on a badly scaled LP that a cold
            # solve, then a cold primal simplex without presolve, still solves.
            for strategy, pre in ((DUAL_SIMPLEX, "choose"), (PRIMAL_SIMPLEX, "off")):
                ms, more = self._cold_solve(strategy, pre)
                iters += more
                status = self._status_map.get(ms)
                if status is not None:
                    break
        return status, ms, iters

    def _optimum(self, want_cost: np.ndarray, iters: int) -> LPResult:
        """The optimal solve's result, with a warm token of its basis (held as current)."""
        h = self._h
        sol = h.getSolution()
        x = np.asarray(sol.col_value, dtype=float)
        ok, basic = h.getBasicVariables()
        token = _HighsWarm(h.getBasis(), self.data.m,
                           basic[basic >= 0] if ok == self._hs.HighsStatus.kOk else None)
        self._current_warm = token
        return LPResult(
            "optimal",
            x,
            float(want_cost @ x),
            np.asarray(sol.col_dual, dtype=float),
            token,
            iters,
        )

    def _cold_solve(self, strategy: int, presolve: str) -> tuple[Any, int]:
        """Solve the current LP again from no basis with HiGHS's ``simplex_strategy`` and
        ``presolve`` (the defaults set back after): its model status and iterations."""
        h = self._h
        h.clearSolver()
        h.setOptionValue("presolve", presolve)
        h.setOptionValue("simplex_strategy", strategy)
        h.run()
        h.setOptionValue("simplex_strategy", DUAL_SIMPLEX)
        h.setOptionValue("presolve", "choose")
        return h.getModelStatus(), int(h.getInfo().simplex_iteration_count)

    def _dual_ray(self) -> np.ndarray | None:
        """HiGHS's dual ray of the infeasible LP it holds (None if it has none)."""
        status, has_ray, ray = self._h.getDualRay()
        if status != self._hs.HighsStatus.kOk or not has_ray:
            return None
        ray = np.asarray(ray, dtype=float)
        return ray if ray.size == self.data.m else None

    def tableau(self) -> Tableau | None:
        """The simplex tableau of the basis the object holds (after an optimal solve).

        None when HiGHS has no factored basis to give (its status is not ``kOk``).
        Used by the root's Gomory cuts (:mod:`milp.bnb.gomory`).
        """
        hs, h = self._hs, self._h
        status, basic = h.getBasicVariables()
        if status != hs.HighsStatus.kOk:
            return None
        basis = h.getBasis()
        # HiGHS's statuses as their integer codes (comparing the enum objects one by one
        # cost three times as much), then ours by a lookup over the codes.
        codes = np.concatenate([np.fromiter(map(int, basis.col_status), np.int64),
                                np.fromiter(map(int, basis.row_status), np.int64)])
        return Tableau(np.asarray(basic, dtype=np.int64), self._tableau_status[codes],
                       self._tableau_row)

    def _tableau_row(self, position: int) -> np.ndarray | None:
        """Row ``position`` of the tableau over columns and row activities (see Tableau)."""
        ok = self._hs.HighsStatus.kOk
        s1, over_columns = self._h.getReducedRow(int(position))
        s2, inverse_row = self._h.getBasisInverseRow(int(position))
        if s1 != ok or s2 != ok:
            return None
        # HiGHS's rows read A x − r = 0 for the row activities r, so B⁻¹[A −I]:
        return np.concatenate([np.asarray(over_columns, float), -np.asarray(inverse_row, float)])

    def add_rows(self, rows: sp.csr_matrix, lower: np.ndarray, upper: np.ndarray) -> None:
        """Append rows (see :meth:`LPBackend.add_rows`); the held basis stays valid (HiGHS
        makes the new rows' slacks basic)."""
        rows = sp.csr_matrix(rows)
        rows.sort_indices()
        self._h.addRows(
            rows.shape[0], np.asarray(lower, dtype=float), np.asarray(upper, dtype=float),
            rows.nnz, rows.indptr[:-1].astype(np.int32), rows.indices.astype(np.int32),
            rows.data.astype(float),
        )
        self.data = _appended(self.data, rows, lower, upper)

    def truncate_rows(self, rows: int, warm: Any = None) -> None:
        """Delete every row after the first ``rows`` (cuts that did not pay), and hold the
        basis of ``warm`` (a token made when the LP had exactly those rows) if given."""
        extra = self.data.m - rows
        if extra <= 0:
            return
        self._h.deleteRows(extra, np.arange(rows, self.data.m, dtype=np.int32))
        d = self.data
        self.data = dataclasses.replace(
            d, A=d.A[:rows], row_lower=d.row_lower[:rows], row_upper=d.row_upper[:rows]
        )
        self._current_warm = None
        if warm is not None and warm.rows == rows:
            self._h.setBasis(warm.basis)
            self._current_warm = warm

    def _fitted(self, warm: _HighsWarm) -> Any:
        """The token's basis; one saved before rows were added gets the new rows' slacks
        basic (made once per token: it goes through Python lists of every status)."""
        missing = self.data.m - warm.rows
        if missing <= 0:
            return warm.basis
        if warm.padded is None or warm.padded[0] != self.data.m:
            fitted = self._hs.HighsBasis()
            fitted.col_status = warm.basis.col_status
            fitted.row_status = (warm.basis.row_status
                                 + [self._hs.HighsBasisStatus.kBasic] * missing)
            fitted.valid = True
            warm.padded = (self.data.m, fitted)
        return warm.padded[1]


@dataclass
class Tableau:
    """A simplex basis and its tableau rows, over the n columns and m row activities.

    Variable ``j < n`` is column ``j``; variable ``n + i`` is the activity ``r_i = A_i x``
    of row ``i`` (bounded by the row's bounds). ``row(p)`` is the tableau row of basis
    position ``p``: a vector α over the n + m variables with ``α·(x, r) = 0`` for every
    point with ``r = A x``; it is 0 at the other basic variables and, at its own, 1 for a
    column (−1 for a row activity: HiGHS's logical variable of row i is −r_i).

    Attributes
    ----------
    basic : numpy.ndarray
        Per basis position, the basic variable: ``j >= 0`` a column, ``−1 − i`` row i.
    status : numpy.ndarray
        Per variable (n + m), one of AT_LOWER, AT_UPPER, BASIC, OTHER (free, or
        nonbasic between its bounds).
    row : callable
        ``row(position) -> numpy.ndarray or None`` (None if the backend cannot give it).
    """

    AT_LOWER: ClassVar[int] = 0
    AT_UPPER: ClassVar[int] = 1
    BASIC: ClassVar[int] = 2
    OTHER: ClassVar[int] = 3

    basic: np.ndarray
    status: np.ndarray
    row: Callable[[int], np.ndarray | None]


def _tableau_status_lookup(highspy: Any) -> np.ndarray:
    """Our :class:`Tableau` status for each HiGHS basis status code (an array indexed by it)."""
    status = highspy.HighsBasisStatus
    lookup = np.full(1 + max(int(v) for v in status.__members__.values()), Tableau.OTHER,
                     dtype=np.int8)
    lookup[int(status.kLower)] = Tableau.AT_LOWER
    lookup[int(status.kUpper)] = Tableau.AT_UPPER
    lookup[int(status.kBasic)] = Tableau.BASIC
    return lookup


class _HighsWarm:
    """The highspy backend's warm token: a basis, the number of rows it was made for, and
    which columns it holds basic.

    The basic columns are read when the token is made, from HiGHS's list of basic variables
    (a numpy array, ~20 µs); reading them later from ``basis.col_status`` would convert the
    whole status vector to Python enums (~400 µs on a model of 400 columns), once per node
    of a best-bound search.
    """

    __slots__ = ("basis", "rows", "padded", "_basic")

    def __init__(self, basis: Any, rows: int, basic_columns: np.ndarray | None = None):
        self.basis = basis
        self.rows = rows
        self.padded: tuple[int, Any] | None = None
        self._basic = basic_columns

    def basic_columns(self, highspy: Any) -> np.ndarray:
        """The indices of the basic columns."""
        if self._basic is None:
            status = np.array(self.basis.col_status) == highspy.HighsBasisStatus.kBasic
            self._basic = np.flatnonzero(status)
        return self._basic


#: LP backends by name (the ``backend`` option of the branch-and-bound).
BACKENDS: dict[str, Callable[[LPData], LPBackend]] = {
    "linprog": LinprogBackend,
    "highspy": HighsBackend,
}


def make_lp_backend(name: str, data: LPData) -> LPBackend:
    """Build the LP backend called ``name`` (one of :data:`BACKENDS`) for ``data``.

    Rows with a coefficient of :data:`ROW_SCALE_FROM` or more reach the solver scaled by a
    power of two (:class:`RowScaledBackend`); every other row as it is.
    """
    try:
        factory = BACKENDS[name]
    except KeyError:
        raise ValueError(f"unknown LP backend {name!r}; choose one of {sorted(BACKENDS)}") from None
    scale = row_scales(data.A)
    if np.all(scale == 1.0):
        return factory(data)
    return RowScaledBackend(factory, data, scale)


#: A row whose largest coefficient magnitude reaches this is scaled by a power of two before
#: the LP solver sees it (HiGHS refuses coefficients of 1e15 and more, and resolves rows of
#: 1e12 poorly against its absolute tolerances); smaller rows, big-M rows of 1e6–1e8
#: included, are passed as they are.
ROW_SCALE_FROM = 2.0**40


def row_scales(A: sp.spmatrix) -> np.ndarray:
    """Per row, the power of two that brings its largest coefficient into [1, 2) when it is
    :data:`ROW_SCALE_FROM` or more; 1 for every other row. A power of two changes no digit:
    the scaled row holds exactly the same points."""
    A = sp.csr_matrix(A)
    m = A.shape[0]
    if m == 0 or A.nnz == 0:
        return np.ones(m)
    biggest = np.zeros(m)
    nonempty = np.diff(A.indptr) > 0
    biggest[nonempty] = np.maximum.reduceat(np.abs(A.data), A.indptr[:-1][nonempty])
    scale = np.ones(m)
    big = np.isfinite(biggest) & (biggest >= ROW_SCALE_FROM)
    scale[big] = np.ldexp(1.0, -np.frexp(biggest[big])[1] + 1)
    return scale


def _scaled(data: LPData, scale: np.ndarray) -> LPData:
    """``data`` with row i multiplied by ``scale[i]`` (sides too; inf stays inf)."""
    return dataclasses.replace(
        data, A=sp.csr_matrix(sp.diags(scale) @ data.A),
        row_lower=data.row_lower * scale, row_upper=data.row_upper * scale)


class RowScaledBackend:
    """An LP backend that sees some rows scaled by powers of two (:func:`row_scales`).

    Everything outside speaks the original rows: :attr:`data` is the unscaled LP (what a
    Farkas proof is checked against), rows added are scaled by the same rule, a ray comes
    back as multipliers of the original rows (``y_i = s_i·y'_i``), and a tableau row's
    entries over the row activities are rescaled (``r'_i = s_i·r_i``). Column values, the
    objective and reduced costs do not change under row scaling.
    """

    def __init__(self, factory: Callable[[LPData], LPBackend], data: LPData,
                 scale: np.ndarray):
        self.data = data
        self.scale = np.asarray(scale, dtype=float)
        self.inner = factory(_scaled(data, self.scale))
        self.name = self.inner.name

    def solve(self, lower: np.ndarray, upper: np.ndarray, **kw: Any) -> LPResult:
        r = self.inner.solve(lower, upper, **kw)
        if r.ray is not None and r.ray.size == self.scale.size:
            r.ray = r.ray * self.scale
        return r

    def add_rows(self, rows: sp.csr_matrix, lower: np.ndarray, upper: np.ndarray) -> None:
        s = row_scales(rows)
        self.inner.add_rows(sp.csr_matrix(sp.diags(s) @ rows), np.asarray(lower) * s,
                            np.asarray(upper) * s)
        self.data = _appended(self.data, sp.csr_matrix(rows), lower, upper)
        self.scale = np.concatenate([self.scale, s])

    def __getattr__(self, name: str) -> Any:
        # tableau and truncate_rows exist only where the inner backend has them
        # (milp.bnb.cuts asks with hasattr).
        if name in ("tableau", "truncate_rows") and hasattr(self.__dict__.get("inner"), name):
            return getattr(self, "_" + name)
        raise AttributeError(name)

    def _tableau(self) -> Tableau | None:
        t = self.inner.tableau()
        if t is None:
            return None
        n, scale = self.data.n, self.scale

        def row(position: int) -> np.ndarray | None:
            alpha = t.row(position)
            if alpha is None:
                return None
            out = alpha.copy()
            out[n:] = alpha[n:] * scale
            return out

        return Tableau(t.basic, t.status, row)

    def _truncate_rows(self, rows: int, warm: Any = None) -> None:
        self.inner.truncate_rows(rows, warm)
        d = self.data
        self.data = dataclasses.replace(d, A=d.A[:rows], row_lower=d.row_lower[:rows],
                                        row_upper=d.row_upper[:rows])
        self.scale = self.scale[:rows]


# ----------------------------------------------------------------------------
# Relaxations, as the search sees them
# ----------------------------------------------------------------------------


@dataclass
class Relaxed:
    """A node's relaxation.

    Attributes
    ----------
    status : str
        ``optimal``, ``infeasible``, ``unbounded``, ``time_limit`` or ``error``.
    x : numpy.ndarray or None
        The relaxation's point (approximate for a QP).
    bound : float
        A valid lower bound on the node's relaxation (``cost·x`` for an LP,
        the tangent-plane bound for a QP); ``nan`` unless optimal.
    value : float
        The objective at ``x`` (equal to ``bound`` for an LP).
    warm : object
        Token to pass to the node's children.
    lp_solves : int
        LPs/QPs this call used.
    message : str
        The backend's words, for an ``error``.
    reduced_costs : numpy.ndarray or None
        The LP's reduced costs (LP relaxations only), for reduced-cost fixing.
    proven : bool
        For ``infeasible``: whether a Farkas proof was checked (:func:`proves_infeasible`);
        False when two solves said so but neither gave a proof that holds (a backend
        without rays, ``linprog``, never gives one).
    """

    status: str
    x: np.ndarray | None = None
    bound: float = math.nan
    value: float = math.nan
    warm: Any = None
    lp_solves: int = 1
    message: str = ""
    reduced_costs: np.ndarray | None = None
    proven: bool = True


#: At most this many rounds of cut separation (and LP re-solves) at one node.
SEPARATION_ROUNDS = 5


class Separator(Protocol):
    """Finds valid rows that cut off an LP point (see :class:`milp.bnb.cuts.SecantCuts`)."""

    def separate(
        self, x: np.ndarray
    ) -> tuple[sp.csr_matrix, np.ndarray, np.ndarray] | None:
        """Rows ``lower <= rows·x <= upper`` violated at ``x``, or None."""
        ...

    def outcome(self, improved: bool) -> None:
        """Told after the re-solve whether the rows raised the LP bound."""
        ...

    def pre_separate(
        self, lower: np.ndarray, upper: np.ndarray
    ) -> tuple[sp.csr_matrix, np.ndarray, np.ndarray] | None:
        """Rows to add before solving over this (propagated) box, or None."""
        ...


class LPRelaxation:
    """The LP relaxation of a node: one backend call, or a few with a separator.

    With a ``separator``, each optimal LP point is offered to it; the rows it
    returns (valid for the whole problem) are appended to the backend for good
    and the LP is solved again, up to :data:`SEPARATION_ROUNDS` times.
    """

    def __init__(self, backend: LPBackend, separator: Separator | None = None):
        self.backend = backend
        self.separator = separator
        self.cuts_added = 0
        # "infeasible" verdicts without a proof that holds: solved again; of those, found
        # feasible after all (see _solve).
        self.infeasible_rechecks = 0
        self.infeasible_overturned = 0

    def solve(
        self,
        lower: np.ndarray,
        upper: np.ndarray,
        *,
        warm: Any = None,
        time_limit: float | None = None,
        box: tuple[np.ndarray, np.ndarray] | None = None,
    ) -> Relaxed:
        """Solve the node's LP; the bound is the LP optimum.

        ``box`` (the node's propagated bounds, continuous columns included) lets the
        separator add the rows it already knows the LP point will need before the solve.
        """
        if self.separator is not None and box is not None:
            cut = self.separator.pre_separate(*box)
            if cut is not None:
                self.backend.add_rows(*cut)
                self.cuts_added += cut[0].shape[0]
        r, solves, proven = self._solve(lower, upper, warm, time_limit)
        for _ in range(SEPARATION_ROUNDS if self.separator is not None else 0):
            if r.status != "optimal":
                break
            cut = self.separator.separate(r.x)
            if cut is None:
                break
            self.backend.add_rows(*cut)
            self.cuts_added += cut[0].shape[0]
            before = r.objective
            r, more, proven = self._solve(lower, upper, r.warm, time_limit)
            solves += more
            self.separator.outcome(r.status != "optimal" or r.objective > before + 1e-9
                                   * max(1.0, abs(before)))
        if r.status == "infeasible":
            return Relaxed("infeasible", message=r.message, lp_solves=solves, proven=proven)
        if r.status != "optimal":
            return Relaxed(r.status, message=r.message, lp_solves=solves)
        return Relaxed(
            "optimal", r.x, r.objective, r.objective, r.warm, lp_solves=solves,
            reduced_costs=r.reduced_costs,
        )

    def _solve(
        self, lower: np.ndarray, upper: np.ndarray, warm: Any, time_limit: float | None
    ) -> tuple[LPResult, int, bool]:
        """One backend solve whose "infeasible" is checked: the result, the LPs it took, and
        for an "infeasible" whether it is proven.

        A backend's "infeasible" stands when its Farkas ray proves it
        (:func:`proves_infeasible`). Otherwise (a ray that proves nothing, or ``linprog``,
        which gives none) the phase-one LP referees (:func:`least_violation`): a positive
        least violation whose multipliers prove it confirms the verdict. Failing that, the
        LP is solved again, cold and without presolve: an optimum found stands; a second
        "infeasible" where phase one found a point is an ``error`` (the node is then a hole,
        never pruned as empty); one it settles neither way is returned unproven
        (:attr:`Relaxed.proven`: the search keeps the node's bound in its answer). On a badly
        scaled big-M model (coefficients from 2e-7 to 3e7) HiGHS's warm-started dual simplex
        declared a node LP infeasible whose optimum a cold solve finds, and the search
        pruned the subtree of the optimum on it.
        """
        r = self.backend.solve(lower, upper, warm=warm, time_limit=time_limit)
        if r.status != "infeasible":
            return r, 1, False
        data = self.backend.data
        if proves_infeasible(data, lower, upper, r.ray):
            return r, 1, True
        self.infeasible_rechecks += 1
        violation, y = least_violation(data, lower, upper, time_limit=time_limit)
        if _refereed(data, lower, upper, violation, y):
            return r, 2, True
        again = self.backend.solve(lower, upper, time_limit=time_limit, presolve=False)
        if again.status == "optimal":
            self.infeasible_overturned += 1
            return again, 3, False
        if again.status == "infeasible" and violation == 0.0:
            return LPResult("error", message="the LP solver calls a node LP infeasible that "
                            "has a point (phase one)"), 3, False
        return again, 3, again.status == "infeasible" and proves_infeasible(
            data, lower, upper, again.ray)

    def recheck(
        self, lower: np.ndarray, upper: np.ndarray, *, time_limit: float | None = None
    ) -> Relaxed:
        """Solve again without presolve (to confirm an "infeasible" root)."""
        r = self.backend.solve(lower, upper, time_limit=time_limit, presolve=False)
        if r.status == "infeasible":
            return Relaxed("infeasible", message=r.message, proven=infeasibility_proven(
                self.backend.data, lower, upper, r.ray, time_limit=time_limit))
        if r.status != "optimal":
            return Relaxed(r.status, message=r.message)
        return Relaxed("optimal", r.x, r.objective, r.objective, r.warm)

    def solve_lp(
        self, lower: np.ndarray, upper: np.ndarray, *, time_limit: float | None = None,
        strict: bool = False,
    ) -> LPResult:
        """The raw LP over a box (used by heuristics that fix columns; ``strict``: see
        :meth:`LPBackend.solve`)."""
        return self.backend.solve(lower, upper, time_limit=time_limit, strict=strict)


def check_psd(Q: sp.spmatrix, *, what: str = "objective Q") -> None:
    """Raise :class:`ModelError` unless the symmetric ``Q`` is positive semidefinite.

    Only the columns that appear in Q are examined (a dense eigenvalue
    problem on that block). The tolerance, ``1e-9 · max(1, max|Q|)``, admits
    round-off in a matrix that is PSD on paper, nothing more.
    """
    Q = sp.csr_matrix(Q)
    used = np.unique(np.concatenate([Q.nonzero()[0], Q.nonzero()[1]]))
    if used.size == 0:
        return
    block = Q[used][:, used].toarray()
    block = 0.5 * (block + block.T)
    lam = float(np.linalg.eigvalsh(block)[0])
    tol = 1e-9 * max(1.0, float(np.abs(block).max()))
    if lam < -tol:
        raise ModelError(
            f"{what} is not positive semidefinite (smallest eigenvalue {lam:.3g}); "
            "the QP relaxation needs a convex objective (PSD Q when minimising, "
            "NSD when maximising)"
        )


class QPRelaxation:
    """The convex QP relaxation of a node: OSQP for the point, HiGHS for a valid bound.

    See the module docstring for why the bound is safe. Per node: one OSQP
    solve (warm-started from the previous node's solution, only the bound
    vectors updated) and one LP on the tangent plane.

    Parameters
    ----------
    data : LPData
        With ``Q`` set (``xᵀQx``, no factor ½; OSQP's ``½xᵀPx`` needs ``P = 2Q``).
    lp_backend : str
        The LP backend used for the bound and for feasibility.
    eps : float
        OSQP's absolute and relative tolerance.
    """

    def __init__(self, data: LPData, lp_backend: str = "linprog", eps: float = 1e-9):
        import osqp

        if data.Q is None:
            raise ValueError("QPRelaxation needs data.Q")
        check_psd(data.Q)
        self.data = data
        self._Q = sp.csr_matrix(data.Q)
        self._lp = make_lp_backend(lp_backend, data)
        n = data.n
        P = sp.triu(2.0 * self._Q, format="csc")
        A = sp.vstack([data.A, sp.identity(n, format="csr")], format="csc")
        self._m = data.m
        self._osqp = osqp.OSQP()
        self._osqp.setup(
            P,
            np.asarray(data.cost, dtype=float),
            A,
            np.concatenate([data.row_lower, data.col_lower]),
            np.concatenate([data.row_upper, data.col_upper]),
            verbose=False,
            eps_abs=eps,
            eps_rel=eps,
            polishing=True,
            max_iter=20000,
            warm_starting=True,
        )
        self._solved = osqp.SolverStatus.OSQP_SOLVED
        self._inaccurate = osqp.SolverStatus.OSQP_SOLVED_INACCURATE
        self._unbounded_checked = False

    def value(self, x: np.ndarray) -> float:
        """``xᵀQx + cᵀx``."""
        return float(x @ (self._Q @ x) + self.data.cost @ x)

    def _tangent_bound(
        self, xhat: np.ndarray, lower: np.ndarray, upper: np.ndarray, time_limit: float | None
    ) -> tuple[LPResult, float]:
        grad = 2.0 * (self._Q @ xhat) + self.data.cost
        r = self._lp.solve(lower, upper, cost=grad, time_limit=time_limit)
        if r.status != "optimal":
            return r, math.nan
        return r, float(r.objective - xhat @ (self._Q @ xhat))

    def has_unbounded_direction(self) -> bool:
        """Whether the QP over the root polytope is unbounded below (if feasible).

        A convex quadratic is unbounded below on a non-empty polyhedron P iff
        some recession direction d of P has ``Qd = 0`` and ``cᵀd < 0`` (for
        PSD Q, ``dᵀQd = 0`` implies ``Qd = 0``; along every other ray the
        quadratic term wins). One LP over the normalised cone ``-1 <= d <= 1``
        decides it, exactly, instead of trusting OSQP's infeasibility test.
        """
        d = self.data
        if np.all(np.isfinite(d.col_lower)) and np.all(np.isfinite(d.col_upper)):
            return False
        n = d.n
        A = sp.vstack([d.A, self._Q], format="csr")
        rl = np.concatenate([np.where(np.isfinite(d.row_lower), 0.0, -np.inf), np.zeros(n)])
        ru = np.concatenate([np.where(np.isfinite(d.row_upper), 0.0, np.inf), np.zeros(n)])
        lo = np.where(np.isfinite(d.col_lower), 0.0, -1.0)
        hi = np.where(np.isfinite(d.col_upper), 0.0, 1.0)
        cone = LinprogBackend(LPData(A, rl, ru, np.asarray(d.cost, dtype=float), lo, hi))
        r = cone.solve(lo, hi)
        return r.status == "optimal" and r.objective < -1e-9 * max(1.0, float(np.abs(d.cost).max()))

    def solve(
        self,
        lower: np.ndarray,
        upper: np.ndarray,
        *,
        warm: Any = None,
        time_limit: float | None = None,
        box: tuple[np.ndarray, np.ndarray] | None = None,
    ) -> Relaxed:
        """Solve the node's QP approximately and bound it safely (``box`` is not used)."""
        if not self._unbounded_checked:
            # Checked at the first (root) call only: children have smaller boxes.
            self._unbounded_checked = True
            if self.has_unbounded_direction():
                return Relaxed("unbounded", lp_solves=1)
        self._osqp.update(
            l=np.concatenate([self.data.row_lower, lower]),
            u=np.concatenate([self.data.row_upper, upper]),
        )
        res = self._osqp.solve(raise_error=False)  # a failed solve falls back to HiGHS below
        st = res.info.status_val
        solves = 1
        if st in (self._solved, self._inaccurate) and res.x is not None:
            xhat = np.clip(np.asarray(res.x, dtype=float), lower, upper)
        else:
            # OSQP gave no usable point (infeasible, iteration limit, ...): let
            # HiGHS decide feasibility, and linearise at its vertex instead.
            r0 = self._lp.solve(lower, upper, time_limit=time_limit)
            solves += 1
            if r0.status != "optimal":
                return Relaxed(r0.status, lp_solves=solves, message=r0.message,
                               proven=r0.status == "infeasible" and infeasibility_proven(
                                   self._lp.data, lower, upper, r0.ray, time_limit=time_limit))
            xhat = r0.x
        r, bound = self._tangent_bound(xhat, lower, upper, time_limit)
        solves += 1
        if r.status == "unbounded":
            bound = -math.inf
        elif r.status != "optimal":
            return Relaxed(r.status, lp_solves=solves, message=r.message,
                           proven=r.status == "infeasible" and infeasibility_proven(
                               self._lp.data, lower, upper, r.ray, time_limit=time_limit))
        return Relaxed(
            "optimal",
            xhat,
            bound,
            self.value(xhat),
            None,
            solves,
        )

    def recheck(
        self, lower: np.ndarray, upper: np.ndarray, *, time_limit: float | None = None
    ) -> Relaxed:
        """Confirm an "infeasible" root with an LP solved without presolve."""
        r = self._lp.solve(lower, upper, cost=self.data.cost, time_limit=time_limit, presolve=False)
        if r.status == "infeasible":
            return Relaxed("infeasible", lp_solves=1, proven=infeasibility_proven(
                self._lp.data, lower, upper, r.ray, time_limit=time_limit))
        return self.solve(lower, upper, time_limit=time_limit)

    def solve_lp(
        self, lower: np.ndarray, upper: np.ndarray, *, time_limit: float | None = None,
        strict: bool = False,
    ) -> LPResult:
        """The QP over a box as an :class:`LPResult` (for heuristics that fix columns;
        ``strict`` is accepted and ignored: OSQP has no such switch).

        The returned ``objective`` is the true ``f(x)`` at OSQP's point; the
        caller re-checks the point's feasibility before trusting it.
        """
        rel = self.solve(lower, upper, time_limit=time_limit)
        if rel.status != "optimal":
            return LPResult(rel.status, message=rel.message)
        return LPResult("optimal", rel.x, rel.value)
