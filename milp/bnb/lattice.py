"""What rows of integer columns say about integer points: lattice and congruence reasoning.

A row whose columns are all integer and whose coefficients are integers, or become
integers when multiplied by a small scale ``s`` (the least common multiple of their
denominators, up to :data:`MAX_DENOMINATOR` each and :data:`MAX_ROW_SCALE` in all), has an
activity that moves in steps of ``g/s`` at integer points, ``g`` the gcd of the scaled
coefficients. Three things follow, each valid for every integer point that meets the rows
within the absolute feasibility tolerance ``tol`` (:mod:`milp.feasibility`):

1. **Rounded sides.** ``hi ← (g/s)·⌊(hi + tol)·s/g⌋`` and ``lo ← (g/s)·⌈(lo − tol)·s/g⌉``.
   Sides that cross prove that no integer point meets the row: ``2x + 2y = 3000001`` has
   no integer solution, whatever the columns' bounds, and no branching would ever show it
   (each node's LP is feasible). An inequality's side moves to the lattice, which
   tightens the LP.
2. **Congruences.** On an equality ``Σ a_j x_j = b`` (scaled, so integer), take a column
   k and ``g_k`` the gcd of the *other* coefficients: every integer point has
   ``a_k x_k ≡ b (mod g_k)``, so ``x_k ≡ r_k (mod m_k)`` with ``d = gcd(a_k, g_k)``,
   ``m_k = g_k/d`` and ``r_k = (b/d)·(a_k/d)⁻¹ mod m_k``. ``4x + 4y + 12z + 7w =
   482769685`` gives ``w ≡ 3 (mod 4)``: a bound that branching puts on w is rounded to
   that class, and a node with ``w <= 2`` is proven empty without an LP. Where a column is
   in several equalities their congruences are merged (Chinese remainder theorem); two
   that no integer meets prove the model infeasible.
3. **Systems of equalities.** Rows can fail together where each alone has integer
   points. The equalities that share continuous columns are combined to eliminate them
   (exact rational Gaussian elimination): ``−18y + 1.5z = b₁`` and ``36x − 24y + 1.5z =
   b₂`` give ``36x − 6y = b₂ − b₁``, a row of integer columns whose gcd test (1.) and
   congruences (2.) are read too, with the allowance the combination carries (a row with a
   continuous column no other row has is left out first: it constrains no integer point,
   bounds aside). And the integer equalities of each
   connected set of rows (at most :data:`SYSTEM_MAX_ROWS` rows and
   :data:`SYSTEM_MAX_COLUMNS` columns) are tested for an integer solution at all, bounds
   aside, by Hermite elimination: unimodular column operations bring the system to a
   lower-triangular form ``L y = c`` with ``x = U y``, which has an integer solution if and
   only if the forward substitution divides evenly at every pivot (``x + y + 2z = 2k + 1``
   with ``x − y + 2w = 0`` has none: their sum is even).

The presolve (:mod:`milp.bnb.presolve`, step 0) applies all three at the root; the congruences
go with the problem (:attr:`milp.bnb.problem.Problem.congruences`) to the bound
propagation of every node (:class:`milp.bnb.propagate.Propagator`).
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass
from fractions import Fraction

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components

from .problem import EXACT_INTEGER_LIMIT, Congruences, Problem

#: A row's coefficients are scaled to integers with denominators up to this one...
MAX_DENOMINATOR = 1000
#: ... and a scale (their least common multiple) up to this one.
MAX_ROW_SCALE = 10**6
#: A congruence modulus above this is not kept (its arithmetic would leave the floats).
MAX_MODULUS = 2**40
#: Systems of equalities (3. in the module docstring) are read up to this many rows...
SYSTEM_MAX_ROWS = 100
#: ... and columns per connected set of rows.
SYSTEM_MAX_COLUMNS = 500
#: Hermite elimination gives up (proves nothing) once an entry exceeds this magnitude.
SYSTEM_MAX_ENTRY = 2**128


@dataclass
class Lattice:
    """What :func:`integer_rows` found.

    Attributes
    ----------
    lower, upper : numpy.ndarray
        The rows' sides, rounded (1. in the module docstring).
    tightened : int
        How many sides moved.
    congruences : Congruences
        The merged congruences of the equality rows (2.).
    infeasible : str
        Empty, or why no integer point exists.
    """

    lower: np.ndarray
    upper: np.ndarray
    tightened: int
    congruences: Congruences
    infeasible: str = ""


def no_congruences() -> Congruences:
    """An empty set of congruences."""
    empty = np.zeros(0)
    return Congruences(np.zeros(0, dtype=np.int64), empty, empty)


def integer_rows(
    problem: Problem, feas_tol: float, row_names: list[str] | None = None
) -> Lattice:
    """Round the sides of the rows of integer columns and collect the congruences.

    Only the model's own rows (:attr:`Problem.model_rows`) are read. ``row_names`` name
    the problem's rows in an infeasibility message (default: the model's).
    """
    d = problem.data
    A = sp.csr_matrix(d.A)
    m = d.m if problem.model_rows is None else problem.model_rows
    lower, upper = d.row_lower.copy(), d.row_upper.copy()
    is_int = np.zeros(problem.n, dtype=bool)
    is_int[problem.int_idx] = True
    tightened = 0
    found: dict[int, tuple[int, int]] = {}  # column -> (modulus, residue)
    on_lattice: dict[int, Fraction] = {}  # equalities: the lattice point their side is
    col_extent = np.maximum(np.abs(problem.lower), np.abs(problem.upper))
    for i in _candidate_rows(A, m, lower, upper, is_int, feas_tol).tolist():
        lo, hi = lower[i], upper[i]
        row = _row_lattice(A, i, lo, hi, col_extent, feas_tol)
        if row is None:
            continue
        tightened += int(row.new_hi < hi) + int(row.new_lo > lo)
        lower[i], upper[i] = row.new_lo, row.new_hi
        if row.empty:
            reason = _no_lattice_point(_names(problem, row_names)[i], row, lo, hi)
            return Lattice(lower, upper, tightened, no_congruences(), reason)
        if row.congruent:
            rhs = row.k_lo * row.g  # the scaled side, an exact integer
            on_lattice[i] = Fraction(rhs, row.scale)
            cols = A.indices[A.indptr[i]:A.indptr[i + 1]].tolist()
            conflict = _merge_row_congruences(found, row.coefs, rhs, cols)
            if conflict is not None:
                j, mod, res = conflict
                return Lattice(lower, upper, tightened, no_congruences(), (
                    f"column {problem.names[j]}: the equalities it is in need it "
                    f"≡ {found[j][1]} (mod {found[j][0]}) and, by row "
                    f"{_names(problem, row_names)[i]}, ≡ {res} (mod {mod}); no integer is both"))
    names = _names(problem, row_names)
    reason = _equality_systems(problem, A, m, lower, upper, is_int, feas_tol, names, found,
                               on_lattice)
    if reason:
        return Lattice(lower, upper, tightened, no_congruences(), reason)
    return Lattice(lower, upper, tightened, _as_congruences(found))


def _names(problem: Problem, row_names: list[str] | None) -> list[str]:
    """The rows' names in a message: ``row_names``, else the model's."""
    return problem.model.matrix().row_names if row_names is None else row_names


def _candidate_rows(
    A: sp.csr_matrix, m: int, lower: np.ndarray, upper: np.ndarray, is_int: np.ndarray,
    feas_tol: float,
) -> np.ndarray:
    """The model rows step 1 reads: nonempty, over integer columns alone, with a finite
    side, and not already on their lattice (:func:`_quiet`)."""
    lengths = np.diff(A.indptr)[:m]
    row_of = np.repeat(np.arange(m), lengths)
    continuous = np.bincount(row_of, ~is_int[A.indices[: A.indptr[m]]], m) > 0
    finite = np.isfinite(lower[:m]) | np.isfinite(upper[:m])
    candidates = np.flatnonzero(~continuous & (lengths > 0) & finite)
    return candidates[~_quiet(A, m, lengths, row_of, lower, upper, feas_tol)[candidates]]


@dataclass
class _RowLattice:
    """A row of integer columns on its activity's lattice (1. in the module docstring): its
    coefficients scaled to integers, their gcd, the scale, the allowance of
    :func:`row_allowance` and what :func:`lattice_sides` made of its sides."""

    coefs: list[int]
    g: int
    scale: int
    allow: float
    k_lo: int | None
    k_hi: int | None
    new_lo: float
    new_hi: float

    @property
    def empty(self) -> bool:
        """No lattice point lies within the sides: no integer point meets the row."""
        return self.k_lo is not None and self.k_hi is not None and self.k_lo > self.k_hi

    @property
    def congruent(self) -> bool:
        """An equality of two or more columns on one lattice point: it gives congruences."""
        return self.k_lo is not None and self.k_lo == self.k_hi and len(self.coefs) >= 2


def _row_lattice(
    A: sp.csr_matrix, i: int, lo: float, hi: float, col_extent: np.ndarray, feas_tol: float
) -> _RowLattice | None:
    """Row i on its lattice, or None when its coefficients or sides are not exact enough
    (:func:`integer_scale`, :func:`lattice_sides`)."""
    s, e = A.indptr[i], A.indptr[i + 1]
    scale = integer_scale(A.data[s:e])
    if scale is None:
        return None
    coefs = [int(v) for v in np.rint(A.data[s:e] * scale)]
    g = math.gcd(*coefs)
    allow = row_allowance(A.data[s:e], col_extent[A.indices[s:e]], lo, hi, feas_tol)
    sides = lattice_sides(lo, hi, g, scale, allow)
    if sides is None:
        return None
    return _RowLattice(coefs, g, scale, allow, *sides)


def _no_lattice_point(name: str, row: _RowLattice, lo: float, hi: float) -> str:
    """Why no integer point meets a row whose sides hold no lattice point."""
    step = f"{row.g}" if row.scale == 1 else f"{row.g}/{row.scale}"
    where = (f"its right-hand side {lo:.17g} is not one" if lo == hi
             else f"none lies in [{lo:.17g}, {hi:.17g}]")
    return (f"row {name}: its columns are integer and its coefficients "
            f"multiples of {step}, so at an integer point its activity is a "
            f"multiple of {step}; {where} (within {row.allow:.3g}: the feasibility "
            "tolerance and the rounding of a float sum of its terms)")


def _merge_row_congruences(
    found: dict[int, tuple[int, int]], coefs: list[int], rhs: int, cols: list[int]
) -> tuple[int, int, int] | None:
    """Merge the congruences of the integer equality ``Σ coefs·x[cols] = rhs`` into ``found``
    (column → (modulus, residue), by the Chinese remainder theorem); the first column and
    congruence ``(j, modulus, residue)`` that no integer of ``found[j]`` meets, else None."""
    for k, (mod, res) in _row_congruences(coefs, rhs).items():
        j = cols[k]
        merged = _crt(found[j], (mod, res)) if j in found else (mod, res)
        if merged is None:
            return j, mod, res
        found[j] = merged
    return None


#: The rounding a float evaluation of a row may carry, per term: this many units of
#: roundoff (2⁻⁵³) of the largest of its terms' magnitudes and its sides (an activity
#: 0.1·x + 0.2·y summed in floats, or a side written as such a sum, is off by a few).
ROUNDING_UNITS = 4


def row_allowance(coefficients: np.ndarray, extent: np.ndarray, lo: float, hi: float,
                  feas_tol: float) -> float:
    """How far an integer point's activity, evaluated in floats, may miss a row's side and
    still meet it: the feasibility tolerance plus the rounding of the float sum
    (:data:`ROUNDING_UNITS` roundoffs per term of the largest magnitude among the terms over
    the columns' bounds, ``extent``, and the row's sides). ``0.1x + 0.2y = 0.1 + 0.2`` has
    the side 0.30000000000000004, one roundoff from 3/10, the lattice point x = y = 1 meets.
    """
    with np.errstate(invalid="ignore"):
        terms = np.abs(coefficients) * extent
    finite = terms[np.isfinite(terms)]
    size = max(float(finite.max()) if finite.size else 0.0,
               abs(lo) if math.isfinite(lo) else 0.0, abs(hi) if math.isfinite(hi) else 0.0)
    return feas_tol + ROUNDING_UNITS * coefficients.size * size * 2.0**-53


def lattice_sides(
    lo: float, hi: float, g: int, scale: int, allow: float
) -> tuple[int | None, int | None, float, float] | None:
    """A row's sides on its activity's lattice ``(g/scale)·ℤ``, in exact arithmetic.

    Returns ``(k_lo, k_hi, new_lo, new_hi)``: the least and greatest lattice indices within
    the sides widened by ``allow`` (None for an infinite side), and the sides, each moved to
    its lattice point when that moves it by more than ``allow`` (else left as it is: a
    float side one roundoff off its lattice point stays, and so the LP and the feasibility
    check see the row as written). ``k_lo > k_hi`` proves that no integer point meets the
    row. None when a side is too large for exact integers in floats.
    """
    step = Fraction(g, scale)
    k_lo = k_hi = None
    new_lo, new_hi = lo, hi
    for side in (lo, hi):
        if math.isfinite(side) and abs(side * scale) >= EXACT_INTEGER_LIMIT:
            return None
    if math.isfinite(hi):
        exact = Fraction(hi)
        k_hi = math.floor((exact + Fraction(allow)) / step)
        if exact - k_hi * step > allow:
            new_hi = float(k_hi * step)
    if math.isfinite(lo):
        exact = Fraction(lo)
        k_lo = math.ceil((exact - Fraction(allow)) / step)
        if k_lo * step - exact > allow:
            new_lo = float(k_lo * step)
    return k_lo, k_hi, new_lo, new_hi


def _quiet(
    A: sp.csr_matrix, m: int, lengths: np.ndarray, row_of: np.ndarray, lower: np.ndarray,
    upper: np.ndarray, feas_tol: float,
) -> np.ndarray:
    """Rows with integer coefficients whose sides are on their lattice already and that
    give no congruence (an equality with two unit coefficients gives none): the per-row
    pass can skip them (a vector test; one-hot rows, most rows of 0-1 models)."""
    data = A.data[: A.indptr[m]]
    integral = (data == np.rint(data)) & (np.abs(data) < EXACT_INTEGER_LIMIT)
    all_integral = np.bincount(row_of, ~integral, m) == 0
    g = np.ones(m)
    nonempty = lengths > 0
    if nonempty.any():
        ints = np.where(integral, np.abs(data), 0.0).astype(np.int64)
        g[nonempty] = np.gcd.reduceat(ints, A.indptr[:m][nonempty])
    g = np.maximum(g, 1.0)
    lo, hi = lower[:m], upper[:m]
    with np.errstate(invalid="ignore", over="ignore"):
        hi_on = ~np.isfinite(hi) | (np.floor((hi + feas_tol) / g) * g >= hi)
        lo_on = ~np.isfinite(lo) | (np.ceil((lo - feas_tol) / g) * g <= lo)
    units = np.bincount(row_of, np.abs(data) == 1, m)
    congruent = (lo == hi) & (units < 2) & (lengths >= 2)
    return all_integral & hi_on & lo_on & ~congruent


def _row_congruences(coefs: list[int], rhs: int) -> dict[int, tuple[int, int]]:
    """For each position k of an integer equality ``Σ coefs·x = rhs`` whose other
    coefficients share a factor with no integer inverse of its own, ``(m_k, r_k)``."""
    n = len(coefs)
    if sum(1 for a in coefs if abs(a) == 1) >= 2:
        return {}  # every column has a unit coefficient among the others: no modulus
    prefix = [0] * (n + 1)
    suffix = [0] * (n + 1)
    for k in range(n):
        prefix[k + 1] = math.gcd(prefix[k], coefs[k])
        suffix[n - 1 - k] = math.gcd(suffix[n - k], coefs[n - 1 - k])
    out = {}
    for k, a in enumerate(coefs):
        g_other = math.gcd(prefix[k], suffix[k + 1])
        d = math.gcd(a, g_other)
        modulus = g_other // d
        if modulus < 2:
            continue
        # rhs is a multiple of gcd(all) = d (the row's sides are on the lattice).
        residue = (rhs // d) * pow(a // d, -1, modulus) % modulus
        out[k] = (modulus, residue)
    return out


def _crt(a: tuple[int, int], b: tuple[int, int]) -> tuple[int, int] | None:
    """``x ≡ r1 (mod m1)`` and ``x ≡ r2 (mod m2)`` as one congruence, or None if none."""
    (m1, r1), (m2, r2) = a, b
    g = math.gcd(m1, m2)
    if (r2 - r1) % g:
        return None
    lcm = m1 // g * m2
    t = ((r2 - r1) // g) * pow(m1 // g, -1, m2 // g) % (m2 // g) if m2 // g > 1 else 0
    return lcm, (r1 + m1 * t) % lcm


def integer_scale(coefficients: np.ndarray) -> int | None:
    """The least s > 0 that makes every coefficient an integer, or None beyond
    :data:`MAX_DENOMINATOR`, :data:`MAX_ROW_SCALE` or :data:`EXACT_INTEGER_LIMIT`.

    A coefficient counts as p/q only if it is the float nearest p/q (0.1 is 1/10;
    0.3333333333 is not 1/3: over columns up to 10⁹ the difference moves the activity by
    more than the tolerance, and the rounded sides would cut off integer points)."""
    scale = 1
    if not np.all(coefficients == np.rint(coefficients)):
        for v in coefficients.tolist():
            f = _exact(v)
            if f is None:
                return None
            scale = math.lcm(scale, f.denominator)
            if scale > MAX_ROW_SCALE:
                return None
    if np.any(np.abs(coefficients * scale) >= EXACT_INTEGER_LIMIT):
        return None
    return scale


def merge_congruences(
    a: Congruences | None, b: Congruences | None, names: list[str]
) -> Congruences | None | str:
    """Both sets as one (per column, by the Chinese remainder theorem); a message naming
    the column if two congruences of it have no common integer."""
    if a is None or not len(a):
        return b if b is not None and len(b) else None
    if b is None or not len(b):
        return a
    found: dict[int, tuple[int, int]] = {}
    for cong in (a, b):
        for j, mod, res in zip(cong.cols.tolist(), cong.moduli.tolist(),
                               cong.residues.tolist(), strict=True):
            mr = (int(mod), int(res))
            if j in found:
                both = _crt(found[j], mr)
                if both is None:
                    return (f"column {names[j]}: its equalities need it ≡ {found[j][1]} "
                            f"(mod {found[j][0]}) and ≡ {mr[1]} (mod {mr[0]}); no integer "
                            "is both")
                mr = both
            found[j] = mr
    return _as_congruences(found)


def _as_congruences(found: dict[int, tuple[int, int]]) -> Congruences:
    found = {j: mr for j, mr in found.items() if 2 <= mr[0] <= MAX_MODULUS}
    cols = np.array(sorted(found), dtype=np.int64)
    return Congruences(
        cols,
        np.array([float(found[j][0]) for j in cols.tolist()]),
        np.array([float(found[j][1]) for j in cols.tolist()]),
    )


def _exact(v: float) -> Fraction | None:
    """v as a fraction with a denominator up to MAX_DENOMINATOR whose nearest float is v
    (0.1 is 1/10), or None."""
    if v.is_integer():
        return Fraction(int(v))
    f = Fraction(v).limit_denominator(MAX_DENOMINATOR)
    return f if float(f) == v else None


#: A row over integer columns derived from equalities: (the rows combined, its columns,
#: its side, its integer coefficients).
_IntegerRow = tuple[list[int], list[int], int, list[int]]


def _equality_systems(
    problem: Problem,
    A: sp.csr_matrix,
    m: int,
    lower: np.ndarray,
    upper: np.ndarray,
    is_int: np.ndarray,
    feas_tol: float,
    names: list[str],
    found: dict[int, tuple[int, int]],
    on_lattice: dict[int, Fraction] | None = None,
) -> str:
    """3. in the module docstring; adds the congruences of derived rows to ``found``.
    Returns why no integer point exists, or "".

    ``on_lattice`` holds the exact sides of the integer equalities step 1 read (their
    lattice points; a float side such as 0.30000000000000004 is not a small fraction)."""
    on_lattice = on_lattice or {}
    col_extent = np.maximum(np.abs(problem.lower), np.abs(problem.upper))
    cache: dict[float, Fraction | None] = {}
    for component in _equality_sets(A, m, lower, upper, is_int):
        rows, rhs, slack = _exact_rows(A, component, lower, upper, on_lattice, col_extent,
                                       feas_tol, cache)
        if len(rows) < 2:
            continue
        derived = _eliminate_continuous(list(rows), rows, rhs, is_int)
        if derived is None:
            continue
        system, reason = _integer_combinations(derived, slack, names)
        if reason:
            return reason
        for combo, cols, b, ints in system:
            if len(combo) > 1:  # a derived row: its congruences, as step 2 reads a row
                conflict = _merge_row_congruences(found, ints, b, cols)
                if conflict is not None:
                    return (f"column {problem.names[conflict[0]]}: the equalities it is in "
                            f"need it in two residue classes that no integer shares")
        if len(system) >= 2 and not _has_integer_solution(system):
            what = ", ".join(sorted({names[i] for combo, *_ in system for i in combo}))
            return (f"rows {what}: these equalities have no integer solution together "
                    "(Hermite elimination of their integer lattice; bounds aside), though "
                    "each may have one alone")
    return ""


def _equality_sets(
    A: sp.csr_matrix, m: int, lower: np.ndarray, upper: np.ndarray, is_int: np.ndarray
) -> Iterator[list[int]]:
    """The connected sets of equalities (through shared columns, by the sparsity pattern
    alone) of a size Hermite elimination can afford (:data:`SYSTEM_MAX_ROWS`,
    :data:`SYSTEM_MAX_COLUMNS`), each without its free rows (:func:`_without_free_rows`)."""
    eq = np.flatnonzero((lower[:m] == upper[:m]) & np.isfinite(lower[:m])
                        & (np.diff(A.indptr)[:m] > 0))
    if eq.size < 2:
        return
    E = A[eq]
    pattern = sp.csr_matrix((np.ones(E.nnz), E.indices, E.indptr), shape=E.shape)
    _, label = connected_components(pattern @ pattern.T, directed=False)
    for members in np.split(np.argsort(label, kind="stable"),
                            np.flatnonzero(np.diff(np.sort(label))) + 1):
        if not 2 <= members.size <= SYSTEM_MAX_ROWS:
            continue
        component = _without_free_rows(A, eq[members].tolist(), is_int)
        if len(component) < 2 or np.unique(A[component].indices).size > SYSTEM_MAX_COLUMNS:
            continue
        yield component


def _exact_rows(
    A: sp.csr_matrix, component: list[int], lower: np.ndarray, upper: np.ndarray,
    on_lattice: dict[int, Fraction], col_extent: np.ndarray, feas_tol: float,
    cache: dict[float, Fraction | None],
) -> tuple[dict[int, dict[int, Fraction]], dict[int, Fraction], float]:
    """Each equality of the set as {column: coefficient} over exact fractions, its side, and
    the largest allowance of the rows read (:func:`row_allowance`). Rows that are not exact
    are left out (fewer rows prove less, never wrongly)."""
    rows: dict[int, dict[int, Fraction]] = {}
    rhs: dict[int, Fraction] = {}
    slack = 0.0
    for i in component:
        s, e = A.indptr[i], A.indptr[i + 1]
        coefs = _exact_coefficients(A.indices[s:e], A.data[s:e], cache)
        if coefs is None:
            continue
        b = on_lattice.get(i)
        if b is None:
            b = _exact(float(lower[i]))
        if b is not None and abs(float(lower[i])) < EXACT_INTEGER_LIMIT:
            rows[i], rhs[i] = coefs, b
            slack = max(slack, row_allowance(
                A.data[s:e], col_extent[A.indices[s:e]], lower[i], upper[i], feas_tol))
    return rows, rhs, slack


def _exact_coefficients(
    cols: np.ndarray, values: np.ndarray, cache: dict[float, Fraction | None]
) -> dict[int, Fraction] | None:
    """A row's coefficients as exact fractions (:func:`_exact`), or None if one is not."""
    coefs = {}
    for j, v in zip(cols.tolist(), values.tolist(), strict=True):
        f = cache[v] if v in cache else cache.setdefault(v, _exact(v))
        if f is None:
            return None
        coefs[j] = f
    return coefs


