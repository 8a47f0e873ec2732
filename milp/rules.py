r"""Big-M rules: logic on boolean columns written as linear rows.

A mixed-integer linear program can only state linear inequalities, yet a design
problem is full of logic: *if* propeller 2 is selected *then* the thrust is
that propeller's thrust; *exactly one* region of a curve is active. The big-M
technique turns each such statement into a few linear rows over a boolean
column δ ∈ {0, 1} and the continuous columns x. This module writes those rows
into a :class:`milp.Model`, in the form of the paper (*Multicopter Design
Optimization and Validation*, section 3, after Bemporad and Morari 1999 and
Mignone 2002).

The idea in one example
-----------------------
Suppose we want "δ = 0 → f(x) ≤ 0" for an affine f. Write

    f(x) ≤ M·δ,        where M ≥ max f(x) over the box of column bounds.

At δ = 0 the row reads f(x) ≤ 0, the statement we want. At δ = 1 it reads
f(x) ≤ M, which every x in the box satisfies anyway: the row is switched off.
Every rule below is built the same way: a row that is the wanted linear
statement at one value of δ and is *implied by the column bounds* at the
other. Such a row is linear in δ, so it interpolates between the two cases,
and at a fractional δ (in the LP relaxation that branch-and-bound solves) it
lies in between.

Choosing M
----------
The constant must be large enough and no larger:

- too small, and the "switched off" row still cuts away points that the logic
  allows: the model becomes wrong, silently;
- too large, and the LP relaxation is weak (a small fractional δ already
  switches the row largely off, so branch-and-bound needs more nodes), and
  the tolerances stop meaning what they say: with M = 10⁹, a δ = 10⁻⁶ that
  the integrality tolerance accepts as 0 still relaxes the row by 10³.

So each rule computes the tightest M it can prove valid: with the paper's
notation

    m = min f(x),   M = max f(x)   over x ∈ X,

where X is the box of column bounds, by interval arithmetic
(:meth:`Model.bounds_of`): for f = Σ aⱼ xⱼ + c, M = c + Σ aⱼ·(uⱼ if aⱼ > 0
else lⱼ). An expression over a column with an infinite bound has no finite M;
the rule then raises :class:`~milp.errors.UnboundedExpressionError` naming
the column. There is no fallback to a default such as 10⁶. A caller who
knows tighter bounds (from other rows, say) passes ``bounds=(m, M)``; the
rule records that they came from the caller. Bounds that are too narrow
make the model wrong, as described above.

What each rule records
----------------------
Each row gets a label derived from the caller's ``label`` (``f"{label}.r1"``
...), a provenance ``"<caller's provenance>; rule 1, row 2 of 4"`` and a
``meta`` dict with the rule, the row, ``m``, ``M`` (rule 4 also ``M_tilde``
and ``m_tilde``, rules 19a/19b also ``eps``), ``bounds_from`` (interval
arithmetic or the caller) and ``sources``: every column of f with the
``(lower, upper)`` bounds that m and M were computed from. Hence
:meth:`Model.big_m_values` lists every M together with where it came from.
Each function returns a :class:`RuleRows` with the same information. (The
model stores one such record per rule application and spells out each row's
label, provenance and meta when the row is read: :mod:`milp.rowstore`.)

The rules
---------
- :func:`product`, rule 1: z = δ·f(x).
- :func:`product_all`, rule 4: z = (δ₁ ∧ … ∧ δₙ)·f(x).
- :func:`nonpositive_implies_off`, rule 19a: [f(x) ≤ 0] → [δ = 0].
- :func:`nonnegative_implies_off`, rule 19b: [f(x) ≥ 0] → [δ = 0].
- :func:`conditional_equality`: [δ₁ ∧ … ∧ δₙ] → [lhs = f(x)], with no
  auxiliary column.
- :func:`piecewise_linear`: the paper's approximation y ≈ g(x) of a positive
  increasing function (its Fig. 3), built from rules 1, 19a and 19b.
- :func:`product_alls` and :func:`conditional_equalities`: the batch forms of
  rule 4 and of the conditional equality, for layouts that apply them hundreds
  of times (the same rows, written as one batch).

In every rule f(x) is an affine expression (a :class:`~milp.model.LinExpr`,
a :class:`~milp.model.Var` or a number).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from .errors import ModelError
from .model import ExprLike, Kind, LinExpr, Model, Var

#: ε relative to the magnitude max(|m|, |M|) of f (see :func:`default_eps`).
EPS_RELATIVE = 1e-5
#: The smallest default ε, for an f of tiny magnitude (see :func:`default_eps`).
EPS_ABSOLUTE = 1e-6


@dataclass(slots=True)
class RuleRows:
    """What one rule wrote into a model, for audits and ``explain``.

    Attributes
    ----------
    rule : str
        ``"rule 1"``, ``"rule 4"``, ``"rule 19a"``, ``"rule 19b"``,
        ``"conditional equality"``, ``"one-hot"`` or ``"sum of regions"``.
    rows : list of int
        Indices of the rows written, in order.
    m, M : float or None
        The lower and upper bound of f(x) the rows use (None for a row
        without a big-M constant, such as the one-hot row).
    sources : dict
        Column name → ``(lower, upper)``: the column bounds that m and M
        were computed from (recorded also when the caller gave ``bounds``).
    meta : dict
        Everything else the rule recorded: ``bounds_from``, and for rule 4
        ``M_tilde``, ``m_tilde``, for rules 19a/19b ``eps``.
    """

    rule: str
    rows: list[int]
    m: float | None
    M: float | None
    sources: dict[str, tuple[float, float]]
    meta: dict[str, Any] = field(default_factory=dict)


def default_eps(m: float, M: float) -> float:
    """The default ε of rules 19a/19b for an f with range [m, M].

    ``max(EPS_ABSOLUTE, EPS_RELATIVE · max(|m|, |M|))``, i.e. 10⁻⁵ of the
    magnitude of f, and at least 10⁻⁶.

    The paper takes ε "typically the machine precision", but an LP solver
    accepts a row that is violated by less than its feasibility tolerance
    (HiGHS: 10⁻⁷ by default, other solvers 10⁻⁹ to 10⁻⁶), and a
    branch-and-bound accepts δ = 1 − 10⁻⁶ as integral, which loosens the row
    ``f ≥ m + (ε − m)·δ`` by 10⁻⁶·|ε − m|. An ε below both is not enforced
    at all: the solver would accept δ = 1 with f = 0. With ε = 10⁻⁵·max(|m|,
    |M|) the strict inequality survives both tolerances (f ≥ about
    0.9·ε > 0), while staying far below any difference the multicopter model
    resolves (e.g. a region of the n³ approximation spans 1/230 of its range).

    Parameters
    ----------
    m, M : float
        Lower and upper bound of f.

    Returns
    -------
    float
        ε > 0.
    """
    return max(EPS_ABSOLUTE, EPS_RELATIVE * max(abs(m), abs(M)))


# ----------------------------------------------------------------------------
# Shared plumbing: validation, ranges, writing rows with provenance and meta
# ----------------------------------------------------------------------------


def _affine(f: ExprLike, argname: str) -> LinExpr:
    try:
        e = LinExpr.of(f)
    except TypeError as exc:
        raise ModelError(f"{argname}: {exc}") from None
    # Zero coefficients carry no bound information (and 0·∞ would poison
    # the interval arithmetic), so they are dropped before anything else.
    return LinExpr._own({j: a for j, a in e.terms.items() if a != 0.0}, e.constant)


def _check_label(label: str, argname: str = "label") -> None:
    if not isinstance(label, str) or not label or any(map(str.isspace, label)):
        raise ModelError(f"{argname} {label!r} must be a non-empty string without whitespace")


def _check_boolean(model: Model, var: Var, argname: str) -> None:
    if not isinstance(var, Var):
        raise ModelError(f"{argname} must be a column handle (Var), not {type(var).__name__}")
    kind = model.kind(var)
    if kind is Kind.BINARY:
        return
    lower, upper = model.bounds(var)
    if kind is not Kind.INTEGER or lower < 0.0 or upper > 1.0:
        raise ModelError(
            f"{argname} {model.column_name(var.index)!r} must be a binary column (δ ∈ {{0, 1}}), "
            f"it is {kind.value} with bounds [{lower}, {upper}]"
        )


def _check_deltas(model: Model, deltas: Sequence[Var], argname: str = "deltas") -> list[Var]:
    deltas = list(deltas)
    if not deltas:
        raise ModelError(f"{argname} must hold at least one boolean column")
    binary = Kind.BINARY
    if not (all(type(d) is Var for d in deltas)
            and all(k is binary for k in model.kinds(deltas))):
        for i, d in enumerate(deltas):  # finds the offender and says what it is
            _check_boolean(model, d, f"{argname}[{i}]")
    if len({d.index for d in deltas}) != len(deltas):
        raise ModelError(f"{argname} lists the same column twice")
    return deltas


def _check_absent(e: LinExpr, columns: Sequence[Var], what: str, model: Model) -> None:
    for v in columns:
        if v.index in e.terms:
            raise ModelError(f"{what} must not contain the column {model.column_name(v.index)!r}")


def _sources(model: Model, e: LinExpr) -> dict[str, tuple[float, float]]:
    return {model.column_name(j): model.bounds(j) for j in e.terms}


def _range_of(
    model: Model,
    e: LinExpr,
    bounds: tuple[float, float] | None,
    context: str,
) -> tuple[float, float, str]:
    """m, M of ``e`` and where they came from (``"interval arithmetic"`` or ``"caller"``)."""
    if bounds is None:
        m, M = model.bounds_of(e, context=context)
        return m, M, "interval arithmetic"
    try:
        m, M = (float(b) for b in bounds)
    except (TypeError, ValueError):
        raise ModelError(f"{context}: bounds must be a pair (m, M), got {bounds!r}") from None
    if not (math.isfinite(m) and math.isfinite(M)):
        raise ModelError(f"{context}: bounds (m, M) = ({m}, {M}) must be finite")
    if m > M:
        raise ModelError(f"{context}: bounds (m, M) = ({m}, {M}) have m > M")
    return m, M, "caller"


@dataclass
class _RowSpec:
    expr: LinExpr
    sense: str
    rhs: float


# A row as the model stores it: (columns, coefficients, lower, upper).
_Raw = tuple[list[int], list[float], float, float]
_INF = math.inf


def _raw(spec: _RowSpec) -> _Raw:
    bound = spec.rhs - spec.expr.constant
    lo, hi = {"<=": (-_INF, bound), ">=": (bound, _INF), "==": (bound, bound)}[spec.sense]
    return list(spec.expr.terms), list(spec.expr.terms.values()), lo, hi


def _write(
    model: Model,
    rule: str,
    label: str,
    provenance: str,
    specs: Sequence[_RowSpec | _Raw],
    meta: dict[str, Any],
) -> list[int]:
    """Write ``specs`` as one rule item: rows ``f"{label}.r1"`` … with provenance and meta.

    Row k of n gets the provenance ``"<provenance>; <rule>, row k of n"`` and the
    meta ``{"rule": rule, "row": "k of n", **meta}``, made when the row is read
    (:meth:`milp.model.Model.add_rule_rows`). All labels are checked before the
    first row is written, so that a failing rule leaves the model as it was.
    """
    raw = [_raw(sp) if type(sp) is _RowSpec else sp for sp in specs]
    at = model.add_rule_rows([rule], [label], [len(raw)], [provenance], [meta],
                             ([r[0] for r in raw], [r[1] for r in raw], [r[2] for r in raw],
                              [r[3] for r in raw]))
    return list(range(at, at + len(raw)))


def _write_items(
    model: Model,
    labels: Sequence[str],
    provenances: Sequence[str],
    made: Sequence[tuple[Sequence[_RowSpec | _Raw], dict[str, Any], RuleRows]],
) -> list[RuleRows]:
    """Write rule items made by a ``_*_rows`` helper (rows, meta, RuleRows without rows)
    as one batch, as :func:`_write` writes one; fills in and returns each RuleRows."""
    raws = [[_raw(sp) if type(sp) is _RowSpec else sp for sp in specs] for specs, _, _ in made]
    flat = [r for rows in raws for r in rows]
    at = model.add_rule_rows(
        [rule_rows.rule for _, _, rule_rows in made], labels, [len(rows) for rows in raws],
        provenances, [meta for _, meta, _ in made],
        ([r[0] for r in flat], [r[1] for r in flat], [r[2] for r in flat], [r[3] for r in flat]))
    out = []
    for rows, (_, _, rule_rows) in zip(raws, made, strict=True):
        rule_rows.rows = list(range(at, at + len(rows)))
        out.append(rule_rows)
        at += len(rows)
    return out


def _rule1_rows(z: int, d: int, f: LinExpr, m: float, M: float) -> list[_Raw]:
    """Rule 1's four rows for z = δ·f(x) (see :func:`product`), as raw rows."""
    fc, fv, c = list(f.terms), list(f.terms.values()), f.constant
    return [
        ([d, z], [-M, 1.0], -_INF, 0.0),
        ([d, z], [m, -1.0], -_INF, 0.0),
        ([d, z, *fc], [-m, 1.0, *(-a for a in fv)], -_INF, -m + c),
        ([d, z, *fc], [M, -1.0, *fv], -_INF, M - c),
    ]


