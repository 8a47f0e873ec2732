"""Matrix statistics of a model, and the warnings a 1e-6 tolerance calls for.

:func:`matrix_stats` counts rows, columns, integers and nonzeros, gives the
range of the nonzero magnitudes of A, b (row sides), column bounds, g and Q,
and flags two numerical threats (``python -m milp stats`` prints them):

Dynamic range (rule ``dynamic_range``)
    A row whose ``max|a_ij| / min|a_ij|`` (over its nonzeros) exceeds
    ``1 / feas_tol`` (1e6 for the default 1e-6). An LP solver meets its
    feasibility tolerance on rows it has scaled (about by their largest
    coefficient), so in effect ``feas_tol`` applies relative to the row's scale
    there (the engine then checks points absolutely, :mod:`milp.feasibility`);
    once the ratio passes
    ``1 / feas_tol``, a unit change in the column with the smallest
    coefficient moves the row by less than ``feas_tol`` times its largest
    coefficient, so round-off in the large terms (and the tolerance itself)
    can hide that column's effect entirely.
Big-M (rule ``big_m``)
    A coefficient ``|a_ij| >= 1 / int_tol`` (1e6 for the default 1e-6) on an
    integer or binary column, and any big-M constant of that size recorded
    by a rule (:meth:`milp.model.Model.big_m_values`). With integrality
    tolerance ``int_tol`` a binary at ``δ = int_tol`` counts as 0, yet it
    still contributes ``|a|·int_tol >= 1`` to the row: "off" is no longer
    off (the trickle flow of big-M models).

The thresholds follow from the tolerances, which are parameters, so the
rule is the same at any tolerance.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from .model import Model

__all__ = [
    "CoefficientRanges",
    "MagnitudeRange",
    "MatrixStats",
    "OutOfRange",
    "StatsWarning",
    "Trickle",
    "coefficient_ranges",
    "coefficients_outside",
    "matrix_stats",
    "trickle_flow",
]


@dataclass(frozen=True)
class MagnitudeRange:
    """The smallest and largest nonzero finite magnitude of a set of numbers.

    ``count`` is how many nonzero finite values there are (``min_abs`` and
    ``max_abs`` are None when it is 0).
    """

    count: int
    min_abs: float | None
    max_abs: float | None

    @property
    def ratio(self) -> float | None:
        """``max_abs / min_abs``, or None without values."""
        if self.min_abs is None or self.max_abs is None:
            return None
        return self.max_abs / self.min_abs

    @staticmethod
    def of(values: np.ndarray) -> MagnitudeRange:
        """The range of ``|values|`` over the nonzero finite entries."""
        v = np.abs(np.asarray(values, dtype=float).ravel())
        v = v[np.isfinite(v) & (v > 0)]
        if v.size == 0:
            return MagnitudeRange(0, None, None)
        return MagnitudeRange(int(v.size), float(v.min()), float(v.max()))


@dataclass(frozen=True)
class StatsWarning:
    """One numerical threat: which rule, where, and how large.

    Attributes
    ----------
    rule : str
        ``dynamic_range`` or ``big_m`` (see the module docstring).
    row : str
        The row's label.
    provenance : str
        Which rule or equation wrote the row.
    value : float
        The row's ``max|a| / min|a|`` (``dynamic_range``) or the coefficient
        or recorded M (``big_m``).
    column : str or None
        For ``big_m`` on a coefficient, the integer column it multiplies.
    """

    rule: str
    row: str
    provenance: str
    value: float
    column: str | None = None

    def describe(self) -> str:
        """One line for a person."""
        prov = f" ({self.provenance})" if self.provenance else ""
        if self.rule == "dynamic_range":
            return f"row {self.row}{prov}: max|a|/min|a| = {self.value:.3g}"
        if self.column is not None:
            return f"row {self.row}{prov}: coefficient {self.value:.6g} on integer {self.column}"
        return f"row {self.row}{prov}: recorded big-M {self.value:.6g}"


@dataclass(frozen=True)
class MatrixStats:
    """What :func:`matrix_stats` found. Counts are plain integers; ranges over nonzeros.

    Attributes
    ----------
    name : str
        The model's name.
    rows, columns, nonzeros : int
        Shape of A and its stored nonzeros.
    equality_rows, less_rows, greater_rows, range_rows, free_rows : int
        Rows by sense (``==``, ``<=``, ``>=``, two-sided, neither side).
    integers, binaries, general_integers, continuous : int
        Columns by kind; a binary is an integer column with bounds inside [0, 1].
    coefficients, rhs, bounds, objective, quadratic : MagnitudeRange
        Nonzero magnitudes of A, of the finite row sides b, of the finite
        column bounds, of g and of Q.
    worst_row_ratio : float or None
        The largest ``max|a| / min|a|`` of any row, and ``worst_row`` its label.
    feas_tol, int_tol : float
        The tolerances the warnings assume.
    warnings : list of StatsWarning
        Every row that breaks a rule, worst first within each rule.
    """

    name: str
    rows: int
    columns: int
    nonzeros: int
    equality_rows: int
    less_rows: int
    greater_rows: int
    range_rows: int
    free_rows: int
    integers: int
    binaries: int
    general_integers: int
    continuous: int
    coefficients: MagnitudeRange
    rhs: MagnitudeRange
    bounds: MagnitudeRange
    objective: MagnitudeRange
    quadratic: MagnitudeRange
    worst_row_ratio: float | None
    worst_row: str | None
    feas_tol: float
    int_tol: float
    warnings: list[StatsWarning] = field(default_factory=list)

    @property
    def dynamic_range_limit(self) -> float:
        """``1 / feas_tol``: rows with a larger ``max|a| / min|a|`` are flagged."""
        return 1.0 / self.feas_tol

    @property
    def big_m_limit(self) -> float:
        """``1 / int_tol``: integer coefficients and recorded M at least this large are flagged."""
        return 1.0 / self.int_tol

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dict (infinite or undefined numbers become None)."""

        def clean(v: Any) -> Any:
            if isinstance(v, float) and not math.isfinite(v):
                return None
            if isinstance(v, dict):
                return {k: clean(x) for k, x in v.items()}
            if isinstance(v, list):
                return [clean(x) for x in v]
            return v

        out = clean(asdict(self))
        for key in ("coefficients", "rhs", "bounds", "objective", "quadratic"):
            out[key]["ratio"] = clean(getattr(self, key).ratio)
        out["dynamic_range_limit"] = self.dynamic_range_limit
        out["big_m_limit"] = self.big_m_limit
        return out


