r"""The tightest big-M constants a model's bounds and rows allow, and the root LP bound of each.

A rule of :mod:`milp.rules` takes m = min f(x) and M = max f(x) over the box of column bounds
(the paper's definition, by interval arithmetic). Each of its rows, however, only has to hold
at one value of its boolean δ, so each constant only has to bound f on the points with that δ:

=========  =====================================  ==============================
rule 1     r1 −M·δ + z ≤ 0,  r2 m·δ − z ≤ 0        bind at δ = 1: m, M of f | δ = 1
           r3 z ≤ f − m(1−δ), r4 z ≥ f − M(1−δ)    bind at δ = 0: m, M of f | δ = 0
rule 19a   −f + (ε − m)·δ ≤ −m                     m matters at δ = 0 only
rule 19b   f + (M + ε)·δ ≤ M                       M matters at δ = 0 only
cond. eq.  d ≤ M⁺(n − Σδᵢ), d ≥ m⁻(n − Σδᵢ)         bind where some δᵢ = 0
=========  =====================================  ==============================

:func:`tighten_big_m` probes each such δ: it fixes δ = 1, then δ = 0, propagates the rows
(:class:`milp.bnb.propagate.Propagator`, the search's own propagation, from the root's
propagated box) and takes the bounds of f over the box that results. Every feasible point
with that δ lies in it, so the constants stay valid; they are never looser than the paper's.
The rows are written again through the rule's own table (:meth:`milp.rules.Table.rows_for`),
rule 1 with (m₁, M₁) for rows 1–2 and (m₀, M₀) for rows 3–4; the conditional equality with
M⁺, m⁻ from the hull of the boxes with one δᵢ at 0 each. A probe that proves a value of δ
impossible leaves that side's constants as they were. Rule 4 is left as written (its M̃ and
m̃ serve rows that bind at both values of δ).

:func:`root_lp_bound` solves the LP relaxation of a model's arrays (HiGHS through
``scipy.optimize.linprog``), for the comparison of the two.
"""

from __future__ import annotations

import math
from collections import defaultdict
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
import scipy.sparse as sp
from scipy.optimize import linprog

from .bnb.problem import build_problem
from .bnb.propagate import Propagator
from .model import LinExpr, MatrixForm, Model
from .rowstore import split_item_row
from .rules import conditional, rule1, rule19

__all__ = [
    "Tightened",
    "TightenedApplication",
    "root_lp_bound",
    "switched_columns",
    "switched_function",
    "tighten_big_m",
]


_TABLES = {"rule 1": rule1.TABLE, "rule 19a": rule19.TABLE_19A, "rule 19b": rule19.TABLE_19B,
           "conditional equality": conditional.TABLE}


@dataclass
class TightenedApplication:
    """One rule application: the constants as written and the tightest ones found.

    Attributes
    ----------
    application : str
        The rule application's label (its rows are ``f"{application}.r1"`` …).
    rule : str
        ``"rule 1"``, ``"rule 19a"``, ``"rule 19b"`` or ``"conditional equality"``.
    delta : str
        The boolean column probed (the conditional equality's: joined by ``" ∧ "``).
    m, M : float
        The constants as written (over the box of column bounds).
    m_on, M_on : float or None
        Bounds of f when δ = 1 (rule 1's rows 1–2); None where no row uses them or δ = 1 is
        impossible.
    m_off, M_off : float or None
        Bounds of f when δ = 0 (rule 1's rows 3–4, rule 19a's m, rule 19b's M; for the
        conditional equality, of d(x) when some δᵢ = 0).
    impossible : list of int
        The values of δ the probe proved infeasible.
    """

    application: str
    rule: str
    delta: str
    m: float
    M: float
    m_on: float | None = None
    M_on: float | None = None
    m_off: float | None = None
    M_off: float | None = None
    impossible: list[int] = field(default_factory=list)

    @property
    def size(self) -> float:
        """The largest |constant| the rows as written use: max(|m|, |M|) for rule 1, |m| for
        rule 19a, |M| for rule 19b, max(M⁺, −m⁻) for the conditional equality."""
        return self._largest(self.m, self.M, self.m, self.M)

    @property
    def tight_size(self) -> float:
        """The largest |constant| the tightened rows use (as :attr:`size`)."""
        def pick(tight: float | None, written: float) -> float:
            return written if tight is None else tight

        return self._largest(pick(self.m_on, self.m), pick(self.M_on, self.M),
                             pick(self.m_off, self.m), pick(self.M_off, self.M))

    def _largest(self, m_on: float, M_on: float, m_off: float, M_off: float) -> float:
        if self.rule == "rule 19a":
            return abs(m_off)
        if self.rule == "rule 19b":
            return abs(M_off)
        if self.rule == "conditional equality":
            return max(max(0.0, M_off), -min(0.0, m_off))
        return max(abs(m_on), abs(M_on), abs(m_off), abs(M_off))

    @property
    def key_constant(self) -> tuple[str, float, float | None]:
        """The constant that decides the row's relaxation, as written and tightest: rule 1's
        M of rows 1 (z ≤ M·δ), rule 19a's m, rule 19b's M, the conditional equality's M⁺."""
        if self.rule == "rule 1":
            return "M (δ = 1)", self.M, self.M_on
        if self.rule == "rule 19a":
            return "m (δ = 0)", self.m, self.m_off
        if self.rule == "rule 19b":
            return "M (δ = 0)", self.M, self.M_off
        return ("M⁺", max(0.0, self.M),
                None if self.M_off is None else max(0.0, self.M_off))


