"""The model as the search sees it: a minimisation over arrays, with its one-hot groups."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.sparse as sp

from ..feasibility import INT_TOL, is_feasible
from ..model import Model
from ..relax import LPData

#: :meth:`Problem.misses_a_row` multiplies by a dense copy of the rows up to this many
#: entries (m·n), by the sparse rows beyond.
DENSE_ROW_TEST_ENTRIES = 50_000
#: Rows whose scaled coefficients or sides reach this magnitude, and columns whose bounds
#: do, are left alone by the integer-row reasoning (milp.bnb.lattice): beyond it a float no
#: longer holds every integer.
EXACT_INTEGER_LIMIT = 2.0**52


@dataclass(frozen=True)
class Congruences:
    """Integer columns that every integer point holds to ``x_j ≡ r_j (mod m_j)``.

    One entry per column (the congruences of several rows merged), ``m_j >= 2``.
    """

    cols: np.ndarray
    moduli: np.ndarray
    residues: np.ndarray

    def __len__(self) -> int:
        return int(self.cols.size)

    def round_bounds(self, lower: np.ndarray, upper: np.ndarray) -> None:
        """Move the columns' finite bounds inwards to their classes, in place."""
        c = self.cols
        lo, hi = lower[c], upper[c]
        m, r = self.moduli, self.residues
        ok_lo = np.abs(lo) < EXACT_INTEGER_LIMIT
        ok_hi = np.abs(hi) < EXACT_INTEGER_LIMIT
        lower[c] = np.where(ok_lo, lo + np.mod(r - np.where(ok_lo, lo, 0.0), m), lo)
        upper[c] = np.where(ok_hi, hi - np.mod(np.where(ok_hi, hi, 0.0) - r, m), hi)

    def remapped(self, new_index: np.ndarray) -> Congruences:
        """The same congruences in another column numbering (−1: the column is gone)."""
        j = new_index[self.cols]
        keep = j >= 0
        return Congruences(j[keep], self.moduli[keep], self.residues[keep])



@dataclass(frozen=True)
class OneHotGroup:
    """A row ``Σ_{i∈G} δ_i = 1`` over binary columns with unit coefficients."""

    row: int
    label: str
    members: np.ndarray  # column indices, ascending (the row order of a PWL chain)


@dataclass(frozen=True)
class ImpliedBounds:
    """Implications ``δ_j = 1 → lower_k <= x_k <= upper_k`` over a problem's columns.

    Found by probing (:mod:`milp.bnb.structure`); bound propagation fixes δ_j to 0 at a
    node whose box on x_k misses ``[lower_k, upper_k]`` (:mod:`milp.bnb.propagate`).
    ``n`` is the column count of the problem whose indices these are: a problem of
    another size (a presolved one) needs :meth:`remapped` first.
    """

    n: int
    delta: np.ndarray
    column: np.ndarray
    lower: np.ndarray
    upper: np.ndarray

    @property
    def size(self) -> int:
        """Number of implications."""
        return int(self.delta.size)

    def remapped(self, new_index: np.ndarray, n: int) -> ImpliedBounds:
        """The implications in another problem's columns (``new_index[j]``, −1: removed).

        An implication whose boolean or column was removed is dropped: a removed boolean
        is fixed, and a removed column is fixed inside the box the implication was valid
        for.
        """
        d, c = new_index[self.delta], new_index[self.column]
        keep = (d >= 0) & (c >= 0)
        return ImpliedBounds(n, d[keep], c[keep], self.lower[keep], self.upper[keep])