def _rule19a_row(d: int, f: LinExpr, m: float, eps: float) -> _Raw:
    """Rule 19a's row −f(x) + (ε − m)·δ ≤ −m (see :func:`nonpositive_implies_off`)."""
    return ([*f.terms, d], [*(-a for a in f.terms.values()), eps - m], -_INF, -m + f.constant)


def _rule19b_row(d: int, f: LinExpr, M: float, eps: float) -> _Raw:
    """Rule 19b's row f(x) + (M + ε)·δ ≤ M (see :func:`nonnegative_implies_off`)."""
    return ([*f.terms, d], [*f.terms.values(), M + eps], -_INF, M - f.constant)


# ----------------------------------------------------------------------------
# Rule 1
# ----------------------------------------------------------------------------


def product(
    model: Model,
    z: Var,
    delta: Var,
    f: ExprLike,
    *,
    label: str,
    provenance: str = "",
    bounds: tuple[float, float] | None = None,
) -> RuleRows:
    r"""Rule 1: z = δ·f(x), the product of a boolean and an affine function.

    The statement is "IF δ = 1 THEN z = f(x) ELSE z = 0". With m = min f(x),
    M = max f(x), the paper writes it as the four rows

    ====  ===================================
    r1    −M·δ + z ≤ 0
    r2    m·δ − z ≤ 0
    r3    −m·δ + z ≤ f(x) − m
    r4    M·δ − z ≤ −f(x) + M
    ====  ===================================

    At δ = 0, rows 1–2 give 0 ≤ z ≤ 0, and rows 3–4 read f(x) − M ≤ z ≤
    f(x) − m, which z = 0 satisfies because m ≤ f(x) ≤ M. At δ = 1, rows 3–4
    give f(x) ≤ z ≤ f(x), and rows 1–2 read m ≤ z ≤ M, which z = f(x)
    satisfies. This holds for every sign of m and M (including m = M).

    Parameters
    ----------
    model : Model
        Where the rows go.
    z : Var
        The product column (its own bounds should not be tighter than
        [min(0, m), max(0, M)], or they cut away values of the product).
    delta : Var
        A binary column.
    f : LinExpr, Var or number
        The affine f(x); must not contain z or δ.
    label : str
        Row labels are ``f"{label}.r1"`` … ``f"{label}.r4"``.
    provenance : str
        Prefix of each row's provenance (e.g. ``"eq. 35"``).
    bounds : (float, float), optional
        (m, M) known to the caller, tighter than the interval arithmetic;
        must be finite with m ≤ M.

    Returns
    -------
    RuleRows
        The four rows, m, M and the column bounds they came from.

    Raises
    ------
    UnboundedExpressionError
        f(x) has a column with an infinite bound (and no ``bounds`` given).
    """
    rule = "rule 1"
    _check_label(label)
    _check_boolean(model, delta, "delta")
    if not isinstance(z, Var):
        raise ModelError(f"z must be a column handle (Var), not {type(z).__name__}")
    e = _affine(f, "f")
    _check_absent(e, [z, delta], "f", model)
    m, M, origin = _range_of(model, e, bounds, f"{rule} for {z.name} = {delta.name}·f(x)")
    sources = _sources(model, e)
    specs = _rule1_rows(z.index, delta.index, e, m, M)
    meta = {"m": m, "M": M, "sources": sources, "bounds_from": origin}
    rows = _write(model, rule, label, provenance, specs, meta)
    return RuleRows(rule, rows, m, M, sources, {"bounds_from": origin})


# ----------------------------------------------------------------------------
# Rule 4
# ----------------------------------------------------------------------------