@dataclass
class Tightened:
    """What :func:`tighten_big_m` found and the model's arrays with the tightened rows.

    Attributes
    ----------
    applications : list of TightenedApplication
        Every rule 1, 19a, 19b and conditional-equality application, in row order.
    form : MatrixForm
        The model's arrays with those applications' rows rewritten (same rows, same order).
    changed_rows : int
        Rows whose numbers changed.
    skipped : dict
        Rule → how many applications were left as written (other rules, or rows whose δ
        could not be told apart from z).
    """

    applications: list[TightenedApplication]
    form: MatrixForm
    changed_rows: int
    skipped: dict[str, int]


def _range(e: LinExpr, lo: np.ndarray, hi: np.ndarray) -> tuple[float, float]:
    low = high = e.constant
    for j, a in e.terms.items():
        if a > 0:
            low += a * lo[j]
            high += a * hi[j]
        else:
            low += a * hi[j]
            high += a * lo[j]
    return float(low), float(high)


def switched_function(
    rule: str, meta: Mapping[str, Any], rows: Sequence[tuple[Mapping[int, float], float]],
    column_index: Mapping[str, int],
) -> LinExpr | None:
    """The affine f(x) a rule application switches, read back from its rows.

    Parameters
    ----------
    rule : str
        The rule name the rows record (``meta["rule"]``).
    meta : dict
        The meta of the application's first row (``m``, ``M``, ``sources``, …).
    rows : list of (coefficients, upper)
        The application's rows in order: column → coefficient, and the row's upper side.
    column_index : mapping
        Column name → index (``meta["sources"]`` names f's columns).

    Returns
    -------
    LinExpr or None
        f(x) (for the conditional equality: d(x) = lhs − f(x)); None for a rule that switches
        no affine function (one-hot, sum of regions) or rows that do not match the table.
    """
    src = [column_index[n] for n in meta.get("sources", {}) if n in column_index]
    # (row, sign of f in it, where f's constant goes): the row of the table that holds f
    # with its constant moved to the upper side, as rules/*.py write it.
    reading = {"rule 1": 3, "rule 19a": 0, "rule 19b": 0, "rule 4": 1,
               "conditional equality": 0}
    if rule not in reading or meta.get("M") is None or len(rows) <= reading[rule]:
        return None
    coefficients, upper = rows[reading[rule]]
    m, M = float(meta["m"]), float(meta["M"])
    if rule == "rule 1":  # M·δ − z + f ≤ M
        sign, constant = 1.0, M - upper
    elif rule == "rule 19a":  # −f + (ε − m)·δ ≤ −m
        sign, constant = -1.0, upper + m
    elif rule == "rule 19b":  # f + (M + ε)·δ ≤ M
        sign, constant = 1.0, M - upper
    elif rule == "rule 4":  # z − f ≤ M̃ (row 2: z ≤ f + M̃)
        sign, constant = -1.0, upper - float(meta.get("M_tilde", max(0.0, -m)))
    else:  # d + M⁺·Σδ ≤ n·M⁺
        n = sum(1 for j in coefficients if j not in src)
        sign, constant = 1.0, float(meta.get("M_plus", max(0.0, M))) * n - upper
    return LinExpr({j: sign * coefficients[j] for j in src if j in coefficients}, constant)