def _integer_combinations(
    derived: list[tuple[list[int], dict[int, Fraction], Fraction, Fraction]], slack: float,
    names: list[str],
) -> tuple[list[_IntegerRow], str]:
    """The derived rows scaled to integers, each side at its lattice point, and why no
    integer point exists ("" unless a row's side lies off its lattice by more than its
    allowance). A row whose allowance spans half its gcd or more is left out: it proves
    nothing."""
    system: list[_IntegerRow] = []
    for combo, coefs, b, weight in derived:
        cols = sorted(coefs)
        scale = math.lcm(*(coefs[j].denominator for j in cols), b.denominator)
        ints = [int(coefs[j] * scale) for j in cols]
        g = math.gcd(*ints)
        value = b * scale
        allowance = weight * scale * Fraction(slack)
        nearest = round(value / g) * g
        if abs(value - nearest) > allowance:
            what = ", ".join(names[i] for i in combo)
            return system, (
                f"rows {what}: a combination of these equalities that leaves out "
                f"their continuous columns reads Σ a·x = {float(value):.17g} over "
                f"integer columns with integer coefficients of gcd {g}, which no "
                f"integer point meets (within {slack:.3g} on each row)")
        if 2 * allowance < g:
            system.append((combo, cols, nearest, ints))
    return system, ""


