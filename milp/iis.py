"""Irreducible infeasible subsets (IIS) of a mixed-integer model, by a deletion filter.

An infeasible model has, among its rows and column bounds, subsets that are
infeasible on their own; an *irreducible* infeasible subset is one that
becomes feasible when any single member is dropped. It is the smallest
honest answer to "why is there no solution": everything outside it can be
ignored, everything inside it is needed.

The elements
------------
A candidate element is a row (by index) or the bounds of a column (both
sides together; "dropping" them makes the column free, −∞ … +∞). By default
every row is a candidate, and so are the bounds of every column that
appears in some row, except binary columns: a binary's [0, 1] is its domain
{0, 1}, not a constraint one could drop (it stays, as does integrality).
Columns in no row cannot take part in a conflict and are left alone.

The algorithm: a deletion filter, by blocks
-------------------------------------------
The classic deletion filter (Chinneck and Dravnieks 1991; for MILP, Guieu
and Chinneck 1999) walks the candidates in order and drops each one whose
removal leaves the rest infeasible; what remains is irreducible, because a
member was kept only when dropping it made a *superset* of the final set
feasible, and dropping it from the final set then is feasible too.

Testing one element at a time needs one solve per candidate (thousands
here). :func:`deletion_filter` tests *blocks*: it tries to drop a whole
block at once; if the rest stays infeasible the block is gone in one solve,
otherwise the block is split in halves and each half is tried in turn
(the divide-and-conquer of QuickXplain, Junker 2004). The result is the same
kind of set (every kept member was tested alone), in about
k·log₂(n/k) solves for an IIS of k members among n candidates.

Hierarchical groups. ``group_by`` gives keys from coarse to fine (for the
multicopter: the equation, then the rule application). The filter runs
over the coarsest groups first (a group is dropped or kept as a whole),
then over the finer groups inside the survivors, and, with ``refine=True``,
over single elements last. A group whose members are exactly those of a
group kept at the level above is kept without a new test (it was needed in a
larger set, so it is needed in the smaller one). Stopping early
(``refine=False``) gives a set that is irreducible *at that level*: dropping
any one remaining group makes it feasible, although a group may hold members
that are not needed.

The order matters: of several IIS, the filter finds the one that keeps the
*latest* candidates. By default the groups of each level are tried largest
first, column bounds before rows: dropping big groups early makes the later
tests small and fast, and leaves an explanation by few, small groups of rows
(a bound derived from rows by interval arithmetic says the same as those
rows, only less clearly; a big-M row also carries bounds in its m and M, so
a model can hold several IIS that say the same thing in different rows).

The feasibility test
--------------------
Each test is "is the model with these rows and bounds infeasible?":

1. LP first: the LP relaxation (integrality dropped) is solved by HiGHS
   through ``scipy.optimize.milp``; if the relaxation is infeasible, so is
   the MILP, and no MILP solve is needed. If the relaxation's point happens
   to be integral, the MILP is feasible.
2. Otherwise the MILP feasibility problem (objective 0) is solved by
   ``solver``, by default :func:`milp.oracle.solve` (the reference, and fast).

A MILP test that stops without an answer (time limit) counts as "not proven
infeasible": the element is kept, the result stays infeasible but may not be
irreducible, and :attr:`IIS.uncertain` says how often it happened.
"""

from __future__ import annotations

import math
import time
from collections import deque
from collections.abc import Callable, Hashable, Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any, TypeVar

import numpy as np
from scipy.optimize import Bounds, LinearConstraint, milp

from .errors import MilpError
from .model import Kind, LinExpr, Model
from .result import SolveResult

__all__ = ["IIS", "Element", "IISError", "deletion_filter", "find_iis", "is_infeasible"]

T = TypeVar("T", bound=Hashable)


class IISError(MilpError):
    """The model is feasible (there is no IIS), or a test could not be decided at the start."""


@dataclass(frozen=True)
class Element:
    """One candidate of an IIS: a row or the bounds of a column.

    Attributes
    ----------
    kind : str
        ``"row"`` or ``"bounds"``.
    index : int
        The row index (``kind == "row"``) or the column index (``"bounds"``).
    name : str
        The row label or the column name.
    """

    kind: str
    index: int
    name: str

    def __str__(self) -> str:
        return self.name if self.kind == "row" else f"bounds of {self.name}"