def matrix_stats(model: Model, *, feas_tol: float = 1e-6, int_tol: float = 1e-6) -> MatrixStats:
    """Count a model's rows, columns and nonzeros, range its numbers, flag threats.

    Parameters
    ----------
    model : Model
        The model.
    feas_tol : float
        The feasibility tolerance to protect; rows with ``max|a|/min|a| >
        1/feas_tol`` are flagged (``dynamic_range``).
    int_tol : float
        The integrality tolerance; coefficients ``|a| >= 1/int_tol`` on integer
        columns and recorded big-M constants of that size are flagged (``big_m``).

    Returns
    -------
    MatrixStats
    """
    if not (0 < feas_tol < 1 and 0 < int_tol < 1):
        raise ValueError(
            f"tolerances must be in (0, 1), got feas_tol={feas_tol}, int_tol={int_tol}"
        )
    mf = model.matrix()
    lo, hi = mf.row_lower, mf.row_upper
    lo_fin, hi_fin = np.isfinite(lo), np.isfinite(hi)
    equal = lo_fin & hi_fin & (lo == hi)
    integer = mf.integrality.astype(bool)
    binary = integer & (mf.col_lower >= 0) & (mf.col_upper <= 1)

    A = mf.A.tocsr()
    A.sum_duplicates()
    A.eliminate_zeros()
    provenance = [r.provenance for r in model.rows()]
    worst_ratio, worst_row, warnings = _dynamic_range(abs(A), mf.row_names, provenance,
                                                      1.0 / feas_tol)
    warnings += _big_m(model, A, integer, provenance, 1.0 / int_tol)

    sides = np.concatenate([lo[lo_fin], hi[hi_fin & ~equal]])
    col_bounds = np.concatenate([mf.col_lower, mf.col_upper])
    return MatrixStats(
        name=model.name,
        rows=mf.m,
        columns=mf.n,
        nonzeros=int(A.nnz),
        equality_rows=int(equal.sum()),
        less_rows=int((~lo_fin & hi_fin).sum()),
        greater_rows=int((lo_fin & ~hi_fin).sum()),
        range_rows=int((lo_fin & hi_fin & ~equal).sum()),
        free_rows=int((~lo_fin & ~hi_fin).sum()),
        integers=int(integer.sum()),
        binaries=int(binary.sum()),
        general_integers=int((integer & ~binary).sum()),
        continuous=int((~integer).sum()),
        coefficients=MagnitudeRange.of(A.data),
        rhs=MagnitudeRange.of(sides),
        bounds=MagnitudeRange.of(col_bounds),
        objective=MagnitudeRange.of(mf.c),
        quadratic=MagnitudeRange.of(mf.Q.data if mf.Q is not None else np.zeros(0)),
        worst_row_ratio=worst_ratio,
        worst_row=worst_row,
        feas_tol=feas_tol,
        int_tol=int_tol,
        warnings=warnings,
    )


