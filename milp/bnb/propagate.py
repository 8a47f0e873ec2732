"""Bound propagation on the rows (activity-based), vectorised over the nonzeros.

For a row ``rl <= Σ a_j x_j <= ru`` and the box of a node, the least activity
of the other columns bounds each column: with ``a_j > 0``,

    x_j <= (ru − minact_{−j}) / a_j      and      x_j >= (rl − maxact_{−j}) / a_j,

(the sides swap for ``a_j < 0``), where ``minact_{−j}`` is the row's least
activity without column j. An integer column's new bound is rounded inwards.
A row whose least activity exceeds ``ru`` (or greatest is below ``rl``) proves
the node infeasible without an LP. This is how a region boolean δ of a
piecewise-linear approximation gets fixed to 0 once the node's bounds on x
leave the region's interval (rules 19a/19b).

Piecewise-linear structures (:meth:`milp.model.Model.add_structure`, written
by :func:`milp.rules.piecewise_linear`) add one more rule per round: a region
boolean δᵢ is fixed to 0 once the node's bounds on x miss the region's
interval [x_{i−1}, x_i]. The rows imply it, but a single row cannot see it for
the regions below x (their exclusion needs z's lower bound, which only δᵢ = 1
gives).

The congruences the presolve found on integer equalities (:mod:`milp.bnb.lattice`,
``x_j ≡ r_j (mod m_j)``) round the bounds of their columns to the class in every round:
a branch ``w <= 2`` on a column with ``w ≡ 3 (mod 4)`` is empty at once.

Only integer columns' tightened bounds are handed to the LP; continuous ones
are used within the rounds only (valid, but an LP fed bounds computed by
floating-point sums can turn a feasible node numerically infeasible).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from .problem import Problem

#: Propagation rounds per node (each round is a few passes over the nonzeros).
MAX_ROUNDS = 20
#: Propagation stops after a round that fixed nothing integer and shrank no continuous
#: domain by this share of its width.
TAIL_SHRINK = 0.6
#: Up to this many regions (piecewise-linear records and implications) are all checked in
#: every round; beyond, only those of the columns whose bounds moved.
REGIONS_CHECKED_WHOLE = 4096
#: A new integer bound is taken if it moves by at least this much after rounding ...
_INT_SLACK = 1e-6
#: ... beyond the rounding its float arithmetic may carry: this many roundoffs (2⁻⁵³) per
#: term of the row's magnitude (its terms over the root box and its side) over the
#: column's coefficient. At activities of 1e10 a bound computed as (side − residual)/a is
#: off by 1e-5 or more, and a bound floored without this allowance cut off the integer
#: the row holds exactly.
ROUNDING_UNITS = 4
#: Node propagation is judged after this many nodes (see NodePropagation) ...
JUDGED_AFTER_NODES = 200
#: ... and kept if it proved a node infeasible or fixed at least this many integer bounds
#: per node on average.
KEPT_FIXINGS_PER_NODE = 2.0


def _ranges(starts: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    """The concatenation of ``arange(s, s + l)`` for each pair."""
    total = int(lengths.sum())
    if total == 0:
        return np.zeros(0, dtype=np.int64)
    offsets = np.cumsum(lengths) - lengths
    return np.repeat(starts - offsets, lengths) + np.arange(total)


@dataclass
class Propagated:
    """The outcome at a node: infeasible, or the integer columns whose bounds moved."""

    infeasible: bool
    cols: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    box: tuple[np.ndarray, np.ndarray] | None = None
    """Every column's propagated bounds, continuous ones included: valid for any sub-box,
    so a child node can start its propagation from it (``run(..., start=box)``)."""


class NodePropagation:
    """Whether the search propagates at its nodes: the rule that switches it off where it
    does not pay.

    Propagation costs about as much as a node's LP on small models. It pays when it proves
    nodes infeasible without their LP, or fixes many integer columns (the region booleans of
    a piecewise-linear approximation, which the LP would leave fractional). On a covering
    model (MIPLIB stein27) or a network design with general integers (bell3a) it proves
    nothing infeasible and fixes about one column per node, which the LP finds for itself:
    the tree is the same without it. So the first :data:`JUDGED_AFTER_NODES` nodes are
    propagated and counted; after them propagation goes on only if it proved a node
    infeasible or fixed :data:`KEPT_FIXINGS_PER_NODE` integer bounds per node or more. The
    root's propagation and the dives' are not affected.
    """

    def __init__(self) -> None:
        self.nodes = 0
        self.infeasible = 0
        self.fixings = 0
        self.on = True

    def wanted(self) -> bool:
        """Whether to propagate at the next node."""
        return self.on

    def record(self, infeasible: bool, fixings: int) -> None:
        """Count one propagated node; judge once JUDGED_AFTER_NODES are counted."""
        self.nodes += 1
        self.infeasible += int(infeasible)
        self.fixings += fixings
        if self.nodes == JUDGED_AFTER_NODES:
            self.on = (self.infeasible > 0
                       or self.fixings >= KEPT_FIXINGS_PER_NODE * self.nodes)


def _propagated_rows(problem: Problem) -> sp.csr_matrix:
    """The rows propagation reads (:attr:`Problem.propagated_rows`), duplicates summed."""
    A = problem.data.A.tocsr()
    rows = problem.propagated_rows
    if rows is not None and rows < A.shape[0]:
        A = A[:rows]
    A.sum_duplicates()
    return A


def _regions(problem: Problem) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Every region's x, boolean, and interval ends: the piecewise-linear structures' (a
    boolean the presolve removed, −1, left out with its interval), then the implications."""
    region_x, region_delta, region_lo, region_hi = [], [], [], []
    for st in problem.structures:
        if st.get("kind") != "piecewise-linear" or int(st["x"]) < 0:
            continue
        deltas = np.asarray(st["deltas"], dtype=np.int64)
        bx = np.asarray(st["breakpoints_x"], dtype=float)
        present = deltas >= 0
        region_x.append(np.full(int(present.sum()), int(st["x"]), dtype=np.int64))
        region_delta.append(deltas[present])
        region_lo.append(bx[:-1][present])
        region_hi.append(bx[1:][present])
    implied = problem.implied
    if implied is not None and implied.size:
        if implied.n != problem.n:
            raise ValueError(f"Problem.implied is over {implied.n} columns, the problem "
                             f"has {problem.n}: remap it (ImpliedBounds.remapped)")
        region_x.append(implied.column)
        region_delta.append(implied.delta)
        region_lo.append(implied.lower)
        region_hi.append(implied.upper)
    if not region_x or not sum(part.size for part in region_x):
        return np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0), np.zeros(0)
    return (np.concatenate(region_x), np.concatenate(region_delta), np.concatenate(region_lo),
            np.concatenate(region_hi))