@dataclass
class Problem:
    """A model turned into a minimisation of ``xᵀQx + c·x`` (the constant kept apart).

    Attributes
    ----------
    sign : float
        +1 for a minimisation, −1 for a maximisation: the model's objective is
        ``sign · (internal + c0)``.
    c0 : float
        The internal (minimisation) constant.
    lower, upper : numpy.ndarray
        Root bounds, integer columns' bounds rounded inwards.
    int_idx : numpy.ndarray
        Indices of the integer and binary columns.
    groups : list of OneHotGroup
        Detected one-hot rows.
    group_of : numpy.ndarray
        For each column, the index of the first group that contains it, or −1.
    integral_objective : bool
        Every integer point has an integral ``c·x`` (integer costs on integer
        columns, none on continuous ones, no Q), so bounds may be rounded up.
    """

    model: Model
    data: LPData
    c0: float
    sign: float
    lower: np.ndarray
    upper: np.ndarray
    int_idx: np.ndarray
    names: list[str]
    groups: list[OneHotGroup]
    group_of: np.ndarray
    integral_objective: bool
    model_lower: np.ndarray
    model_upper: np.ndarray
    priority: np.ndarray | None = None
    """Branching priorities of the columns (:meth:`milp.model.Model.add_column`), or None."""
    propagated_rows: int | None = None
    """Bound propagation reads only the first this many rows (None: all). The root's GMI
    cuts come after them: dense rows that cost propagation much and rarely tighten a bound."""
    model_rows: int | None = None
    """The first this many rows are the model's own (after the presolve, what is left of
    them); :meth:`feasible` checks those only. Rows beyond are the root's cuts: an integer
    point of the model meets them by construction, and numerical trouble in a cut must
    not reject a point the model accepts. None: every row."""
    congruences: Congruences | None = None
    """Integer columns every integer point holds to ``x_j ≡ r_j (mod m_j)`` (found by the
    presolve, :mod:`milp.bnb.lattice`); propagation rounds their bounds to the class."""
    structures: list[dict] = field(default_factory=list)
    """The model's structures (:meth:`milp.model.Model.add_structure`) in this problem's
    column indices. After the presolve (:mod:`milp.bnb.presolve`) a column it removed reads
    −1 in them."""
    implied: ImpliedBounds | None = None
    """Implications found by probing the rows (:func:`milp.bnb.structure.detect`), in this
    problem's columns (None: none looked for)."""

    @property
    def n(self) -> int:
        """Number of columns."""
        return self.data.n

    @property
    def is_quadratic(self) -> bool:
        """Whether the objective has a Q."""
        return self.data.Q is not None

    def to_model_sense(self, value: float) -> float:
        """An internal objective value (or bound) in the model's own sense."""
        return self.sign * (value + self.c0)

    def objective(self, x: np.ndarray) -> float:
        """Internal objective ``xᵀQx + c·x`` at x (without the constant)."""
        v = float(self.data.cost @ x)
        if self.data.Q is not None:
            v += float(x @ (self.data.Q @ x))
        return v

    def _model_rows(self) -> tuple[Any, np.ndarray, np.ndarray]:
        """The model's rows (the cuts appended after them left out): A, lower, upper."""
        d = self.data
        k = d.m if self.model_rows is None else self.model_rows
        if k == d.m:
            return d.A, d.row_lower, d.row_upper
        cached = self.__dict__.get("_model_A")  # sliced once per data
        if cached is None or cached[0] is not d.A:
            cached = self.__dict__["_model_A"] = (d.A, d.A[:k])
        return cached[1], d.row_lower[:k], d.row_upper[:k]

    def feasible(self, x: np.ndarray, tol: float, int_tol: float = INT_TOL) -> bool:
        """Whether x is a point of the model: its rows and column bounds hold within ``tol``
        and its integer columns are integral within ``int_tol`` (the rule of
        :mod:`milp.feasibility`, absolute). Every incumbent the search accepts passes here."""
        A, row_lower, row_upper = self._model_rows()
        return is_feasible(A, row_lower, row_upper, self.model_lower,
                           self.model_upper, x, tol, self.int_idx, int_tol)

    def misses_a_row(self, x: np.ndarray, tol: float) -> bool:
        """Whether some model row's activity leaves its bounds by more than ``tol`` at x.

        The row part of :meth:`feasible` in three array operations: a quick rejection for
        heuristics that try a point at every node (True means :meth:`feasible` is False;
        False proves nothing).
        """
        A, row_lower, row_upper = self._model_rows()
        if A.shape[0] * A.shape[1] <= DENSE_ROW_TEST_ENTRIES:
            # On a small model a dense product costs a few µs, where scipy's sparse
            # product spends more on its dispatch than on the arithmetic.
            cached = self.__dict__.get("_dense_A")
            if cached is None or cached[0] is not A:
                cached = self.__dict__["_dense_A"] = (A, A.toarray())
            ax = cached[1] @ x
        else:
            ax = A @ x
        return bool((ax > row_upper + tol).any() or (ax < row_lower - tol).any())

    def round_bound(self, bound: float) -> float:
        """A node bound, rounded up to the next integer when the objective is integral.

        The slack ``max(1e-6, 1e-9·|bound|)`` keeps an LP bound that is an
        integer up to round-off from being pushed to the next one.
        """
        if not self.integral_objective or not math.isfinite(bound):
            return bound
        return float(math.ceil(bound - max(1e-6, 1e-9 * abs(bound))))

    def zero_objective(self) -> Problem:
        """The same feasible set with objective 0 (to look for any integer point)."""
        n = self.n
        return Problem(
            self.model,
            self.data.with_cost(np.zeros(n)),
            0.0,
            1.0,
            self.lower,
            self.upper,
            self.int_idx,
            self.names,
            self.groups,
            self.group_of,
            True,
            self.model_lower,
            self.model_upper,
            self.priority,
            model_rows=self.model_rows,
            congruences=self.congruences,
            structures=self.structures,
            implied=self.implied,
        )


