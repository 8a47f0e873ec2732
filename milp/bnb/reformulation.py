"""Points for equalities in general integers: the lattice reformulation ``x = x₀ + Qλ``.

A row ``Σ a_j x_j = b`` over integer columns with large coefficients (``1861 x₀ + 4470 x₁
+ … = 9340122``, the columns in ``[0, 400]``) defeats a search in x. The LP relaxation is
feasible at every node, rounding misses the row by a coefficient, a dive fixes one column
at a time and dead-ends, and branching on ``x_j`` splits a box whose integer points, a thin
lattice, lie nowhere in particular. The lattice itself, though, is easy to write down:

1. **A particular solution and the kernel** (Hermite elimination,
   :func:`.lattice.integer_solutions`, the presolve's test for an integer solution).
   Unimodular column operations bring the system ``A x = b`` (integer A and b, all
   equalities over the same integer columns) to lower-triangular form ``A U = [L 0]``;
   forward substitution gives ``y`` with ``L y = b`` (or proves that no integer point
   exists), ``x₀ = U [y; 0]`` and the last ``n − r`` columns of ``U`` span
   ``{z ∈ ℤⁿ : A z = 0}``. Every integer solution is ``x₀ + Qλ``, ``λ ∈ ℤᵏ``, and each
   ``λ`` gives one.
2. **A reduced basis** (Lenstra, Lenstra and Lovász 1982, :func:`lll_reduced`). The
   elimination's kernel vectors are long and nearly parallel; LLL reduction turns them into
   short, nearly orthogonal ones spanning the same lattice, so a unit step in λ is a short
   step in x, and ``x₀`` is moved to the lattice point nearest the root's LP point
   (Babai's nearest plane, :func:`nearest_point`).
3. **A bounded search in λ** (Aardal, Hurkens and Lenstra, "Solving a system of linear
   Diophantine equations with lower and upper bounds on the variables", Math. Oper. Res.
   25, 2000). The model is rewritten over λ and the columns outside the system: the
   equalities hold for every λ and leave, the columns' bounds become rows
   ``l ≤ x₀ + Qλ ≤ u``, every other row and the objective are substituted. Branching on a
   ``λ_i`` moves along a short lattice direction, where branching on ``x_j`` did not; the
   reformulated model is an ordinary MILP, solved by this same engine
   (:func:`milp.bnb.solve`) with a node limit. Its points map back exactly, in integers.

The rewritten model has exactly the integer points of the original (the map λ ↦ x₀ + Qλ is
a bijection onto the integer solutions of the system), so when its search ends with
``optimal`` or ``infeasible`` (the tree exhausted) that is a proof for the box it was built
over; :class:`LatticeOutcome` says so, and the search may close the node.

The nested solve runs without a lattice search of its own (it would find no system to
rewrite: its equalities over integer columns are gone).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np
import scipy.sparse as sp
from scipy.optimize import linprog

from ..model import LinExpr, Model
from .lattice import integer_scale, integer_solutions
from .options import BnbOptions
from .problem import EXACT_INTEGER_LIMIT, Problem
from .submip import NestedSolve

#: The system is rewritten only over at most this many columns (LLL's exact arithmetic)...
LATTICE_MAX_COLUMNS = 40
#: ... and only when one of its rows has a coefficient this large or larger (in magnitude,
#: scaled to integers): rows of unit coefficients (one-hot rows, flow balances) have
#: points every rounding finds, and a basis of their kernel is no shorter than the columns.
LATTICE_MIN_COEFFICIENT = 2
#: The nested search of λ stops after this many nodes.
LATTICE_NODES = 1000
#: LLL's δ (Lovász's condition ``|b*_k|² ≥ (δ − μ²)|b*_{k−1}|²``), as a fraction.
LLL_DELTA = Fraction(99, 100)
#: The unit roundoff that bounds the substitution's float arithmetic (2⁻⁵³, doubled for
#: the subtraction of the shift): see :func:`_reformulated`.
SUBSTITUTION_ROUNDING = 2.0 ** -52
#: A bound on λ_i from its LP range is rounded with this slack (relative, at least
#: absolute), so that no integer point is lost to the LP's round-off.
LAMBDA_BOUND_SLACK = 1e-6


class _Unproven(Exception):
    """The rewritten model could not be built on proven ground (an LP's verdict only)."""


@dataclass
class System:
    """Integer equalities ``A x_J = b`` of a problem: its rows, columns J, A and b (ints)."""

    rows: list[int]
    columns: list[int]
    matrix: list[list[int]]
    rhs: list[int]


@dataclass
class LatticeOutcome:
    """What :func:`lattice_search` found.

    Attributes
    ----------
    x : numpy.ndarray or None
        The best point found, a point of the problem (rows exact on the system).
    proven : bool
        The search of λ ended with ``optimal`` or ``infeasible``: over the box it was given,
        x is optimal (or, x None, no integer point exists).
    bound : float
        A lower bound on the problem's objective over the box (internal sense), valid when
        ``proven``; ``-inf`` otherwise.
    nodes, lp_solves : int
        The nested search's work.
    """

    x: np.ndarray | None
    proven: bool
    bound: float
    nodes: int
    lp_solves: int


def equality_system(problem: Problem) -> System | None:
    """The model's equalities over integer columns alone, as integers, or None when there are
    none worth rewriting (see :data:`LATTICE_MAX_COLUMNS`, :data:`LATTICE_MIN_COEFFICIENT`).

    Rows whose coefficients are not exact small fractions (:func:`.lattice.integer_scale`)
    or whose side is not on the lattice of the scaled row are left to the rows the
    reformulated model carries as they are.
    """
    d = problem.data
    A = sp.csr_matrix(d.A)
    m = d.m if problem.model_rows is None else problem.model_rows
    is_int = np.zeros(problem.n, dtype=bool)
    is_int[problem.int_idx] = True
    rows: list[int] = []
    entries: list[dict[int, int]] = []
    rhs: list[int] = []
    largest = 0
    for i in np.flatnonzero(d.row_lower[:m] == d.row_upper[:m]).tolist():
        s, e = A.indptr[i], A.indptr[i + 1]
        cols = A.indices[s:e]
        if e - s < 2 or not is_int[cols].all() or not math.isfinite(d.row_lower[i]):
            continue
        scale = integer_scale(A.data[s:e])
        if scale is None:
            continue
        b = d.row_lower[i] * scale
        if abs(b) >= EXACT_INTEGER_LIMIT or b != round(b):
            continue
        coefs = [int(v) for v in np.rint(A.data[s:e] * scale)]
        rows.append(i)
        entries.append(dict(zip(cols.tolist(), coefs, strict=True)))
        rhs.append(int(round(b)))
        largest = max(largest, max(abs(a) for a in coefs))
    if not rows or largest < LATTICE_MIN_COEFFICIENT:
        return None
    columns = sorted({j for row in entries for j in row})
    if len(columns) > LATTICE_MAX_COLUMNS:
        return None
    matrix = [[row.get(j, 0) for j in columns] for row in entries]
    return System(rows, columns, matrix, rhs)


def lll_reduced(basis: list[list[int]], delta: Fraction = LLL_DELTA) -> list[list[int]]:
    """An LLL-reduced basis of the lattice ``basis`` spans (linearly independent integer
    vectors), in exact integer arithmetic.

    Cohen's integral LLL (H. Cohen, *A Course in Computational Algebraic Number Theory*,
    algorithm 2.6.7): ``d[i]`` is the Gram determinant of the first i vectors and
    ``lam[k][j] = d[j+1] · μ_kj`` (both integers), so no fraction is ever formed. Only
    unimodular operations change the vectors (``b_k −= q·b_l``, swaps): the lattice is the
    same whatever the reduction achieves.
    """
    lll = _IntegralLLL(basis, delta)
    k_max = len(lll.b)
    if k_max <= 1:
        return lll.b
    lll.gram_schmidt(0)
    lll.done = 1
    k = 1
    while k < k_max:
        if k >= lll.done:
            lll.gram_schmidt(k)
            lll.done = k + 1
        lll.reduce(k, k - 1)
        if lll.lovasz_fails(k):
            lll.exchange(k)
            k = max(1, k - 1)
        else:
            for ell in range(k - 2, -1, -1):
                lll.reduce(k, ell)
            k += 1
    return lll.b


def _dot(u: list[int], v: list[int]) -> int:
    return sum(x * y for x, y in zip(u, v, strict=True))


class _IntegralLLL:
    """The state of Cohen's integral LLL (:func:`lll_reduced`) and its three steps.

    ``b`` holds the vectors, ``d[0] = 1`` and ``d[i + 1]`` the Gram determinant of
    ``b[0..i]``, ``lam[k][j]`` (j < k) the scaled Gram–Schmidt coefficients; both are known
    for ``b[0..done-1]``.
    """

    def __init__(self, basis: list[list[int]], delta: Fraction):
        self.b = [list(v) for v in basis]
        k_max = len(self.b)
        self.p, self.q = delta.numerator, delta.denominator
        self.d = [1] + [0] * k_max
        self.lam = [[0] * k_max for _ in range(k_max)]
        self.done = 0

    def gram_schmidt(self, k: int) -> None:
        """``d[k + 1]`` and ``lam[k][j]`` of b_k, from those of the vectors before it."""
        b, d, lam = self.b, self.d, self.lam
        for j in range(k + 1):
            u = _dot(b[k], b[j])
            for i in range(j):
                u = (d[i + 1] * u - lam[k][i] * lam[j][i]) // d[i]
            if j < k:
                lam[k][j] = u
            else:
                d[k + 1] = u

    def reduce(self, k: int, ell: int) -> None:
        """Size-reduce b_k against b_ell (subtract the nearest integer multiple)."""
        b, d, lam = self.b, self.d, self.lam
        if 2 * abs(lam[k][ell]) > d[ell + 1]:
            r = (2 * lam[k][ell] + d[ell + 1]) // (2 * d[ell + 1])  # nearest integer
            b[k] = [x - r * y for x, y in zip(b[k], b[ell], strict=True)]
            lam[k][ell] -= r * d[ell + 1]
            for i in range(ell):
                lam[k][i] -= r * lam[ell][i]

    def lovasz_fails(self, k: int) -> bool:
        """Whether b_{k-1} and b_k break Lovász's condition (they are to be swapped)."""
        d, lam = self.d, self.lam
        # Lovász: d_{k+1}·d_{k-1} ≥ δ·d_k² − lam², scaled by δ's denominator.
        return self.q * d[k + 1] * d[k - 1] < self.p * d[k] * d[k] - self.q * lam[k][k - 1] ** 2

    def exchange(self, k: int) -> None:
        """Swap b_{k-1} and b_k, and bring d and lam up to date."""
        b, d, lam = self.b, self.d, self.lam
        b[k], b[k - 1] = b[k - 1], b[k]
        for j in range(k - 1):
            lam[k][j], lam[k - 1][j] = lam[k - 1][j], lam[k][j]
        mu = lam[k][k - 1]
        new = (d[k - 1] * d[k + 1] + mu * mu) // d[k]
        for i in range(k + 1, self.done):
            t = lam[i][k]
            lam[i][k] = (d[k + 1] * lam[i][k - 1] - mu * t) // d[k]
            lam[i][k - 1] = (new * t + mu * lam[i][k]) // d[k + 1]
        d[k] = new


def nearest_point(x0: list[int], basis: list[list[int]], target: np.ndarray) -> list[int]:
    """The point ``x₀ + Σ c_i basis[i]`` (c integer) near ``target``: Babai's nearest plane
    over the (reduced) basis, in exact rational arithmetic (the elimination's x₀ can have
    thirty digits, beyond any float)."""
    def dot(u: list, v: list) -> Fraction:
        return sum((a * b for a, b in zip(u, v, strict=True)), Fraction(0))

    stars: list[list[Fraction]] = []  # Gram–Schmidt: b*_i and |b*_i|²
    norms: list[Fraction] = []
    for v in basis:
        w = [Fraction(a) for a in v]
        for u, norm in zip(stars, norms, strict=True):
            mu = dot(v, u) / norm
            w = [wi - mu * ui for wi, ui in zip(w, u, strict=True)]
        stars.append(w)
        norms.append(dot(w, w))
    t = [Fraction(float(v)) for v in target]
    x = list(x0)
    for i in range(len(basis) - 1, -1, -1):
        c = round(dot([ti - xi for ti, xi in zip(t, x, strict=True)], stars[i]) / norms[i])
        if c:
            x = [xj + c * bj for xj, bj in zip(x, basis[i], strict=True)]
    return x


def lattice_search(
    problem: Problem,
    x_lp: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    time_left: Callable[[], float | None],
    options: BnbOptions,
    solve: NestedSolve | None,
) -> LatticeOutcome | None:
    """Search the integer points of ``problem`` in the box ``[lower, upper]`` through the
    lattice of its equalities (the module docstring); None when there is no system to
    rewrite (or its arithmetic leaves the exact floats).

    ``x_lp`` (the box's LP point) is where the particular solution is moved to, so that
    λ = 0 lies near the relaxation's optimum. The rewritten model is solved with
    ``options`` (tolerances, gaps, backend), at most :data:`LATTICE_NODES` nodes and the
    time left.
    """
    if problem.is_quadratic:
        return None
    system = equality_system(problem)
    if system is None:
        return None
    try:
        solved = integer_solutions(system.matrix, system.rhs)
    except OverflowError:
        return None
    if solved is None:  # no integer point at all (the presolve usually says so first)
        return LatticeOutcome(None, True, math.inf, 0, 0)
    x0, kernel = solved
    basis = lll_reduced(kernel)
    J = np.array(system.columns)
    x0 = nearest_point(x0, basis, x_lp[J])
    if any(abs(v) >= EXACT_INTEGER_LIMIT for v in x0) or any(
            abs(v) >= EXACT_INTEGER_LIMIT for vec in basis for v in vec):
        return None
    Q = np.array(basis, dtype=float).T.reshape(len(J), len(basis))  # column i: basis[i]
    try:
        model = _reformulated(problem, system, np.array(x0, dtype=float), Q, lower, upper)
    except _Unproven:  # an LP said the box holds no lattice point: a claim, not a proof
        return None
    if model is None:  # the box holds no point of the lattice
        return LatticeOutcome(None, True, math.inf, 0, 0)
    if solve is None:  # a Search made without the engine's entry point
        return None
    r = solve(model, dataclasses.replace(
        options, node_limit=LATTICE_NODES, time_limit=time_left(), lattice=False, log=None,
        progress_interval=None, record_tree=False, pool_rel_tol=None))
    proven = r.status in ("optimal", "infeasible")
    if r.x is None:
        return LatticeOutcome(None, proven and r.status == "infeasible",
                              math.inf if r.status == "infeasible" else -math.inf,
                              r.nodes, r.lp_solves)
    k = Q.shape[1]
    lam = [int(round(v)) for v in r.x[:k]]
    x = np.empty(problem.n)
    others = np.setdiff1d(np.arange(problem.n), J)
    x[others] = r.x[k:]
    x[J] = [x0[t] + sum(basis[i][t] * lam[i] for i in range(k)) for t in range(len(J))]
    bound = r.bound if proven else -math.inf
    return LatticeOutcome(x, proven, bound, r.nodes, r.lp_solves)


def _reformulated(
    problem: Problem,
    system: System,
    x0: np.ndarray,
    Q: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
) -> Model | None:
    """The problem over ``(λ, the columns outside the system)``, minimising its internal
    objective (constant aside); None when no λ puts ``x₀ + Qλ`` in the box."""
    J = np.array(system.columns)
    others = np.setdiff1d(np.arange(problem.n), J)
    lo_J, hi_J = lower[J] - x0, upper[J] - x0  # l − x₀ ≤ Qλ ≤ u − x₀
    lam_lo, lam_hi = _lambda_bounds(Q, lo_J, hi_J)
    if lam_lo is None:
        return None
    reach = np.maximum(np.abs(lam_lo), np.abs(lam_hi))  # the largest |λ_i| in the box
    model, position = _lambda_model(problem, others, lam_lo, lam_hi, lower, upper)
    rows = _Rows()
    for t in range(Q.shape[0]):  # the system's columns' bounds, as rows in λ
        nz = np.flatnonzero(Q[t])
        if nz.size and (np.isfinite(lo_J[t]) or np.isfinite(hi_J[t])):
            rows.add(nz.tolist(), Q[t, nz].tolist(), float(lo_J[t]), float(hi_J[t]))
    _add_substituted_rows(rows, problem, system, x0, Q, position, reach)
    if rows.cols:
        n_rows = len(rows.cols)
        model.add_rows(rows.cols, rows.vals, rows.lo, rows.hi,
                       labels=[f"r{i}" for i in range(n_rows)],
                       provenances=["lattice reformulation"] * n_rows, metas=[None] * n_rows)
    cost = problem.data.cost
    objective = {i: float(v) for i, v in enumerate(cost[J] @ Q) if v != 0}
    objective.update({int(position[j]): float(cost[j]) for j in others.tolist() if cost[j]})
    model.set_objective(LinExpr(objective, float(cost[J] @ x0)))
    return model


@dataclass
class _Rows:
    """The rewritten model's rows as they are made: columns, values and sides of each."""

    cols: list[list[int]] = field(default_factory=list)
    vals: list[list[float]] = field(default_factory=list)
    lo: list[float] = field(default_factory=list)
    hi: list[float] = field(default_factory=list)

    def add(self, cols: list[int], vals: list[float], lo: float, hi: float) -> None:
        self.cols.append(cols)
        self.vals.append(vals)
        self.lo.append(lo)
        self.hi.append(hi)


def _lambda_model(
    problem: Problem, others: np.ndarray, lam_lo: np.ndarray, lam_hi: np.ndarray,
    lower: np.ndarray, upper: np.ndarray,
) -> tuple[Model, np.ndarray]:
    """The rewritten model's columns, λ first, then the columns outside the system in the
    box; and each original column's position among them (−1 for the system's)."""
    k = lam_lo.size
    is_int = np.zeros(problem.n, dtype=bool)
    is_int[problem.int_idx] = True
    model = Model("lattice")
    model.add_columns([f"lambda{i}" for i in range(k)], lam_lo, lam_hi, kind="integer")
    for j in others.tolist():
        model.add_column(f"c{j}", lower[j], upper[j],
                         kind="integer" if is_int[j] else "continuous")
    position = np.full(problem.n, -1, dtype=np.int64)
    position[others] = k + np.arange(others.size)
    return model, position


def _add_substituted_rows(
    rows: _Rows, problem: Problem, system: System, x0: np.ndarray, Q: np.ndarray,
    position: np.ndarray, reach: np.ndarray,
) -> None:
    """Every model row outside the system, with ``x_J = x₀ + Qλ`` substituted."""
    d = problem.data
    A = sp.csr_matrix(d.A)
    m = d.m if problem.model_rows is None else problem.model_rows
    in_system = set(system.rows)
    where_J = np.full(problem.n, -1, dtype=np.int64)
    where_J[system.columns] = np.arange(len(system.columns))
    for i in range(m):
        if i in in_system:
            continue
        s, e = A.indptr[i], A.indptr[i + 1]
        ci, ai = A.indices[s:e], A.data[s:e]
        t = where_J[ci]
        on_J = t >= 0
        k = Q.shape[1]
        lam_coef = ai[on_J] @ Q[t[on_J]] if on_J.any() else np.zeros(k)
        shift = float(ai[on_J] @ x0[t[on_J]]) if on_J.any() else 0.0
        row_cols = np.flatnonzero(lam_coef).tolist() + position[ci[~on_J]].tolist()
        row_vals = lam_coef[lam_coef != 0].tolist() + ai[~on_J].tolist()
        if not row_cols:
            continue
        slack = _substitution_slack(ai[on_J], t[on_J], x0, Q, reach, e - s,
                                    float(d.row_lower[i]), float(d.row_upper[i]))
        rows.add(row_cols, row_vals, float(d.row_lower[i]) - shift - slack,
                 float(d.row_upper[i]) - shift + slack)


def _substitution_slack(
    a: np.ndarray, t: np.ndarray, x0: np.ndarray, Q: np.ndarray, reach: np.ndarray,
    length: int, row_lower: float, row_upper: float,
) -> float:
    """How far the float arithmetic of a row's substitution may move it: its terms on the
    system's columns are ``a`` at positions ``t`` of x₀ and Q, and ``length`` its nonzeros.

    The substitution is float arithmetic, and the engine's row tolerance is absolute: a
    shift of 2e10 carries a rounding of 4e-6, more than the tolerance, and a point of the
    original row would miss the rewritten one (MIPLIB-free: the float_sums family of
    tests/milp/model_families.py, seed 99, called infeasible). Each side is widened by a
    bound on that rounding, so the rewritten model loses no point; the points it gives are
    checked on the original rows before they count.
    """
    k = Q.shape[1]
    terms = 0.0
    if a.size:
        on_lam = np.abs(a) @ np.abs(Q[t])  # |a|·|Q| per λ_i (0·inf is 0)
        used = on_lam > 0
        terms = float(np.abs(a) @ np.abs(x0[t])) + float(on_lam[used] @ reach[used])
    return (length + k + 2) * SUBSTITUTION_ROUNDING * (
        terms + max(abs(row_lower) if math.isfinite(row_lower) else 0.0,
                    abs(row_upper) if math.isfinite(row_upper) else 0.0))


def _lambda_bounds(
    Q: np.ndarray, lo: np.ndarray, hi: np.ndarray
) -> tuple[np.ndarray, np.ndarray] | tuple[None, None]:
    """Each λ_i's integer range over ``lo ≤ Qλ ≤ hi`` (two LPs per λ_i; ±inf where the
    polytope is unbounded), or (None, None) when it is empty."""
    k = Q.shape[1]
    A_ub = np.vstack([Q[np.isfinite(hi)], -Q[np.isfinite(lo)]])
    b_ub = np.concatenate([hi[np.isfinite(hi)], -lo[np.isfinite(lo)]])
    lam_lo, lam_hi = np.full(k, -np.inf), np.full(k, np.inf)
    for i in range(k):
        for sense in (1.0, -1.0):
            c = np.zeros(k)
            c[i] = sense
            r = linprog(c, A_ub=A_ub, b_ub=b_ub, bounds=[(None, None)] * k, method="highs")
            if r.status == 2:
                raise _Unproven  # an LP's "infeasible" is its own arithmetic's claim
            if r.status != 0:
                continue
            v = float(r.x[i])
            slack = max(LAMBDA_BOUND_SLACK, LAMBDA_BOUND_SLACK * abs(v))
            if sense > 0:
                lam_lo[i] = math.ceil(v - slack)
            else:
                lam_hi[i] = math.floor(v + slack)
    if np.any(lam_lo > lam_hi):
        return None, None
    return lam_lo, lam_hi
