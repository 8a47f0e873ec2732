"""Coefficient tightening: a binary's coefficient shrunk to what the rest of its row allows.

For a row ``Σ a_j x_j <= b`` and a binary y in it with ``a_y > 0``, let ``M₋`` be the
greatest activity of the row's *other* columns over the box. If ``M₋ < b``, the row is
slack by ``d = b − M₋`` whenever y = 0, and

    ``(a_y − d)·y + Σ_{j≠y} a_j x_j <= b − d``

has the same integer points (y = 1: the same row; y = 0: ``Σ_{j≠y} a_j x_j <= M₋``, which
the box already says) and a tighter LP relaxation. A binary with ``a_y < 0`` is
complemented first. On a big-M row ``x − M·y <= 0`` with x at most U over the box
(``U < M``) it gives ``x − U·y <= 0``: the big-M tightened to the bound the other rows
imply (Savelsbergh, "Preprocessing and probing techniques for mixed integer programming
problems", ORSA J. Comput. 6, 1994; HiGHS and SCIP do it in their presolves). MIPLIB
fixnet6's arc capacities are a hundred times the flow the network can carry; tightened, its
root LP bound moves most of the way to the optimum (the figures in benchmarks/README.md).

A ``>=`` side is the ``<=`` side of the negated row; equalities and ranged rows are left
alone (both sides would have to move together), and so are rows the box satisfies with
every binary at its worst (redundant rows: no point of the relaxation would change, but the
box's bounds would become the columns' own, and that alone grew MIPLIB bell5's tree from
5,379 nodes to more than 80,000). ``M₋`` is computed over a box the caller
must enforce from then on: the tightened row has the same points as the old one *within
that box* only, and a box propagated from the rows may owe a bound to the very row being
tightened (``x <= U`` from the row ``x − M·y <= 0`` and y's bound, say), which the new row
no longer implies. The caller (:func:`milp.bnb.presolve.presolve`, step 4) makes the box's
bounds of every column in a changed row the problem's own (a continuous one widened first,
by :data:`WIDENING`, since floating-point sums found it). ``d`` is taken smaller by a
safety allowance of ``feas_tol · max(1, |b|, |M₋|)``, and a reduction of less than
:data:`MIN_SHARE` of the coefficient is not made. A coefficient is not shrunk below
1/:data:`MAX_RANGE` of its row's largest (unless the row's own range is wider, or it goes
to 0): a tiny coefficient is the difference of two large ones, and LP solvers fail on it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

#: A coefficient is tightened only when it shrinks by at least this share of itself.
MIN_SHARE = 1e-3
#: A tightened coefficient is kept at least 1/MAX_RANGE of its row's largest (or the row's
#: own smallest, if that is smaller): see :func:`tighten_coefficients`.
MAX_RANGE = 1e3
#: A continuous column's propagated bound is widened by this share of max(1, |bound|)
#: before it becomes the column's own (see the module docstring).
WIDENING = 1e-5


def tighten_coefficients(
    A: sp.csr_matrix,
    row_lower: np.ndarray,
    row_upper: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    binary: np.ndarray,
    feas_tol: float,
    continuous: np.ndarray | None = None,
) -> tuple[sp.csr_matrix, np.ndarray, np.ndarray, int, np.ndarray]:
    """The rows with their binaries' coefficients tightened (module docstring).

    Parameters
    ----------
    A, row_lower, row_upper : the rows (one side finite, the other infinite, are read)
    lower, upper : numpy.ndarray
        A box valid for every point of the model, which the caller enforces from now on
        for the columns returned.
    binary : numpy.ndarray
        Boolean mask of the binary columns (at 0 and 1 in the box).
    feas_tol : float
        The model's feasibility tolerance (the safety allowance's scale).
    continuous : numpy.ndarray, optional
        Boolean mask of the continuous columns. Given, only rows with one of them are
        tightened (big-M rows ``x − M·y <= 0``); rows of integers alone are left as written.
        On some MIPLIB models their tightening weakens the root's cuts and on others it
        helps (benchmarks/README.md, issue 24's easy tier).

    Returns
    -------
    (A, row_lower, row_upper, tightened, columns)
        New arrays (the inputs are not changed), how many coefficients moved, and the
        columns of the rows that changed (whose box bounds the new rows rely on).
    """
    A = sp.csr_matrix(A, copy=True)
    rl, ru = row_lower.copy(), row_upper.copy()
    rows = _RowsAsUpper.of(A, rl, ru, lower, upper)
    tightened = 0
    relied_on = np.zeros(A.shape[1], dtype=bool)
    for i in _candidate_rows(rows, binary, feas_tol, continuous).tolist():
        s, e = A.indptr[i], A.indptr[i + 1]
        a, b, count = _tightened_row(rows.a[s:e].copy(), float(rows.b[i]),
                                     rows.most[s:e].copy(), binary[A.indices[s:e]], feas_tol)
        if count:
            tightened += count
            relied_on[A.indices[s:e]] = True
            A.data[s:e] = a * rows.sign[i]
            if rows.sign[i] > 0:
                ru[i] = b
            else:
                rl[i] = -b
    A.eliminate_zeros()
    return A, rl, ru, tightened, np.flatnonzero(relied_on)


@dataclass
class _RowsAsUpper:
    """The rows read as ``Σ a x <= b``: the upper side as it is, the lower side negated."""

    A: sp.csr_matrix
    one_sided: np.ndarray  #: per row: exactly one side finite
    sign: np.ndarray  #: per row: +1 (the upper side read) or −1 (the lower side, negated)
    b: np.ndarray  #: per row: the side read, as a ``<=`` side
    row_of: np.ndarray  #: per nonzero: its row
    a: np.ndarray  #: per nonzero: its coefficient in the ``<=`` reading
    most: np.ndarray  #: per nonzero: its term's greatest value over the box

    @classmethod
    def of(cls, A: sp.csr_matrix, rl: np.ndarray, ru: np.ndarray, lower: np.ndarray,
           upper: np.ndarray) -> _RowsAsUpper:
        """The reading of the rows ``rl <= A x <= ru`` over the box ``[lower, upper]``."""
        row_of = np.repeat(np.arange(A.shape[0]), np.diff(A.indptr))
        sign = np.where(np.isfinite(ru), 1.0, -1.0)
        a = A.data * sign[row_of]
        with np.errstate(invalid="ignore"):
            most = np.where(a > 0, a * upper[A.indices], a * lower[A.indices])
        return cls(A, np.isfinite(rl) != np.isfinite(ru), sign, np.where(sign > 0, ru, -rl),
                   row_of, a, most)


def _candidate_rows(rows: _RowsAsUpper, binary: np.ndarray, feas_tol: float,
                    continuous: np.ndarray | None) -> np.ndarray:
    """The rows worth the loop of :func:`_tightened_row`: one-sided, finite over the box, of
    two columns or more, not redundant, and with a binary that passes the loop's test
    against the row as it stands (most big-M rows are tight already), vectorised."""
    A, row_of, m = rows.A, rows.row_of, rows.A.shape[0]
    lengths = np.diff(A.indptr)
    finite_rows = np.bincount(row_of, ~np.isfinite(rows.most), m) == 0
    candidates = (rows.one_sided & (np.bincount(row_of, binary[A.indices], m) > 0)
                  & finite_rows & (lengths >= 2))
    if continuous is not None:
        candidates &= np.bincount(row_of, continuous[A.indices], m) > 0
    total_of_row = np.bincount(row_of, np.where(np.isfinite(rows.most), rows.most, 0.0), m)
    # A row the box satisfies whatever its binaries are is redundant: its tightening would
    # change no point of the relaxation, only make the box's bounds the columns' own.
    candidates &= total_of_row > rows.b
    a, b_all = rows.a, rows.b[row_of]
    rest_all = total_of_row[row_of] - rows.most
    with np.errstate(invalid="ignore"):
        safety_all = feas_tol * np.maximum(1.0, np.maximum(np.abs(b_all), np.abs(rest_all)))
        d_all = np.where(a > 0, np.minimum(b_all - rest_all - safety_all, a),
                         np.minimum(b_all - a - rest_all - safety_all, -a))
    passes = binary[A.indices] & (d_all >= MIN_SHARE * np.abs(a))
    return np.flatnonzero(candidates & (np.bincount(row_of, passes, m) > 0))


def _coefficient_floor(a: np.ndarray) -> float:
    """The smallest coefficient a tightening may leave in a row of coefficients ``a``.

    No smaller, relative to the row's largest, than the row's own smallest or 1/MAX_RANGE
    of its largest. A coefficient left at a thousandth of the others is the difference of
    two large numbers (a − d, d ≈ a), and it widens the row's range (the regression catalog
    k07: rows of range 1.7e3 went to 3.4e6 without this floor), which LP solvers handle
    worst.
    """
    magnitudes = np.abs(a[a != 0])
    if not magnitudes.size:
        return 0.0
    biggest = float(magnitudes.max())
    return biggest / max(MAX_RANGE, biggest / float(magnitudes.min()))


def _tightened_row(a: np.ndarray, b: float, terms: np.ndarray, is_binary: np.ndarray,
                   feas_tol: float) -> tuple[np.ndarray, float, int]:
    """One row ``a·x <= b`` with its binaries' coefficients tightened in turn, each against
    the row as the ones before left it (``terms``: each term's greatest over the box).
    Returns the new coefficients and side, and how many coefficients moved."""
    floor = _coefficient_floor(a)
    total = float(terms.sum())
    count = 0
    for k in np.flatnonzero(is_binary).tolist():
        rest = total - terms[k]  # M₋: the greatest activity without this binary
        safety = feas_tol * max(1.0, abs(b), abs(rest))
        if a[k] > 0:
            d = min(b - rest - safety, a[k])  # the row's slack at y = 0
            if d < a[k]:  # not removed outright: keep what is left above the floor
                d = min(d, a[k] - floor)
            if d < MIN_SHARE * a[k]:
                continue
            a[k] -= d
            b -= d
            terms[k] = a[k]  # the binary's greatest term, at y = 1
        else:
            # y = 1 − y' puts −a_k > 0 on y' and b − a_k on the right: the slack at
            # y' = 0 (y = 1) is d; tightening y' by it, written back on y, adds d to
            # a_k and leaves b as it was.
            d = min(b - a[k] - rest - safety, -a[k])
            if d < -a[k]:
                d = min(d, -a[k] - floor)
            if d < MIN_SHARE * -a[k]:
                continue
            a[k] += d  # the greatest term stays 0, at y = 0
        total = float(terms.sum())
        count += 1
    return a, b, count
