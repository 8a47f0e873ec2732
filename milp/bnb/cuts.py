"""Root cutting planes (lifted knapsack covers, c-MIR cuts and Gomory mixed-integer
cuts) and the secant cuts of convex piecewise-linear approximations.

A row (or one side of it) read as ``Σ w_j y_j <= β`` over binary ``y`` with
``w > 0`` (binaries with a negative coefficient are complemented, ``y = 1 −
x``; other columns, and binaries fixed at the root, move to the right-hand side
at their least contribution) admits, for every *cover* C (``Σ_C w_j > β``),

    Σ_{j∈C} y_j <= |C| − 1,

because at most |C| − 1 items of C fit. Lifting gives the items outside C a
coefficient too, and may raise those of the heaviest items of C
(:func:`lifting_coefficients`): an item at least as heavy as any of C can only replace
one of them, so it gets at least 1 (the *extended* cover), and a heavier one may get 2
or more, where taking it leaves room for at most |C| − 3 items of C. Each such cut holds for
every integer-feasible point, so it is added for the whole tree. The
separation is the usual greedy one (items by ``(1 − y*_j)/w_j``), made minimal;
rounds repeat while cuts are violated and the root bound still moves.
The same rounds separate c-MIR cuts from the rows and their aggregations
(:mod:`milp.bnb.mir`; the first round is a trial over a few base rows, taken back with
the GMI trial when the bound does not move, and separation stops in the tail where
rounds gain little; those slack at the root's last LP are dropped at the end) and read
Gomory mixed-integer cuts off the root LP's tableau (:mod:`milp.bnb.gomory`). Those are
dense: the ones slack at the root's last LP are dropped at the end, and bound
propagation does not read the ones kept (they go last, beyond
:attr:`Problem.propagated_rows`).
The model itself is never changed: cuts live in the search's LP data only.
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp

from ..relax import BACKENDS, LPData, make_lp_backend
from .gomory import gomory_cuts
from .mir import MirSeparator
from .problem import Problem

#: Separation rounds at the root.
MAX_ROUNDS = 20
#: A cut must be violated by this much at the LP point to be added.
MIN_VIOLATION = 1e-4
#: Stop when three rounds together move the root bound by less than this (relative).
MIN_PROGRESS = 1e-5
#: GMI cuts are separated in the first this many rounds only.
GOMORY_ROUNDS = 10
#: At most this many GMI source rows per round (the most fractional first).
GOMORY_PER_ROUND = 100
#: ... and in the first round, the trial that decides whether GMI cuts are separated at all.
GOMORY_TRIAL = 10
#: GMI separation stops after a round whose cuts raise the root bound by less than this
#: (relative); if all of them together raised it by less, they are all dropped.
GOMORY_MIN_GAIN = 1e-6
#: At most this many c-MIR cuts per round (:mod:`milp.bnb.mir`).
MIR_PER_ROUND = 300
#: The first c-MIR round tries this many base rows: a trial; if its cuts do not raise the
#: root bound (GOMORY_MIN_GAIN), no more are separated and none is kept.
MIR_TRIAL_ROWS = 10
#: When the rounds would end for want of new cuts while the c-MIR trial has found nothing
#: in its :data:`MIR_TRIAL_ROWS` rows, one more round tries this many. Not from the start:
#: the rows the first c-MIR cuts come from steer the later rounds' points, and a wide first
#: trial lowered the bound after cuts of MIPLIB p0548, p0282 and bell5; but without it
#: vpm1's root closes nothing instead of all of its gap (benchmarks/README.md).
MIR_WIDE_TRIAL_ROWS = 50
#: c-MIR separation stops after two rounds that each raised the root bound by less than
#: this share of what all rounds together raised it (the tail, where each round costs as
#: much as the first and gains little).
MIR_TAIL = 0.01
#: A cut counts as binding at the root's last LP within this (relative) slack.
BINDING_TOL = 1e-6


@dataclass
class _Knapsack:
    """One side of one row as ``Σ w·y <= beta`` over binaries (``comp``: y = 1 − x)."""

    cols: np.ndarray
    w: np.ndarray
    comp: np.ndarray
    beta: float


@dataclass
class RootCuts:
    """What :func:`add_root_cuts` did: the problem with the cuts kept, and the figures of the
    loop.

    The covers are all kept for the whole tree (dropping those slack at the last root LP was
    tried and did not pay: MIPLIB p0033/p0201/p0282/p0548/lseu/mod008, 18.2 s with dropping
    against 17.3 s without); c-MIR and GMI cuts slack at the root's last LP are dropped, and
    all of a kind when its first round did not move the bound.
    """

    problem: Problem
    """The problem with the cuts kept appended (covers and c-MIR cuts, then GMI cuts beyond
    :attr:`Problem.propagated_rows`); the input problem itself when none is kept."""
    cuts: int
    """How many cuts were kept, of every kind."""
    rounds: int
    """Separation rounds that added a cut."""
    lp_solves: int
    """Root LPs solved."""
    bound_before: float
    """The root LP bound before any cut (nan if no root LP was solved to optimality)."""
    bound_after: float
    """The root LP bound with the cuts."""
    backend: Any = None
    """The LP backend of ``problem`` that solved the last root LP (None if none did):
    the search's root then starts from its basis instead of solving cold again."""
    gomory: int = 0
    """How many of ``cuts`` are GMI cuts (the rest are covers)."""
    gomory_dropped: int = 0
    """GMI cuts separated but dropped at the end, slack at the root's last LP."""
    mir: int = 0
    """How many of ``cuts`` are c-MIR cuts (:mod:`milp.bnb.mir`)."""
    mir_dropped: int = 0
    """c-MIR cuts separated but dropped at the end, slack at the root's last LP."""