def product_all(
    model: Model,
    z: Var,
    deltas: Sequence[Var],
    f: ExprLike,
    *,
    label: str,
    provenance: str = "",
    bounds: tuple[float, float] | None = None,
    tighten: bool = False,
) -> RuleRows:
    r"""Rule 4: z = (δ₁ ∧ … ∧ δₙ)·f(x), the product of a conjunction and f.

    The statement is "IF all δᵢ = 1 THEN z = f(x) ELSE z = 0". With m, M
    the bounds of f(x), M̃ = max(0, −m) and m̃ = min(0, −M), the paper writes
    the 4 + 2n rows

    =========  ==========================================
    r1         z + M̃·Σδᵢ ≤ f(x) + n·M̃
    r2         z ≤ f(x) + M̃
    r3         −z − m̃·Σδᵢ ≤ −f(x) − n·m̃
    r4         −z ≤ −f(x) − m̃
    r5 …       z + m̃·δᵢ ≤ 0           (i = 1 … n)
    … r(4+2n)  −z − M̃·δᵢ ≤ 0          (i = 1 … n)
    =========  ==========================================

    Why it holds. Rows 5 … read min(0, m)·δᵢ ≤ z ≤ max(0, M)·δᵢ (since
    −M̃ = min(0, m) and −m̃ = max(0, M)). If some δᵢ = 0 they give z = 0;
    with k = n − Σδᵢ ≥ 1, rows 1–4 then ask f(x) + m̃·k ≤ 0 ≤ f(x) + M̃·k and
    f(x) + m̃ ≤ 0 ≤ f(x) + M̃, true for every sign: f(x) + M̃ ≥ f(x) − m ≥ 0
    if m < 0, and f(x) ≥ m ≥ 0 otherwise (symmetrically for m̃). If all
    δᵢ = 1, rows 1 and 3 give z = f(x), and rows 2, 4, 5 … hold because
    M̃ ≥ 0 ≥ m̃ and min(0, m) ≤ f(x) ≤ max(0, M).

    So the paper's rule is exact at every boolean point for every sign of m
    and M (the tests check all δ ∈ {0,1}ⁿ for n ≤ 3). It is, however,
    weaker in the LP relaxation than rule 1 when f has one sign: for m > 0
    the clamp M̃ = max(0, −m) = 0 turns rows 1 and 2 into the same row
    z ≤ f(x), and rows r(5+n) … into n copies of z ≥ 0, where rule 1 (n = 1)
    has z ≤ f(x) − m·(1 − δ) and z ≥ m·δ (symmetrically for M < 0).
    ``tighten=True`` adds, in that case, the n + 1 valid rows

    - m > 0: z ≤ f(x) − m·(1 − δᵢ) for each i, and z ≥ m·(Σδᵢ − n + 1);
    - M < 0: z ≥ f(x) − M·(1 − δᵢ) for each i, and z ≤ M·(Σδᵢ − n + 1);

    with which the relaxation for n = 1 is that of rule 1. (Valid: if some
    δⱼ = 0 then z = 0 and, for m > 0, f(x) − m ≥ 0 and f(x) ≥ 0 cover both
    δᵢ = 0 and δᵢ = 1 with another δⱼ = 0, while Σδ − n + 1 ≤ 0.)

    Parameters
    ----------
    model : Model
        Where the rows go.
    z : Var
        The product column.
    deltas : sequence of Var
        n ≥ 1 distinct binary columns.
    f : LinExpr, Var or number
        The affine f(x); must not contain z or any δᵢ.
    label : str
        Row labels are ``f"{label}.r1"`` … ``f"{label}.r{4 + 2n}"`` (and on,
        with ``tighten``).
    provenance : str
        Prefix of each row's provenance.
    bounds : (float, float), optional
        (m, M) known to the caller; finite, m ≤ M.
    tighten : bool
        Add the n + 1 rows above when 0 ∉ [m, M] (default: the paper's rows
        only). Nothing is added when m ≤ 0 ≤ M.

    Returns
    -------
    RuleRows
        The rows; ``meta`` has ``M_tilde``, ``m_tilde`` and ``tightened``.
    """
    return _write_items(model, [label], [provenance],
                        [_product_all_rows(model, z, deltas, f, label, bounds, tighten)])[0]


def product_alls(
    model: Model,
    items: Sequence[tuple[Var, Sequence[Var], ExprLike]],
    *,
    labels: Sequence[str],
    provenances: Sequence[str],
    bounds: Sequence[tuple[float, float] | None] | None = None,
) -> list[RuleRows]:
    """:func:`product_all` for many ``(z, deltas, f)`` items, written as one batch.

    The same rows, labels, provenance and meta as one call per item (item i labeled
    ``labels[i]``, with ``provenances[i]`` and, if given, ``bounds[i]``); for a layout
    that writes one product per component triple. Every item is checked before the first
    row is written.
    """
    bounds = [None] * len(items) if bounds is None else list(bounds)
    if not len(items) == len(labels) == len(provenances) == len(bounds):
        raise ModelError("product_alls: items, labels, provenances and bounds must have one "
                         "entry each")
    return _write_items(model, labels, provenances, [
        _product_all_rows(model, z, deltas, f, label, b, False)
        for (z, deltas, f), label, b in zip(items, labels, bounds, strict=True)])


def _product_all_rows(
    model: Model,
    z: Var,
    deltas: Sequence[Var],
    f: ExprLike,
    label: str,
    bounds: tuple[float, float] | None,
    tighten: bool,
) -> tuple[list[_RowSpec | _Raw], dict[str, Any], RuleRows]:
    """The checks, m and M, and the rows of one rule 4 (the RuleRows' ``rows`` is filled
    in when they are written)."""
    rule = "rule 4"
    _check_label(label)
    deltas = _check_deltas(model, deltas)
    if not isinstance(z, Var):
        raise ModelError(f"z must be a column handle (Var), not {type(z).__name__}")
    e = _affine(f, "f")
    _check_absent(e, [z, *deltas], "f", model)
    names = " ∧ ".join(d.name for d in deltas)
    m, M, origin = _range_of(model, e, bounds, f"{rule} for {z.name} = ({names})·f(x)")
    sources = _sources(model, e)
    n = len(deltas)
    M_tilde = max(0.0, -m)
    m_tilde = min(0.0, -M)
    total = LinExpr.sum(deltas)
    # The rows as (columns, coefficients, lower, upper), f's constant c moved over.
    zj, ds = z.index, [d.index for d in deltas]
    fc, fv, c = list(e.terms), list(e.terms.values()), e.constant
    neg_fv = [-a for a in fv]
    specs: list[_RowSpec | _Raw] = [
        ([zj, *ds, *fc], [1.0, *[M_tilde] * n, *neg_fv], -_INF, n * M_tilde + c),
        ([zj, *fc], [1.0, *neg_fv], -_INF, M_tilde + c),
        ([zj, *ds, *fc], [-1.0, *[-m_tilde] * n, *fv], -_INF, -n * m_tilde - c),
        ([zj, *fc], [-1.0, *fv], -_INF, -m_tilde - c),
    ]
    specs += [([zj, d], [1.0, m_tilde], -_INF, 0.0) for d in ds]
    specs += [([zj, d], [-1.0, -M_tilde], -_INF, 0.0) for d in ds]
    tightened = False
    if tighten and m > 0.0:
        specs += [_RowSpec(z - e - m * d, "<=", -m) for d in deltas]
        specs.append(_RowSpec(z - m * total, ">=", -m * (n - 1)))
        tightened = True
    elif tighten and M < 0.0:
        specs += [_RowSpec(z - e - M * d, ">=", -M) for d in deltas]
        specs.append(_RowSpec(z - M * total, "<=", -M * (n - 1)))
        tightened = True
    extra = {"M_tilde": M_tilde, "m_tilde": m_tilde, "n": n, "tightened": tightened}
    meta = {"m": m, "M": M, "sources": sources, "bounds_from": origin, **extra}
    return specs, meta, RuleRows(rule, [], m, M, sources, {"bounds_from": origin, **extra})


# ----------------------------------------------------------------------------
# Rules 19a and 19b
# ----------------------------------------------------------------------------


def _eps_of(eps: float | None, m: float, M: float, context: str) -> float:
    if eps is None:
        return default_eps(m, M)
    eps = float(eps)
    if not (math.isfinite(eps) and eps > 0.0):
        raise ModelError(f"{context}: eps must be a finite positive number, got {eps}")
    return eps


def nonpositive_implies_off(
    model: Model,
    delta: Var,
    f: ExprLike,
    *,
    label: str,
    provenance: str = "",
    eps: float | None = None,
    bounds: tuple[float, float] | None = None,
) -> RuleRows:
    r"""Rule 19a: [f(x) ≤ 0] → [δ = 0], one row.

    The paper cites rules 19a/19b as modified from Mignone (2002) (δ = 0
    instead of δ = 1) but does not write them; this is our derivation.

    Derivation. The contrapositive of [f(x) ≤ 0] → [δ = 0] is
    [δ = 1] → [f(x) > 0]. A linear program has no strict inequality, so
    "f(x) > 0" becomes f(x) ≥ ε for a small ε > 0. We need a row that reads
    f(x) ≥ ε at δ = 1 and is implied by the bounds at δ = 0, where the
    tightest thing always true is f(x) ≥ m. Interpolating linearly in δ:

        f(x) ≥ m·(1 − δ) + ε·δ,   i.e. in the paper's ``A x ≤ b`` form

    ====  ===================================
    r1    −f(x) + (ε − m)·δ ≤ −m
    ====  ===================================

    (This is the rule [f(x) ≤ 0] → [δ = 1] of Bemporad and Morari, written
    f(x) ≥ ε + (m − ε)·δ, with δ replaced by 1 − δ.) Only m enters; M is
    recorded for the audit. If m ≥ ε the row never binds (f is always
    positive, δ is free); if M < ε it forces δ = 0.

    The price of ε: points with 0 < f(x) < ε are treated as if f(x) ≤ 0
    (δ = 1 is forbidden there). See :func:`default_eps` for why the default
    ε is 10⁻⁵·max(|m|, |M|) and not the machine precision the paper
    suggests, and :func:`piecewise_linear` for why this gap is harmless
    there.

    Parameters
    ----------
    model : Model
        Where the row goes.
    delta : Var
        A binary column.
    f : LinExpr, Var or number
        The affine f(x); must not contain δ.
    label : str
        The row label is ``f"{label}.r1"``.
    provenance : str
        Prefix of the row's provenance.
    eps : float, optional
        ε > 0; default :func:`default_eps` (m, M).
    bounds : (float, float), optional
        (m, M) known to the caller; finite, m ≤ M.

    Returns
    -------
    RuleRows
        The row; ``meta["eps"]`` is the ε used.
    """
    return _implies_off(model, "rule 19a", "<=", delta, f, label, provenance, eps, bounds)


