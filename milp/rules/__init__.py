r"""Big-M rules: logic on boolean columns written as linear rows.

A mixed-integer linear program can only state linear inequalities, yet a design
problem is full of logic: *if* propeller 2 is selected *then* the thrust is
that propeller's thrust; *exactly one* region of a curve is active. The big-M
technique turns each such statement into a few linear rows over a boolean
column δ ∈ {0, 1} and the continuous columns x. This package writes those rows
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
One module per rule, each opening with the rule's table (:mod:`milp.rules.table` is the
notation, and the one writer every form of every rule goes through):

======================  =====================================================================
:mod:`.rule1`           :func:`product` (and the batch :func:`products`): z = δ·f(x)
:mod:`.rule4`           :func:`product_all` (:func:`product_alls`): z = (δ₁ ∧ … ∧ δₙ)·f(x)
:mod:`.rule19`          :func:`nonpositive_implies_off` (19a): [f(x) ≤ 0] → [δ = 0], and
                        :func:`nonnegative_implies_off` (19b): [f(x) ≥ 0] → [δ = 0]
:mod:`.conditional`     :func:`conditional_equality` (:func:`conditional_equalities`):
                        [δ₁ ∧ … ∧ δₙ] → [lhs = f(x)], with no auxiliary column
:mod:`.piecewise`       :func:`piecewise_linear`: the paper's approximation y ≈ g(x) of a
                        positive increasing function (its Fig. 3), written with the tables of
                        rules 1, 19a and 19b, a one-hot row and a sum row;
                        :func:`convex_line_errors`: each line's largest error from a convex g
:mod:`.tangents`        :func:`tangent_envelope`: y ≥ g(x) for a convex g by its tangents;
                        :func:`tangent_points`, :func:`tangent_breakpoints`,
                        :func:`envelope_pieces`
:mod:`.forbid`          :func:`forbid_combination`: [δ₁ ∧ … ∧ δₖ] → [Σ_S δⱼ = 0], no big-M
:mod:`.common`          the checks, m and M, ε, :class:`RuleRows`
======================  =====================================================================

The batch forms write the same rows as one call per item, as one batch, for layouts that
apply a rule hundreds of times. :data:`TABLES` holds every rule's table by the name its rows
record (``meta["rule"]``), for tools that print a row's general form.

In every rule f(x) is an affine expression (a :class:`~milp.model.LinExpr`,
a :class:`~milp.model.Var` or a number). Each rule takes ``meta``: more for its rows' meta
(a model built from a paper records there the equations a row writes).
"""

from __future__ import annotations

from . import conditional, forbid, piecewise, rule1, rule4, rule19, tangents
from .common import EPS_ABSOLUTE, EPS_RELATIVE, RuleRows, default_eps
from .conditional import conditional_equalities, conditional_equality
from .forbid import forbid_combination
from .piecewise import PiecewiseLinear, convex_line_errors, piecewise_linear
from .rule1 import product, products
from .rule4 import product_all, product_alls
from .rule19 import nonnegative_implies_off, nonpositive_implies_off
from .table import Table
from .tangents import (
    TangentEnvelope,
    envelope_pieces,
    tangent_breakpoints,
    tangent_envelope,
    tangent_points,
)

TABLES: dict[str, Table] = {t.rule: t for t in (
    rule1.TABLE, rule4.TABLE, rule19.TABLE_19A, rule19.TABLE_19B, conditional.TABLE,
    piecewise.ONE_HOT, piecewise.SUM_OF_REGIONS, tangents.TABLE, forbid.TABLE)}
"""Every rule's table, by the rule name its rows record as ``meta["rule"]``."""

__all__ = [
    "EPS_ABSOLUTE",
    "EPS_RELATIVE",
    "TABLES",
    "PiecewiseLinear",
    "RuleRows",
    "Table",
    "TangentEnvelope",
    "conditional_equalities",
    "conditional_equality",
    "convex_line_errors",
    "default_eps",
    "envelope_pieces",
    "forbid_combination",
    "nonnegative_implies_off",
    "nonpositive_implies_off",
    "piecewise_linear",
    "product",
    "product_all",
    "product_alls",
    "products",
    "tangent_breakpoints",
    "tangent_envelope",
    "tangent_points",
]