@dataclass
class Cut:
    """One cut ``Σ val·x[idx] <= rhs``, and the separator that found it."""

    idx: np.ndarray
    val: np.ndarray
    rhs: float
    kind: str
    """``"cover"`` (a lifted knapsack cover), ``"mir"`` (:mod:`milp.bnb.mir`) or
    ``"gomory"`` (:mod:`milp.bnb.gomory`)."""

    @property
    def key(self) -> bytes:
        """The cut's support and coefficients, to find a cut separated twice."""
        return self.idx.tobytes() + self.val.tobytes()


def _knapsacks(problem: Problem) -> list[_Knapsack]:
    """Every row side that reads as a binary knapsack after moving the rest right.

    Vectorised over the nonzeros of the rows with two or more binaries (most big-M rows
    have one); the knapsacks come in row order, a row's upper side before its lower.
    """
    d = problem.data
    A = d.A.tocsr()
    lower, upper = problem.lower, problem.upper
    is_int = np.zeros(problem.n, dtype=bool)
    is_int[problem.int_idx] = True
    binary = is_int & (lower == 0.0) & (upper == 1.0)
    m = A.shape[0]
    rows = np.repeat(np.arange(m), np.diff(A.indptr))
    per_row = np.bincount(rows, weights=binary[A.indices], minlength=m)
    candidate = per_row >= 2
    nz = np.flatnonzero(candidate[rows])
    r, cols, vals = rows[nz], A.indices[nz], A.data[nz]
    is_bin = binary[cols]
    found = []
    for side, (sign, rhs_all) in enumerate(((1.0, d.row_upper), (-1.0, -d.row_lower))):
        c = sign * vals
        rest = ~is_bin
        with np.errstate(invalid="ignore"):
            least = np.where(c > 0, c * lower[cols], c * upper[cols])
        least = np.where(rest, least, 0.0)
        unbounded = np.bincount(r, ~np.isfinite(least), m) > 0
        with np.errstate(invalid="ignore"):
            beta = rhs_all - np.bincount(r, np.where(np.isfinite(least), least, 0.0), m)
        # c·x = c − c·(1 − x) for a complemented item (a negative weight).
        beta = beta - np.bincount(r, np.where(is_bin & (c < 0), c, 0.0), m)
        weight = np.bincount(r, np.where(is_bin, np.abs(c), 0.0), m)
        with np.errstate(invalid="ignore"):
            binds = weight > beta + 1e-9 * np.maximum(1.0, np.abs(beta))
        keep = candidate & np.isfinite(rhs_all) & ~unbounded & binds
        found += [(int(i), side, sign, float(beta[i])) for i in np.flatnonzero(keep)]
    out = []
    for i, _, sign, beta_i in sorted(found):
        s, e = A.indptr[i], A.indptr[i + 1]
        row_cols, c = A.indices[s:e], sign * A.data[s:e]
        b = binary[row_cols]
        wb = c[b]
        out.append(_Knapsack(row_cols[b].astype(np.int64), np.abs(wb), wb < 0, beta_i))
    return out