def _without_free_rows(A: sp.csr_matrix, rows: list[int], is_int: np.ndarray) -> list[int]:
    """The rows left once every row with a continuous column that no other row of the set
    has is removed, again and again: such a row holds for any values of the others (its
    own continuous column absorbs it; bounds aside), so it constrains no integer point."""
    rows = list(rows)
    while True:
        counts: dict[int, int] = {}
        for i in rows:
            for j in A.indices[A.indptr[i]:A.indptr[i + 1]].tolist():
                if not is_int[j]:
                    counts[j] = counts.get(j, 0) + 1
        kept = [i for i in rows
                if not any(not is_int[j] and counts[j] == 1
                           for j in A.indices[A.indptr[i]:A.indptr[i + 1]].tolist())]
        if len(kept) == len(rows):
            return kept
        rows = kept


def _eliminate_continuous(
    component: list[int],
    rows: dict[int, dict[int, Fraction]],
    rhs: dict[int, Fraction],
    is_int: np.ndarray,
) -> list[tuple[list[int], dict[int, Fraction], Fraction, Fraction]] | None:
    """The component's rows with every continuous column eliminated (Gaussian, exact):
    ``(rows combined, coefficients, right-hand side, Σ|multipliers|)`` per row left over
    integer columns; None if the rows fill in beyond the size limit."""
    work = [([i], dict(rows[i]), rhs[i], Fraction(1)) for i in component]
    continuous = sorted({j for i in component for j in rows[i] if not is_int[j]})
    for c in continuous:
        at = next((k for k, w in enumerate(work) if c in w[1]), None)
        if at is None:
            continue
        p_combo, p_coefs, p_rhs, p_weight = work.pop(at)
        for k, (combo, coefs, b, weight) in enumerate(work):
            if c not in coefs:
                continue
            factor = coefs[c] / p_coefs[c]
            new = dict(coefs)
            for j, v in p_coefs.items():
                value = new.get(j, Fraction(0)) - factor * v
                if value:
                    new[j] = value
                else:
                    new.pop(j, None)
            if len(new) > SYSTEM_MAX_COLUMNS:
                return None
            work[k] = (combo + p_combo, new, b - factor * p_rhs, weight + abs(factor) * p_weight)
    return [w for w in work if w[1]]


