r"""Rule 4: z = (δ₁ ∧ … ∧ δₙ)·f(x), the product of a conjunction and an affine function.

The statement is "IF all δᵢ = 1 THEN z = f(x) ELSE z = 0". With m, M the bounds of f(x),
M̃ = max(0, −m) and m̃ = min(0, −M), the paper writes the 4 + 2n rows of :data:`TABLE`:

=========  ==========================================
r1         z + M̃·Σδᵢ ≤ f(x) + n·M̃
r2         z ≤ f(x) + M̃
r3         −z − m̃·Σδᵢ ≤ −f(x) − n·m̃
r4         −z ≤ −f(x) − m̃
r5 …       z + m̃·δᵢ ≤ 0           (i = 1 … n)
… r(4+2n)  −z − M̃·δᵢ ≤ 0          (i = 1 … n)
=========  ==========================================

Why it holds. Rows 5 … read min(0, m)·δᵢ ≤ z ≤ max(0, M)·δᵢ (since −M̃ = min(0, m) and
−m̃ = max(0, M)). If some δᵢ = 0 they give z = 0; with k = n − Σδᵢ ≥ 1, rows 1–4 then ask
f(x) + m̃·k ≤ 0 ≤ f(x) + M̃·k and f(x) + m̃ ≤ 0 ≤ f(x) + M̃, true for every sign:
f(x) + M̃ ≥ f(x) − m ≥ 0 if m < 0, and f(x) ≥ m ≥ 0 otherwise (symmetrically for m̃). If all
δᵢ = 1, rows 1 and 3 give z = f(x), and rows 2, 4, 5 … hold because M̃ ≥ 0 ≥ m̃ and
min(0, m) ≤ f(x) ≤ max(0, M).

So the paper's rule is exact at every boolean point for every sign of m and M (the tests
check all δ ∈ {0,1}ⁿ for n ≤ 3). It is, however, weaker in the LP relaxation than rule 1
when f has one sign: for m > 0 the clamp M̃ = max(0, −m) = 0 turns rows 1 and 2 into the
same row z ≤ f(x), and rows r(5+n) … into n copies of z ≥ 0, where rule 1 (n = 1) has
z ≤ f(x) − m·(1 − δ) and z ≥ m·δ (symmetrically for M < 0). ``tighten=True`` adds, in that
case, the n + 1 valid rows of :data:`TIGHTER_IF_POSITIVE` or :data:`TIGHTER_IF_NEGATIVE`

- m > 0: z ≤ f(x) − m·(1 − δᵢ) for each i, and z ≥ m·(Σδᵢ − (n − 1));
- M < 0: z ≥ f(x) − M·(1 − δᵢ) for each i, and z ≤ M·(Σδᵢ − (n − 1));

with which the relaxation for n = 1 is that of rule 1. (Valid: if some δⱼ = 0 then z = 0
and, for m > 0, f(x) − m ≥ 0 and f(x) ≥ 0 cover both δᵢ = 0 and δᵢ = 1 with another δⱼ = 0,
while Σδ − n + 1 ≤ 0.)
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from ..model import ExprLike, Model, Var
from .common import (
    Application,
    RuleRows,
    affine,
    check_absent,
    check_batch,
    check_column,
    check_deltas,
    check_label,
    range_of,
    sources,
    write,
)
from .table import Constant, Slot, Table

z = Slot("z", "z")
deltas = Slot("deltas", "Σδᵢ", "sum")
f = Slot("f", "f(x)", "affine")
m = Constant("m", "m")
M = Constant("M", "M")
n = Constant("n", "n")
M_tilde = Constant("M_tilde", "M̃")
m_tilde = Constant("m_tilde", "m̃")

TABLE = Table("rule 4", "z = (δ₁ ∧ … ∧ δₙ)·f(x), the product of a conjunction and an affine "
              "function", [
                  z + M_tilde * deltas <= f + n * M_tilde,
                  z <= f + M_tilde,
                  -z - m_tilde * deltas <= -f - n * m_tilde,
                  -z <= -f - m_tilde,
                  z + m_tilde * deltas.each <= 0,
                  -z - M_tilde * deltas.each <= 0,
              ])
"""Rule 4's rows (M̃ = max(0, −m), m̃ = min(0, −M))."""