def one_hot_groups(
    A: Any, row_lower: np.ndarray, row_upper: np.ndarray, is_int: np.ndarray,
    lower: np.ndarray, upper: np.ndarray, row_names: list[str],
) -> tuple[list[OneHotGroup], np.ndarray]:
    """The one-hot groups of the rows (:func:`find_one_hot_groups`) and each column's group
    (−1: none; a column in two groups belongs to the first)."""
    groups = find_one_hot_groups(A, row_lower, row_upper, is_int, lower, upper, row_names)
    group_of = np.full(A.shape[1], -1, dtype=np.int64)
    for g_id in range(len(groups) - 1, -1, -1):  # first group wins
        group_of[groups[g_id].members] = g_id
    return groups, group_of


def build_problem(model: Model, int_tol: float) -> Problem:
    """Arrays of ``model`` as a minimisation, with root bounds and one-hot groups."""
    mf = model.matrix()
    c, c0, Q = mf.minimization()
    lower = mf.col_lower.astype(float).copy()
    upper = mf.col_upper.astype(float).copy()
    is_int = mf.integrality.astype(bool)
    int_idx = np.flatnonzero(is_int)
    # An integer column's bounds can be rounded inwards without losing a point.
    lower[int_idx] = np.ceil(lower[int_idx] - int_tol)
    upper[int_idx] = np.floor(upper[int_idx] + int_tol)
    Qs = sp.csr_matrix(Q) if Q is not None and Q.nnz else None
    data = LPData(mf.A.tocsr(), mf.row_lower, mf.row_upper, np.asarray(c, float), lower, upper, Qs)
    groups, group_of = one_hot_groups(mf.A, mf.row_lower, mf.row_upper, is_int, lower, upper,
                                      mf.row_names)
    integral = (
        Qs is None
        and not np.any(c[~is_int] != 0.0)
        and bool(np.all(c[is_int] == np.round(c[is_int])))
    )
    return Problem(
        model,
        data,
        float(c0),
        -1.0 if mf.maximize else 1.0,
        lower,
        upper,
        int_idx,
        list(mf.col_names),
        groups,
        group_of,
        integral,
        mf.col_lower,
        mf.col_upper,
        mf.priority,
        model_rows=mf.m,
        structures=list(getattr(model, "structures", [])),
    )


def find_one_hot_groups(
    A: sp.csr_matrix,
    row_lower: np.ndarray,
    row_upper: np.ndarray,
    is_int: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    row_names: list[str],
) -> list[OneHotGroup]:
    """Rows ``Σ δ_i = 1`` with unit coefficients over at least two binary columns."""
    A = sp.csr_matrix(A)
    binary = is_int & (lower >= 0.0) & (upper <= 1.0)
    candidates = np.flatnonzero((row_lower == 1.0) & (row_upper == 1.0))
    groups = []
    for i in candidates:
        s, e = A.indptr[i], A.indptr[i + 1]
        cols = A.indices[s:e]
        if cols.size >= 2 and np.all(A.data[s:e] == 1.0) and np.all(binary[cols]):
            groups.append(OneHotGroup(int(i), row_names[i], np.sort(cols).astype(np.int64)))
    return groups
