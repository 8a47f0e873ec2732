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

Only integer columns' tightened bounds are handed to the LP; continuous ones
are used within the rounds only (valid, but an LP fed bounds computed by
floating-point sums can turn a feasible node numerically infeasible).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .problem import Problem

#: Propagation rounds per node (each round is a few passes over the nonzeros).
MAX_ROUNDS = 20
#: A new integer bound is taken if it moves by at least this much after rounding.
_INT_SLACK = 1e-6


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


class Propagator:
    """Activity-based bound tightening over one problem's rows."""

    def __init__(self, problem: Problem, feas_tol: float):
        A = problem.data.A.tocsr()
        A.sum_duplicates()
        self.m = A.shape[0]
        self.row = np.repeat(np.arange(self.m), np.diff(A.indptr))
        self.col = A.indices.astype(np.int64)
        self.a = A.data.astype(float)
        self.rl = problem.data.row_lower
        self.ru = problem.data.row_upper
        self.is_int = np.zeros(problem.n, dtype=bool)
        self.is_int[problem.int_idx] = True
        self.tol = feas_tol
        self.pos = self.a > 0
        self.enabled = self.a.size > 0
        # The nonzeros grouped by column, for a per-column min/max by reduceat (ufunc.at is
        # several times slower).
        self.by_col = np.argsort(self.col, kind="stable")
        sorted_cols = self.col[self.by_col]
        self.col_starts = np.flatnonzero(np.r_[True, sorted_cols[1:] != sorted_cols[:-1]])
        self.col_present = sorted_cols[self.col_starts] if sorted_cols.size else sorted_cols
        self.pwl = [
            (int(st["x"]), np.asarray(st["deltas"], dtype=np.int64),
             np.asarray(st["breakpoints_x"], dtype=float))
            for st in getattr(problem.model, "structures", [])
            if st.get("kind") == "piecewise-linear"
        ]

    def _activity(
        self, lower: np.ndarray, upper: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Per nonzero: least and greatest contribution; per row: finite sums and inf counts."""
        lo, hi = lower[self.col], upper[self.col]
        with np.errstate(invalid="ignore"):
            cmin = np.where(self.pos, self.a * lo, self.a * hi)
            cmax = np.where(self.pos, self.a * hi, self.a * lo)
        inf_min = np.isinf(cmin)
        inf_max = np.isinf(cmax)
        m = self.m
        smin = np.bincount(self.row, np.where(inf_min, 0.0, cmin), m)
        smax = np.bincount(self.row, np.where(inf_max, 0.0, cmax), m)
        nmin = np.bincount(self.row, inf_min, m)
        nmax = np.bincount(self.row, inf_max, m)
        return cmin, cmax, smin, smax, nmin, nmax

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
        """
        lo0, hi0 = lower, upper
        empty = np.zeros(0, dtype=np.int64)
        if not self.enabled:
            return Propagated(False, empty, lo0, hi0)
        first_sub = None
        if start is None:
            lo, hi = lower.copy(), upper.copy()
        else:
            lo, hi = np.maximum(lower, start[0]), np.minimum(upper, start[1])
            moved_cols = (lo != start[0]) | (hi != start[1])
            dirty_rows = np.zeros(self.m, dtype=bool)
            dirty_rows[self.row[moved_cols[self.col]]] = True
            first_sub = np.flatnonzero(dirty_rows[self.row])
        # The rows' scale for the infeasibility test does not change between rounds.
        scale_u = self.tol * np.maximum(1.0, np.abs(np.where(np.isfinite(self.ru), self.ru, 0)))
        scale_l = self.tol * np.maximum(1.0, np.abs(np.where(np.isfinite(self.rl), self.rl, 0)))
        prev = None
        for _ in range(MAX_ROUNDS):
            cmin, cmax, smin, smax, nmin, nmax = self._activity(lo, hi)
            if np.any((nmin == 0) & (smin > self.ru + scale_u)) or np.any(
                (nmax == 0) & (smax < self.rl - scale_l)
            ):
                return Propagated(True, empty, lo0, hi0)
            # Only rows whose activity moved since the last round can give new bounds (the
            # others' were applied then): their nonzeros are the ones worked on below.
            if prev is None:
                sub = np.arange(self.a.size) if first_sub is None else first_sub
            else:
                dirty = ((smin != prev[0]) | (smax != prev[1]) | (nmin != prev[2])
                         | (nmax != prev[3]))
                sub = np.flatnonzero(dirty[self.row])
            prev = (smin, smax, nmin, nmax)
            r, a, c = self.row[sub], self.a[sub], self.col[sub]
            cmin, cmax, pos = cmin[sub], cmax[sub], self.pos[sub]
            # Residual activity of the other columns, where it is finite.
            inf_min_here = np.isinf(cmin)
            inf_max_here = np.isinf(cmax)
            res_min_ok = (nmin[r] - inf_min_here) == 0
            res_max_ok = (nmax[r] - inf_max_here) == 0
            with np.errstate(invalid="ignore", divide="ignore"):
                res_min = smin[r] - np.where(inf_min_here, 0.0, cmin)
                res_max = smax[r] - np.where(inf_max_here, 0.0, cmax)
                from_u = (self.ru[r] - res_min) / a  # bound on x_j from the row's upper side
                from_l = (self.rl[r] - res_max) / a  # ... from its lower side
            ok_u = res_min_ok & np.isfinite(self.ru[r])
            ok_l = res_max_ok & np.isfinite(self.rl[r])
            # a > 0: from_u is an upper bound, from_l a lower bound; a < 0: swapped.
            ub_cand = np.where(pos, np.where(ok_u, from_u, np.inf), np.where(ok_l, from_l, np.inf))
            lb_cand = np.where(
                pos, np.where(ok_l, from_l, -np.inf), np.where(ok_u, from_u, -np.inf)
            )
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
            # Continuous bounds move only by a clear margin (no creeping).
            cont = ~ints
            margin = 1e-6 * np.maximum(1.0, np.abs(np.where(np.isfinite(hi), hi, 0.0)))
            keep_hi = cont & ~(new_hi < hi - margin)
            new_hi[keep_hi] = hi[keep_hi]
            margin = 1e-6 * np.maximum(1.0, np.abs(np.where(np.isfinite(lo), lo, 0.0)))
            keep_lo = cont & ~(new_lo > lo + margin)
            new_lo[keep_lo] = lo[keep_lo]
            for xj, deltas, bx in self.pwl:
                x_lo, x_hi = new_lo[xj], new_hi[xj]
                slack = self.tol * max(1.0, abs(x_lo), abs(x_hi))
                outside = (bx[1:] < x_lo - slack) | (bx[:-1] > x_hi + slack)
                new_hi[deltas[outside]] = np.minimum(new_hi[deltas[outside]], 0.0)
            if np.any(new_lo > new_hi + self.tol * np.maximum(1.0, np.abs(new_hi))):
                return Propagated(True, empty, lo0, hi0)
            new_lo = np.minimum(new_lo, new_hi)  # a continuous crossing within tolerance
            changed = (new_hi < hi) | (new_lo > lo)
            if not changed.any():
                break
            lo, hi = new_lo, new_hi
        moved = np.flatnonzero(self.is_int & ((lo > lo0) | (hi < hi0)))
        out_lo, out_hi = lo0.copy(), hi0.copy()
        out_lo[moved], out_hi[moved] = lo[moved], hi[moved]
        return Propagated(False, moved, out_lo, out_hi, (lo, hi))