def nonnegative_implies_off(
    model: Model,
    delta: Var,
    f: ExprLike,
    *,
    label: str,
    provenance: str = "",
    eps: float | None = None,
    bounds: tuple[float, float] | None = None,
) -> RuleRows:
    r"""Rule 19b: [f(x) ≥ 0] → [δ = 0], one row.

    Derivation. This is rule 19a applied to −f(x), whose minimum is −M:
    [−f(x) ≤ 0] → [δ = 0] is written −f(x) ≥ −M·(1 − δ) + ε·δ, that is
    f(x) ≤ M·(1 − δ) − ε·δ: at δ = 1 it reads f(x) ≤ −ε, at δ = 0 it reads
    f(x) ≤ M, which always holds. In the paper's ``A x ≤ b`` form

    ====  ===================================
    r1    f(x) + (M + ε)·δ ≤ M
    ====  ===================================

    Only M enters; m is recorded for the audit. Points with −ε < f(x) < 0
    are treated as if f(x) ≥ 0 (δ = 1 is forbidden there); see
    :func:`nonpositive_implies_off` for the role of ε.

    Parameters
    ----------
    model, delta, f, label, provenance, eps, bounds
        As for :func:`nonpositive_implies_off`.

    Returns
    -------
    RuleRows
        The row; ``meta["eps"]`` is the ε used.
    """
    return _implies_off(model, "rule 19b", ">=", delta, f, label, provenance, eps, bounds)


def _implies_off(
    model: Model,
    rule: str,
    sense: str,
    delta: Var,
    f: ExprLike,
    label: str,
    provenance: str,
    eps: float | None,
    bounds: tuple[float, float] | None,
) -> RuleRows:
    """Rules 19a (``sense = "<="``) and 19b (``">="``): checks, m and M, ε, the one row."""
    _check_label(label)
    _check_boolean(model, delta, "delta")
    e = _affine(f, "f")
    _check_absent(e, [delta], "f", model)
    context = f"{rule} for [f(x) {sense} 0] -> [{delta.name} = 0]"
    m, M, origin = _range_of(model, e, bounds, context)
    eps = _eps_of(eps, m, M, context)
    sources = _sources(model, e)
    row = (_rule19a_row(delta.index, e, m, eps) if sense == "<="
           else _rule19b_row(delta.index, e, M, eps))
    meta = {"m": m, "M": M, "eps": eps, "sources": sources, "bounds_from": origin}
    rows = _write(model, rule, label, provenance, [row], meta)
    return RuleRows(rule, rows, m, M, sources, {"bounds_from": origin, "eps": eps})


# ----------------------------------------------------------------------------
# Conditional equality
# ----------------------------------------------------------------------------


def conditional_equality(
    model: Model,
    lhs: ExprLike,
    f: ExprLike,
    deltas: Sequence[Var],
    *,
    label: str,
    provenance: str = "",
    bounds: tuple[float, float] | None = None,
) -> RuleRows:
    r"""[δ₁ ∧ … ∧ δₙ] → [lhs = f(x)], two rows and no auxiliary column.

    Where rule 4 needs a product column z, an equality that only has to hold
    when all δᵢ are true can be written directly on d = lhs − f(x). With m, M
    the bounds of d, M⁺ = max(0, M) and m⁻ = min(0, m):

    ====  ===================================
    r1    lhs − f(x) ≤ M⁺·(n − Σδᵢ)
    r2    lhs − f(x) ≥ m⁻·(n − Σδᵢ)
    ====  ===================================

    If all δᵢ = 1 the rows give lhs = f(x). Otherwise n − Σδᵢ = k ≥ 1 and
    the rows read k·m⁻ ≤ d ≤ k·M⁺, implied by m ≤ d ≤ M. The clamps at 0
    matter only when 0 ∉ [m, M], i.e. when lhs = f(x) is impossible: with
    the unclamped M < 0 and k = 2 the first row would read d ≤ 2M < M and
    cut away allowed points (the tests check it). With the clamp, the rows
    then simply force some δᵢ = 0.

    The multicopter formulation uses this rule to fit the paper's
    eqs. 46–57 into the Table 4 blocks, which have one column per arm where
    the equations ask for one product per (propeller, motor) pair.

    Parameters
    ----------
    model : Model
        Where the rows go.
    lhs, f : LinExpr, Var or number
        Both sides of the conditional equality; neither may contain a δᵢ.
    deltas : sequence of Var
        n ≥ 1 distinct binary columns.
    label : str
        Row labels ``f"{label}.r1"``, ``f"{label}.r2"``.
    provenance : str
        Prefix of each row's provenance.
    bounds : (float, float), optional
        (m, M) of lhs − f(x) known to the caller; finite, m ≤ M.

    Returns
    -------
    RuleRows
        The two rows; m, M are the bounds of lhs − f(x); ``meta`` has the
        clamped ``M_plus`` and ``m_minus`` that the rows use.
    """
    return _write_items(model, [label], [provenance],
                        [_conditional_equality_rows(model, lhs, f, deltas, label, bounds)])[0]


def conditional_equalities(
    model: Model,
    items: Sequence[tuple[ExprLike, ExprLike, Sequence[Var]]],
    *,
    labels: Sequence[str],
    provenances: Sequence[str],
) -> list[RuleRows]:
    """:func:`conditional_equality` for many ``(lhs, f, deltas)`` items, written as one batch.

    The same rows, labels, provenance and meta as one call per item (item i labeled
    ``labels[i]``, with ``provenances[i]``), with m and M from interval arithmetic; for a
    layout that writes hundreds of them. Every item is checked before the first row is
    written.
    """
    if not len(items) == len(labels) == len(provenances):
        raise ModelError("conditional_equalities: items, labels and provenances must have "
                         "one entry each")
    return _write_items(model, labels, provenances, [
        _conditional_equality_rows(model, lhs, f, deltas, label, None)
        for (lhs, f, deltas), label in zip(items, labels, strict=True)])


def _conditional_equality_rows(
    model: Model,
    lhs: ExprLike,
    f: ExprLike,
    deltas: Sequence[Var],
    label: str,
    bounds: tuple[float, float] | None,
) -> tuple[list[_Raw], dict[str, Any], RuleRows]:
    """The checks, m and M, and the two rows of one conditional equality (rows not yet
    written: the RuleRows' ``rows`` is filled in by the caller)."""
    rule = "conditional equality"
    _check_label(label)
    deltas = _check_deltas(model, deltas)
    e_lhs, e_f = _affine(lhs, "lhs"), _affine(f, "f")
    _check_absent(e_lhs, deltas, "lhs", model)
    _check_absent(e_f, deltas, "f", model)
    d = _affine(e_lhs - e_f, "lhs - f")
    names = " ∧ ".join(v.name for v in deltas)
    m, M, origin = _range_of(model, d, bounds, f"{rule} [{names}] -> [lhs = f(x)]")
    sources = _sources(model, d)
    n = len(deltas)
    M_plus, m_minus = max(0.0, M), min(0.0, m)
    # d + M⁺·Σδ ≤ n·M⁺ and d + m⁻·Σδ ≥ n·m⁻, d's constant moved over.
    dc, dv, ds = list(d.terms), list(d.terms.values()), [v.index for v in deltas]
    specs = [
        ([*dc, *ds], [*dv, *[M_plus] * n], -_INF, n * M_plus - d.constant),
        ([*dc, *ds], [*dv, *[m_minus] * n], n * m_minus - d.constant, _INF),
    ]
    extra = {"M_plus": M_plus, "m_minus": m_minus, "n": n}
    meta = {"m": m, "M": M, "sources": sources, "bounds_from": origin, **extra}
    return specs, meta, RuleRows(rule, [], m, M, sources, {"bounds_from": origin, **extra})


# ----------------------------------------------------------------------------
# The piecewise-linear approximation of a positive increasing function
# ----------------------------------------------------------------------------