TIGHTER_IF_POSITIVE = Table("rule 4", "the rows that make rule 4 as tight as rule 1 when m > 0", [
    z <= f - m * (1 - deltas.each),
    z >= m * (deltas - (n - 1)),
])
"""With ``tighten=True`` and m > 0: n + 1 valid rows more."""

TIGHTER_IF_NEGATIVE = Table("rule 4", "the rows that make rule 4 as tight as rule 1 when M < 0", [
    z >= f - M * (1 - deltas.each),
    z <= M * (deltas - (n - 1)),
])
"""With ``tighten=True`` and M < 0: n + 1 valid rows more."""


def application(
    model: Model,
    z_col: Var,
    delta_cols: Sequence[Var],
    f_expr: ExprLike,
    bounds: tuple[float, float] | None,
    tighten: bool,
) -> tuple[Application, Table | None]:
    """The checks, m and M, M̃ and m̃ of one rule 4, and the table of its extra rows (if any)."""
    delta_cols = check_deltas(model, delta_cols)
    check_column(z_col, "z")
    e = affine(f_expr, "f")
    check_absent(e, [z_col, *delta_cols], "f", model)
    names = " ∧ ".join(d.name for d in delta_cols)
    lo, hi, origin = range_of(model, e, bounds, f"rule 4 for {z_col.name} = ({names})·f(x)")
    src = sources(model, e)
    extra_table = None
    if tighten and lo > 0.0:
        extra_table = TIGHTER_IF_POSITIVE
    elif tighten and hi < 0.0:
        extra_table = TIGHTER_IF_NEGATIVE
    count = len(delta_cols)
    extra = {"M_tilde": max(0.0, -lo), "m_tilde": min(0.0, -hi), "n": count,
             "tightened": extra_table is not None}
    app = Application(
        {"z": z_col.index, "deltas": [d.index for d in delta_cols]}, {"f": e},
        {"m": lo, "M": hi, "n": float(count), "M_tilde": extra["M_tilde"],
         "m_tilde": extra["m_tilde"]},
        {"m": lo, "M": hi, "sources": src, "bounds_from": origin, **extra},
        RuleRows(TABLE.rule, [], lo, hi, src, {"bounds_from": origin, **extra}))
    return app, extra_table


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
    meta: Mapping[str, Any] | None = None,
) -> RuleRows:
    r"""Rule 4: z = (δ₁ ∧ … ∧ δₙ)·f(x), the product of a conjunction and f (:data:`TABLE`).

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
        Add the n + 1 rows of the module docstring when 0 ∉ [m, M] (default: the paper's
        rows only). Nothing is added when m ≤ 0 ≤ M.
    meta : dict, optional
        More for each row's meta (e.g. ``{"equations": ("35",)}``).

    Returns
    -------
    RuleRows
        The rows; ``meta`` has ``M_tilde``, ``m_tilde`` and ``tightened``.
    """
    check_label(label)
    app, extra_table = application(model, z, deltas, f, bounds, tighten)
    tables = [TABLE] if extra_table is None else [TABLE, extra_table]
    return write(model, tables, [app], [label], [provenance], meta)[0]


def product_alls(
    model: Model,
    items: Sequence[tuple[Var, Sequence[Var], ExprLike]],
    *,
    labels: Sequence[str],
    provenances: Sequence[str],
    bounds: Sequence[tuple[float, float] | None] | None = None,
    meta: Mapping[str, Any] | None = None,
) -> list[RuleRows]:
    """:func:`product_all` for many ``(z, deltas, f)`` items, written as one batch.

    The same rows, labels, provenance and meta as one call per item (item i labeled
    ``labels[i]``, with ``provenances[i]`` and, if given, ``bounds[i]``; ``meta`` for every
    item); for a layout that writes one product per component triple. Every item is checked
    before the first row is written.
    """
    bounds = [None] * len(items) if bounds is None else list(bounds)
    check_batch("product_alls", "items, labels, provenances and bounds", items, labels,
                provenances, bounds)
    apps = []
    for (z, ds, f), label, b in zip(items, labels, bounds, strict=True):
        check_label(label)
        apps.append(application(model, z, ds, f, b, False)[0])
    if not apps:
        return []
    return write(model, [TABLE], apps, labels, provenances, meta)
