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
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from .model import Model

__all__ = ["MatrixStats", "MagnitudeRange", "StatsWarning", "matrix_stats"]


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
    absA = abs(A)
    labels = mf.row_names
    provenance = [r.provenance for r in model.rows()]
    warnings: list[StatsWarning] = []

    # Per-row max|a| / min|a| over each row's nonzeros.
    worst_ratio: float | None = None
    worst_row: str | None = None
    lengths = np.diff(absA.indptr)
    filled = np.flatnonzero(lengths)
    if filled.size:
        starts = absA.indptr[filled]
        row_max = np.maximum.reduceat(absA.data, starts)
        row_min = np.minimum.reduceat(absA.data, starts)
        ratios = row_max / row_min
        k = int(np.argmax(ratios))
        worst_ratio, worst_row = float(ratios[k]), labels[filled[k]]
        limit = 1.0 / feas_tol
        for k in sorted(np.flatnonzero(ratios > limit), key=lambda k: -ratios[k]):
            i = int(filled[k])
            warnings.append(
                StatsWarning("dynamic_range", labels[i], provenance[i], float(ratios[k]))
            )

    # Big coefficients on integer columns, then recorded M not already seen as a coefficient.
    big_limit = 1.0 / int_tol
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
