r"""Rule 1: z = δ·f(x), the product of a boolean and an affine function.

The statement is "IF δ = 1 THEN z = f(x) ELSE z = 0". With m = min f(x), M = max f(x), the
paper writes it as the four rows of :data:`TABLE`:

====  ===================================
r1    −M·δ + z ≤ 0
r2    m·δ − z ≤ 0
r3    −m·δ + z ≤ f(x) − m
r4    M·δ − z ≤ −f(x) + M
====  ===================================

At δ = 0, rows 1–2 give 0 ≤ z ≤ 0, and rows 3–4 read f(x) − M ≤ z ≤ f(x) − m, which z = 0
satisfies because m ≤ f(x) ≤ M. At δ = 1, rows 3–4 give f(x) ≤ z ≤ f(x), and rows 1–2 read
m ≤ z ≤ M, which z = f(x) satisfies. This holds for every sign of m and M (including m = M).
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
    check_boolean,
    check_column,
    check_label,
    range_of,
    sources,
    write,
)
from .table import Constant, Slot, Table

z = Slot("z", "z")
delta = Slot("delta", "δ")
f = Slot("f", "f(x)", "affine")
m = Constant("m", "m")
M = Constant("M", "M")

TABLE = Table("rule 1", "z = δ·f(x), the product of a boolean and an affine function", [
    -M * delta + z <= 0,
    m * delta - z <= 0,
    -m * delta + z <= f - m,
    M * delta - z <= -f + M,
])
"""Rule 1's rows (slots z, δ, f; constants m = min f, M = max f)."""


def application(
    model: Model,
    z_col: Var,
    delta_col: Var,
    f_expr: ExprLike,
    bounds: tuple[float, float] | None = None,
) -> Application:
    """The checks, m and M of one rule 1 z = δ·f(x): what :data:`TABLE` is written with."""
    check_boolean(model, delta_col, "delta")
    check_column(z_col, "z")
    e = affine(f_expr, "f")
    check_absent(e, [z_col, delta_col], "f", model)
    lo, hi, origin = range_of(model, e, bounds, f"rule 1 for {z_col.name} = "
                              f"{delta_col.name}·f(x)")
    src = sources(model, e)
    return Application({"delta": delta_col.index, "z": z_col.index}, {"f": e},
                       {"m": lo, "M": hi},
                       {"m": lo, "M": hi, "sources": src, "bounds_from": origin},
                       RuleRows(TABLE.rule, [], lo, hi, src, {"bounds_from": origin}))


def product(
    model: Model,
    z: Var,
    delta: Var,
    f: ExprLike,
    *,
    label: str,
    provenance: str = "",
    bounds: tuple[float, float] | None = None,
    meta: Mapping[str, Any] | None = None,
) -> RuleRows:
    r"""Rule 1: z = δ·f(x), the product of a boolean and an affine function (:data:`TABLE`).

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
    meta : dict, optional
        More for each row's meta (e.g. ``{"equations": ("35",)}``).

    Returns
    -------
    RuleRows
        The four rows, m, M and the column bounds they came from.

    Raises
    ------
    UnboundedExpressionError
        f(x) has a column with an infinite bound (and no ``bounds`` given).
    """
    return products(model, [(z, delta, f)], labels=[label], provenances=[provenance],
                    bounds=[bounds], meta=meta)[0]


def products(
    model: Model,
    items: Sequence[tuple[Var, Var, ExprLike]],
    *,
    labels: Sequence[str],
    provenances: Sequence[str],
    bounds: Sequence[tuple[float, float] | None] | None = None,
    meta: Mapping[str, Any] | None = None,
) -> list[RuleRows]:
    """:func:`product` for many ``(z, delta, f)`` items, written as one batch.

    The same rows, labels, provenance and meta as one call per item (item i labeled
    ``labels[i]``, with ``provenances[i]`` and, if given, ``bounds[i]``; ``meta`` for every
    item). Every item is checked before the first row is written.
    """
    bounds = [None] * len(items) if bounds is None else list(bounds)
    check_batch("products", "items, labels, provenances and bounds", items, labels,
                provenances, bounds)
    for label in labels:
        check_label(label)
    apps = [application(model, z, d, f, b) for (z, d, f), b in zip(items, bounds, strict=True)]
    if not apps:
        return []
    return write(model, [TABLE], apps, labels, provenances, meta)