def _separate(k: _Knapsack, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, float] | None:
    """A violated lifted cover for one knapsack at x, as ``(cols, coefs, rhs)``, or None."""
    y = np.where(k.comp, 1.0 - x[k.cols], x[k.cols])
    if np.count_nonzero(y > 1e-9) < 2 or not k.beta > 0.0:
        return None
    eps = 1e-9 * max(1.0, abs(k.beta))
    order = np.argsort((1.0 - y) / k.w, kind="stable")
    csum = np.cumsum(k.w[order])
    reach = np.flatnonzero(csum > k.beta + eps)
    if reach.size == 0:
        return None
    cover = order[: reach[0] + 1]
    # Minimal: drop items of least y while what is left still covers.
    total = float(k.w[cover].sum())
    keep = np.ones(cover.size, dtype=bool)
    for pos in np.argsort(y[cover], kind="stable"):
        if total - k.w[cover[pos]] > k.beta + eps:
            keep[pos] = False
            total -= k.w[cover[pos]]
    cover = cover[keep]
    size = cover.size
    if size < 2:
        return None
    alpha = lifting_coefficients(k.w, cover, k.beta, eps)
    if float(alpha @ y) <= size - 1 + MIN_VIOLATION:
        return None
    ext = np.flatnonzero(alpha > 0)
    cols = k.cols[ext]
    comp = k.comp[ext]
    coefs = np.where(comp, -alpha[ext], alpha[ext])
    rhs = float(size - 1 - alpha[ext][comp].sum())
    return cols, coefs, rhs


def lifting_coefficients(w: np.ndarray, cover: np.ndarray, beta: float, tol: float) -> np.ndarray:
    """The coefficients of the lifted cover inequality ``Σ α_j y_j <= |C| − 1``.

    Letchford and Souli's lifting ("On lifted cover inequalities: a new lifting procedure
    with unusual properties", Operations Research Letters 47, 2019): cap the cover's
    weights at the level ā where ``Σ_C min(ā, w_j) = β`` (the cap removes exactly the
    excess λ = w(C) − β), and let ``S_h`` be the sum of the h + 1 largest capped weights.
    An item of weight z gets ``g(z) = min{h : z <= S_h}``; the items of C at or below ā
    get 1. g is superadditive and never above the exact lifting function (S_{h−1} is at
    least the sum of the h largest cover weights less λ), so the inequality is valid; it
    holds the extended cover (g(z) >= 1 for z >= max_C w) and more: a heavy item outside
    C can count 2 or more. ``tol`` errs toward smaller coefficients.

    Parameters
    ----------
    w : numpy.ndarray
        The knapsack's weights (all positive).
    cover : numpy.ndarray
        Indices into ``w`` of a cover (``w[cover].sum() > beta``).
    beta : float
        The knapsack's capacity (positive).
    tol : float
        Absolute tolerance on the weights.

    Returns
    -------
    numpy.ndarray
        α, one per item of ``w`` (integers, as floats).
    """
    wc = np.sort(w[cover])[::-1]
    level = _cap_level(wc, beta)
    capped_sums = np.cumsum(np.minimum(level, wc))
    alpha = np.searchsorted(capped_sums, w - tol, side="left").astype(float)
    alpha[cover] = np.maximum(alpha[cover], 1.0)
    return alpha


def _cap_level(w_desc: np.ndarray, beta: float) -> float:
    """The level ā with ``Σ min(ā, w_j) = β``, for weights sorted largest first (sum > β).

    Lowers the largest weights together, one step to the next weight at a time, until
    they have given up the excess (a loop over a cover's few items: cheaper than arrays).
    """
    weights = w_desc.tolist()
    excess = sum(weights) - beta
    level = weights[0]
    for i in range(1, len(weights)):
        step = i * (level - weights[i])  # the i largest lowered from level to weights[i]
        if step >= excess:
            return level - excess / i
        excess -= step
        level = weights[i]
    return level - excess / len(weights)