def _has_integer_solution(system: list[_IntegerRow]) -> bool:
    """Whether ``Σ_k ints[k]·x[cols[k]] = b`` for every row has an integer solution
    (:func:`integer_solutions`); True when it gives up."""
    columns = sorted({j for _, cols, _, _ in system for j in cols})
    where = {j: k for k, j in enumerate(columns)}
    M = []
    for _, cols, _, ints in system:
        row = [0] * len(columns)
        for j, v in zip(cols, ints, strict=True):
            row[where[j]] = v
        M.append(row)
    try:
        return integer_solutions(M, [b for _, _, b, _ in system], with_kernel=False) is not None
    except OverflowError:
        return True


def _clear_row(M: list[list[int]], U: list[list[int]], i: int, r: int) -> None:
    """Column operations on columns r.. of M, and the same on U, until row i has one
    nonzero there at most (Euclid on its entries; the rows above are zero in these
    columns). Raises OverflowError once an entry passes :data:`SYSTEM_MAX_ENTRY`."""
    row = M[i]
    n = len(row)
    while True:
        nz = [k for k in range(r, n) if row[k]]
        if len(nz) <= 1:
            return
        k_min = min(nz, key=lambda k: abs(row[k]))
        for k in nz:
            if k == k_min:
                continue
            q = row[k] // row[k_min]
            for other in M[i:]:
                other[k] -= q * other[k_min]
                if abs(other[k]) > SYSTEM_MAX_ENTRY:
                    raise OverflowError("Hermite elimination: entries too large")
            for other in U:
                other[k] -= q * other[k_min]