@dataclass
class IIS:
    """An irreducible infeasible subset, and how it was found.

    Attributes
    ----------
    elements : list of Element
        The members, in model order (bounds first, then rows).
    groups : list of str
        The keys of the finest level filtered (the element names when
        ``irreducible == "elements"``), in order of first member.
    irreducible : str
        ``"elements"`` (no member can be dropped) or ``"groups"`` (no group of
        the finest level filtered can be dropped).
    tests, lp_infeasible, milp_tests, uncertain : int
        Feasibility tests made; of them, decided by the LP relaxation's
        infeasibility; that needed a MILP solve; that ended without an answer.
    seconds : float
        Wall time.
    """

    elements: list[Element]
    groups: list[str]
    irreducible: str
    tests: int = 0
    lp_infeasible: int = 0
    milp_tests: int = 0
    uncertain: int = 0
    seconds: float = 0.0
    levels: list[list[str]] = field(default_factory=list)

    @property
    def rows(self) -> list[int]:
        """Indices of the rows in the IIS."""
        return [e.index for e in self.elements if e.kind == "row"]

    @property
    def bounds(self) -> list[int]:
        """Indices of the columns whose bounds are in the IIS."""
        return [e.index for e in self.elements if e.kind == "bounds"]

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dict."""
        return {
            "rows": [e.name for e in self.elements if e.kind == "row"],
            "bounds": [e.name for e in self.elements if e.kind == "bounds"],
            "groups": list(self.groups),
            "irreducible": self.irreducible,
            "tests": self.tests,
            "lp_infeasible": self.lp_infeasible,
            "milp_tests": self.milp_tests,
            "uncertain": self.uncertain,
            "seconds": self.seconds,
        }


# ----------------------------------------------------------------------------
# The filter, on any items
# ----------------------------------------------------------------------------


def deletion_filter(
    items: Sequence[T],
    infeasible_without: Callable[[set[T]], bool],
    *,
    keep: Iterable[T] = (),
) -> list[T]:
    """The block deletion filter over ``items`` (see the module docstring).

    Parameters
    ----------
    items : sequence
        Candidates, in the order they should be tried (earlier ones are
        dropped in preference).
    infeasible_without : callable
        ``infeasible_without(dropped)`` tells whether the problem stays
        infeasible when every item in ``dropped`` is removed. It is only
        called with sets that grow by deletions the filter has accepted plus
        one trial block, and it must be monotone: if dropping a set leaves
        the problem feasible, dropping a larger set does too.
    keep : iterable, optional
        Items known to be needed: kept without a test (and returned).

    Returns
    -------
    list
        The kept items, in the given order: dropping any one of them (with
        all the dropped ones) makes the problem feasible.
    """
    order = list(items)
    dropped: set[T] = set()
    kept: set[T] = set(keep) & set(order)
    pending: deque[list[T]] = deque([[t for t in order if t not in kept]])
    while pending:
        block = [t for t in pending.popleft() if t not in dropped and t not in kept]
        if not block:
            continue
        trial = set(block)
        if infeasible_without(dropped | trial):
            dropped |= trial
        elif len(block) == 1:
            kept.add(block[0])
        else:
            half = len(block) // 2
            pending.appendleft(block[half:])
            pending.appendleft(block[:half])
    return [t for t in order if t in kept]


# ----------------------------------------------------------------------------
# Feasibility of a sub-model
# ----------------------------------------------------------------------------


def _submodel(model: Model, rows: np.ndarray, free_columns: np.ndarray) -> Model:
    """The model with only ``rows`` (a boolean mask) and ``free_columns`` made free.

    Objective 0: only feasibility is asked.
    """
    mf = model.matrix()
    sub = Model(f"{model.name}_subset")
    for c in model.columns():
        lo, hi = (-math.inf, math.inf) if free_columns[c.index] else (c.lower, c.upper)
        sub.add_column(c.name, lo, hi, c.kind)
    A = mf.A
    for i in np.flatnonzero(rows):
        lo, hi = A.indptr[i], A.indptr[i + 1]
        terms = dict(zip(A.indices[lo:hi].tolist(), A.data[lo:hi].tolist(), strict=True))
        sub.add_range(LinExpr(terms), mf.row_lower[i], mf.row_upper[i],
                      label=mf.row_names[i])
    return sub


class _Tester:
    """Counts and runs the feasibility tests of one IIS search."""

    def __init__(
        self,
        model: Model,
        solver: Callable[[Model], SolveResult],
        lp_first: bool,
        int_tol: float,
    ):
        self.model = model
        self.mf = model.matrix()
        self.solver = solver
        self.lp_first = lp_first
        self.int_tol = int_tol
        self.tests = self.lp_infeasible = self.milp_tests = self.uncertain = 0

    def infeasible(self, rows: np.ndarray, free_columns: np.ndarray) -> bool:
        """Whether the model restricted to ``rows`` with ``free_columns`` free is infeasible."""
        self.tests += 1
        mf = self.mf
        lo = np.where(free_columns, -np.inf, mf.col_lower)
        hi = np.where(free_columns, np.inf, mf.col_upper)
        if not rows.any():
            # Only bounds and integrality: infeasible only if an integer column has no
            # integer in its bounds.
            integer = mf.integrality.astype(bool)
            empty = np.ceil(lo - self.int_tol) > np.floor(hi + self.int_tol)
            return bool(np.any(integer & empty))
        if self.lp_first:
            res = milp(
                np.zeros(mf.n),
                bounds=Bounds(lo, hi),
                constraints=[LinearConstraint(mf.A[rows], mf.row_lower[rows], mf.row_upper[rows])],
                options={"disp": False},
            )
            if res.status == 2:
                self.lp_infeasible += 1
                return True
            if res.status == 0 and res.x is not None:
                frac = np.abs(res.x - np.round(res.x))[mf.integrality.astype(bool)]
                if frac.size == 0 or frac.max() <= self.int_tol:
                    return False
        self.milp_tests += 1
        result = self.solver(_submodel(self.model, rows, free_columns))
        if result.status == "infeasible":
            return True
        if result.status not in ("optimal", "unbounded"):
            self.uncertain += 1
        return False


def is_infeasible(
    model: Model, *, solver: Callable[[Model], SolveResult] | None = None
) -> bool:
    """Whether a model has no feasible point (LP relaxation first, then ``solver``).

    Parameters
    ----------
    model : Model
        The model.
    solver : callable, optional
        A MILP solver taking a Model and returning a SolveResult; default
        :func:`milp.oracle.solve` without a time limit.
    """
    tester = _Tester(model, solver or _default_solver(None), True, 1e-9)
    n, m = model.num_columns, model.num_rows
    return tester.infeasible(np.ones(m, dtype=bool), np.zeros(n, dtype=bool))


def _default_solver(time_limit: float | None) -> Callable[[Model], SolveResult]:
    from .oracle import solve

    return lambda sub: solve(sub, time_limit=time_limit, check=False)


def candidate_bound_columns(model: Model) -> list[int]:
    """Columns whose bounds are IIS candidates by default.

    Every column that appears in some row and has a finite bound, except
    binaries (their bounds are their domain).
    """
    A = model.matrix().A.tocsc()
    used = np.diff(A.indptr) > 0
    out = []
    for c in model.columns():
        if not used[c.index] or c.kind is Kind.BINARY:
            continue
        if math.isfinite(c.lower) or math.isfinite(c.upper):
            out.append(c.index)
    return out


def find_iis(
    model: Model,
    *,
    group_by: Sequence[Callable[[Element], str]] = (),
    refine: bool = True,
    bound_columns: Iterable[int] | None = None,
    bounds_first: bool = True,
    solver: Callable[[Model], SolveResult] | None = None,
    time_limit: float | None = None,
    lp_first: bool = True,
    int_tol: float = 1e-9,
    largest_first: bool = True,
) -> IIS:
    """An irreducible infeasible subset of an infeasible model's rows and bounds.

    Parameters
    ----------
    model : Model
        An infeasible model (the objective is ignored).
    group_by : sequence of callables
        Keys from coarse to fine, each mapping an :class:`Element` to a group
        name; the filter drops whole groups of the first level, then of the
        next inside the survivors, and so on (see the module docstring).
    refine : bool
        Finish with single elements (an IIS in the strict sense). Without
        it, the result is irreducible at the last level of ``group_by``.
    bound_columns : iterable of int, optional
        Columns whose bounds are candidates; default
        :func:`candidate_bound_columns`. Bounds not listed always stay.
    bounds_first : bool
        Try dropping bounds before rows (prefer explanations by rows).
    solver : callable, optional
        MILP solver ``Model -> SolveResult`` for the feasibility tests;
        default :func:`milp.oracle.solve`.
    time_limit : float, optional
        Seconds per MILP test (with the default solver).
    lp_first : bool
        Try the LP relaxation before each MILP solve.
    int_tol : float
        How close to an integer the LP point's integer columns must be to
        count as a MILP solution.
    largest_first : bool
        At each level, try the groups with the most members first (bounds
        before rows if ``bounds_first``); otherwise in model order.

    Returns
    -------
    IIS

    Raises
    ------
    IISError
        If the model is feasible (or its feasibility could not be decided).
    """
    start = time.perf_counter()
    tester = _Tester(model, solver or _default_solver(time_limit), lp_first, int_tol)
    elements, bound_elems = _candidates(model, bound_columns, bounds_first)
    infeasible_with = _kept_test(tester, model, bound_elems)
    if not infeasible_with(set(elements)):
        raise IISError(
            f"model {model.name!r} is feasible (or its infeasibility could not be shown): "
            "it has no irreducible infeasible subset"
        )
    refine = refine or not group_by  # without groups, single elements are the only level
    keys = list(group_by) + ([lambda e: f"{e.kind}:{e.index}"] if refine else [])
    survivors, levels = _filter_levels(elements, keys, infeasible_with, largest_first, refine)
    if refine:
        groups_out = [str(e) for e in survivors]
        irreducible = "elements"
    else:
        groups_out = levels[-1]
        irreducible = "groups"
    return IIS(
        elements=survivors,
        groups=groups_out,
        irreducible=irreducible,
        tests=tester.tests,
        lp_infeasible=tester.lp_infeasible,
        milp_tests=tester.milp_tests,
        uncertain=tester.uncertain,
        seconds=time.perf_counter() - start,
        levels=levels,
    )


def _candidates(model: Model, bound_columns: Iterable[int] | None,
                bounds_first: bool) -> tuple[list[Element], list[Element]]:
    """The candidate elements in the order they are tried, and those that are bounds."""
    cols = list(candidate_bound_columns(model) if bound_columns is None else bound_columns)
    names = model.column_names
    labels = model.row_labels
    bound_elems = [Element("bounds", j, names[j]) for j in sorted(set(cols))]
    row_elems = [Element("row", i, labels[i]) for i in range(model.num_rows)]
    elements = bound_elems + row_elems if bounds_first else row_elems + bound_elems
    return elements, bound_elems


def _kept_test(tester: _Tester, model: Model,
               bound_elems: list[Element]) -> Callable[[set[Element]], bool]:
    """``infeasible_with(kept)``: whether the model is infeasible with only the rows in
    ``kept``, and the candidate bounds not in ``kept`` made free."""
    n, m = model.num_columns, model.num_rows

    def infeasible_with(kept: set[Element]) -> bool:
        rows = np.zeros(m, dtype=bool)
        free = np.zeros(n, dtype=bool)
        free[[e.index for e in bound_elems]] = True
        for e in kept:
            if e.kind == "row":
                rows[e.index] = True
            else:
                free[e.index] = False
        return tester.infeasible(rows, free)

    return infeasible_with


def _filter_levels(
    elements: list[Element],
    keys: list[Callable[[Element], str]],
    infeasible_with: Callable[[set[Element]], bool],
    largest_first: bool,
    refine: bool,
) -> tuple[list[Element], list[list[str]]]:
    """Run the filter level by level; return the surviving elements (in model order) and
    the group keys kept at each level (but the single elements' level of ``refine``)."""
    survivors = list(elements)
    position = {e: k for k, e in enumerate(elements)}
    levels: list[list[str]] = []
    previous: list[frozenset[Element]] | None = None  # the groups kept a level up
    for level, key in enumerate(keys):
        groups: dict[str, list[Element]] = {}
        for e in survivors:
            groups.setdefault(key(e), []).append(e)
        kept_groups = _filter_groups(groups, set(survivors), previous,
                                     infeasible_with, largest_first)
        previous = [frozenset(groups[g]) for g in kept_groups]
        survivors = [e for g in kept_groups for e in groups[g]]
        survivors.sort(key=position.__getitem__)
        if not (refine and level == len(keys) - 1):
            levels.append(kept_groups)
    return survivors, levels


def _filter_groups(
    groups: dict[str, list[Element]],
    alive: set[Element],
    previous: list[frozenset[Element]] | None,
    infeasible_with: Callable[[set[Element]], bool],
    largest_first: bool,
) -> list[str]:
    """One level of the filter: the keys of the groups kept, each dropped or kept whole.

    ``previous`` holds the groups kept at the level above (None at the first level).
    """
    # A group that is a whole kept group of the level above is still needed: dropping it
    # from a smaller set than the one it was tested in leaves that set feasible too.
    known = ([g for g, members in groups.items() if frozenset(members) in previous]
             if previous is not None else ())

    def without(dropped: set[str]) -> bool:
        gone = {e for g in dropped for e in groups[g]}
        return infeasible_with(alive - gone)

    order = list(groups)
    if largest_first:
        # Big groups first: dropping them early makes the later tests small (fast), and
        # the explanation ends up in few, small groups.
        order.sort(key=lambda g: (groups[g][0].kind != "bounds", -len(groups[g])))
    return deletion_filter(order, without, keep=known)