def _dynamic_range(absA: Any, labels: Sequence[str], provenance: Sequence[str],
                   limit: float) -> tuple[float | None, str | None, list[StatsWarning]]:
    """Each row's max|a| / min|a| over its nonzeros: the worst ratio, its row, and a
    ``dynamic_range`` warning for each row above ``limit``, largest first."""
    warnings: list[StatsWarning] = []
    lengths = np.diff(absA.indptr)
    filled = np.flatnonzero(lengths)
    if not filled.size:
        return None, None, warnings
    starts = absA.indptr[filled]
    row_max = np.maximum.reduceat(absA.data, starts)
    row_min = np.minimum.reduceat(absA.data, starts)
    ratios = row_max / row_min
    k = int(np.argmax(ratios))
    for f in sorted(np.flatnonzero(ratios > limit), key=lambda f: -ratios[f]):
        i = int(filled[f])
        warnings.append(StatsWarning("dynamic_range", labels[i], provenance[i], float(ratios[f])))
    return float(ratios[k]), labels[filled[k]], warnings


def _big_m(model: Model, A: Any, integer: np.ndarray, provenance: Sequence[str],
           big_limit: float) -> list[StatsWarning]:
    """``big_m`` warnings: coefficients of at least ``big_limit`` on integer columns, largest
    first, then the recorded M of that size not already seen as a coefficient."""
    mf = model.matrix()
    labels = mf.row_names
    warnings: list[StatsWarning] = []
    coo = A.tocoo()
    mask = integer[coo.col] & (np.abs(coo.data) >= big_limit)
    seen: set[tuple[str, float]] = set()
    order = np.argsort(-np.abs(coo.data[mask]), kind="stable")
    rows_m, cols_m, vals_m = coo.row[mask][order], coo.col[mask][order], coo.data[mask][order]
    for i, j, v in zip(rows_m, cols_m, vals_m, strict=True):
        label = labels[int(i)]
        warnings.append(
            StatsWarning("big_m", label, provenance[int(i)], float(v), mf.col_names[int(j)])
        )
        seen.add((label, abs(float(v))))
    recorded = [(r, p, v) for r, p, v in model.big_m_values() if abs(v) >= big_limit]
    for label, prov, v in sorted(recorded, key=lambda t: -abs(t[2])):
        if (label, abs(v)) not in seen:
            warnings.append(StatsWarning("big_m", label, prov, float(v)))
    return warnings