class Propagator:
    """Activity-based bound tightening over one problem's rows."""

    def __init__(self, problem: Problem, feas_tol: float):
        A = _propagated_rows(problem)
        self.m = A.shape[0]
        self.row = np.repeat(np.arange(self.m), np.diff(A.indptr))
        self.col = A.indices.astype(np.int64)
        self.a = A.data.astype(float)
        self.rl = problem.data.row_lower[: self.m]
        self.ru = problem.data.row_upper[: self.m]
        self.is_int = np.zeros(problem.n, dtype=bool)
        self.is_int[problem.int_idx] = True
        self.tol = feas_tol
        # x_j ≡ r_j (mod m_j) of the presolve's integer equalities (milp.bnb.lattice).
        self.congruences = problem.congruences
        self.pos = self.a > 0
        self.enabled = self.a.size > 0
        self._set_tolerances(problem, np.diff(A.indptr), feas_tol)
        self._group_by_column()
        # Where each row's nonzeros are (CSR order), for the incremental update of the
        # activities after a round.
        self.row_ptr = A.indptr.astype(np.int64)
        self.n = problem.n
        self._set_regions(problem)

    def _set_tolerances(self, problem: Problem, lengths: np.ndarray, feas_tol: float) -> None:
        """The rows' scales for the infeasibility test (``scale_u``, ``scale_l``) and the
        rounding each nonzero's bounds may carry (``bound_rounding``, see
        :data:`ROUNDING_UNITS`): per row the same for its activity."""
        finite_ru = np.where(np.isfinite(self.ru), self.ru, 0.0)
        finite_rl = np.where(np.isfinite(self.rl), self.rl, 0.0)
        extent = np.maximum(np.abs(problem.lower), np.abs(problem.upper))[self.col]
        with np.errstate(invalid="ignore"):
            terms = np.abs(self.a) * extent
        magnitude = np.bincount(self.row, np.where(np.isfinite(terms), terms, 0.0),
                                minlength=self.m).astype(float)
        magnitude += np.maximum(np.abs(finite_ru), np.abs(finite_rl))
        row_rounding = ROUNDING_UNITS * (lengths.astype(float) + 3) * magnitude * 2.0**-53
        self.scale_u = feas_tol * np.maximum(1.0, np.abs(finite_ru)) + row_rounding
        self.scale_l = feas_tol * np.maximum(1.0, np.abs(finite_rl)) + row_rounding
        with np.errstate(divide="ignore"):
            self.bound_rounding = row_rounding[self.row] / np.abs(self.a)

    def _group_by_column(self) -> None:
        """The nonzeros grouped by column, for a per-column min/max by reduceat (ufunc.at is
        several times slower)."""
        self.by_col = np.argsort(self.col, kind="stable")
        sorted_cols = self.col[self.by_col]
        self.col_starts = np.flatnonzero(np.r_[True, sorted_cols[1:] != sorted_cols[:-1]])
        self.col_present = sorted_cols[self.col_starts] if sorted_cols.size else sorted_cols

    def _set_regions(self, problem: Problem) -> None:
        """The regions (δ = 1 puts x in [lo, hi]) of the piecewise-linear structures and the
        implications, checked when x's bounds move: the entries sorted by x, with each
        column's range, so a round reads only the moved columns'."""
        region_x, region_delta, region_lo, region_hi = _regions(problem)
        order = np.argsort(region_x, kind="stable")
        self.region_x = region_x[order]
        self.region_delta = region_delta[order]
        self.region_lo = region_lo[order]
        self.region_hi = region_hi[order]
        self.region_ptr = np.searchsorted(self.region_x, np.arange(self.n + 1))
        self.region_cols = np.zeros(self.n, dtype=bool)
        self.region_cols[self.region_x] = True

    def _activity(
        self, lower: np.ndarray, upper: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Per nonzero: least and greatest contribution; per row: finite sums and inf counts."""
        cmin, cmax = self._contributions(lower, upper, slice(None))
        inf_min = np.isinf(cmin)
        inf_max = np.isinf(cmax)
        m = self.m
        smin = np.bincount(self.row, np.where(inf_min, 0.0, cmin), m)
        smax = np.bincount(self.row, np.where(inf_max, 0.0, cmax), m)
        nmin = np.bincount(self.row, inf_min, m)
        nmax = np.bincount(self.row, inf_max, m)
        return cmin, cmax, smin, smax, nmin, nmax

    def _contributions(
        self, lower: np.ndarray, upper: np.ndarray, nz: slice | np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """The least and greatest a_j·x_j of the nonzeros ``nz`` over the box."""
        a, pos, col = self.a[nz], self.pos[nz], self.col[nz]
        lo, hi = lower[col], upper[col]
        with np.errstate(invalid="ignore"):
            return np.where(pos, a * lo, a * hi), np.where(pos, a * hi, a * lo)

    def _update_activity(
        self,
        changed: np.ndarray,
        lo: np.ndarray,
        hi: np.ndarray,
        act: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray],
        finite_box: bool = False,
    ) -> tuple[np.ndarray, np.ndarray]:
        """Bring ``act`` (in place) up to date after the columns ``changed`` moved.

        Returns the rows whose activity was recomputed and their nonzeros (in CSR order):
        the only rows that can give new bounds in the next round. Each touched row's sums
        are recomputed from its contributions, not updated by differences, so that no
        round-off accumulates over the rounds.
        """
        cmin, cmax, smin, smax, nmin, nmax = act
        # Masks over columns and rows, not sorting: O(nonzeros) passes are faster here
        # than np.unique and index ranges (a fifth of the propagation's time, II-4).
        col_mask = np.zeros(self.n, dtype=bool)
        col_mask[changed] = True
        nz = np.flatnonzero(col_mask[self.col])
        cmin[nz], cmax[nz] = self._contributions(lo, hi, nz)
        row_mask = np.zeros(self.m, dtype=bool)
        row_mask[self.row[nz]] = True
        rows = np.flatnonzero(row_mask)
        sub = np.flatnonzero(row_mask[self.row])
        lengths = self.row_ptr[rows + 1] - self.row_ptr[rows]
        seg = np.cumsum(lengths) - lengths
        if finite_box:  # no infinite contribution to count (see run)
            smin[rows] = np.add.reduceat(cmin[sub], seg)
            smax[rows] = np.add.reduceat(cmax[sub], seg)
            return rows, sub
        inf_min, inf_max = np.isinf(cmin[sub]), np.isinf(cmax[sub])
        smin[rows] = np.add.reduceat(np.where(inf_min, 0.0, cmin[sub]), seg)
        smax[rows] = np.add.reduceat(np.where(inf_max, 0.0, cmax[sub]), seg)
        nmin[rows] = np.add.reduceat(inf_min.astype(np.int64), seg)
        nmax[rows] = np.add.reduceat(inf_max.astype(np.int64), seg)
        return rows, sub

    def _regions(
        self,
        lo: np.ndarray,
        hi: np.ndarray,
        new_lo: np.ndarray,
        new_hi: np.ndarray,
        pending: np.ndarray | None,
    ) -> np.ndarray | None:
        """Fix to 0 (in ``new_hi``) each δ whose region misses its column's new bounds.

        Checks the columns whose bounds this round moved (lo, hi → new_lo, new_hi) and the
        ``pending`` ones (None: every column), or every region when they are few; returns
        the columns of the δs it moved, whose own regions the next round checks (None when
        the next round checks every region).
        """
        whole = self.region_x.size <= REGIONS_CHECKED_WHOLE
        if whole or pending is None:
            ent = slice(None)
        else:
            check = pending | (new_lo != lo) | (new_hi != hi)
            cols = np.flatnonzero(check & self.region_cols)
            starts = self.region_ptr[cols]
            lengths = self.region_ptr[cols + 1] - starts
            ent = _ranges(starts, lengths)
        x = self.region_x[ent]
        x_lo, x_hi = new_lo[x], new_hi[x]
        with np.errstate(invalid="ignore"):
            slack = self.tol * np.maximum(1.0, np.maximum(np.abs(x_lo), np.abs(x_hi)))
            outside = (self.region_hi[ent] < x_lo - slack) | (self.region_lo[ent] > x_hi + slack)
        out_deltas = self.region_delta[ent][outside]
        if whole:  # every region is checked again in the next round
            new_hi[out_deltas] = np.minimum(new_hi[out_deltas], 0.0)
            return None
        moved = np.zeros(self.n, dtype=bool)
        moved[out_deltas[new_hi[out_deltas] > 0.0]] = True
        new_hi[out_deltas] = np.minimum(new_hi[out_deltas], 0.0)
        return moved

    def run(
        self,
        lower: np.ndarray,
        upper: np.ndarray,
        start: tuple[np.ndarray, np.ndarray] | None = None,
    ) -> Propagated:
        """Tighten copies of the node's bounds; report infeasibility or the integer changes.

        ``start`` is the propagated box of an enclosing node (the parent's
        :attr:`Propagated.box`): its bounds hold here too, so the rounds begin
        from it, on the rows of the columns whose bounds differ from it only.

        A round: each nonzero's candidate bounds from its row's residual activity
        (:meth:`_candidates`), the tightest per column kept where they tighten
        (:meth:`_tightened`), the regions of piecewise-linear structures checked, and the
        activities of the rows of the columns that moved updated. The rounds stop at
        :data:`MAX_ROUNDS`, when nothing moves, at an empty row or crossed bounds
        (infeasible), or after a round in the creeping tail (:meth:`_in_the_tail`).
        """
        lo0, hi0 = lower, upper
        empty = np.zeros(0, dtype=np.int64)
        if not self.enabled:
            return Propagated(False, empty, lo0, hi0)
        lo, hi, sub, pending = self._start_box(lower, upper, start)
        act = self._activity(lo, hi)
        if self._empty_rows(act, None):
            return Propagated(True, empty, lo0, hi0)
        # In a finite box (every bound of the paper's models) no contribution is infinite:
        # the rounds then skip the bookkeeping of infinite residuals. An infinite row side
        # needs none either: (±inf − residual)/a is an infinite bound of the harmless sign.
        finite_box = bool(np.isfinite(lo).all() and np.isfinite(hi).all())
        for _ in range(MAX_ROUNDS):
            # Only rows whose activity moved since the last round can give new bounds (the
            # others' were applied then): their nonzeros, sub, are the ones worked on.
            lb_cand, ub_cand = self._candidates(sub, act, finite_box)
            new_lo, new_hi = self._tightened(lo, hi, sub, lb_cand, ub_cand)
            if self.region_x.size:
                pending = self._regions(lo, hi, new_lo, new_hi, pending)
            if np.any(new_lo > new_hi + self.tol * np.maximum(1.0, np.abs(new_hi))):
                return Propagated(True, empty, lo0, hi0)
            new_lo = np.minimum(new_lo, new_hi)  # a continuous crossing within tolerance
            changed = np.flatnonzero((new_hi < hi) | (new_lo > lo))
            if not changed.size:
                break
            tail = self._in_the_tail(lo, hi, new_lo, new_hi, changed)
            lo, hi = new_lo, new_hi
            if tail:
                break
            rows, sub = self._update_activity(changed, lo, hi, act, finite_box)
            if self._empty_rows(act, rows):
                return Propagated(True, empty, lo0, hi0)
        moved = np.flatnonzero(self.is_int & ((lo > lo0) | (hi < hi0)))
        out_lo, out_hi = lo0.copy(), hi0.copy()
        out_lo[moved], out_hi[moved] = lo[moved], hi[moved]
        return Propagated(False, moved, out_lo, out_hi, (lo, hi))

    def _start_box(self, lower: np.ndarray, upper: np.ndarray,
                   start: tuple[np.ndarray, np.ndarray] | None
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray | None]:
        """The box the rounds begin from (copies), the nonzeros of the first round, and the
        columns whose regions are yet to be checked against their bounds (None: all)."""
        if start is None:
            return lower.copy(), upper.copy(), np.arange(self.a.size), None
        lo, hi = np.maximum(lower, start[0]), np.minimum(upper, start[1])
        moved_cols = (lo != start[0]) | (hi != start[1])
        dirty_rows = np.zeros(self.m, dtype=bool)
        dirty_rows[self.row[moved_cols[self.col]]] = True
        return lo, hi, np.flatnonzero(dirty_rows[self.row]), moved_cols.copy()

    def _empty_rows(self, act: tuple[np.ndarray, ...], rows: np.ndarray | None) -> bool:
        """Whether a row (of ``rows``; None: every row) cannot hold in the box: its least
        activity above its upper side, or its largest below its lower side."""
        _, _, smin, smax, nmin, nmax = act
        if rows is None:
            return bool(np.any((nmin == 0) & (smin > self.ru + self.scale_u)) or np.any(
                (nmax == 0) & (smax < self.rl - self.scale_l)))
        return bool(np.any((nmin[rows] == 0)
                           & (smin[rows] > self.ru[rows] + self.scale_u[rows]))
                    or np.any((nmax[rows] == 0)
                              & (smax[rows] < self.rl[rows] - self.scale_l[rows])))

    def _candidates(self, sub: np.ndarray, act: tuple[np.ndarray, ...], finite_box: bool
                    ) -> tuple[np.ndarray, np.ndarray]:
        """For each nonzero of ``sub``, the lower and upper bound its row's sides imply on its
        column given the others' activity (an integer column's by a rounding margin)."""
        cmin_all, cmax_all, smin, smax, nmin, nmax = act
        r, a, c = self.row[sub], self.a[sub], self.col[sub]
        cmin, cmax, pos = cmin_all[sub], cmax_all[sub], self.pos[sub]
        if finite_box:
            with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
                from_u = (self.ru[r] - (smin[r] - cmin)) / a
                from_l = (self.rl[r] - (smax[r] - cmax)) / a
            ub_cand = np.where(pos, from_u, from_l)
            lb_cand = np.where(pos, from_l, from_u)
        else:
            # Residual activity of the other columns, where it is finite.
            inf_min_here = np.isinf(cmin)
            inf_max_here = np.isinf(cmax)
            res_min_ok = (nmin[r] - inf_min_here) == 0
            res_max_ok = (nmax[r] - inf_max_here) == 0
            with np.errstate(invalid="ignore", divide="ignore"):
                res_min = smin[r] - np.where(inf_min_here, 0.0, cmin)
                res_max = smax[r] - np.where(inf_max_here, 0.0, cmax)
                from_u = (self.ru[r] - res_min) / a  # bound on x_j from the upper side
                from_l = (self.rl[r] - res_max) / a  # ... from its lower side
            ok_u = res_min_ok & np.isfinite(self.ru[r])
            ok_l = res_max_ok & np.isfinite(self.rl[r])
            # a > 0: from_u is an upper bound, from_l a lower bound; a < 0: swapped.
            ub_cand = np.where(pos, np.where(ok_u, from_u, np.inf),
                               np.where(ok_l, from_l, np.inf))
            lb_cand = np.where(
                pos, np.where(ok_l, from_l, -np.inf), np.where(ok_u, from_u, -np.inf)
            )
        # An integer bound is floored: the float error must not cross an integer. (A
        # continuous one moves only by a clear margin, in _tightened.)
        rounding = np.where(self.is_int[c], self.bound_rounding[sub], 0.0)
        return lb_cand - rounding, ub_cand + rounding

    def _tightened(self, lo: np.ndarray, hi: np.ndarray, sub: np.ndarray,
                   lb_cand: np.ndarray, ub_cand: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The box with each column's tightest candidate: integer bounds rounded (and to
        their congruences), continuous ones moved only by a clear margin (no creeping)."""
        c = self.col[sub]
        new_hi = hi.copy()
        new_lo = lo.copy()
        if sub.size == self.a.size:  # every nonzero: per column by reduceat
            cp = self.col_present
            new_hi[cp] = np.minimum(
                hi[cp], np.minimum.reduceat(ub_cand[self.by_col], self.col_starts))
            new_lo[cp] = np.maximum(
                lo[cp], np.maximum.reduceat(lb_cand[self.by_col], self.col_starts))
        else:
            np.minimum.at(new_hi, c, ub_cand)
            np.maximum.at(new_lo, c, lb_cand)
        ints = self.is_int
        new_hi[ints] = np.floor(new_hi[ints] + _INT_SLACK)
        new_lo[ints] = np.ceil(new_lo[ints] - _INT_SLACK)
        if self.congruences is not None:
            self.congruences.round_bounds(new_lo, new_hi)
        cont = ~ints
        margin = 1e-6 * np.maximum(1.0, np.abs(np.where(np.isfinite(hi), hi, 0.0)))
        keep_hi = cont & ~(new_hi < hi - margin)
        new_hi[keep_hi] = hi[keep_hi]
        margin = 1e-6 * np.maximum(1.0, np.abs(np.where(np.isfinite(lo), lo, 0.0)))
        keep_lo = cont & ~(new_lo > lo + margin)
        new_lo[keep_lo] = lo[keep_lo]
        return new_lo, new_hi

    def _in_the_tail(self, lo: np.ndarray, hi: np.ndarray, new_lo: np.ndarray,
                     new_hi: np.ndarray, changed: np.ndarray) -> bool:
        """Whether the round moved no integer bound and shrank no continuous domain by
        :data:`TAIL_SHRINK` or more: the creeping tail of a chain of rows, to stop after
        (MIPLIB bell3a: 480 -> 820 nodes/s, the same tree; the paper's models unchanged,
        whose chains mass -> n² -> regions move by far more)."""
        width = hi[changed] - lo[changed]
        with np.errstate(invalid="ignore", divide="ignore"):
            shrink = (hi[changed] - new_hi[changed] + new_lo[changed] - lo[changed]) / width
        return not (self.is_int[changed].any()
                    or np.any(~np.isfinite(width) | (shrink >= TAIL_SHRINK)))