def add_root_cuts(
    problem: Problem,
    backend: str,
    deadline: float | None,
    int_tol: float,
    gomory: bool = True,
    mir: bool = True,
) -> RootCuts:
    """Cut off the root LP's point in rounds; the problem with the cuts worth keeping.

    Each round solves the root LP (warm, from the previous round's basis) and separates, at
    its point, lifted knapsack covers from the rows that read as binary knapsacks, c-MIR cuts
    (with ``mir``; the first round a trial over :data:`MIR_TRIAL_ROWS` base rows) and GMI
    cuts off the tableau (with ``gomory``, in the first :data:`GOMORY_ROUNDS` rounds; the
    first a trial of :data:`GOMORY_TRIAL` cuts). The rounds stop at :data:`MAX_ROUNDS`, at
    the deadline, at an integral or non-optimal LP, when no new cut is found, or when three
    rounds together raise the bound by less than :data:`MIN_PROGRESS`. A trial that does not
    move the bound is taken back out of the LP (all GMI cuts; all c-MIR cuts too if theirs did
    not), and c-MIR separation stops in the tail where rounds gain less than
    :data:`MIR_TAIL` of the whole. At the end the c-MIR and GMI cuts slack at the root's last
    LP are dropped; the covers are all kept. See :class:`RootCuts` for what is returned.

    Parameters
    ----------
    problem : Problem
        A linear problem (cuts are not used with a quadratic objective).
    backend : str
        LP backend for the root solves (GMI cuts need one with a ``tableau``).
    deadline : float or None
        ``time.perf_counter()`` value at which to stop.
    int_tol : float
        Integrality tolerance (an integral root needs no cuts).
    gomory : bool
        Whether to separate GMI cuts too.
    mir : bool
        Whether to separate c-MIR cuts too.

    Returns
    -------
    RootCuts
    """
    loop = _RootCutLoop(problem, backend, int_tol, gomory, mir)
    if not loop.sacks and not loop.gomory and loop.mirs is None:
        return RootCuts(problem, 0, 0, 0, math.nan, math.nan)
    loop.run(deadline)
    return loop.result()