def switched_columns(
    rule: str, meta: Mapping[str, Any], rows: Sequence[Mapping[int, float]],
    column_index: Mapping[str, int], binary: np.ndarray,
) -> list[int]:
    """The continuous columns of the quantity a rule application switches on and off.

    Rule 1 and rule 4: the product column z (the one column of the rows that is neither
    boolean nor in f); rules 19a/19b: the columns of f; the conditional equality: the columns
    of d = lhs − f. Empty for a row no rule wrote or a rule without a switched quantity.

    Parameters
    ----------
    rule, meta : str, mapping
        ``meta["rule"]`` and the meta of the application's first row.
    rows : sequence of mapping
        Each row of the application: column → coefficient.
    column_index : mapping
        Column name → index.
    binary : numpy.ndarray of bool
        Which columns are binary.
    """
    src = {column_index[n] for n in meta.get("sources", {}) if n in column_index}
    if rule in ("rule 1", "rule 4"):
        cols = set().union(*(set(r) for r in rows)) - src
        return sorted(j for j in cols if not binary[j])
    if rule in ("rule 19a", "rule 19b", "conditional equality"):
        return sorted(j for j in src if not binary[j])
    return []


def tighten_big_m(model: Model, *, int_tol: float = 1e-6, feas_tol: float = 1e-6) -> Tightened:
    """Probe the booleans of every rule 1, 19a, 19b and conditional equality and rewrite the
    rows with the tightest constants.

    Parameters
    ----------
    model : Model
        A model whose rule rows record ``rule``, ``m``, ``M`` (and ``eps``) and ``sources``
        in their meta, as :mod:`milp.rules` writes them.
    int_tol, feas_tol : float
        The tolerances of the propagation (those of the branch-and-bound).

    Returns
    -------
    Tightened
    """
    mf = model.matrix()
    rows = model.rows()
    problem = build_problem(model, int_tol)
    probe = _Probes(problem, Propagator(problem, feas_tol))
    groups, skipped = _applications(rows)
    reader = _Reader(mf)
    new_rows: dict[int, tuple[list[int], list[float], float, float]] = {}
    applications: list[TightenedApplication] = []
    for stem, idx in groups.items():
        switch = reader.read(stem, idx, rows[idx[0]].meta, skipped)
        if switch is None:
            continue
        app = TightenedApplication(stem, switch.rule,
                                   " ∧ ".join(mf.col_names[j] for j in switch.deltas),
                                   switch.m, switch.M)
        if switch.rule == "conditional equality":
            written = _tightened_conditional(switch, app, probe)
        else:
            written = _tightened_single(switch, app, probe)
        for i, row in zip(idx, written, strict=True):
            new_rows[i] = row
        applications.append(app)

    form, changed = _rewritten(mf, new_rows)
    return Tightened(applications, form, changed, dict(skipped))


def _applications(rows: Sequence[Any]) -> tuple[dict[str, list[int]], defaultdict[str, int]]:
    """The rows of each application of a rule of :data:`_TABLES`, by label stem, and how
    many applications of other rules (counted at their first row) are left as written."""
    groups: dict[str, list[int]] = defaultdict(list)
    skipped: defaultdict[str, int] = defaultdict(int)
    for i, r in enumerate(rows):
        rule = r.meta.get("rule")
        if rule is None or r.meta.get("M") is None:
            continue
        split = split_item_row(r.label)
        if rule not in _TABLES or split is None:
            if split is None or split[1] == 1:
                skipped[str(rule)] += 1
            continue
        groups[split[0]].append(i)
    return groups, skipped


class _Probes:
    """The propagated box of each probe δ_j = value, from the root's propagated box, made
    once (None when the probe is infeasible)."""

    def __init__(self, problem: Any, propagator: Propagator):
        self.problem = problem
        self.propagator = propagator
        root = propagator.run(problem.lower, problem.upper)
        if root.infeasible or root.box is None:
            self.start = (problem.lower, problem.upper)
        else:
            self.start = root.box
        self.boxes: dict[tuple[int, int], tuple[np.ndarray, np.ndarray] | None] = {}

    def __call__(self, j: int, value: int) -> tuple[np.ndarray, np.ndarray] | None:
        """The box with δ_j fixed to ``value`` and propagated, or None if it is empty."""
        key = (j, value)
        if key not in self.boxes:
            lo, hi = self.problem.lower.copy(), self.problem.upper.copy()
            lo[j] = hi[j] = float(value)
            out = self.propagator.run(lo, hi, start=self.start)
            self.boxes[key] = None if out.infeasible or out.box is None else out.box
        return self.boxes[key]