@dataclass
class PiecewiseLinear:
    """The rows and columns of one approximation y ≈ g(x), and how to evaluate it.

    Region i (1-based) spans ``breakpoints_x[i-1] <= x <= breakpoints_x[i]``
    and uses the secant ``slopes[i-1]·x + intercepts[i-1]`` through
    ``(breakpoints_x[i-1], breakpoints_y[i-1])`` and
    ``(breakpoints_x[i], breakpoints_y[i])``.

    Attributes
    ----------
    name : str
        The name the columns and row labels derive from.
    x, y : Var
        The argument and the approximated value.
    g : callable
        The function approximated.
    x_max : float
        The domain is [0, x_max].
    breakpoints_x, breakpoints_y : numpy.ndarray
        N + 1 breakpoints x_k = g⁻¹(y_k), y_k equally spaced.
    slopes, intercepts : numpy.ndarray
        aᵢ and kᵢ of the N secants.
    deltas, zs : list of Var
        δᵢ (region i is on) and zᵢ = δᵢ·(aᵢx + kᵢ).
    eps : float
        The ε of the rule 19a/19b rows.
    products : list of RuleRows
        Rule 1 for each zᵢ.
    lower_exclusions, upper_exclusions : list of RuleRows
        Rule 19a [zᵢ ≤ y_{i−1}] → [δᵢ = 0] and rule 19b [zᵢ ≥ yᵢ] → [δᵢ = 0].
    one_hot, total : RuleRows
        Σ δᵢ = 1 and y = Σ zᵢ.
    """

    name: str
    x: Var
    y: Var
    g: Callable[[float], float]
    x_max: float
    breakpoints_x: np.ndarray
    breakpoints_y: np.ndarray
    slopes: np.ndarray
    intercepts: np.ndarray
    deltas: list[Var]
    zs: list[Var]
    eps: float
    one_hot: RuleRows
    total: RuleRows
    # (products, lower exclusions, upper exclusions), made when first read: an
    # approximation of a thousand regions would otherwise make 3,000 records nobody reads
    _make_rule_rows: Callable[[], tuple[list[RuleRows], list[RuleRows], list[RuleRows]]] = \
        field(repr=False, compare=False)
    _rule_rows: tuple[list[RuleRows], list[RuleRows], list[RuleRows]] | None = \
        field(default=None, init=False, repr=False, compare=False)

    def _regions(self) -> tuple[list[RuleRows], list[RuleRows], list[RuleRows]]:
        if self._rule_rows is None:
            self._rule_rows = self._make_rule_rows()
        return self._rule_rows

    @property
    def products(self) -> list[RuleRows]:
        """Rule 1 for each zᵢ."""
        return self._regions()[0]

    @property
    def lower_exclusions(self) -> list[RuleRows]:
        """Rule 19a [zᵢ ≤ y_{i−1}] → [δᵢ = 0] for each region."""
        return self._regions()[1]

    @property
    def upper_exclusions(self) -> list[RuleRows]:
        """Rule 19b [zᵢ ≥ yᵢ] → [δᵢ = 0] for each region."""
        return self._regions()[2]

    @property
    def n_regions(self) -> int:
        """N, the number of regions."""
        return len(self.slopes)

    @property
    def rows(self) -> list[int]:
        """Every row index this approximation wrote, in the order written."""
        out: list[int] = []
        for rr in (*self.products, *self._exclusions(), self.one_hot, self.total):
            out += rr.rows
        return out

    def _exclusions(self) -> list[RuleRows]:
        return [
            r
            for pair in zip(self.lower_exclusions, self.upper_exclusions, strict=True)
            for r in pair
        ]

    def region_of(self, x: float) -> int:
        """The region (1 … N) whose interval holds x (at a breakpoint: the upper one)."""
        x = self._check_x(x)
        i = int(np.searchsorted(self.breakpoints_x, x, side="right"))
        return min(max(i, 1), self.n_regions)

    def value(self, x: float) -> float:
        """The approximation at x ∈ [0, x_max]: the secant of x's region."""
        i = self.region_of(x)
        return float(self.slopes[i - 1] * x + self.intercepts[i - 1])

    def max_error(self) -> float:
        """max |g(x) − approximation(x)| over [0, x_max].

        Per region: the largest error on 129 equally spaced points, refined by
        a bounded scalar search between the neighbours of that point (exact
        for an error that is unimodal in each region, as for a convex or
        concave g).
        """
        worst = 0.0
        for i in range(self.n_regions):
            lo, hi = float(self.breakpoints_x[i]), float(self.breakpoints_x[i + 1])
            a, k = float(self.slopes[i]), float(self.intercepts[i])

            def err(t: float, a: float = a, k: float = k) -> float:
                return abs(float(self.g(t)) - (a * t + k))

            grid = np.linspace(lo, hi, 129)
            errs = [err(float(t)) for t in grid]
            j = int(np.argmax(errs))
            worst = max(worst, errs[j])
            left, right = float(grid[max(j - 1, 0)]), float(grid[min(j + 1, 128)])
            if right > left:
                res = minimize_scalar(
                    lambda t: -err(t),
                    bounds=(left, right),
                    method="bounded",
                    options={"xatol": 1e-12 * max(1.0, abs(hi))},
                )
                worst = max(worst, -float(res.fun))
        return worst

    def max_secant_error(self, derivative_inverse: Callable[[np.ndarray], np.ndarray],
                         x_range: tuple[float, float] | None = None) -> float:
        """max (approximation − g) over [0, x_max] (or ``x_range``) for a convex g, in
        closed form.

        A secant of a convex g lies above g on its region, and the gap aᵢx + kᵢ − g(x) is
        concave there, largest where g′(x) = aᵢ, i.e. at x = (g′)⁻¹(aᵢ) (clipped to the
        region). ``derivative_inverse`` is (g′)⁻¹ on arrays. Unlike :meth:`max_error`, no
        search: the bound holds for every x of every region, which a certificate needs.
        ``x_range`` (x's column bounds, say) leaves out the regions x cannot reach.
        """
        lo, hi = self.breakpoints_x[:-1], self.breakpoints_x[1:]
        if x_range is not None:
            reach = (hi >= x_range[0]) & (lo <= x_range[1])
            lo = np.maximum(lo, x_range[0])[reach]
            hi = np.minimum(hi, x_range[1])[reach]
        else:
            reach = np.ones(len(lo), dtype=bool)
        with np.errstate(all="ignore"):
            t = np.clip(np.nan_to_num(derivative_inverse(self.slopes[reach]), nan=0.0), lo, hi)
        gap = self.slopes[reach] * t + self.intercepts[reach] - _on_grid(self.g, t)
        if gap.size == 0:
            return 0.0
        # The rounding of the secants' own coefficients, so the bound stays on the safe side.
        slack = 1e-12 * float(np.max(np.abs(self.breakpoints_y)))
        return float(max(0.0, float(np.max(gap)))) * (1.0 + 1e-9) + slack

    def _check_x(self, x: float) -> float:
        x = float(x)
        if not 0.0 <= x <= self.x_max:
            raise ValueError(f"x = {x} is outside the domain [0, {self.x_max}] of {self.name}")
        return x


def _cleaned(values: np.ndarray, tiny: float) -> list[float]:
    """0 for each bound that differs from 0 only by round-off (e.g. the last secant at
    x_max minus y_N), so that no row carries a 1e-18 coefficient."""
    return np.where(np.abs(values) <= tiny, 0.0, values).tolist()


def _on_grid(g: Callable[[float], float], grid: np.ndarray) -> np.ndarray:
    """g at every grid point: one call on the array where g takes one (``v * v``), else
    point by point."""
    try:
        with np.errstate(all="ignore"):
            values = np.asarray(g(grid), dtype=float)
        if values.shape == grid.shape:
            return values
    except (TypeError, ValueError):
        pass
    return np.array([float(g(float(t))) for t in grid])


def _breakpoints(
    g: Callable[[float], float],
    x_max: float,
    n_regions: int,
    g_inverse: Callable[[float], float] | None,
    name: str,
) -> tuple[np.ndarray, np.ndarray]:
    """x_k, y_k with y_k equally spaced between g(0) and g(x_max)."""
    g0, g1 = float(g(0.0)), float(g(x_max))
    if not (math.isfinite(g0) and math.isfinite(g1)):
        raise ModelError(f"{name}: g(0) = {g0} and g(x_max) = {g1} must be finite")
    # Strictly increasing on a grid (a finer check than the breakpoints alone).
    grid = np.linspace(0.0, x_max, 16 * n_regions + 1)
    values = _on_grid(g, grid)
    if not np.all(np.isfinite(values)) or not np.all(np.diff(values) > 0.0):
        raise ModelError(f"{name}: g must be finite and strictly increasing on [0, {x_max}]")
    ys = g0 + (g1 - g0) * np.arange(n_regions + 1) / n_regions
    xs = np.empty(n_regions + 1)
    xs[0], xs[-1] = 0.0, x_max
    ys[-1] = g1
    if g_inverse is not None and n_regions > 1:
        inner = ys[1:-1]
        xs[1:-1] = _on_grid(g_inverse, inner)
        off = ~(np.abs(_on_grid(g, xs[1:-1]) - inner) <= 1e-9 * np.maximum(1.0, np.abs(inner)))
        if off.any():
            k = int(np.flatnonzero(off)[0]) + 1
            raise ModelError(f"{name}: g_inverse({ys[k]}) = {xs[k]} but g of that is {g(xs[k])}")
    elif g_inverse is None:
        for k in range(1, n_regions):
            xs[k] = brentq(
                lambda t, yk=ys[k]: float(g(t)) - yk, 0.0, x_max, xtol=1e-15 * max(1.0, x_max)
            )
    if not np.all(np.diff(xs) > 0.0):
        raise ModelError(f"{name}: breakpoints x_k = {xs.tolist()} are not strictly increasing")
    return xs, ys


def _given_breakpoints(
    g: Callable[[float], float],
    x_max: float,
    n_regions: int,
    breakpoints: Sequence[float],
    values: Sequence[float] | None,
    name: str,
) -> tuple[np.ndarray, np.ndarray]:
    """x_k as given and y_k as given (default g(x_k)), checked: 0 = x_0 < … < x_N = x_max,
    y increasing."""
    xs = np.asarray(breakpoints, dtype=float)
    if xs.shape != (n_regions + 1,):
        raise ModelError(f"{name}: {xs.size} breakpoints given for {n_regions} regions "
                         f"(need {n_regions + 1})")
    if not (np.all(np.isfinite(xs)) and xs[0] == 0.0 and xs[-1] == x_max
            and np.all(np.diff(xs) > 0.0)):
        raise ModelError(f"{name}: breakpoints must increase strictly from 0 to x_max = {x_max}")
    ys = _on_grid(g, xs) if values is None else np.asarray(values, dtype=float)
    if ys.shape != xs.shape or not (np.all(np.isfinite(ys)) and np.all(np.diff(ys) > 0.0)):
        raise ModelError(f"{name}: the values at the breakpoints must be finite and strictly "
                         "increasing, one per breakpoint")
    return xs, ys