class _RootCutLoop:
    """The state of :func:`add_root_cuts` between its rounds, and its steps."""

    def __init__(self, problem: Problem, backend: str, int_tol: float, gomory: bool,
                 mir: bool) -> None:
        self.problem, self.backend_name, self.int_tol = problem, backend, int_tol
        self.sacks = _knapsacks(problem)
        # All knapsacks' items in one array, to find those with a fractional item at once.
        self.sack_cols = (np.concatenate([k.cols for k in self.sacks]) if self.sacks
                          else np.zeros(0, np.int64))
        self.sack_start = np.cumsum([0] + [k.cols.size for k in self.sacks[:-1]])
        self.data = problem.data  # the LP's rows: the model's and every cut so far
        self.is_int = np.zeros(problem.n, dtype=bool)
        self.is_int[problem.int_idx] = True
        self.mirs = (MirSeparator(self.data.A, self.data.row_lower, self.data.row_upper,
                                  problem.lower, problem.upper, self.is_int) if mir else None)
        self.gomory = gomory and hasattr(BACKENDS.get(backend), "tableau")
        self.lp: Any = None
        self.lps = 0
        self.first = self.last = math.nan
        self.history: list[float] = []  # the root bound after each round
        self.rounds = 0
        self.seen: set[bytes] = set()
        self.cuts: list[Cut] = []  # every cut in the LP, in the order added
        self.x_last: np.ndarray | None = None  # the LP point over all rows added, once known
        self.gomory_sent = False  # the last round added GMI cuts
        # Before the first GMI round: (rows, basis token, cuts so far, LP point).
        self.trial: tuple[int, Any, int, np.ndarray] | None = None
        self.dropped_trial = 0
        self.before_gomory = math.nan  # the root bound before the first GMI cuts
        self.mir_trial = False  # the last round was the first to add c-MIR cuts
        self.mir_rows = MIR_TRIAL_ROWS  # the base rows of the c-MIR trial
        self.mir_sent = False  # the last round added c-MIR cuts
        self.mir_useless = False  # that round did not move the bound: no c-MIR cut is kept

    def run(self, deadline: float | None) -> None:
        """The rounds: solve, judge the last round's cuts, separate, add."""
        self.lp = make_lp_backend(self.backend_name, self.data)
        for round_no in range(MAX_ROUNDS):
            if deadline is not None and time.perf_counter() >= deadline:
                break
            r = self.lp.solve(self.problem.lower, self.problem.upper)
            self.lps += 1
            if r.status != "optimal":
                break
            stalled = self._record(r)
            self._judge_mir(stalled)
            if self.gomory_sent and stalled:
                self.gomory = False  # they no longer move the bound
                if self.trial is not None:
                    if self._take_back_trial() or self._widen_mir_trial():
                        continue
                    break  # the LP is back at its optimum before the trial, nothing is new
            self.trial = None
            if self._finished(r):
                break
            if not self._add(self._round_cuts(r, round_no)) and not self._widen_mir_trial():
                break

    def _record(self, r: Any) -> bool:
        """Note the round's bound and point; whether the bound stalled since the last round
        (:data:`GOMORY_MIN_GAIN`)."""
        if math.isnan(self.first):
            self.first = r.objective
        self.last = r.objective
        self.x_last = r.x
        self.history.append(self.last)
        return len(self.history) > 1 and (
            self.last - self.history[-2] <= GOMORY_MIN_GAIN * max(1.0, abs(self.last)))

    def _judge_mir(self, stalled: bool) -> None:
        """Stop c-MIR separation after a useless first round, or in the tail."""
        h = self.history
        if self.mir_trial and stalled:
            # The first c-MIR round did not move the bound (the paper's big-M models): no
            # more are separated, and none is kept.
            self.mirs, self.mir_useless = None, True
        elif self.mir_sent and len(h) > 2 and (
                h[-2] - h[-3] < MIR_TAIL * (h[-2] - h[0])) and (
                self.last - h[-2] < MIR_TAIL * (self.last - h[0])):
            self.mirs = None  # the tail: each round of them gains little of what all gained
        self.mir_trial = False

    def _take_back_trial(self) -> bool:
        """The first GMI round did not move the bound (big-M models: the paper's never do).

        Take its rows back out, with the basis from before them, so the tree's LPs do not
        carry them; that round's covers go back in (its c-MIR cuts too, unless they were
        judged useless with it). Returns whether any cut went back in.
        """
        m_before, token, kept, x_before = self.trial
        self.lp.truncate_rows(m_before, token)
        back = [c for c in self.cuts[kept:]
                if c.kind != "gomory" and not (self.mir_useless and c.kind == "mir")]
        self.dropped_trial = len(self.cuts) - kept - len(back)
        self.cuts[kept:] = back
        self.data = (_with_rows(self.problem.data, self.cuts) if self.cuts
                     else self.problem.data)
        if back:
            self.lp.add_rows(self.data.A[m_before:], self.data.row_lower[m_before:],
                             self.data.row_upper[m_before:])
        self.trial = None
        self.history.pop()
        self.gomory_sent = False
        self.last, self.x_last = self.history[-1], x_before
        return bool(back)

    def _widen_mir_trial(self) -> bool:
        """Whether the c-MIR trial, which has found nothing yet, gets one more round over
        :data:`MIR_WIDE_TRIAL_ROWS` base rows (the rounds would end otherwise)."""
        if (self.mirs is None or self.mir_rows != MIR_TRIAL_ROWS
                or any(c.kind == "mir" for c in self.cuts)):
            return False
        self.mir_rows = MIR_WIDE_TRIAL_ROWS
        return True

    def _finished(self, r: Any) -> bool:
        """Three rounds gained less than :data:`MIN_PROGRESS`, or the LP point is integral."""
        h = self.history
        if len(h) > 3 and self.last - h[-4] <= MIN_PROGRESS * max(1.0, abs(self.last)):
            return True
        xi = r.x[self.problem.int_idx]
        return bool(np.all(np.abs(xi - np.round(xi)) <= self.int_tol))

    def _round_cuts(self, r: Any, round_no: int) -> list[Cut]:
        """The round's cuts at the LP point: covers, then c-MIR cuts, then GMI cuts."""
        found = self._covers(r.x) + self._mir_cuts(r.x) + self._gomory_cuts(r, round_no)
        self.gomory_sent = any(c.kind == "gomory" for c in found)
        return found

    def _covers(self, x: np.ndarray) -> list[Cut]:
        """A lifted cover of each knapsack with a fractional item at x."""
        if not self.sacks:
            return []
        # Items all integral at x: x satisfies the knapsack, and so every cover cut.
        at = x[self.sack_cols]
        fractional = np.add.reduceat(np.abs(at - np.round(at)) > 1e-6, self.sack_start)
        out = []
        for s_id in np.flatnonzero(fractional).tolist():
            cut = _separate(self.sacks[s_id], x)
            if cut is not None:
                out.append(Cut(*cut, "cover"))
        return out

    def _mir_cuts(self, x: np.ndarray) -> list[Cut]:
        """c-MIR cuts at x (the first round a trial over a few base rows: cheap where
        nothing rounds)."""
        if self.mirs is None:
            return []
        first_mir = not any(c.kind == "mir" for c in self.cuts)
        found = self.mirs.separate(x, MIR_PER_ROUND, self.mir_rows if first_mir else None)
        self.mir_trial = first_mir and bool(found)
        self.mir_sent = bool(found)
        return [Cut(*cut, "mir") for cut in found]

    def _gomory_cuts(self, r: Any, round_no: int) -> list[Cut]:
        """GMI cuts off the LP's tableau; before the first, the state :attr:`trial` keeps
        to take them back out."""
        if not (self.gomory and round_no < GOMORY_ROUNDS):
            return []
        p, data = self.problem, self.data
        if math.isnan(self.before_gomory) and hasattr(self.lp, "truncate_rows"):
            self.trial = (data.m, r.warm, len(self.cuts), r.x)
        found = []
        tableau = self.lp.tableau()
        if tableau is not None:
            # The first round is a trial with a few cuts: if they do not move the
            # bound it costs little (the paper's big-M models: about 10 ms).
            per_round = GOMORY_TRIAL if self.trial is not None else GOMORY_PER_ROUND
            found = gomory_cuts(tableau, data.A, data.row_lower, data.row_upper,
                                p.lower, p.upper, self.is_int, r.x, per_round)
        if math.isnan(self.before_gomory):
            self.before_gomory = self.last
        return [Cut(*cut, "gomory") for cut in found]

    def _add(self, found: list[Cut]) -> int:
        """Add the cuts not separated before to the LP; how many."""
        new = []
        for cut in found:
            if cut.key in self.seen:
                continue
            self.seen.add(cut.key)
            new.append(cut)
        if new:
            self.cuts += new
            self.rounds += 1
            self.lp.add_rows(*_cut_rows(self.problem.n, new))
            self.data = self.lp.data
            self.x_last = None
        return len(new)

    def result(self) -> RootCuts:
        """The problem with the cuts kept, after the rounds."""
        p = self.problem
        if not self.cuts:
            return RootCuts(p, 0, self.rounds, self.lps, self.first, self.last,
                            self.lp if self.lps else None, 0, self.dropped_trial)
        if all(c.kind == "cover" for c in self.cuts):
            # The backend holds the cuts and the last basis: a warm start for the search's root.
            return RootCuts(dataclasses.replace(p, data=self.data), len(self.cuts), self.rounds,
                            self.lps, self.first, self.last, self.lp, 0, self.dropped_trial)
        sparse, dense = self._kept(self._last_point())
        kept_mir = sum(c.kind == "mir" for c in sparse)
        mir_dropped = sum(c.kind == "mir" for c in self.cuts) - kept_mir
        dropped = sum(c.kind == "gomory" for c in self.cuts) - len(dense) + self.dropped_trial
        if not sparse and not dense:
            return RootCuts(p, 0, self.rounds, self.lps, self.first, self.last, None, 0,
                            dropped, 0, mir_dropped)
        final = dataclasses.replace(p, data=_with_rows(p.data, sparse + dense),
                                    propagated_rows=p.data.m + len(sparse))
        return RootCuts(final, len(sparse) + len(dense), self.rounds, self.lps, self.first,
                        self.last, None, len(dense), dropped, kept_mir, mir_dropped)

    def _last_point(self) -> np.ndarray | None:
        """The LP point over every cut (solved once more if the last round added rows)."""
        if self.x_last is None:
            r = self.lp.solve(self.problem.lower, self.problem.upper)
            self.lps += 1
            self.x_last = r.x if r.status == "optimal" else None
            if self.x_last is not None:
                self.last = r.objective
        return self.x_last

    def _kept(self, x: np.ndarray | None) -> tuple[list[Cut], list[Cut]]:
        """The cuts kept: the sparse ones (covers, and c-MIR cuts binding at x) and the dense
        ones (GMI cuts binding at x, none if they never raised the bound).

        GMI cuts are dense: those slack at the root's last LP are dropped (all of them if
        they never raised the bound: they would only slow every LP of the tree), and the ones
        kept go after the model's rows and the covers, beyond bound propagation's reach.
        c-MIR cuts are sparse (the support of a few rows): propagated like covers, but only
        those binding at the root's last LP are kept, as for GMI cuts.
        """
        useless = self.last - self.before_gomory <= GOMORY_MIN_GAIN * max(1.0, abs(self.last))
        sparse, dense = [], []
        for cut in self.cuts:
            if cut.kind == "cover":
                sparse.append(cut)
            elif cut.kind == "mir":
                if not self.mir_useless and (x is None or _binding(cut, x)):
                    sparse.append(cut)
            elif not useless and (x is None or _binding(cut, x)):
                dense.append(cut)
        return sparse, dense