@dataclass
class _Switch:
    """One rule application read back from its rows: what its table needs to write them
    again."""

    rule: str
    deltas: list[int]
    """Its booleans (one, except for the conditional equality)."""
    z: int | None
    """Rule 1's product column (None for the other rules)."""
    f: LinExpr
    """The affine f(x) it switches (the conditional equality's d(x))."""
    m: float
    M: float
    eps: float


class _Reader:
    """Reads rule applications back from a model's arrays (:meth:`read`)."""

    def __init__(self, mf: MatrixForm):
        self.mf = mf
        self.A = mf.A.tocsr()
        self.index = {n: j for j, n in enumerate(mf.col_names)}
        self.binary = mf.integrality.astype(bool) & (mf.col_lower >= 0) & (mf.col_upper <= 1)

    def read(self, stem: str, idx: list[int], meta: Mapping[str, Any],
             skipped: defaultdict[str, int]) -> _Switch | None:
        """The application whose rows are ``idx`` (``meta``: its first row's), or None,
        counted in ``skipped``, when its rows do not have the shape its table writes."""
        A, rule = self.A, meta["rule"]
        source_cols = {self.index[n] for n in meta.get("sources", {})}
        cols_of = [dict(zip(A.indices[A.indptr[i]:A.indptr[i + 1]].tolist(),
                            A.data[A.indptr[i]:A.indptr[i + 1]].tolist(), strict=True))
                   for i in idx]
        others = set().union(*(set(c) for c in cols_of)) - source_cols
        deltas = sorted(j for j in others if self.binary[j])
        if not deltas:  # a δ coefficient of 0 (e.g. rule 19a with m = ε = 0): nothing to do
            skipped[f"{rule} without a δ term"] += 1
            return None
        if (len(deltas) != 1 and rule != "conditional equality") or (
                rule == "rule 1" and (len(idx) != 4 or len(others) != 2)):
            skipped[rule] += 1
            return None
        m, M, eps = float(meta["m"]), float(meta["M"]), float(meta.get("eps", 0.0))
        f = switched_function(rule, meta, [(c, float(self.mf.row_upper[i]))
                                           for c, i in zip(cols_of, idx, strict=True)],
                              self.index)
        if f is None:
            skipped[rule] += 1
            return None
        z = next(j for j in others if j != deltas[0]) if rule == "rule 1" else None
        return _Switch(rule, deltas, z, f, m, M, eps)


def _clipped_range(f: LinExpr, box: tuple[np.ndarray, np.ndarray], m: float, M: float
                   ) -> tuple[float, float]:
    """The bounds of f over the box, kept within the written [m, M]."""
    lo, hi = _range(f, *box)
    return max(m, lo), min(M, hi)


def _or_written(tight: float | None, written: float) -> float:
    """The tightened constant where one was found, else the one as written."""
    return written if tight is None else tight


def _tightened_conditional(s: _Switch, app: TightenedApplication, probe: _Probes
                           ) -> list[tuple[list[int], list[float], float, float]]:
    """Probe each δᵢ = 0 of a conditional equality, record m⁻, M⁺ in ``app`` and return
    its rows written again with them."""
    # Rows 1-2 bind where some δᵢ = 0 (k = n − Σδᵢ ≥ 1): d's bounds over the boxes
    # with one δᵢ at 0 each bound d there, and k ≥ 1 keeps d ≤ k·max(0, M₀).
    boxes = [probe(j, 0) for j in s.deltas]
    ranges = [_range(s.f, *b) for b in boxes if b is not None]
    if ranges:
        app.m_off = max(s.m, min(r[0] for r in ranges))
        app.M_off = min(s.M, max(r[1] for r in ranges))
    app.impossible = [0] if not ranges else []
    return conditional.TABLE.rows_for(
        {"deltas": s.deltas}, {"d": s.f},
        {"n": float(len(s.deltas)),
         "M_plus": max(0.0, _or_written(app.M_off, s.M)),
         "m_minus": min(0.0, _or_written(app.m_off, s.m))})