# ----------------------------------------------------------------------------
# Coefficient ranges of a part of the model, coefficients outside a range, trickle flow
# ----------------------------------------------------------------------------

#: The range of |a_ij| outside which a coefficient is flagged (Gurobi's and HiGHS's advice).
SMALL_COEFFICIENT = 1e-5
LARGE_COEFFICIENT = 1e5


@dataclass(frozen=True)
class CoefficientRanges:
    """The nonzero magnitudes of one part of a model (HiGHS's "Coefficient ranges").

    ``matrix`` over the entries a_ij of the part's rows and columns; ``rhs`` over the finite
    sides of its rows; ``bounds`` over the finite bounds and ``objective`` over the
    objective coefficients of its columns.
    """

    matrix: MagnitudeRange
    rhs: MagnitudeRange
    bounds: MagnitudeRange
    objective: MagnitudeRange

    def to_json(self) -> dict[str, Any]:
        """``{"matrix": {"count", "min_abs", "max_abs", "ratio"}, …}``."""
        return {k: {"count": r.count, "min_abs": r.min_abs, "max_abs": r.max_abs,
                    "ratio": r.ratio}
                for k, r in (("matrix", self.matrix), ("rhs", self.rhs),
                             ("bounds", self.bounds), ("objective", self.objective))}


def coefficient_ranges(
    form: Any, rows: np.ndarray | None = None, columns: np.ndarray | None = None
) -> CoefficientRanges:
    """The coefficient ranges of the rows ``rows`` and the columns ``columns`` of a model.

    Parameters
    ----------
    form : MatrixForm
        ``model.matrix()``.
    rows, columns : array of int, optional
        Row and column indices. ``matrix`` ranges over the entries in both, ``rhs`` over the
        rows, ``bounds`` and ``objective`` over the columns. Given rows only, the columns are
        those the rows touch; given columns only, the rows are those the columns appear in;
        given neither, the whole model.
    """
    A = form.A.tocsr()
    if rows is not None and columns is None:  # the columns those rows touch
        columns = np.unique(A[np.asarray(rows, dtype=np.int64)].indices)
    elif columns is not None and rows is None:  # the rows those columns touch
        rows = np.unique(A.tocsc()[:, np.asarray(columns, dtype=np.int64)].indices)
    rows = np.arange(A.shape[0]) if rows is None else np.asarray(rows, dtype=np.int64)
    columns = np.arange(A.shape[1]) if columns is None else np.asarray(columns, dtype=np.int64)
    sub = A[rows][:, columns]
    lo, hi = form.row_lower[rows], form.row_upper[rows]
    equal = np.isfinite(lo) & (lo == hi)
    sides = np.concatenate([lo[np.isfinite(lo)], hi[np.isfinite(hi) & ~equal]])
    bounds = np.concatenate([form.col_lower[columns], form.col_upper[columns]])
    return CoefficientRanges(MagnitudeRange.of(sub.data), MagnitudeRange.of(sides),
                             MagnitudeRange.of(bounds), MagnitudeRange.of(form.c[columns]))


@dataclass(frozen=True)
class OutOfRange:
    """One coefficient a_ij with |a_ij| outside [low, high]."""

    row: int
    column: int
    value: float


def coefficients_outside(
    form: Any, low: float = SMALL_COEFFICIENT, high: float = LARGE_COEFFICIENT
) -> list[OutOfRange]:
    """Every nonzero a_ij with |a_ij| < low or > high, largest deviation first.

    Parameters
    ----------
    form : MatrixForm
        ``model.matrix()``.
    low, high : float
        The range; 1e-5 and 1e5 by default (the thresholds Gurobi's guidelines and HiGHS's
        model checks use).
    """
    if not (0 < low < high):
        raise ValueError(f"coefficients_outside: need 0 < low < high, got {low}, {high}")
    coo = form.A.tocoo()
    mag = np.abs(coo.data)
    mask = (mag > 0) & ((mag < low) | (mag > high))
    score = np.where(mag < low, low / np.maximum(mag, 1e-300), mag / high)[mask]
    order = np.argsort(-score, kind="stable")
    r, c, v = coo.row[mask][order], coo.col[mask][order], coo.data[mask][order]
    return [OutOfRange(int(i), int(j), float(a)) for i, j, a in zip(r, c, v, strict=True)]


