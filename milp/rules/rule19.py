r"""Rules 19a and 19b: [f(x) ≤ 0] → [δ = 0] and [f(x) ≥ 0] → [δ = 0], one row each.

The paper cites rules 19a/19b as modified from Mignone (2002) (δ = 0 instead of δ = 1) but
does not write them; this is our derivation.

Rule 19a. The contrapositive of [f(x) ≤ 0] → [δ = 0] is [δ = 1] → [f(x) > 0]. A linear
program has no strict inequality, so "f(x) > 0" becomes f(x) ≥ ε for a small ε > 0. We need
a row that reads f(x) ≥ ε at δ = 1 and is implied by the bounds at δ = 0, where the tightest
thing always true is f(x) ≥ m. Interpolating linearly in δ:

    f(x) ≥ m·(1 − δ) + ε·δ,   i.e. in the paper's ``A x ≤ b`` form

====  ===================================
r1    −f(x) + (ε − m)·δ ≤ −m
====  ===================================

(This is the rule [f(x) ≤ 0] → [δ = 1] of Bemporad and Morari, written
f(x) ≥ ε + (m − ε)·δ, with δ replaced by 1 − δ.) Only m enters; M is recorded for the audit.
If m ≥ ε the row never binds (f is always positive, δ is free); if M < ε it forces δ = 0.

Rule 19b is rule 19a applied to −f(x), whose minimum is −M: [−f(x) ≤ 0] → [δ = 0] is written
−f(x) ≥ −M·(1 − δ) + ε·δ, that is f(x) ≤ M·(1 − δ) − ε·δ: at δ = 1 it reads f(x) ≤ −ε, at
δ = 0 it reads f(x) ≤ M, which always holds. In the paper's ``A x ≤ b`` form

====  ===================================
r1    f(x) + (M + ε)·δ ≤ M
====  ===================================

Only M enters; m is recorded for the audit.

The price of ε: points with 0 < f(x) < ε (19a) or −ε < f(x) < 0 (19b) are treated as if
f(x) ≤ 0 (resp. ≥ 0): δ = 1 is forbidden there. See :func:`milp.rules.default_eps` for why
the default ε is 10⁻⁵·max(|m|, |M|) and not the machine precision the paper suggests, and
:func:`milp.rules.piecewise_linear` for why this gap is harmless there.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from ..model import ExprLike, Model, Var
from .common import (
    Application,
    RuleRows,
    affine,
    check_absent,
    check_boolean,
    check_label,
    eps_of,
    range_of,
    sources,
    write,
)
from .table import Constant, Slot, Table

delta = Slot("delta", "δ")
f = Slot("f", "f(x)", "affine")
m = Constant("m", "m")
M = Constant("M", "M")
eps = Constant("eps", "ε")

TABLE_19A = Table("rule 19a", "[f(x) ≤ 0] → [δ = 0]", [
    -f + (eps - m) * delta <= -m,
])
"""Rule 19a's row."""

TABLE_19B = Table("rule 19b", "[f(x) ≥ 0] → [δ = 0]", [
    f + (M + eps) * delta <= M,
])
"""Rule 19b's row."""


def application(
    model: Model,
    table: Table,
    delta_col: Var,
    f_expr: ExprLike,
    eps_value: float | None,
    bounds: tuple[float, float] | None,
) -> Application:
    """The checks, m and M, and ε of one rule 19a or 19b."""
    check_boolean(model, delta_col, "delta")
    e = affine(f_expr, "f")
    check_absent(e, [delta_col], "f", model)
    sense = "<=" if table is TABLE_19A else ">="
    context = f"{table.rule} for [f(x) {sense} 0] -> [{delta_col.name} = 0]"
    lo, hi, origin = range_of(model, e, bounds, context)
    eps_value = eps_of(eps_value, lo, hi, context)
    src = sources(model, e)
    return Application({"delta": delta_col.index}, {"f": e},
                       {"m": lo, "M": hi, "eps": eps_value},
                       {"m": lo, "M": hi, "eps": eps_value, "sources": src, "bounds_from": origin},
                       RuleRows(table.rule, [], lo, hi, src,
                                {"bounds_from": origin, "eps": eps_value}))


def _implies_off(model: Model, table: Table, delta: Var, f: ExprLike, label: str,
                 provenance: str, eps: float | None, bounds: tuple[float, float] | None,
                 meta: Mapping[str, Any] | None) -> RuleRows:
    check_label(label)
    app = application(model, table, delta, f, eps, bounds)
    return write(model, [table], [app], [label], [provenance], meta)[0]


def nonpositive_implies_off(
    model: Model,
    delta: Var,
    f: ExprLike,
    *,
    label: str,
    provenance: str = "",
    eps: float | None = None,
    bounds: tuple[float, float] | None = None,
    meta: Mapping[str, Any] | None = None,
) -> RuleRows:
    r"""Rule 19a: [f(x) ≤ 0] → [δ = 0], one row (:data:`TABLE_19A`).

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
        ε > 0; default :func:`milp.rules.default_eps` (m, M).
    bounds : (float, float), optional
        (m, M) known to the caller; finite, m ≤ M.
    meta : dict, optional
        More for the row's meta.

    Returns
    -------
    RuleRows
        The row; ``meta["eps"]`` is the ε used.
    """
    return _implies_off(model, TABLE_19A, delta, f, label, provenance, eps, bounds, meta)


def nonnegative_implies_off(
    model: Model,
    delta: Var,
    f: ExprLike,
    *,
    label: str,
    provenance: str = "",
    eps: float | None = None,
    bounds: tuple[float, float] | None = None,
    meta: Mapping[str, Any] | None = None,
) -> RuleRows:
    r"""Rule 19b: [f(x) ≥ 0] → [δ = 0], one row (:data:`TABLE_19B`).

    Parameters
    ----------
    model, delta, f, label, provenance, eps, bounds, meta
        As for :func:`nonpositive_implies_off`.

    Returns
    -------
    RuleRows
        The row; ``meta["eps"]`` is the ε used.
    """
    return _implies_off(model, TABLE_19B, delta, f, label, provenance, eps, bounds, meta)