def _tightened_single(s: _Switch, app: TightenedApplication, probe: _Probes
                      ) -> list[tuple[list[int], list[float], float, float]]:
    """Probe δ = 0 (and for rule 1 δ = 1) of a rule 1, 19a or 19b application, record the
    bounds of f in ``app`` and return its rows written again with them."""
    d = s.deltas[0]
    off = probe(d, 0)
    if off is None:
        app.impossible.append(0)
    else:
        app.m_off, app.M_off = _clipped_range(s.f, off, s.m, s.M)
    if s.rule == "rule 1":
        on = probe(d, 1)
        if on is None:
            app.impossible.append(1)
        else:
            app.m_on, app.M_on = _clipped_range(s.f, on, s.m, s.M)
        # Rows 1-2 bind at δ = 1, rows 3-4 at δ = 0.
        first = rule1.TABLE.rows_for({"z": s.z, "delta": d}, {"f": s.f},
                                     {"m": _or_written(app.m_on, s.m),
                                      "M": _or_written(app.M_on, s.M)})
        second = rule1.TABLE.rows_for({"z": s.z, "delta": d}, {"f": s.f},
                                      {"m": _or_written(app.m_off, s.m),
                                       "M": _or_written(app.M_off, s.M)})
        return first[:2] + second[2:]
    constants = {"m": s.m, "M": s.M, "eps": s.eps}
    if s.rule == "rule 19a" and app.m_off is not None:
        constants["m"] = app.m_off
    if s.rule == "rule 19b" and app.M_off is not None:
        constants["M"] = app.M_off
    return _TABLES[s.rule].rows_for({"delta": d}, {"f": s.f}, constants)


def _rewritten(mf: MatrixForm, new_rows: dict[int, tuple[list[int], list[float], float, float]]
               ) -> tuple[MatrixForm, int]:
    """The arrays with rows replaced (zero coefficients dropped), and how many changed."""
    A = mf.A.tocsr()
    indptr, indices, data = [0], [], []
    lower, upper = mf.row_lower.copy(), mf.row_upper.copy()
    changed = 0
    for i in range(A.shape[0]):
        s, e = A.indptr[i], A.indptr[i + 1]
        if i in new_rows:
            cols, vals, lo, hi = new_rows[i]
            keep = [(c, v) for c, v in zip(cols, vals, strict=True) if v != 0.0]
            before = dict(zip(A.indices[s:e].tolist(), A.data[s:e].tolist(), strict=True))
            if dict(keep) != before or lo != lower[i] or hi != upper[i]:
                changed += 1
            indices += [c for c, _ in keep]
            data += [v for _, v in keep]
            lower[i], upper[i] = lo, hi
        else:
            indices += A.indices[s:e].tolist()
            data += A.data[s:e].tolist()
        indptr.append(len(indices))
    new_a = sp.csr_matrix((np.asarray(data, float), np.asarray(indices, np.int64),
                           np.asarray(indptr, np.int64)), shape=A.shape)
    return replace(mf, A=new_a, row_lower=lower, row_upper=upper), changed


def root_lp_bound(form: MatrixForm) -> dict[str, Any]:
    """The LP relaxation's optimum of a model's arrays (integrality dropped).

    Returns
    -------
    dict
        ``status`` (``optimal``, ``infeasible``, ``unbounded`` or ``error``), ``bound`` (the
        optimum in the model's own sense, None unless optimal) and ``iterations``.
    """
    if form.Q is not None and form.Q.nnz:
        raise ValueError("root_lp_bound: the model has a quadratic objective")
    c, c0, _ = form.minimization()
    A = form.A.tocsr()
    lo, hi = form.row_lower, form.row_upper
    eq = np.isfinite(lo) & np.isfinite(hi) & (lo == hi)
    up = np.isfinite(hi) & ~eq
    dn = np.isfinite(lo) & ~eq
    A_ub = sp.vstack([A[up], -A[dn]]).tocsr()
    b_ub = np.concatenate([hi[up], -lo[dn]])
    res = linprog(c, A_ub=A_ub if A_ub.shape[0] else None, b_ub=b_ub if b_ub.size else None,
                  A_eq=A[eq] if eq.any() else None, b_eq=lo[eq] if eq.any() else None,
                  bounds=np.column_stack([form.col_lower, form.col_upper]), method="highs")
    status = {0: "optimal", 2: "infeasible", 3: "unbounded"}.get(res.status, "error")
    bound = None
    if status == "optimal":
        value = float(res.fun) + c0
        bound = -value if form.maximize else value
        if not math.isfinite(bound):
            bound = None
    return {"status": status, "bound": bound, "iterations": int(getattr(res, "nit", 0) or 0)}