def piecewise_linear(
    model: Model,
    x: Var,
    y: Var,
    g: Callable[[float], float],
    x_max: float,
    n_regions: int,
    *,
    name: str,
    provenance: str = "",
    deltas: Sequence[Var] | None = None,
    zs: Sequence[Var] | None = None,
    eps: float | None = None,
    g_inverse: Callable[[float], float] | None = None,
    secant_cuts: bool = False,
    breakpoints: Sequence[float] | None = None,
    breakpoint_values: Sequence[float] | None = None,
) -> PiecewiseLinear:
    r"""y ≈ g(x) on [0, x_max] with N regions equally spaced on the y-axis (Fig. 3).

    The paper's nonlinear function approximation, for a positive, increasing
    g (its uses: n³ and the squares of the roll and pitch lengths). The
    y-range is cut into N equal parts, y_k = M·k/N with M = g(x_max)
    (k = 0 … N); the breakpoints are x_k = g⁻¹(y_k) (by ``g_inverse`` if
    given, else numerically by Brent's method); region i uses the secant
    aᵢx + kᵢ through (x_{i−1}, y_{i−1}) and (xᵢ, yᵢ). The rows are exactly
    the paper's list:

    ======================  ======================================  ========
    zᵢ = δᵢ·(aᵢx + kᵢ)      rule 1                                  4 rows
    [zᵢ ≤ y_{i−1}] → δᵢ=0   rule 19a on f = zᵢ − y_{i−1}            1 row
    [zᵢ ≥ yᵢ] → δᵢ=0        rule 19b on f = zᵢ − yᵢ                 1 row
    Σ δᵢ = 1                one region on                           1 row
    y = Σ zᵢ                                                        1 row
    ======================  ======================================  ========

    (i = 1 … N: 6N + 2 rows, 2N columns.) With δᵢ = 1, rule 1 makes
    zᵢ = aᵢx + kᵢ and the two exclusions keep it inside [y_{i−1}, yᵢ], which
    (the secant being increasing) means x inside [x_{i−1}, xᵢ]; every other
    zⱼ is 0, so y = aᵢx + kᵢ. Equal spacing in y
    rather than x puts more regions where g is steep.

    If g(0) ≠ 0 the y_k run from g(0) instead of 0:
    y_k = g(0) + (g(x_max) − g(0))·k/N (the paper's formula when g(0) = 0,
    as in all its uses; with g(0) > 0 its first regions would be empty).

    Breakpoints and ε. Rules 19a/19b carry an ε that makes their implication
    strict. Here the default is ε = 0: the regions are closed intervals and
    neighbouring regions share their breakpoint, where both secants give the
    same y (the approximation is continuous), so nothing is lost and no x in
    [0, x_max] is excluded. With ε > 0 region i admits only
    y_{i−1} + ε ≤ zᵢ ≤ yᵢ − ε: every x within about ε/aᵢ of a breakpoint,
    x = 0 and x = x_max included, becomes infeasible, and since ε must
    exceed the solver's tolerances times the big-M (see :func:`default_eps`,
    about 10⁻⁵ of the range of g) that band catches real designs (see
    ``reference/ERRATA.md``, F5 and F8). The paper's "ε typically the machine
    precision" amounts to ε = 0 in floating point.

    Parameters
    ----------
    model : Model
        Where the rows (and new columns) go.
    x, y : Var
        The argument (finite bounds; the domain [0, x_max] is then implied
        by the rows) and the approximated value.
    g : callable
        float → float, strictly increasing on [0, x_max].
    x_max : float
        The upper end of the domain, > 0.
    n_regions : int
        N ≥ 1.
    name : str
        New columns are ``f"{name}_delta{i}"`` and ``f"{name}_z{i}"``; row
        labels start with ``f"{name}."``.
    provenance : str
        Prefix of each row's provenance (e.g. ``"eqs. 62-64"``).
    deltas, zs : sequence of Var, optional
        Pre-made columns (N binaries; N columns), for a layout that owns its
        columns. The zᵢ bounds are set to what rule 1 implies,
        [min(0, mᵢ), max(0, Mᵢ)] for mᵢ, Mᵢ the bounds of aᵢx + kᵢ.
    eps : float, optional
        ε ≥ 0 of the exclusion rows; default 0 (closed regions, see above).
        Must be below half a region's height.
    g_inverse : callable, optional
        The exact inverse of g, to place the breakpoints without root finding.
    secant_cuts : bool
        Ask a branch-and-bound to cut with the secants where the LP point lies
        below a convex approximation (above a concave one): recorded in the
        structure, used by :class:`milp.bnb.cuts.SecantCuts`. Worth it where the
        objective's bound runs through y; it adds no row to the model.
    breakpoints : sequence of float, optional
        The N + 1 breakpoints x_0 = 0 < x_1 < … < x_N = x_max themselves, in
        place of the equal spacing in y. The approximation is exact at every
        breakpoint (both neighbouring secants pass through (x_k, g(x_k))), so a
        caller who knows the finitely many x its model can take puts the
        breakpoints there and the approximation is exact wherever it is used.
    breakpoint_values : sequence of float, optional
        With ``breakpoints``: the approximation's value at each, in place of
        g(x_k) (strictly increasing). :func:`tangent_breakpoints` gives the
        breakpoints and values of the envelope of g's tangents.

    Returns
    -------
    PiecewiseLinear
        Breakpoints, secants, the columns and every rule's rows, with
        :meth:`~PiecewiseLinear.value` and :meth:`~PiecewiseLinear.max_error`.
    """
    _check_label(name, "name")
    if not isinstance(n_regions, (int, np.integer)) or isinstance(n_regions, bool):
        raise ModelError(f"{name}: n_regions must be an integer, got {n_regions!r}")
    n_regions = int(n_regions)
    if n_regions < 1:
        raise ModelError(f"{name}: n_regions must be at least 1, got {n_regions}")
    x_max = float(x_max)
    if not (math.isfinite(x_max) and x_max > 0.0):
        raise ModelError(f"{name}: x_max must be finite and positive, got {x_max}")
    for v, argname in ((x, "x"), (y, "y")):
        if not isinstance(v, Var):
            raise ModelError(f"{name}: {argname} must be a column handle (Var)")
    if x.index == y.index:
        raise ModelError(f"{name}: x and y must be different columns")
    if breakpoint_values is not None and breakpoints is None:
        raise ModelError(f"{name}: breakpoint_values need breakpoints")
    if breakpoints is None:
        xs, ys = _breakpoints(g, x_max, n_regions, g_inverse, name)
    else:
        xs, ys = _given_breakpoints(g, x_max, n_regions, breakpoints, breakpoint_values, name)
    slopes = np.diff(ys) / np.diff(xs)
    intercepts = ys[:-1] - slopes * xs[:-1]

    height = float(np.min(np.diff(ys)))
    eps = 0.0 if eps is None else float(eps)
    if not (math.isfinite(eps) and eps >= 0.0):
        raise ModelError(f"{name}: eps must be a finite number >= 0, got {eps}")
    if 2.0 * eps >= height:
        raise ModelError(
            f"{name}: eps = {eps} leaves no room in regions of height {height} "
            f"(need 2·eps < (g(x_max) − g(0))/n_regions)"
        )

    # Every label is checked before the first column or row is added, so that
    # a clash leaves the model as it was. Items in the paper's order: every product
    # (rule 1, 4 rows), then each region's two exclusions (rules 19a and 19b, 1 row each).
    js = range(1, n_regions + 1)
    item_labels = [f"{name}.z{j}" for j in js]
    item_labels += [lab for j in js for lab in (f"{name}.lo{j}", f"{name}.hi{j}")]
    item_counts = [4] * n_regions + [1] * (2 * n_regions)
    taken = model.taken_rule_row(item_labels, item_counts)
    taken = taken or next(iter(model.existing_rows([f"{name}.onehot", f"{name}.sum"])), None)
    if taken is not None:
        raise ModelError(f"{name}: row label {taken!r} already exists")

    # Rule 1's bounds of each secant over x's column bounds fix the z bounds. The
    # secants are increasing, so this is bounds_of(aᵢx + kᵢ) for every region at once.
    x_lo, x_hi = model.bounds(x)
    if not (math.isfinite(x_lo) and math.isfinite(x_hi)):
        model.bounds_of(x, context=f"{name}: rule 1 for z1")  # raises, naming x
    secant_lo = slopes * x_lo + intercepts
    secant_hi = slopes * x_hi + intercepts
    secant_ranges = list(zip(secant_lo.tolist(), secant_hi.tolist(), strict=True))

    # Given columns are validated, and new names checked, before anything is added.
    if deltas is not None:
        deltas = list(deltas)
        if len(deltas) != n_regions:
            raise ModelError(f"{name}: {len(deltas)} deltas given for {n_regions} regions")
        _check_deltas(model, deltas)
    if zs is not None:
        zs = list(zs)
        if len(zs) != n_regions:
            raise ModelError(f"{name}: {len(zs)} zs given for {n_regions} regions")
        if not all(isinstance(z, Var) for z in zs):
            raise ModelError(f"{name}: zs must be column handles (Var)")
    used = [x.index, y.index] + [v.index for v in (*(deltas or ()), *(zs or ()))]
    if len(set(used)) != len(used):
        raise ModelError(f"{name}: x, y, deltas and zs must be distinct columns")
    new_names = [] if deltas is not None else [f"{name}_delta{i}" for i in range(1, n_regions + 1)]
    new_names += [] if zs is not None else [f"{name}_z{i}" for i in range(1, n_regions + 1)]
    for col in new_names:
        try:
            model.index(col)
        except ModelError:
            continue
        raise ModelError(f"{name}: column {col!r} already exists")

    if deltas is None:
        deltas = [
            model.add_binary(
                f"{name}_delta{i + 1}",
                description=f"region {i + 1} of {n_regions} of {name}: "
                f"{xs[i]:.6g} < x < {xs[i + 1]:.6g}",
                group=name,
            )
            for i in range(n_regions)
        ]
    given_zs = zs is not None
    if zs is None:
        zs = [
            model.add_column(
                f"{name}_z{i + 1}",
                min(0.0, lo),
                max(0.0, hi),
                description=f"z{i + 1} = δ{i + 1}·(a{i + 1}·x + k{i + 1}), region {i + 1} "
                f"of {name}",
                group=name,
            )
            for i, (lo, hi) in enumerate(secant_ranges)
        ]
    z_lo, z_hi = np.minimum(secant_lo, 0.0), np.maximum(secant_hi, 0.0)
    if given_zs:
        model.set_column_bounds(zs, z_lo, z_hi)

    base = f"{provenance}; " if provenance else ""
    base += f"nonlinear function approximation {name}"
    # m and M of rule 1's f = aᵢx + kᵢ and of the exclusions' zᵢ − y_{i−1} and zᵢ − yᵢ
    # (round-off at 0 cleaned), region by region.
    tiny = 1e-12 * float(np.max(np.abs(ys)))
    m1, M1 = secant_lo, secant_hi
    m_lo, M_lo = _cleaned(z_lo - ys[:-1], tiny), _cleaned(z_hi - ys[:-1], tiny)
    m_hi, M_hi = _cleaned(z_lo - ys[1:], tiny), _cleaned(z_hi - ys[1:], tiny)
    # The rows of product(), nonpositive_implies_off() and nonnegative_implies_off()
    # (_rule1_rows, _rule19a_row, _rule19b_row for f = aᵢx + kᵢ and zᵢ − y), every
    # region at once, in CSR form: an approximation has thousands of rows.
    d_idx = np.array([v.index for v in deltas], dtype=np.int64)
    z_idx = np.array([v.index for v in zs], dtype=np.int64)
    x_idx = np.full(n_regions, x.index, dtype=np.int64)
    one = np.ones(n_regions)
    # region by region: r1 [d, z], r2 [d, z], r3 [d, z, x], r4 [d, z, x]
    product_cols = np.column_stack([d_idx, z_idx, d_idx, z_idx, d_idx, z_idx, x_idx,
                                    d_idx, z_idx, x_idx])
    product_vals = np.column_stack([-M1, one, m1, -one, -m1, one, -slopes, M1, -one, slopes])
    product_upper = np.column_stack([0.0 * one, 0.0 * one, -m1 + intercepts, M1 - intercepts])
    # then region by region: lo [z, d], hi [z, d]
    exclusion_cols = np.column_stack([z_idx, d_idx, z_idx, d_idx])
    exclusion_vals = np.column_stack([-one, eps - np.array(m_lo), one, np.array(M_hi) + eps])
    exclusion_upper = np.column_stack([-np.array(m_lo) - ys[:-1], np.array(M_hi) + ys[1:]])
    lengths = np.concatenate([np.tile([2, 2, 3, 3], n_regions), np.full(2 * n_regions, 2)])
    indptr = np.zeros(len(lengths) + 1, dtype=np.int64)
    np.cumsum(lengths, out=indptr[1:])
    upper = np.concatenate([product_upper.ravel(), exclusion_upper.ravel()])
    csr = (indptr, np.concatenate([product_cols.ravel(), exclusion_cols.ravel()]),
           np.concatenate([product_vals.ravel(), exclusion_vals.ravel()]),
           np.full(len(upper), -_INF), upper)

    ia = "interval arithmetic"
    m1l, M1l = m1.tolist(), M1.tolist()
    names = [z.name for z in zs]
    z_lo_list, z_hi_list = z_lo.tolist(), z_hi.tolist()

    def provenance_of(item: int) -> str:
        if item < n_regions:
            j = item + 1
            return f"{base}, z{j} = δ{j}·(a{j}·x + k{j})"
        j, side = divmod(item - n_regions, 2)
        j += 1
        if side == 0:
            return f"{base}, [z{j} <= y{j - 1}] -> [δ{j} = 0]"
        return f"{base}, [z{j} >= y{j}] -> [δ{j} = 0]"

    def meta_of(item: int) -> dict[str, Any]:
        if item < n_regions:
            return {"m": m1l[item], "M": M1l[item], "sources": {x.name: (x_lo, x_hi)},
                    "bounds_from": ia}
        i, side = divmod(item - n_regions, 2)
        m, M = (m_lo[i], M_lo[i]) if side == 0 else (m_hi[i], M_hi[i])
        return {"m": m, "M": M, "eps": eps, "sources": {names[i]: (z_lo_list[i], z_hi_list[i])},
                "bounds_from": ia}

    first = model.add_rule_rows(
        ["rule 1"] * n_regions + ["rule 19a", "rule 19b"] * n_regions,
        item_labels, item_counts, provenance_of, meta_of, csr)

    def rule_rows() -> tuple[list[RuleRows], list[RuleRows], list[RuleRows]]:
        x_sources = {x.name: (x_lo, x_hi)}
        at = first + 4 * n_regions
        products = [RuleRows("rule 1", list(range(first + 4 * i, first + 4 * i + 4)), m1l[i],
                             M1l[i], x_sources, {"bounds_from": ia}) for i in range(n_regions)]
        z_bounds = list(zip(z_lo_list, z_hi_list, strict=True))
        lower = [RuleRows("rule 19a", [at + 2 * i], m_lo[i], M_lo[i], {names[i]: z_bounds[i]},
                          {"bounds_from": ia, "eps": eps}) for i in range(n_regions)]
        upper = [RuleRows("rule 19b", [at + 2 * i + 1], m_hi[i], M_hi[i],
                          {names[i]: z_bounds[i]}, {"bounds_from": ia, "eps": eps})
                 for i in range(n_regions)]
        return products, lower, upper

    one_hot = _single_row(
        model,
        "one-hot",
        f"{name}.onehot",
        f"{base}, one region on",
        LinExpr(dict.fromkeys([d.index for d in deltas], 1.0)),
        1.0,
    )
    total = _single_row(
        model,
        "sum of regions",
        f"{name}.sum",
        f"{base}, y = Σ z",
        LinExpr({y.index: 1.0, **dict.fromkeys([z.index for z in zs], -1.0)}),
        0.0,
    )
    # What the rows imply, for a branch-and-bound's propagation (milp.bnb.propagate).
    steps = np.diff(slopes)
    shape = "convex" if np.all(steps >= 0.0) else "concave" if np.all(steps <= 0.0) else "neither"
    model.add_structure("piecewise-linear", name=name, x=x.index,
                        deltas=[d.index for d in deltas], breakpoints_x=xs.copy(),
                        y=y.index, slopes=slopes.copy(), intercepts=intercepts.copy(),
                        shape=shape, secant_cuts=bool(secant_cuts))
    return PiecewiseLinear(
        name=name,
        x=x,
        y=y,
        g=g,
        x_max=x_max,
        breakpoints_x=xs,
        breakpoints_y=ys,
        slopes=slopes,
        intercepts=intercepts,
        deltas=deltas,
        zs=zs,
        eps=eps,
        one_hot=one_hot,
        total=total,
        _make_rule_rows=rule_rows,
    )