def integer_solutions(
    matrix: list[list[int]], rhs: list[int], with_kernel: bool = True
) -> tuple[list[int], list[list[int]]] | None:
    """Every integer solution of ``matrix · x = rhs``: ``(x₀, kernel)``, the solutions being
    ``x₀ + Σ λ_i kernel[i]`` (λ integer); None when there is none.

    Hermite elimination: unimodular column operations ``M ← M U`` bring each row in turn to
    one nonzero at the next pivot column r (Euclid on its entries in columns r..), so that
    ``M U = [L 0]`` with L lower-triangular; ``L y = rhs`` is solved by forward substitution,
    which has an integer solution if and only if every pivot divides evenly. Then ``x₀ =
    U [y; 0]`` and the last ``n − r`` columns of U span the integer kernel. With
    ``with_kernel`` False, U is not kept and the answer is ``([], [])`` or None (solvable or
    not). Raises OverflowError once an entry of M passes :data:`SYSTEM_MAX_ENTRY`.
    """
    M = [list(row) for row in matrix]
    n = len(M[0]) if M else 0
    # U[i][j]: the column operations so far, applied to the identity
    U = [[int(i == j) for j in range(n)] for i in range(n)] if with_kernel else []
    y: list[int] = []
    r = 0
    for i, row in enumerate(M):
        _clear_row(M, U, i, r)
        nz = [k for k in range(r, n) if row[k]]
        target = rhs[i] - sum(row[k] * y[k] for k in range(r))
        if not nz:  # a row dependent on the ones above
            if target != 0:
                return None
            continue
        k = nz[0]
        if k != r:
            for other in (*M[i:], *U):
                other[k], other[r] = other[r], other[k]
        if target % row[r]:
            return None
        y.append(target // row[r])
        r += 1
    if not with_kernel:
        return [], []
    x0 = [sum(U[j][t] * y[t] for t in range(r)) for j in range(n)]
    kernel = [[U[j][t] for j in range(n)] for t in range(r, n)]
    return x0, kernel