def _binding(cut: Cut, x: np.ndarray) -> bool:
    """Whether ``cut`` holds with (nearly) no slack at x."""
    return float(cut.val @ x[cut.idx]) >= cut.rhs - BINDING_TOL * max(1.0, abs(cut.rhs))


def _with_rows(data: LPData, cuts: list[Cut]) -> LPData:
    """``data`` with the rows of ``cuts`` appended."""
    rows, lower, upper = _cut_rows(data.n, cuts)
    return LPData(
        sp.vstack([data.A, rows], format="csr"),
        np.concatenate([data.row_lower, lower]),
        np.concatenate([data.row_upper, upper]),
        data.cost,
        data.col_lower,
        data.col_upper,
        data.Q,
    )


def _cut_rows(n: int, cuts: list[Cut]) -> tuple[sp.csr_matrix, np.ndarray, np.ndarray]:
    """The rows ``Σ val·x[idx] <= rhs`` of ``cuts`` over n columns, with their lower and upper
    sides."""
    lengths = np.array([len(c.idx) for c in cuts])
    indptr = np.concatenate([[0], np.cumsum(lengths)])
    rows = sp.csr_matrix((np.concatenate([c.val for c in cuts]),
                          np.concatenate([c.idx for c in cuts]), indptr),
                         shape=(len(cuts), n))
    return rows, np.full(len(cuts), -np.inf), np.asarray([c.rhs for c in cuts], dtype=float)