def _single_row(
    model: Model, rule: str, label: str, provenance: str, expr: LinExpr, rhs: float
) -> RuleRows:
    meta = {"rule": rule, "row": "1 of 1"}
    i = model.add_row(expr, "==", rhs, label=label, provenance=provenance, meta=meta)
    return RuleRows(rule, [i], None, None, {})


def tangent_points(values: Sequence[float] | np.ndarray, x_max: float = math.inf, *,
                   merge_relative: float = 1e-6) -> np.ndarray:
    """The distinct values in (0, x_max], sorted, those closer than ``merge_relative``
    (relative) to the previous one left out.

    A tangent at a within a relative δ of x underestimates a smooth convex g at x by about
    g″(x)·(δx)²/2: for δ = 1e-6, some 1e-12 of g(x) for the powers used here.
    """
    v = np.unique(np.asarray(values, dtype=float).ravel())
    if v.size and not (np.all(np.isfinite(v)) and v[0] > 0.0 and v[-1] <= x_max):
        raise ModelError(f"tangent points must lie in (0, x_max = {x_max}]")
    keep: list[float] = []
    for t in v.tolist():
        if not keep or t > keep[-1] * (1.0 + merge_relative):
            keep.append(t)
    return np.array(keep)


def tangent_breakpoints(
    points: Sequence[float] | np.ndarray,
    x_max: float,
    n_regions: int,
    g: Callable[[float], float],
    derivative: Callable[[float], float],
) -> tuple[np.ndarray, np.ndarray]:
    r"""Breakpoints and values for :func:`piecewise_linear` that make it the envelope of the
    tangents of a convex g at given points.

    The largest of the tangents ℓₐ(x) = g(a) + g′(a)(x − a) at points a₁ < … < aₙ is a
    convex piecewise-linear function: tangent i rules between the crossings
    cᵢ₋₁ < aᵢ < cᵢ of tangent i with its neighbours. It equals g at every aᵢ and lies
    below g everywhere else, since a convex g lies above each tangent. Used as the
    approximation, it is exact at every aᵢ, each aᵢ lies inside one region (no
    breakpoint sits on it, so no point has two representations), and the model stays a
    relaxation of y = g(x): its bound is a valid bound of the exact problem.

    While there are fewer than ``n_regions`` points, a tangent is added where the envelope
    lies furthest below g (at the crossing with the largest gap, or at the domain's ends),
    which tightens the relaxation and changes nothing at the given points.

    Parameters
    ----------
    points : array of float
        Strictly increasing, in (0, x_max] (see :func:`tangent_points`); at most
        ``n_regions`` of them.
    x_max : float
        The domain is [0, x_max].
    n_regions : int
        The number of regions (= tangents) to make.
    g, derivative : callable
        The convex, increasing function and its derivative.

    Returns
    -------
    (breakpoints_x, breakpoints_y) : numpy.ndarray
        n_regions + 1 breakpoints from 0 to x_max and the envelope's value at each.
    """
    pts = [float(a) for a in np.asarray(points, dtype=float).ravel()]
    if not pts or len(pts) > n_regions:
        raise ModelError(f"{len(pts)} tangent points for {n_regions} regions")
    if not (pts[0] > 0.0 and pts[-1] <= x_max and all(b > a for a, b in zip(pts, pts[1:],
                                                                             strict=False))):
        raise ModelError(f"tangent points must increase strictly within (0, x_max = {x_max}]")

    def line(a: float) -> tuple[float, float]:
        slope = float(derivative(a))
        return slope, float(g(a)) - slope * a

    def crossing(a: float, b: float) -> float:
        (sa, ka), (sb, kb) = line(a), line(b)
        c = (kb - ka) / (sa - sb) if sa != sb else 0.5 * (a + b)
        return min(max(c, a), b)  # rounding may put it a hair outside [a, b]

    def gap(c: float, a: float) -> float:
        s, k = line(a)
        return float(g(c)) - (s * c + k)

    # The widest gaps first: (−gap, where to add a tangent); the ends count as gaps too.
    while len(pts) < n_regions:
        candidates = [(gap(0.5 * pts[0], pts[0]), 0.5 * pts[0])]
        if pts[-1] < x_max:
            mid = 0.5 * (pts[-1] + x_max)
            candidates.append((gap(mid, pts[-1]), mid))
        for a, b in zip(pts, pts[1:], strict=False):
            c = crossing(a, b)
            if a < c < b:
                candidates.append((gap(c, a), c))
        _, at = max(candidates)
        if at in pts:
            break
        pts = sorted([*pts, at])
    if len(pts) < n_regions:
        raise ModelError(f"could not place {n_regions} distinct tangents on [0, {x_max}]")
    xs = [0.0] + [crossing(a, b) for a, b in zip(pts, pts[1:], strict=False)] + [float(x_max)]
    lines = [line(a) for a in pts]
    ys = [lines[0][0] * xs[0] + lines[0][1]]
    ys += [s * x + k for (s, k), x in zip(lines, xs[1:], strict=True)]
    return np.array(xs), np.array(ys)


