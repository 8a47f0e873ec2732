r"""The conditional equality [δ₁ ∧ … ∧ δₙ] → [lhs = f(x)]: two rows, no auxiliary column.

Where rule 4 needs a product column z, an equality that only has to hold when all δᵢ are
true can be written directly on d = lhs − f(x). With m, M the bounds of d, M⁺ = max(0, M)
and m⁻ = min(0, m), the rows of :data:`TABLE` are

====  ===================================
r1    lhs − f(x) ≤ M⁺·(n − Σδᵢ)
r2    lhs − f(x) ≥ m⁻·(n − Σδᵢ)
====  ===================================

If all δᵢ = 1 the rows give lhs = f(x). Otherwise n − Σδᵢ = k ≥ 1 and the rows read
k·m⁻ ≤ d ≤ k·M⁺, implied by m ≤ d ≤ M. The clamps at 0 matter only when 0 ∉ [m, M], i.e.
when lhs = f(x) is impossible: with the unclamped M < 0 and k = 2 the first row would read
d ≤ 2M < M and cut away allowed points (the tests check it). With the clamp, the rows then
simply force some δᵢ = 0.

The multicopter formulation uses this rule to fit the paper's eqs. 46–57 into the Table 4
blocks, which have one column per arm where the equations ask for one product per
(propeller, motor) pair.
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
    check_deltas,
    check_label,
    range_of,
    sources,
    write,
)
from .table import Constant, Slot, Table

lhs_minus_f = Slot("d", "lhs − f(x)", "affine")
deltas = Slot("deltas", "Σδᵢ", "sum")
n = Constant("n", "n")
M_plus = Constant("M_plus", "M⁺")
m_minus = Constant("m_minus", "m⁻")

TABLE = Table("conditional equality", "[δ₁ ∧ … ∧ δₙ] → [lhs = f(x)], no auxiliary column", [
    lhs_minus_f <= M_plus * (n - deltas),
    lhs_minus_f >= m_minus * (n - deltas),
])
"""The conditional equality's rows (M⁺ = max(0, M), m⁻ = min(0, m) of lhs − f(x))."""


def application(
    model: Model,
    lhs: ExprLike,
    f: ExprLike,
    delta_cols: Sequence[Var],
    bounds: tuple[float, float] | None,
) -> Application:
    """The checks, m and M (of lhs − f(x)), M⁺ and m⁻ of one conditional equality."""
    delta_cols = check_deltas(model, delta_cols)
    e_lhs, e_f = affine(lhs, "lhs"), affine(f, "f")
    check_absent(e_lhs, delta_cols, "lhs", model)
    check_absent(e_f, delta_cols, "f", model)
    d = affine(e_lhs - e_f, "lhs - f")
    names = " ∧ ".join(v.name for v in delta_cols)
    lo, hi, origin = range_of(model, d, bounds, f"conditional equality [{names}] -> "
                              "[lhs = f(x)]")
    src = sources(model, d)
    extra = {"M_plus": max(0.0, hi), "m_minus": min(0.0, lo), "n": len(delta_cols)}
    return Application({"deltas": [v.index for v in delta_cols]}, {"d": d},
                       {"n": float(extra["n"]), "M_plus": extra["M_plus"],
                        "m_minus": extra["m_minus"]},
                       {"m": lo, "M": hi, "sources": src, "bounds_from": origin, **extra},
                       RuleRows(TABLE.rule, [], lo, hi, src, {"bounds_from": origin, **extra}))


def conditional_equality(
    model: Model,
    lhs: ExprLike,
    f: ExprLike,
    deltas: Sequence[Var],
    *,
    label: str,
    provenance: str = "",
    bounds: tuple[float, float] | None = None,
    meta: Mapping[str, Any] | None = None,
) -> RuleRows:
    r"""[δ₁ ∧ … ∧ δₙ] → [lhs = f(x)], two rows and no auxiliary column (:data:`TABLE`).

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
    meta : dict, optional
        More for each row's meta.

    Returns
    -------
    RuleRows
        The two rows; m, M are the bounds of lhs − f(x); ``meta`` has the
        clamped ``M_plus`` and ``m_minus`` that the rows use.
    """
    check_label(label)
    app = application(model, lhs, f, deltas, bounds)
    return write(model, [TABLE], [app], [label], [provenance], meta)[0]


def conditional_equalities(
    model: Model,
    items: Sequence[tuple[ExprLike, ExprLike, Sequence[Var]]],
    *,
    labels: Sequence[str],
    provenances: Sequence[str],
    meta: Mapping[str, Any] | None = None,
) -> list[RuleRows]:
    """:func:`conditional_equality` for many ``(lhs, f, deltas)`` items, written as one batch.

    The same rows, labels, provenance and meta as one call per item (item i labeled
    ``labels[i]``, with ``provenances[i]``; ``meta`` for every item), with m and M from
    interval arithmetic; for a layout that writes hundreds of them. Every item is checked
    before the first row is written.
    """
    check_batch("conditional_equalities", "items, labels and provenances", items, labels,
                provenances)
    apps = []
    for (lhs, f, ds), label in zip(items, labels, strict=True):
        check_label(label)
        apps.append(application(model, lhs, f, ds, None))
    if not apps:
        return []
    return write(model, [TABLE], apps, labels, provenances, meta)