@dataclass(frozen=True)
class Trickle:
    """How far an integer column off by ``int_tol`` moves a continuous column in one row.

    In row i, with a_ij on the integer column j and a_ik on the continuous column k, a δ_j
    that the integrality tolerance accepts (δ = int_tol for 0, 1 − int_tol for 1) shifts the
    row by |a_ij|·int_tol, which column k can take up by ``trickle = |a_ij|·int_tol / |a_ik|``:
    a switched-off k can reach ``trickle`` (the trickle flow of big-M models).

    Attributes
    ----------
    row, integer_column, column : int
        Row i, the integer column j and the continuous column k (the worst pair of the row).
    trickle : float
        |a_ij|·int_tol / |a_ik|, in k's units.
    resolution : float
        What k must resolve (given by the caller).
    """

    row: int
    integer_column: int
    column: int
    trickle: float
    resolution: float

    @property
    def ratio(self) -> float:
        """trickle / resolution: above 1 the tolerance hides a difference k must resolve."""
        return self.trickle / self.resolution


def trickle_flow(form: Any, int_tol: float, resolution: np.ndarray,
                 switched: Mapping[int, Sequence[int]] | None = None) -> list[Trickle]:
    """For each row with an integer and a continuous column, its worst :class:`Trickle`.

    Parameters
    ----------
    form : MatrixForm
        ``model.matrix()``.
    int_tol : float
        The integrality tolerance of the solver (a value within it of an integer counts as
        integral).
    resolution : numpy.ndarray
        Per column, the smallest difference of that quantity that matters (> 0; ``nan``
        or ``inf`` for a column not to be judged).
    switched : mapping, optional
        Row → the continuous columns the row switches (a big-M row's z, say): only those
        rows are judged, and only on those columns. Default: every row, on every column.

    Returns
    -------
    list of Trickle
        One per row that has both kinds of column and a judged continuous column, the worst
        pair of each (largest trickle / resolution), worst row first.
    """
    if not 0 < int_tol < 1:
        raise ValueError(f"trickle_flow: int_tol must be in (0, 1), got {int_tol}")
    resolution = np.asarray(resolution, dtype=float)
    if resolution.shape != (form.A.shape[1],):
        raise ValueError(f"trickle_flow: one resolution per column needed "
                         f"({form.A.shape[1]}), got shape {resolution.shape}")
    judged = np.isfinite(resolution) & (resolution > 0)
    integer = form.integrality.astype(bool)
    A = form.A.tocsr()
    out: list[Trickle] = []
    for i in (range(A.shape[0]) if switched is None else sorted(switched)):
        s, e = A.indptr[i], A.indptr[i + 1]
        cols, vals = A.indices[s:e], np.abs(A.data[s:e])
        keep = vals > 0
        if switched is not None:
            keep &= integer[cols] | np.isin(cols, np.asarray(switched[i], dtype=np.int64))
        cols, vals = cols[keep], vals[keep]
        ints = integer[cols]
        conts = ~ints & judged[cols]
        if not ints.any() or not conts.any():
            continue
        j_pos = int(np.argmax(np.where(ints, vals, -1.0)))  # the largest integer coefficient
        shift = vals[j_pos] * int_tol
        k_cols, k_vals = cols[conts], vals[conts]
        ratios = shift / k_vals / resolution[k_cols]
        k = int(np.argmax(ratios))
        out.append(Trickle(i, int(cols[j_pos]), int(k_cols[k]), float(shift / k_vals[k]),
                           float(resolution[k_cols[k]])))
    out.sort(key=lambda t: -t.ratio)
    return out