#: An approximation whose secant cuts have not raised the LP bound this many times in a
#: row is no longer separated.
SECANT_PATIENCE = 8
#: A node whose bounds leave x at most this many regions of an approximation gets their
#: secants before its LP (SecantCuts.pre_separate).
PRESEPARATE_PIECES = 3


class SecantCuts:
    """Secant cuts of the convex (or concave) piecewise-linear approximations a model records.

    Only approximations the modeller asked cuts for (``secant_cuts=True`` in
    :func:`milp.rules.piecewise_linear`) are separated: a cut that the objective
    does not feel costs a re-solve and spoils the children's warm start. A
    piecewise-linear approximation y ≈ g(x) whose secant slopes do not decrease
    is convex: y equals the largest of its
    pieces, so every piece gives a valid row y >= aᵢx + kᵢ (y <= aᵢx + kᵢ for a
    concave one). The big-M rows of the approximation leave the LP free to put y
    far below the curve while the region booleans are fractional; one secant
    row at the point's x closes that, and is added only when the LP point
    violates it. Each piece is added once, for the whole tree.
    """

    def __init__(self, problem: Problem, feas_tol: float):
        self.n = problem.n
        self.tol = feas_tol
        self.pieces = []
        self.breakpoints: list[np.ndarray] = []
        for st in problem.structures:
            if (st.get("kind") != "piecewise-linear" or not st.get("secant_cuts")
                    or st.get("shape") not in ("convex", "concave")
                    or min(int(st["x"]), int(st["y"])) < 0):  # x or y fixed by the presolve
                continue
            self.pieces.append((int(st["x"]), int(st["y"]), np.asarray(st["slopes"], float),
                                np.asarray(st["intercepts"], float), st["shape"] == "convex"))
            self.breakpoints.append(np.asarray(st["breakpoints_x"], float))
        self.added: set[tuple[int, int]] = set()
        # Consecutive separations of each approximation that did not raise the LP bound;
        # at SECANT_PATIENCE the approximation is no longer separated (the objective does
        # not care where its y lies).
        self.futile = [0] * len(self.pieces)
        self._last: list[int] = []

    def __bool__(self) -> bool:
        return bool(self.pieces)

    def outcome(self, improved: bool) -> None:
        """Whether the re-solve after the last separation raised the bound."""
        for s_id in self._last:
            self.futile[s_id] = 0 if improved else self.futile[s_id] + 1
        self._last = []

    def separate(self, x: np.ndarray) -> tuple[sp.csr_matrix, np.ndarray, np.ndarray] | None:
        """The most violated piece of each approximation at x, if violated and new."""
        chosen = []
        self._last = []
        for s_id, (xj, yj, a, k, convex) in enumerate(self.pieces):
            if self.futile[s_id] >= SECANT_PATIENCE:
                continue
            on_x = a * x[xj] + k
            i = int(np.argmax(on_x) if convex else np.argmin(on_x))
            gap = (on_x[i] - x[yj]) if convex else (x[yj] - on_x[i])
            if gap <= self.tol * max(1.0, abs(on_x[i])) or (s_id, i) in self.added:
                continue
            self._last.append(s_id)
            chosen.append((s_id, i))
        return self._rows(chosen)

    def pre_separate(
        self, lower: np.ndarray, upper: np.ndarray
    ) -> tuple[sp.csr_matrix, np.ndarray, np.ndarray] | None:
        """Before a node's LP: the new pieces of each approximation whose x is confined, by
        the node's (propagated) bounds, to at most PRESEPARATE_PIECES regions.

        The LP point will lie on one of them; cutting with them before the solve saves the
        re-solve that separating after it would cost.
        """
        chosen = []
        for s_id, bx in enumerate(self.breakpoints):
            if self.futile[s_id] >= SECANT_PATIENCE:
                continue
            xj = self.pieces[s_id][0]
            inside = np.flatnonzero((bx[1:] > lower[xj]) & (bx[:-1] < upper[xj]))
            if 0 < inside.size <= PRESEPARATE_PIECES:
                chosen += [(s_id, int(i)) for i in inside if (s_id, int(i)) not in self.added]
        return self._rows(chosen)

    def _rows(
        self, chosen: list[tuple[int, int]]
    ) -> tuple[sp.csr_matrix, np.ndarray, np.ndarray] | None:
        """The rows of the pieces ``(approximation, piece)``; each is marked added."""
        if not chosen:
            return None
        idx, val, lo, hi = [], [], [], []
        for s_id, i in chosen:
            xj, yj, a, k, convex = self.pieces[s_id]
            self.added.add((s_id, i))
            idx.append([yj, xj])
            val.append([1.0, -float(a[i])])
            lo.append(float(k[i]) if convex else -np.inf)
            hi.append(np.inf if convex else float(k[i]))
        rows = sp.csr_matrix((np.concatenate(val), np.concatenate(idx),
                              np.arange(0, 2 * len(idx) + 1, 2)), shape=(len(idx), self.n))
        return rows, np.asarray(lo), np.asarray(hi)

