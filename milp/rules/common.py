"""What every rule shares: argument checks, m and M, ε, the record of what was written, and
writing a rule's applications into a model through its :class:`~milp.rules.table.Table`."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from ..errors import ModelError
from ..model import ExprLike, Kind, LinExpr, Model, Var
from .table import Table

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
# Checks
# ----------------------------------------------------------------------------


def affine(f: ExprLike, argname: str) -> LinExpr:
    """f as a :class:`LinExpr` without zero coefficients (a ModelError naming ``argname``)."""
    try:
        e = LinExpr.of(f)
    except TypeError as exc:
        raise ModelError(f"{argname}: {exc}") from None
    # Zero coefficients carry no bound information (and 0·∞ would poison
    # the interval arithmetic), so they are dropped before anything else.
    return LinExpr._own({j: a for j, a in e.terms.items() if a != 0.0}, e.constant)


def check_label(label: str, argname: str = "label") -> None:
    """A label is a non-empty string without whitespace."""
    if not isinstance(label, str) or not label or any(map(str.isspace, label)):
        raise ModelError(f"{argname} {label!r} must be a non-empty string without whitespace")


def check_boolean(model: Model, var: Var, argname: str) -> None:
    """``var`` is a binary column (or an integer column within [0, 1])."""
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


def check_column(var: Any, argname: str) -> None:
    """``var`` is a column handle."""
    if not isinstance(var, Var):
        raise ModelError(f"{argname} must be a column handle (Var), not {type(var).__name__}")


def check_deltas(model: Model, deltas: Sequence[Var], argname: str = "deltas") -> list[Var]:
    """At least one boolean column, each once."""
    deltas = list(deltas)
    if not deltas:
        raise ModelError(f"{argname} must hold at least one boolean column")
    binary = Kind.BINARY
    if not (all(type(d) is Var for d in deltas)
            and all(k is binary for k in model.kinds(deltas))):
        for i, d in enumerate(deltas):  # finds the offender and says what it is
            check_boolean(model, d, f"{argname}[{i}]")
    if len({d.index for d in deltas}) != len(deltas):
        raise ModelError(f"{argname} lists the same column twice")
    return deltas


def check_absent(e: LinExpr, columns: Sequence[Var], what: str, model: Model) -> None:
    """None of ``columns`` occurs in ``e``."""
    for v in columns:
        if v.index in e.terms:
            raise ModelError(f"{what} must not contain the column {model.column_name(v.index)!r}")


def sources(model: Model, e: LinExpr) -> dict[str, tuple[float, float]]:
    """Column name → bounds, for every column of ``e``: where m and M came from."""
    return {model.column_name(j): model.bounds(j) for j in e.terms}


def range_of(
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


def eps_of(eps: float | None, m: float, M: float, context: str) -> float:
    """ε as given (finite, > 0) or :func:`default_eps`."""
    if eps is None:
        return default_eps(m, M)
    eps = float(eps)
    if not (math.isfinite(eps) and eps > 0.0):
        raise ModelError(f"{context}: eps must be a finite positive number, got {eps}")
    return eps


def check_batch(name: str, what: str, *sequences: Sequence[Any]) -> None:
    """A batch form's arguments (named in ``what``) have one entry per application."""
    if len({len(s) for s in sequences}) > 1:
        raise ModelError(f"{name}: {what} must have one entry each")


# ----------------------------------------------------------------------------
# One application of a rule, and writing applications through their table
# ----------------------------------------------------------------------------


@dataclass
class Application:
    """One application of a rule: what fills each slot of its table, and its constants.

    ``columns`` maps a slot name to a column index (a ``"column"`` slot) or a list of them
    (a ``"sum"`` or ``"each"`` slot); ``affine`` maps a slot name to its expression;
    ``constants`` maps a constant name to its value. ``meta`` is what each of its rows
    records besides the rule and the row number; ``record`` is what the rule returns.
    """

    columns: dict[str, int | list[int]]
    affine: dict[str, LinExpr]
    constants: dict[str, float]
    meta: dict[str, Any]
    record: RuleRows


def write(
    model: Model,
    tables: Sequence[Table],
    applications: Sequence[Application],
    labels: Sequence[str],
    provenances: Sequence[str],
    extra_meta: Mapping[str, Any] | None = None,
) -> list[RuleRows]:
    """Write the applications of a rule (the rows of each of ``tables`` in turn, all under the
    first table's rule) as rule items: row k of the item labeled L is ``f"{L}.r{k}"`` (see
    :meth:`milp.model.Model.add_rule_rows`). Returns their records with the row indices filled
    in. Nothing is written if any row fails the model's checks."""
    extra = dict(extra_meta or {})
    metas = [{**a.meta, **extra} for a in applications] if extra else [a.meta for a in
                                                                        applications]
    # The first table picks the writer (Table.rows_of); the others' rows follow each's.
    rows, counts = tables[0].rows_of(applications, then=tables[1:])
    at = model.add_rule_rows([tables[0].rule] * len(applications), labels, counts, provenances,
                             metas, rows)
    out = []
    for count, app in zip(counts, applications, strict=True):
        app.record.rows = list(range(at, at + count))
        out.append(app.record)
        at += count
    return out


def write_row(
    model: Model,
    table: Table,
    columns: Mapping[str, int | list[int]],
    constants: dict[str, float],
    *,
    label: str,
    provenance: str,
    meta: dict[str, Any],
) -> int:
    """Write a one-row table as a plain row labeled ``label`` (not ``f"{label}.r1"``)."""
    rows = table.rows_for(columns, {}, constants)
    if len(rows) != 1:
        raise ModelError(f"{table.rule}: write_row needs a table of one row")
    cols, vals, lower, upper = rows[0]
    sense = table.rows[0].sense
    return model.add_row(LinExpr(dict(zip(cols, vals, strict=True))), sense,
                         upper if sense == "<=" else lower, label=label, provenance=provenance,
                         meta=meta)