@dataclass
class TangentEnvelope:
    """The rows y ≥ g(a) + g′(a)·(x − a) of a convex g at its tangent points a.

    Attributes
    ----------
    name : str
        Row labels are ``f"{name}.t{k}"``.
    x, y : Var
        The argument and the value bounded from below.
    g, derivative : callable
        The convex function and its derivative.
    points : list of float
        The tangent points, in the order their rows were written.
    rows : list of int
        One row per point.
    provenance : str
        The head of each row's provenance.
    """

    name: str
    x: Var
    y: Var
    g: Callable[[float], float]
    derivative: Callable[[float], float]
    points: list[float]
    rows: list[int]
    provenance: str = ""

    def value(self, x: float) -> float:
        """The envelope at x: the largest tangent, the least y the rows allow."""
        return max(float(self.g(a)) + float(self.derivative(a)) * (x - a) for a in self.points)

    def is_exact_at(self, x: float, rel_tol: float = 1e-12) -> bool:
        """Whether the envelope equals g at x (to ``rel_tol``): some tangent touches there."""
        gx = float(self.g(x))
        return gx - self.value(x) <= rel_tol * max(1.0, abs(gx))

    def add_point(self, model: Model, a: float) -> int:
        """Write the tangent at one more point (a refinement); return its row index."""
        k = len(self.points) + 1
        row = _tangent_row(model, self, float(a), k)
        self.points.append(float(a))
        self.rows.append(row)
        return row


def _tangent_row(model: Model, env: TangentEnvelope, a: float, k: int) -> int:
    ga, slope = float(env.g(a)), float(env.derivative(a))
    if not (math.isfinite(ga) and math.isfinite(slope)):
        raise ModelError(f"{env.name}: g({a}) = {ga} or g'({a}) = {slope} is not finite")
    head = f"{env.provenance}; " if env.provenance else ""
    return model.add_row(
        LinExpr({env.y.index: 1.0, env.x.index: -slope}) if slope else LinExpr({env.y.index: 1.0}),
        ">=", ga - slope * a, label=f"{env.name}.t{k}",
        provenance=f"{head}tangent of the convex g at x = {a:.10g}: y ≥ g(a) + g′(a)(x − a), "
        f"g(a) = {ga:.10g}, g′(a) = {slope:.10g}",
        meta={"rule": "tangent", "row": "1 of 1", "point": a, "g": ga, "slope": slope})


def tangent_envelope(
    model: Model,
    x: Var,
    y: Var,
    g: Callable[[float], float],
    derivative: Callable[[float], float],
    points: Sequence[float] | np.ndarray,
    *,
    name: str,
    provenance: str = "",
) -> TangentEnvelope:
    r"""y ≥ g(x) for a convex g, as the tangents at given points (an outer approximation).

    A convex g lies above each of its tangents, g(x) ≥ g(a) + g′(a)(x − a), so
    the rows

        y − g′(a)·x ≥ g(a) − a·g′(a)        (one per tangent point a)

    hold at every point with y = g(x): they relax y = g(x) and never exclude it.
    Where a model only needs y as small as possible (y is minimised, or every
    row it enters is easier with a smaller y), the least y they allow is the
    largest tangent, which equals g(x) wherever x is a tangent point. So if x
    can take only finitely many values and each is a tangent point, the
    envelope is exact at every one of them, without a boolean; elsewhere it
    underestimates g, which keeps the model a relaxation (its bound is a valid
    bound of the exact problem). :meth:`TangentEnvelope.add_point` adds a
    tangent where a solution shows the envelope below g.

    Parameters
    ----------
    model : Model
    x, y : Var
        The argument and the column that must be at least g(x).
    g, derivative : callable
        The convex function and its derivative (float → float).
    points : array of float
        The tangent points (each finite, where g and g′ are finite).
    name : str
        Row labels ``f"{name}.t1"``, ``f"{name}.t2"``, …
    provenance : str
        The head of each row's provenance.

    Returns
    -------
    TangentEnvelope
    """
    _check_label(name, "name")
    for v, argname in ((x, "x"), (y, "y")):
        if not isinstance(v, Var):
            raise ModelError(f"{name}: {argname} must be a column handle (Var)")
    if x.index == y.index:
        raise ModelError(f"{name}: x and y must be different columns")
    pts = [float(a) for a in np.asarray(points, dtype=float).ravel()]
    if not pts:
        raise ModelError(f"{name}: at least one tangent point is needed")
    env = TangentEnvelope(name, x, y, g, derivative, [], [], provenance)
    for a in pts:
        env.add_point(model, a)
    return env


def forbid_combination(
    model: Model,
    required: Sequence[Var],
    forbidden: Sequence[Var],
    *,
    label: str,
    provenance: str = "",
    meta: dict[str, Any] | None = None,
) -> int:
    r"""[δ₁ ∧ … ∧ δₖ] → [Σ_{j∈S} δⱼ = 0] for booleans S of which at most one is 1.

    The row Σᵢ δᵢ + Σ_{j∈S} δⱼ ≤ k: with all k required booleans on it forces
    every δⱼ of S off; with one of them off it reads Σ_S δⱼ ≤ 1 (or less),
    which holds since S lies in one at-most-one group (a one-hot row, say the
    batteries of eq. 14). No big-M: it is exact at every boolean point. With S
    empty it reads Σᵢ δᵢ ≤ k, which always holds, so nothing is written and −1
    is returned.
    """
    _check_label(label)
    required, forbidden = list(required), list(forbidden)
    if not required:
        raise ModelError(f"{label}: at least one required boolean is needed")
    _check_deltas(model, required, "required")
    if not forbidden:
        return -1
    _check_deltas(model, forbidden, "forbidden")
    expr = LinExpr({v.index: 1.0 for v in (*required, *forbidden)})
    if len(expr.terms) != len(required) + len(forbidden):
        raise ModelError(f"{label}: required and forbidden booleans must be distinct")
    return model.add_row(expr, "<=", float(len(required)), label=label, provenance=provenance,
                         meta={**(meta or {}), "rule": "forbidden combination", "row": "1 of 1"})
