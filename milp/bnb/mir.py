"""Complemented mixed-integer rounding (c-MIR) cuts from the rows and their aggregations.

The construction (Marchand and Wolsey, "Aggregation and mixed integer rounding to solve
MIPs", Operations Research 49, 2001), for one inequality ``Σ a_j x_j <= β`` valid for
the whole tree (a row side, or a sum of row sides with multipliers of the right sign):

1. **Continuous columns** are written as a distance ``s_j >= 0`` from a bound: the simple
   bounds ``x_j = l_j + s_j`` or ``x_j = u_j − s_j``, or a *variable bound* read off a
   two-column row, ``x_j = v·y + d − s_j`` (``x_j <= v·y + d``, y binary) or
   ``x_j = v·y + d + s_j``; the bound nearest the LP point is taken (the smaller s_j*,
   the stronger the cut). A variable bound moves ``a_j v`` onto y: this is how a flow
   ``x <= u·y`` on a fixed-charge arc enters the cut, as in a flow cover.
2. **Integer columns** are shifted to ``z_j = x_j − l_j`` or complemented,
   ``z_j = u_j − x_j``, whichever bound is nearer the LP point (finite bounds needed).
   The inequality now reads ``Σ g_j z_j + Σ c_j s_j <= β'`` with ``z, s >= 0``.
3. **Rounding.** For a divisor δ > 0 with ``f0 = frac(β'/δ)`` away from 0 and 1, every
   integer point satisfies the MIR inequality

       Σ (⌊g_j/δ⌋ + max(0, f_j − f0)/(1 − f0)) z_j + Σ_{c_j<0} c_j s_j / (δ(1 − f0))
         <= ⌊β'/δ⌋,            f_j = frac(g_j/δ),

   (Nemhauser and Wolsey 1990; the terms with ``c_j > 0`` are dropped, which relaxes).
   δ is tried from the coefficients of the integer columns strictly inside their bounds
   at the LP point, then halved up to three times; the most efficacious cut wins.
4. Substituting back gives a row over the model's columns, cleaned as the GMI cuts are
   (:func:`milp.bnb.gomory._cleaned`: noise dropped, coefficients more than 10⁶ below the
   largest moved to the right-hand side at their worst bound, the right-hand side relaxed).

**Aggregation.** When a row gives no cut, a continuous column strictly inside its bounds
at the LP point (the farthest from them) is eliminated by adding a multiple of another row
holding it, up to :data:`MAX_AGGREGATION` rows: a flow balance summed with its arcs' rows
is where lot-sizing and network design cuts come from.

Every step uses bounds that hold in the whole tree (the root's) and rows of the model, so
each cut is valid everywhere and is added for the whole tree.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.sparse as sp

from .gomory import _cleaned

#: Rows aggregated into one base inequality at most.
MAX_AGGREGATION = 5
#: At most this many base rows are tried per round (the tightest at the LP point first).
MAX_BASE_ROWS = 500
#: β'/δ must have a fractional part in [MIN_FRACTION, 1 − MIN_FRACTION].
MIN_FRACTION = 0.01
#: ... and |β'/δ| at most this (a huge ratio rounds nothing but noise).
MAX_RATIO = 1e6
#: Divisors tried per base inequality (largest LP activity first), each halved this often.
MAX_DIVISORS = 8
HALVINGS = 3
#: At most this many integers are tried for complementing once δ is chosen.
MAX_FLIPS = 10
#: ... one flip per sweep, at most this many sweeps.
MAX_FLIP_SWEEPS = 3
#: A cut is kept when it cuts the LP point by at least this distance (violation / norm).
MIN_EFFICACY = 1e-4
#: Coefficients below this are zero.
ZERO = 1e-12
#: A value within this of an integer is integral (an integer column, a z*).
INTEGRAL = 1e-6
#: A continuous column can be eliminated by aggregation when its s* exceeds this.
INSIDE = 1e-6
#: A row side is a base candidate when its slack at the LP point is at most this
#: (relative to max(1, |side|)): slack rows give weak cuts.
TIGHT = 1e-6


class MirSeparator:
    """c-MIR cuts for one problem's rows and root bounds.

    Parameters
    ----------
    A, row_lower, row_upper : sparse matrix and arrays
        The rows the cuts may combine (the model's; not earlier cuts).
    lower, upper : numpy.ndarray
        Column bounds valid in the whole tree.
    is_int : numpy.ndarray
        Boolean mask of the integer columns.
    """

    def __init__(
        self,
        A: sp.csr_matrix,
        row_lower: np.ndarray,
        row_upper: np.ndarray,
        lower: np.ndarray,
        upper: np.ndarray,
        is_int: np.ndarray,
    ):
        self.A = sp.csr_matrix(A)
        self.A.sum_duplicates()
        self.row_of_entry = np.repeat(np.arange(self.A.shape[0]), np.diff(self.A.indptr))
        self.At = self.A.T.tocsr()
        self.rl, self.ru = row_lower, row_upper
        self.lower, self.upper = lower, upper
        self.is_int = is_int
        self.binary = is_int & (lower == 0.0) & (upper == 1.0)
        bounds = np.concatenate([lower[is_int], upper[is_int]])
        self.integral_bounds = bool(np.all(~np.isfinite(bounds) | (bounds == np.round(bounds))))
        self._variable_bounds()
        self.rounds_through = is_int.copy()
        self.rounds_through[self.vb_col] = True

    def _variable_bounds(self) -> None:
        """Rows ``a x + b y <= / >= r`` (x continuous, y binary) as x <= v·y + d or >=.

        Kept as arrays over the bounds found: column, binary, v, d and whether it is an
        upper bound (``vb_col``, ``vb_y``, ``vb_v``, ``vb_d``, ``vb_upper``).
        """
        A = self.A
        two = np.flatnonzero(np.diff(A.indptr) == 2)
        first = A.indptr[two]
        j, k = A.indices[first].astype(np.int64), A.indices[first + 1].astype(np.int64)
        aj, ak = A.data[first], A.data[first + 1]
        # Order each pair as (continuous x, binary y).
        swap = self.binary[j] & ~self.is_int[k]
        j, k = np.where(swap, k, j), np.where(swap, j, k)
        aj, ak = np.where(swap, ak, aj), np.where(swap, aj, ak)
        ok = self.binary[k] & ~self.is_int[j] & (aj != 0.0)
        two, j, k, aj, ak = two[ok], j[ok], k[ok], aj[ok], ak[ok]
        parts = []
        # a x + b y <= r  →  x <= (r − b y)/a if a > 0, x >= (r − b y)/a if a < 0.
        for r, upper_side in ((self.ru[two], True), (self.rl[two], False)):
            fin = np.isfinite(r)
            parts.append((j[fin], k[fin], -ak[fin] / aj[fin], r[fin] / aj[fin],
                          (aj[fin] > 0) == upper_side))
        self.vb_col = np.concatenate([p[0] for p in parts])
        self.vb_y = np.concatenate([p[1] for p in parts])
        self.vb_v = np.concatenate([p[2] for p in parts])
        self.vb_d = np.concatenate([p[3] for p in parts])
        self.vb_upper = np.concatenate([p[4] for p in parts])

    def _substitutions(self, x: np.ndarray) -> None:
        """Each continuous column's bound nearest x (step 1), for this round.

        ``sub_kind``: 0 ``x = l + s``, 1 ``x = u − s``, 2 ``x = v y + d + s``, 3 ``x = v y +
        d − s``, −1 no finite bound; ``sub_y``, ``sub_v``, ``sub_d`` the bound, ``sub_s``
        the distance s* (a variable bound wins a tie: it brings its binary into the cut).
        """
        n = x.size
        lower, upper = self.lower, self.upper
        with np.errstate(invalid="ignore"):
            d_lb = np.where(np.isfinite(lower), np.maximum(x - lower, 0.0), np.inf)
            d_ub = np.where(np.isfinite(upper), np.maximum(upper - x, 0.0), np.inf)
        kind = np.where(d_ub < d_lb, 1, 0)
        dist = np.minimum(d_lb, d_ub)
        kind[~np.isfinite(dist)] = -1
        sub_d = np.where(kind == 1, upper, lower)
        sub_y = np.full(n, -1, dtype=np.int64)
        sub_v = np.zeros(n)
        if self.vb_col.size:
            j, y = self.vb_col, self.vb_y
            at = self.vb_v * x[y] + self.vb_d
            e = np.maximum(np.where(self.vb_upper, at - x[j], x[j] - at), 0.0)
            # The nearest variable bound per column: sort by (column, distance).
            order = np.lexsort((e, j))
            first = np.r_[True, j[order][1:] != j[order][:-1]]
            best = order[first]
            jb = j[best]
            take = e[best] <= dist[jb]
            best, jb = best[take], jb[take]
            kind[jb] = np.where(self.vb_upper[best], 3, 2)
            sub_y[jb], sub_v[jb], sub_d[jb] = y[best], self.vb_v[best], self.vb_d[best]
            dist[jb] = e[best]
        kind[self.is_int] = -1
        self.sub_kind, self.sub_y, self.sub_v, self.sub_d = kind, sub_y, sub_v, sub_d
        self.sub_s = np.where(np.isfinite(dist), dist, 0.0)
        # The columns that bring a fractional integer into a base inequality: an integer
        # column fractional at x, or a continuous one whose variable bound's binary is.
        # With integral integer bounds, a base inequality without one has every z*
        # integral, and no MIR of it is violated (step 3 of _mir, tested up front).
        fractional = self.is_int & (np.abs(x - np.round(x)) > INTEGRAL)
        vb = kind >= 2
        fractional[vb] = fractional[sub_y[vb]]
        self.brings_fraction = fractional if self.integral_bounds else np.ones(n, dtype=bool)

    def separate(
        self, x: np.ndarray, max_cuts: int, max_rows: int | None = None
    ) -> list[tuple[np.ndarray, np.ndarray, float]]:
        """c-MIR cuts violated at the LP point x, as rows ``coefs·x[cols] <= rhs``.

        At most ``max_cuts`` cuts, from at most ``max_rows`` base rows (default
        :data:`MAX_BASE_ROWS`), the tightest at x first.
        """
        A, rl, ru = self.A, self.rl, self.ru
        self._substitutions(x)
        act = A @ x
        with np.errstate(invalid="ignore"):
            slack_u = (ru - act) / np.maximum(1.0, np.abs(np.where(np.isfinite(ru), ru, 0.0)))
            slack_l = (act - rl) / np.maximum(1.0, np.abs(np.where(np.isfinite(rl), rl, 0.0)))
        self.slack_u, self.slack_l = slack_u, slack_l  # inf where the side is absent
        # A row can give a cut through its integers or its variable bounds' binaries.
        has_int = np.bincount(self.row_of_entry, self.rounds_through[A.indices],
                              A.shape[0]) > 0
        slack = np.concatenate([slack_u, slack_l])
        row = np.tile(np.arange(A.shape[0]), 2)
        sign = np.repeat([1.0, -1.0], A.shape[0])
        ok = np.flatnonzero(np.tile(has_int, 2) & np.isfinite(slack) & (slack <= TIGHT))
        ok = ok[np.lexsort((row[ok], slack[ok]))]  # the tightest first, then by row
        ok = ok[:MAX_BASE_ROWS if max_rows is None else max_rows]
        # A row with no fractional integer and no continuous column to eliminate gives
        # nothing, neither itself (see _substitutions) nor aggregated (see _aggregate).
        useful = self.brings_fraction | ((self.sub_kind >= 0) & (self.sub_s > INSIDE))
        row_useful = np.bincount(self.row_of_entry, useful[A.indices], A.shape[0]) > 0
        ok = ok[row_useful[row[ok]]]
        cuts: list[tuple[np.ndarray, np.ndarray, float]] = []
        seen: set[bytes] = set()
        for i, side in zip(row[ok].tolist(), sign[ok].tolist(), strict=True):
            cut = self._from_row(i, side, x)
            if cut is None:
                continue
            key = cut[0].tobytes() + np.round(cut[1], 9).tobytes()
            if key in seen:
                continue
            seen.add(key)
            cuts.append(cut)
            if len(cuts) >= max_cuts:
                break
        return cuts

    def _row(self, i: int, sign: float) -> tuple[dict[int, float], float]:
        """Row side ``sign·A_i x <= sign·(upper or lower side)`` as (coefficients, rhs)."""
        s, e = self.A.indptr[i], self.A.indptr[i + 1]
        coef = dict(zip(self.A.indices[s:e].tolist(), (sign * self.A.data[s:e]).tolist(),
                        strict=True))
        rhs = sign * (self.ru[i] if sign > 0 else self.rl[i])
        return coef, rhs

    def _from_row(self, i: int, sign: float, x: np.ndarray):
        """A cut from row i's side (aggregated with others if needed), or None."""
        coef, rhs = self._row(i, sign)
        used = {i}
        for _ in range(MAX_AGGREGATION):
            cols = np.fromiter(coef.keys(), dtype=np.int64, count=len(coef))
            vals = np.fromiter(coef.values(), dtype=float, count=len(coef))
            if self.brings_fraction[cols].any():  # else no MIR of it is violated
                cut = self._mir(cols, vals, rhs, x)
                if cut is not None:
                    return cut
            step = self._aggregate(coef, rhs, cols, used)
            if step is None:
                return None
            coef, rhs = step
        return None

    def _aggregate(self, coef: dict[int, float], rhs: float, cols: np.ndarray,
                   used: set[int]):
        """Eliminate the continuous column farthest from its bounds by another row."""
        cont = cols[self.sub_kind[cols] >= 0]
        if cont.size == 0:
            return None
        far = cont[np.argsort(-self.sub_s[cont], kind="stable")]
        for j in far.tolist():
            if self.sub_s[j] <= INSIDE:
                return None
            a_j = coef[j]
            s, e = self.At.indptr[j], self.At.indptr[j + 1]
            # Add t·(row r) with t = −a_j / b, so that x_j cancels: its upper side for t > 0,
            # its lower side for t < 0 (an equality has both). Of the rows that can, the one
            # tightest at x (a slack row only weakens the sum).
            best_row = None
            for r, b in zip(self.At.indices[s:e].tolist(), self.At.data[s:e].tolist(),
                            strict=True):
                if r in used or b == 0.0:
                    continue
                t = -a_j / b
                slack = self.slack_u[r] if t > 0 else self.slack_l[r]
                if math.isfinite(slack) and (best_row is None or slack < best_row[0]):
                    best_row = (slack, r, t)
            if best_row is not None:
                _, r, t = best_row
                side = self.ru[r] if t > 0 else self.rl[r]
                new = dict(coef)
                rs, re_ = self.A.indptr[r], self.A.indptr[r + 1]
                for k, v in zip(self.A.indices[rs:re_].tolist(),
                                self.A.data[rs:re_].tolist(), strict=True):
                    new[k] = new.get(k, 0.0) + t * v
                new.pop(j, None)
                used.add(r)
                return {k: v for k, v in new.items() if abs(v) > ZERO}, rhs + t * side
        return None

    def _mir(self, cols: np.ndarray, vals: np.ndarray, rhs: float, x: np.ndarray):
        """Steps 1–4 on ``Σ vals·x[cols] <= rhs``: the best c-MIR cut, or None."""
        lower, upper = self.lower, self.upper
        cont = ~self.is_int[cols]
        cj, aj = cols[cont], vals[cont]
        kind = self.sub_kind[cj]
        if (kind < 0).any():
            return None  # a continuous column without a finite bound
        beta = rhs - float(aj @ self.sub_d[cj])
        c = np.where((kind == 0) | (kind == 2), aj, -aj)
        vb = kind >= 2
        # The integer part: the row's integers and the variable bounds' binaries.
        icols = np.concatenate([cols[~cont], self.sub_y[cj[vb]]])
        ivals = np.concatenate([vals[~cont], aj[vb] * self.sub_v[cj[vb]]])
        if icols.size == 0:
            return None
        order = np.argsort(icols, kind="stable")
        ints, g = icols[order], ivals[order]
        if vb.any():  # a variable bound's binary may be a row column too: add them up
            first = np.flatnonzero(np.r_[True, ints[1:] != ints[:-1]])
            ints, g = ints[first], np.add.reduceat(g, first)
        nz = np.abs(g) > ZERO
        ints, g = ints[nz], g[nz]
        if ints.size == 0:
            return None
        lo, hi, xi = lower[ints], upper[ints], x[ints]
        # Shift or complement each integer toward its nearer bound.
        comp = np.isfinite(hi) & (~np.isfinite(lo) | (hi - xi < xi - lo))
        if (~comp & ~np.isfinite(lo)).any():
            return None
        beta -= float(g[comp] @ hi[comp]) + float(g[~comp] @ lo[~comp])
        g_arr = np.where(comp, -g, g)
        z_arr = np.where(comp, hi - xi, xi - lo)
        if (np.abs(z_arr - np.round(z_arr)) <= INTEGRAL).all():
            # An integral (z*, s*) satisfies the inequality, so it satisfies every MIR of it.
            return None
        neg = c < 0
        neg_c, neg_s = c[neg], self.sub_s[cj[neg]]
        span = hi - lo
        # Divisors: the coefficients of integers strictly inside their range at x, the
        # ones of largest z* first.
        inside = np.flatnonzero((z_arr > 1e-6) & (span - z_arr > 1e-6)
                                & (np.abs(g_arr) > ZERO))
        deltas: list[float] = []
        for k in inside[np.argsort(-z_arr[inside], kind="stable")].tolist():
            dv = abs(float(g_arr[k]))
            if all(abs(dv - e) > 1e-9 * dv for e in deltas):
                deltas.append(dv)
            if len(deltas) >= MAX_DIVISORS:
                break
        if not deltas:
            return None
        trial = np.array(sorted({d / 2.0 ** h for d in deltas for h in range(HALVINGS + 1)}))
        ones = np.ones(trial.size)
        eff = _efficacy(g_arr * ones[:, None], z_arr * ones[:, None], neg_c, neg_s,
                        beta * ones, trial)
        if not np.isfinite(eff).any():
            return None
        k_best = int(np.argmax(eff))
        delta, best = float(trial[k_best]), float(eff[k_best])
        # Complement the integer whose flip strengthens the cut most, while one does
        # (Marchand and Wolsey's last step; every single flip scored at once).
        flip = np.flatnonzero(np.isfinite(span) & (z_arr > 1e-6))
        flip = flip[np.argsort(-z_arr[flip], kind="stable")][:MAX_FLIPS]
        for _ in range(MAX_FLIP_SWEEPS):
            if flip.size == 0:
                break
            F = flip.size
            g2 = np.repeat(g_arr[None, :], F, axis=0)
            z2 = np.repeat(z_arr[None, :], F, axis=0)
            rows = np.arange(F)
            g2[rows, flip] = -g_arr[flip]
            z2[rows, flip] = span[flip] - z_arr[flip]
            beta2 = beta - g_arr[flip] * span[flip]
            e2 = _efficacy(g2, z2, neg_c, neg_s, beta2, np.full(F, delta))
            k = int(np.argmax(e2))
            if not e2[k] > best + 1e-9:
                break
            j = int(flip[k])
            best, beta = float(e2[k]), float(beta2[k])
            g_arr, z_arr = g2[k], z2[k]
            comp[j] = not comp[j]
            flip = np.delete(flip, k)
        if not best >= MIN_EFFICACY:
            return None
        return self._cut(ints, g_arr, comp, cj, c, kind, beta, delta, x)

    def _cut(self, ints, g_arr, comp, cj, c, kind, beta, delta, x):
        """The MIR cut for δ in the model's columns, cleaned (a ``<=`` row), or None."""
        lower, upper = self.lower, self.upper
        b = beta / delta
        f0 = b - math.floor(b)
        q = g_arr / delta
        G = np.floor(q) + np.maximum(0.0, (q - np.floor(q)) - f0) / (1.0 - f0)
        out = np.zeros(x.size)
        # z = u − x where complemented, z = x − l otherwise.
        np.add.at(out, ints, np.where(comp, -G, G))
        rhs = float(math.floor(b)) - float(G[comp] @ upper[ints[comp]]) + float(
            G[~comp] @ lower[ints[~comp]])
        neg = c < 0
        k = c[neg] / (delta * (1.0 - f0))  # k · s_j on the left, for each such column
        j, kd = cj[neg], kind[neg]
        y, v, d = self.sub_y[j], self.sub_v[j], self.sub_d[j]
        # s = x − l (0), u − x (1), x − v y − d (2), v y + d − x (3).
        sx = np.where((kd == 0) | (kd == 2), 1.0, -1.0)
        np.add.at(out, j, k * sx)
        rhs += float(np.sum(k * sx * d))
        vb = kd >= 2
        np.add.at(out, y[vb], -k[vb] * sx[vb] * v[vb])
        # out·x <= rhs  ⟺  (−out)·x >= −rhs, the form _cleaned takes.
        return _cleaned(-out, -rhs, lower, upper, x)


def _efficacy(
    g: np.ndarray, z: np.ndarray, neg_c: np.ndarray, neg_s: np.ndarray, beta: np.ndarray,
    delta: np.ndarray,
) -> np.ndarray:
    """The MIR cut's efficacy at (z*, s*) per candidate (−inf where δ does not round).

    Row k of ``g`` and ``z`` (shifted integer coefficients and values), ``beta[k]`` and
    ``delta[k]`` are one candidate; ``neg_c`` and ``neg_s`` are the negative continuous
    coefficients and their s*, shared.
    """
    b = beta / delta
    with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
        f0 = b - np.floor(b)
        q = g / delta[:, None]
        fj = q - np.floor(q)
        G = np.floor(q) + np.maximum(0.0, fj - f0[:, None]) / (1.0 - f0[:, None])
        lhs = np.einsum("ij,ij->i", G, z)
        norm2 = np.einsum("ij,ij->i", G, G)
        if neg_c.size:
            k = neg_c[None, :] / (delta * (1.0 - f0))[:, None]
            lhs = lhs + k @ neg_s
            norm2 = norm2 + np.einsum("ij,ij->i", k, k)
        eff = (lhs - np.floor(b)) / np.sqrt(norm2)
    ok = (np.abs(b) <= MAX_RATIO) & (f0 >= MIN_FRACTION) & (f0 <= 1.0 - MIN_FRACTION) & (
        norm2 > 0.0)
    return np.where(ok & np.isfinite(eff), eff, -np.inf)
