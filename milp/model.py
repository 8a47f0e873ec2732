"""A mixed-integer model of named columns and labeled rows.

The model is the one thing every other module of :mod:`milp` shares. It keeps
what an auditor asks about: each column has a name, a one-line description,
bounds, a kind and an optional group (a block of related columns); each row
has a unique label, a provenance (which rule or equation wrote it, e.g.
``"eq. 35"`` or ``"rule 1, row 3 of 4"``) and free metadata (a big-M rule
records its m, M and the bounds they came from).

Rows are stored as ``lower <= a·x <= upper``; the sense (``<=``, ``>=``,
``==`` or ``range``) follows from which side is finite. The objective is the
paper's eq. 9, ``xᵀQx + gᵀx + c₀``, minimised or maximised (note: no factor
½ on Q; the QP and MPS code converts where a convention differs).

Exports
-------
:meth:`Model.matrix` gives sparse A, row bounds, g, Q, column bounds and
integrality; :meth:`Model.pure_form` gives the paper's eq. 10, ``A x ≤ b``
with each equality written as two rows; :meth:`Model.mixed_form` keeps
equalities apart, as scipy's ``linprog`` takes them.

Examples
--------
>>> m = Model("toy")
>>> x = m.add_column("x", 0, 10, description="a length [m]")
>>> d = m.add_binary("d", description="switch")
>>> _ = m.add_row(x - 10 * d, "<=", 0, label="x_off_when_d0", provenance="example")
>>> m.set_objective(-x)
>>> m.matrix().A.toarray()
array([[  1., -10.]])
"""

from __future__ import annotations

import gc
import math
import operator
import re
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from enum import StrEnum
from itertools import chain
from typing import Any

import numpy as np
import scipy.sparse as sp

from .errors import ModelError, SolutionViolationError, UnboundedExpressionError
from .feasibility import FEAS_TOL, INT_TOL, fractionality, row_excess
from .rowstore import RowStore

INF = math.inf


class Kind(StrEnum):
    """The kind of a column."""

    CONTINUOUS = "continuous"
    INTEGER = "integer"
    BINARY = "binary"


# ----------------------------------------------------------------------------
# Expressions
# ----------------------------------------------------------------------------

Number = int | float


class LinExpr:
    """An affine expression ``Σ coef_j · x_j + constant`` over a model's columns.

    Built by arithmetic on :class:`Var` handles (``2 * x - y + 3``); terms are
    keyed by column index. Expressions are values: every operator returns a
    new expression.
    """

    __slots__ = ("terms", "constant")

    def __init__(self, terms: Mapping[int, float] | None = None, constant: float = 0.0):
        self.terms: dict[int, float] = dict(terms) if terms else {}
        self.constant = float(constant)

    @staticmethod
    def _own(terms: dict[int, float], constant: float) -> LinExpr:
        """An expression that takes ``terms`` (a dict nobody else holds) without a copy."""
        e = LinExpr.__new__(LinExpr)
        e.terms, e.constant = terms, constant
        return e

    @staticmethod
    def of(value: ExprLike) -> LinExpr:
        """Convert a :class:`Var`, a number or an expression to a :class:`LinExpr`."""
        if isinstance(value, LinExpr):
            return value
        if isinstance(value, Var):
            return LinExpr._own({value.index: 1.0}, 0.0)
        if isinstance(value, (int, float, np.floating, np.integer)):
            return LinExpr(None, float(value))
        raise TypeError(f"cannot use {type(value).__name__} in a linear expression")

    @staticmethod
    def sum(items: Iterable[ExprLike]) -> LinExpr:
        """Sum of expressions, without the quadratic cost of repeated ``+``."""
        terms: dict[int, float] = {}
        constant = 0.0
        for item in items:
            if type(item) is Var:  # the common case (Σδ, Σz): no expression built
                terms[item.index] = terms.get(item.index, 0.0) + 1.0
                continue
            e = LinExpr.of(item)
            constant += e.constant
            for j, a in e.terms.items():
                terms[j] = terms.get(j, 0.0) + a
        return LinExpr(terms, constant)

    def copy(self) -> LinExpr:
        return LinExpr(self.terms, self.constant)

    def __add__(self, other: ExprLike) -> LinExpr:
        o = LinExpr.of(other)
        terms = dict(self.terms)
        for j, a in o.terms.items():
            terms[j] = terms.get(j, 0.0) + a
        return LinExpr._own(terms, self.constant + o.constant)

    __radd__ = __add__

    def __neg__(self) -> LinExpr:
        return LinExpr._own({j: -a for j, a in self.terms.items()}, -self.constant)

    def __sub__(self, other: ExprLike) -> LinExpr:
        o = LinExpr.of(other)
        terms = dict(self.terms)
        for j, a in o.terms.items():
            terms[j] = terms.get(j, 0.0) - a
        return LinExpr._own(terms, self.constant - o.constant)

    def __rsub__(self, other: ExprLike) -> LinExpr:
        return LinExpr.of(other) + (-self)

    def __mul__(self, k: Number) -> LinExpr:
        if not isinstance(k, (int, float, np.floating, np.integer)):
            raise TypeError("a linear expression can only be multiplied by a number")
        k = float(k)
        return LinExpr._own({j: a * k for j, a in self.terms.items()}, self.constant * k)

    __rmul__ = __mul__

    def __truediv__(self, k: Number) -> LinExpr:
        return self * (1.0 / float(k))

    def __repr__(self) -> str:
        parts = [f"{a:+g}*x[{j}]" for j, a in self.terms.items()]
        if self.constant or not parts:
            parts.append(f"{self.constant:+g}")
        return "LinExpr(" + " ".join(parts) + ")"


class Var:
    """A handle to one column of a model: its index and name, usable in arithmetic."""

    __slots__ = ("index", "name")

    def __init__(self, index: int, name: str):
        self.index = index
        self.name = name

    def _e(self) -> LinExpr:
        return LinExpr._own({self.index: 1.0}, 0.0)

    def __add__(self, o: ExprLike) -> LinExpr:
        return self._e() + o

    __radd__ = __add__

    def __sub__(self, o: ExprLike) -> LinExpr:
        return self._e() - o

    def __rsub__(self, o: ExprLike) -> LinExpr:
        return LinExpr.of(o) - self._e()

    def __neg__(self) -> LinExpr:
        return LinExpr({self.index: -1.0})

    def __mul__(self, k: Number) -> LinExpr:
        return self._e() * k

    __rmul__ = __mul__

    def __truediv__(self, k: Number) -> LinExpr:
        return self._e() / k

    def __repr__(self) -> str:
        return f"Var({self.name!r}, index={self.index})"

    def __eq__(self, other: object) -> bool:  # handles compare by column, not build rows
        return isinstance(other, Var) and other.index == self.index

    def __hash__(self) -> int:
        return hash(self.index)


ExprLike = LinExpr | Var | int | float


# ----------------------------------------------------------------------------
# Columns and rows, as records for reading
# ----------------------------------------------------------------------------


@dataclass(frozen=True)
class Column:
    """One column (variable) of a model, as read back by :meth:`Model.column`."""

    index: int
    name: str
    lower: float
    upper: float
    kind: Kind
    description: str = ""
    group: str | None = None
    priority: int = 0


@dataclass(frozen=True)
class Row:
    """One row (constraint) ``lower <= Σ coefficients·x <= upper`` of a model."""

    index: int
    label: str
    lower: float
    upper: float
    coefficients: dict[int, float]
    provenance: str = ""
    meta: dict[str, Any] = field(default_factory=dict)

    @property
    def sense(self) -> str:
        """``"=="``, ``"<="``, ``">="``, ``"range"`` or ``"free"``."""
        return _sense(self.lower, self.upper)

    @property
    def rhs(self) -> float:
        """The right-hand side: the finite bound (the lower one for a range)."""
        if self.sense in ("==", ">=", "range"):
            return self.lower
        if self.sense == "<=":
            return self.upper
        return 0.0


def _sense(lo: float, hi: float) -> str:
    if lo == hi:
        return "=="
    if lo == -INF and hi == INF:
        return "free"
    if lo == -INF:
        return "<="
    if hi == INF:
        return ">="
    return "range"


# ----------------------------------------------------------------------------
# Array forms
# ----------------------------------------------------------------------------


@dataclass
class MatrixForm:
    """A model as arrays: ``row_lower <= A x <= row_upper``, bounds, objective.

    The objective is ``xᵀ Q x + c·x + c0`` (no factor ½), minimised unless
    ``maximize``. ``integrality[j]`` is 1 for integer and binary columns.
    """

    A: sp.csr_matrix
    row_lower: np.ndarray
    row_upper: np.ndarray
    c: np.ndarray
    c0: float
    Q: sp.csr_matrix | None
    col_lower: np.ndarray
    col_upper: np.ndarray
    integrality: np.ndarray
    col_names: list[str]
    row_names: list[str]
    maximize: bool = False
    priority: np.ndarray | None = None
    """Branching priority of each column (higher first); None when all are 0."""

    @property
    def n(self) -> int:
        """Number of columns."""
        return len(self.c)

    @property
    def m(self) -> int:
        """Number of rows."""
        return self.A.shape[0]

    def minimization(self) -> tuple[np.ndarray, float, sp.csr_matrix | None]:
        """The objective as a minimisation: ``(c, c0, Q)``, negated if the model maximises."""
        if not self.maximize:
            return self.c, self.c0, self.Q
        return -self.c, -self.c0, (-self.Q if self.Q is not None else None)


@dataclass
class PureForm:
    """The paper's eq. 10: ``A x <= b`` only.

    ``origin[k] = (row_index, sign)`` says which model row (or ``-1 - j`` for
    a bound on column ``j``) the k-th inequality came from, and with which sign.
    """

    A: sp.csr_matrix
    b: np.ndarray
    origin: list[tuple[int, int]]


@dataclass
class MixedForm:
    """``A_ub x <= b_ub``, ``A_eq x == b_eq`` and column bounds, as ``linprog`` takes them."""

    A_ub: sp.csr_matrix
    b_ub: np.ndarray
    A_eq: sp.csr_matrix
    b_eq: np.ndarray
    bounds: np.ndarray  # shape (n, 2)
    ub_origin: list[tuple[int, int]]
    eq_origin: list[int]


# ----------------------------------------------------------------------------
# The model
# ----------------------------------------------------------------------------


_WHITESPACE = re.compile(r"\s")


def _check_name(what: str, name: str) -> None:
    if not isinstance(name, str) or not name or _WHITESPACE.search(name):
        raise ModelError(f"{what} name {name!r} must be a non-empty string without whitespace")


def _check_names(what: str, names: Sequence[str]) -> None:
    """:func:`_check_name` for a batch: one regex search over the joined names."""
    try:
        if all(names) and not _WHITESPACE.search("".join(names)):  # join: str only
            return
    except TypeError:
        pass
    for name in names:
        _check_name(what, name)


@contextmanager
def bulk_assembly() -> Iterator[None]:
    """Pause Python's cyclic garbage collector while a large model is assembled.

    Assembly allocates many small objects (row lists, expressions, records) that all stay
    alive; the collector would traverse the growing model again and again and find nothing
    to free. (It cost a third of the build time of the multicopter model at N_a = 8 when
    every row was its own set of Python objects; with rule rows kept in blocks,
    :mod:`milp.rowstore`, about 2 %.) Reference
    counting still frees what goes out of use; the collector is restored on exit, also
    after an error, and nested uses leave it as they found it.

    On exit what the block made moves to the collector's oldest generation
    (``gc.freeze()`` then ``gc.unfreeze()``): it is alive and long-lived, and left in the
    youngest the first collection after the block would traverse all of it to free
    nothing. That collection came right after a ``--time-limit`` stopped a large build,
    between the stop and the exit (``benchmarks/README.md``).
    """
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.freeze()
            gc.unfreeze()
            gc.enable()


class Model:
    """A mixed-integer (quadratic) program with named columns and labeled rows.

    Parameters
    ----------
    name : str
        A name for the model (used as the MPS ``NAME``).
    """

    def __init__(self, name: str = "model"):
        self.name = name
        # columns
        self._col_names: list[str] = []
        self._col_index: dict[str, int] = {}
        self._col_lower: list[float] = []
        self._col_upper: list[float] = []
        self._col_kind: list[Kind] = []
        self._col_desc: list[str] = []
        self._col_group: list[str | None] = []
        self._col_priority: list[int] = []
        # rows: numbers in blocks, labels, provenance and meta made on demand (rowstore)
        self._rows = RowStore()
        # objective
        self._obj: dict[int, float] = {}
        self._obj_constant = 0.0
        self._quad: dict[tuple[int, int], float] = {}
        self.maximize = False
        self._cache: MatrixForm | None = None
        self.structures: list[dict[str, Any]] = []
        """Structure the rows encode, for solvers that can use it (see :meth:`add_structure`)."""

    # -- columns -------------------------------------------------------------

    @property
    def num_columns(self) -> int:
        """Number of columns."""
        return len(self._col_names)

    @property
    def num_rows(self) -> int:
        """Number of rows."""
        return self._rows.count

    def add_column(
        self,
        name: str,
        lower: float = 0.0,
        upper: float = INF,
        kind: Kind | str = Kind.CONTINUOUS,
        description: str = "",
        group: str | None = None,
        priority: int = 0,
    ) -> Var:
        """Add a column and return its handle.

        Parameters
        ----------
        name : str
            Unique, without whitespace (it becomes the MPS column name).
        lower, upper : float
            Bounds; ``-inf`` / ``inf`` for none. A binary column's bounds are
            intersected with [0, 1].
        kind : Kind or str
            ``"continuous"``, ``"integer"`` or ``"binary"``.
        description : str
            One line in the reader's words (for ``explain``).
        group : str, optional
            The block the column belongs to (e.g. ``"x22..x25"``).
        priority : int
            Branching priority (integer columns): a branch-and-bound branches on
            the fractional columns of the highest priority first, as CPLEX's and
            Gurobi's branching priorities. Default 0.
        """
        _check_name("column", name)
        if name in self._col_index:
            raise ModelError(f"duplicate column name {name!r}")
        kind = Kind(kind)
        lower, upper = float(lower), float(upper)
        if kind is Kind.BINARY:
            lower, upper = max(lower, 0.0), min(upper, 1.0)
        if math.isnan(lower) or math.isnan(upper) or lower > upper:
            raise ModelError(f"column {name!r}: lower bound {lower} above upper bound {upper}")
        j = len(self._col_names)
        self._col_names.append(name)
        self._col_index[name] = j
        self._col_lower.append(lower)
        self._col_upper.append(upper)
        self._col_kind.append(kind)
        self._col_desc.append(description)
        self._col_group.append(group)
        self._col_priority.append(int(priority))
        self._cache = None
        return Var(j, name)

    def add_columns(
        self,
        names: Sequence[str],
        lower: Sequence[float],
        upper: Sequence[float],
        kind: Kind | str = Kind.CONTINUOUS,
        descriptions: Sequence[str] | None = None,
        group: str | None = None,
        priority: int = 0,
    ) -> list[Var]:
        """Add a block of columns of one kind, group and priority; return their handles.

        The batch form of :meth:`add_column` (the same checks, done once for the
        block; nothing is added if any column fails them), for layouts of
        thousands of columns. ``lower``, ``upper`` and ``descriptions`` have one
        entry per name.
        """
        k = len(names)
        descriptions = [""] * k if descriptions is None else list(descriptions)
        if not len(lower) == len(upper) == len(descriptions) == k:
            raise ModelError("add_columns: names, lower, upper and descriptions must have "
                             "one entry per column")
        _check_names("column", names)
        if self._col_index.keys() & names or len(set(names)) != k:
            seen: set[str] = set()
            for name in names:
                if name in self._col_index or name in seen:
                    raise ModelError(f"duplicate column name {name!r}")
                seen.add(name)
        kind = Kind(kind)
        lo = np.asarray(lower, dtype=float).reshape(k)
        hi = np.asarray(upper, dtype=float).reshape(k)
        if kind is Kind.BINARY:
            lo, hi = np.maximum(lo, 0.0), np.minimum(hi, 1.0)
        bad = np.isnan(lo) | np.isnan(hi) | (lo > hi)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise ModelError(f"column {names[i]!r}: lower bound {lo[i]} above upper bound "
                             f"{hi[i]}")
        first = len(self._col_names)
        self._col_names.extend(names)
        self._col_index.update(zip(names, range(first, first + k), strict=True))
        self._col_lower.extend(lo.tolist())
        self._col_upper.extend(hi.tolist())
        self._col_kind.extend([kind] * k)
        self._col_desc.extend(descriptions)
        self._col_group.extend([group] * k)
        self._col_priority.extend([int(priority)] * k)
        self._cache = None
        return list(map(Var, range(first, first + k), names))

    def add_binary(self, name: str, description: str = "", group: str | None = None) -> Var:
        """Add a binary column (a boolean δ of the paper)."""
        return self.add_column(name, 0.0, 1.0, Kind.BINARY, description, group)

    def var(self, name_or_index: str | int) -> Var:
        """The handle of a column, by name or index."""
        j = self.index(name_or_index) if isinstance(name_or_index, str) else int(name_or_index)
        if not 0 <= j < self.num_columns:
            raise ModelError(f"no column with index {j}")
        return Var(j, self._col_names[j])

    def index(self, name: str) -> int:
        """Column index of a column name."""
        try:
            return self._col_index[name]
        except KeyError:
            raise ModelError(f"unknown column {name!r}") from None

    def column_name(self, index: int) -> str:
        """Column name of a column index."""
        return self._col_names[index]

    @property
    def column_names(self) -> list[str]:
        """All column names, in index order."""
        return list(self._col_names)

    def column(self, name_or_index: str | int) -> Column:
        """A column's record (name, bounds, kind, description, group)."""
        j = self.index(name_or_index) if isinstance(name_or_index, str) else int(name_or_index)
        return Column(
            j,
            self._col_names[j],
            self._col_lower[j],
            self._col_upper[j],
            self._col_kind[j],
            self._col_desc[j],
            self._col_group[j],
            self._col_priority[j],
        )

    def columns(self) -> list[Column]:
        """Every column's record, in index order."""
        return [self.column(j) for j in range(self.num_columns)]

    def set_bounds(self, var: Var | str | int, lower: float, upper: float) -> None:
        """Change a column's bounds."""
        j = self._j(var)
        lower, upper = float(lower), float(upper)
        if lower > upper:
            raise ModelError(
                f"column {self._col_names[j]!r}: lower bound {lower} above upper bound {upper}"
            )
        self._col_lower[j], self._col_upper[j] = lower, upper
        self._cache = None

    def set_column_bounds(
        self, vars_: Sequence[Var], lower: Sequence[float], upper: Sequence[float]
    ) -> None:
        """Change many columns' bounds at once (the batch form of :meth:`set_bounds`).

        Nothing changes if any pair has lower > upper (or a NaN).
        """
        lo_list, hi_list = list(map(float, lower)), list(map(float, upper))
        if not len(vars_) == len(lo_list) == len(hi_list):
            raise ModelError("set_column_bounds: vars, lower and upper must have one entry each")
        if not all(map(operator.le, lo_list, hi_list)):
            k = next(k for k, (lo, hi) in enumerate(zip(lo_list, hi_list, strict=True))
                     if not lo <= hi)
            raise ModelError(f"column {self._col_names[self._j(vars_[k])]!r}: lower bound "
                             f"{lo_list[k]} above upper bound {hi_list[k]}")
        col_lower, col_upper = self._col_lower, self._col_upper
        for v, lo, hi in zip(map(self._j, vars_), lo_list, hi_list, strict=True):
            col_lower[v], col_upper[v] = lo, hi
        self._cache = None

    def kinds(self, vars_: Iterable[Var | str | int]) -> list[Kind]:
        """The kinds of many columns (see :meth:`kind`)."""
        kind = self._col_kind
        return [kind[v.index] if type(v) is Var else kind[self._j(v)] for v in vars_]

    def add_structure(self, kind: str, **data: Any) -> None:
        """Record a structure that rows already encode, for a solver to exploit.

        It adds no constraint: the rows alone define the model (an MPS export
        loses nothing that matters). A branch-and-bound may use it to propagate
        what the rows imply but single-row reasoning cannot see. Kinds:
        ``"piecewise-linear"`` with ``x`` (column index), ``deltas`` (region
        booleans) and ``breakpoints_x`` (N + 1 values): δᵢ = 1 implies
        breakpoints_x[i−1] <= x <= breakpoints_x[i]; and ``y`` (column index),
        ``slopes``, ``intercepts`` (N values): δᵢ = 1 implies y = aᵢx + kᵢ, with
        ``shape`` ``"convex"`` (slopes nondecreasing: y is the largest of the
        pieces, so y >= aᵢx + kᵢ for every i is valid), ``"concave"`` (y <= every
        piece) or ``"neither"``, and ``secant_cuts`` (the modeller's request to cut
        with the pieces; written by :func:`milp.rules.piecewise_linear`).
        """
        self.structures.append({"kind": kind, **data})

    def bounds(self, var: Var | str | int) -> tuple[float, float]:
        """A column's ``(lower, upper)``."""
        j = self._j(var)
        return self._col_lower[j], self._col_upper[j]

    def kind(self, var: Var | str | int) -> Kind:
        """A column's kind (continuous, integer or binary)."""
        return self._col_kind[self._j(var)]

    def _j(self, var: Var | str | int) -> int:
        if isinstance(var, Var):
            return var.index
        if isinstance(var, str):
            return self.index(var)
        return int(var)

    # -- rows ----------------------------------------------------------------

    def add_row(
        self,
        expr: ExprLike,
        sense: str,
        rhs: ExprLike = 0.0,
        *,
        label: str,
        provenance: str = "",
        meta: dict[str, Any] | None = None,
    ) -> int:
        """Add the row ``expr <sense> rhs`` and return its index.

        Parameters
        ----------
        expr, rhs : LinExpr, Var or number
            Both sides; constants and variables may stand on either side.
        sense : str
            ``"<="``, ``">="`` or ``"=="``.
        label : str
            Unique, without whitespace (it becomes the MPS row name).
        provenance : str
            Which rule or equation wrote it (``"eq. 35"``, ``"rule 1, row 3 of 4"``).
        meta : dict, optional
            Free data for audits, e.g. ``{"rule": "rule 1", "m": -2.0, "M": 3.0}``.
        """
        e = LinExpr.of(expr) - LinExpr.of(rhs)
        bound = -e.constant
        if sense == "<=":
            lo, hi = -INF, bound
        elif sense == ">=":
            lo, hi = bound, INF
        elif sense in ("==", "="):
            lo, hi = bound, bound
        else:
            raise ModelError(f"row {label!r}: unknown sense {sense!r} (use '<=', '>=' or '==')")
        return self._append_row(e.terms, lo, hi, label, provenance, meta)

    def add_range(
        self,
        expr: ExprLike,
        lower: float,
        upper: float,
        *,
        label: str,
        provenance: str = "",
        meta: dict[str, Any] | None = None,
    ) -> int:
        """Add the row ``lower <= expr <= upper`` (an expression's constant is moved over)."""
        e = LinExpr.of(expr)
        lo, hi = float(lower) - e.constant, float(upper) - e.constant
        if lo > hi:
            raise ModelError(f"row {label!r}: lower side {lower} above upper side {upper}")
        return self._append_row(e.terms, lo, hi, label, provenance, meta)

    def _append_row(
        self,
        terms: Mapping[int, float],
        lo: float,
        hi: float,
        label: str,
        provenance: str,
        meta: dict[str, Any] | None,
    ) -> int:
        _check_name("row", label)
        if self._rows.lookup(label) is not None:
            raise ModelError(f"duplicate row label {label!r}: a row with that label already exists")
        n = self.num_columns
        cols = [j for j, a in terms.items() if a != 0.0]
        vals = [a for a in terms.values() if a != 0.0]
        if cols and (min(cols) < 0 or max(cols) >= n):
            raise ModelError(f"row {label!r} refers to a column that does not exist")
        if not all(map(math.isfinite, vals)):
            raise ModelError(f"row {label!r} has a non-finite coefficient")
        if math.isnan(lo) or math.isnan(hi):
            raise ModelError(f"row {label!r} has a NaN right-hand side")
        self._cache = None
        return self._rows.add_one(cols, vals, lo, hi, label, provenance,
                                  dict(meta) if meta else {})

    def add_rows(
        self,
        cols: Sequence[Sequence[int]],
        vals: Sequence[Sequence[float]],
        lower: Sequence[float],
        upper: Sequence[float],
        *,
        labels: Sequence[str],
        provenances: Sequence[str],
        metas: Sequence[dict[str, Any] | None],
        positions: Sequence[str] | None = None,
    ) -> list[int]:
        """Add many rows ``lower[k] <= Σ vals[k]·x[cols[k]] <= upper[k]`` at once.

        The batch form of :meth:`add_range` for rule builders that write
        thousands of rows (a piecewise-linear approximation): the same checks,
        done once for the batch, and nothing is added if any row fails them.
        Zero coefficients are kept out; a column may appear once per row. The
        meta dicts are stored as given (not copied), so the rows of one rule
        may share one; ``positions`` (e.g. ``"2 of 4"``), if given, is each
        row's own ``meta["row"]``, filled in when the row is read.
        """
        k = len(labels)
        if positions is None:
            positions = [None] * k
        if not (len(cols) == len(vals) == len(lower) == len(upper) == len(provenances)
                == len(metas) == len(positions) == k):
            raise ModelError("add_rows: all arguments must have one entry per row")
        _check_names("row", labels)
        self._refuse_taken(self._rows.plain_clash(labels))
        rows = self._clean_lists(cols, vals, lower, upper, lambda r: labels[r])
        self._cache = None
        first = self._rows.add_explicit(
            rows, labels, provenances,
            metas if None not in metas else [m if m is not None else {} for m in metas],
            positions)
        return list(range(first, first + k))

    def add_rule_rows(
        self,
        rules: Sequence[str],
        labels: Sequence[str],
        counts: Sequence[int],
        provenances: Sequence[str] | Callable[[int], str],
        metas: Sequence[dict[str, Any]] | Callable[[int], dict[str, Any]],
        rows: tuple[Any, ...],
    ) -> int:
        """Add the rows of rule items, named on demand; return the first row's index.

        Item i is one application of a rule: it wrote ``counts[i]`` rows. Row k
        of n of the item labeled L gets the label ``f"{L}.rk"``, the provenance
        ``"<provenances[i]>; <rules[i]>, row k of n"`` (without the head when it
        is empty) and the meta ``{"rule": rules[i], "row": "k of n", **metas[i]}``,
        made when the row is read (see :mod:`milp.rowstore`). ``provenances``
        and ``metas`` may be functions of i, so that a rule writing thousands of
        rows formats nothing until it is asked.

        ``rows`` holds the numbers of every item's rows in order: either four
        lists ``(cols, vals, lower, upper)`` as for :meth:`add_rows`, or five
        arrays ``(indptr, indices, data, lower, upper)`` in CSR form. The checks
        are those of :meth:`add_rows`; nothing is added if any fails.
        """
        k = len(labels)
        if not (len(rules) == len(counts) == k) or (
                not callable(provenances) and len(provenances) != k) or (
                not callable(metas) and len(metas) != k):
            raise ModelError("add_rule_rows: rules, labels, counts, provenances and metas "
                             "must have one entry per item")
        if counts and (min(counts) < 0 or not all(
                isinstance(n, (int, np.integer)) and not isinstance(n, bool) for n in counts)):
            raise ModelError("add_rule_rows: counts must be whole numbers >= 0")
        _check_names("row", labels)
        taken = self._rows.item_clash(labels, counts)
        self._refuse_taken(taken)

        def label_of(r: int) -> str:
            ends = np.cumsum(counts)
            item = int(np.searchsorted(ends, r, side="right"))
            return f"{labels[item]}.r{r - int(ends[item]) + int(counts[item]) + 1}"

        total = int(sum(counts))
        if len(rows) == 4:
            clean = self._clean_lists(*rows, label_of)
        elif len(rows) == 5:
            clean = self._clean_arrays(*rows, label_of)
        else:
            raise ModelError("add_rule_rows: rows must be 4 lists or 5 CSR arrays")
        if len(clean[-1]) != total:
            raise ModelError(f"add_rule_rows: {len(clean[-1])} rows for {total} counted")
        self._cache = None
        return self._rows.add_items(clean, rules, labels, counts, provenances, metas)

    def _refuse_taken(self, label: str | None) -> None:
        if label is None:
            return
        if self._rows.lookup(label) is not None:
            raise ModelError(f"duplicate row label {label!r}: a row with that label "
                             "already exists")
        raise ModelError(f"duplicate row label {label!r} in the batch")

    def _clean_lists(
        self,
        cols: Sequence[Sequence[int]],
        vals: Sequence[Sequence[float]],
        lower: Sequence[float],
        upper: Sequence[float],
        label_of: Callable[[int], str],
    ) -> tuple[list[list[int]], list[list[float]], list[float], list[float]]:
        """Rows as lists, checked: columns exist, coefficients finite, lower <= upper.

        Zero coefficients are dropped. Plain-Python checks: C builtins over the
        flattened lists, much faster than numpy for the two rows of a single rule.
        """
        if not len(cols) == len(vals) == len(lower) == len(upper):
            raise ModelError("rows: cols, vals, lower and upper must have one entry per row")
        n = self.num_columns
        clean_cols = [cs if type(cs) is list else list(cs) for cs in cols]
        clean_vals = [vs if type(vs) is list else list(vs) for vs in vals]
        if 0.0 in chain.from_iterable(clean_vals):  # zero coefficients stay out of their rows
            for r in [r for r, vs in enumerate(clean_vals) if 0.0 in vs]:
                vs = clean_vals[r]
                clean_cols[r] = [j for j, a in zip(clean_cols[r], vs, strict=True) if a != 0.0]
                clean_vals[r] = [a for a in vs if a != 0.0]
        flat_cols = list(chain.from_iterable(clean_cols))
        if flat_cols and (min(flat_cols) < 0 or max(flat_cols) >= n):
            bad = next(r for r, cs in enumerate(clean_cols) if cs and (min(cs) < 0 or max(cs) >= n))
            raise ModelError(f"row {label_of(bad)!r} refers to a column that does not exist")
        if not all(map(math.isfinite, chain.from_iterable(clean_vals))):
            bad = next(r for r, vs in enumerate(clean_vals)
                       if not all(math.isfinite(a) for a in vs))
            raise ModelError(f"row {label_of(bad)!r} has a non-finite coefficient")
        lo_list, hi_list = list(map(float, lower)), list(map(float, upper))
        if not all(map(operator.le, lo_list, hi_list)):  # also false for a NaN side
            bad = next(i for i, (lo, hi) in enumerate(zip(lo_list, hi_list, strict=True))
                       if not lo <= hi)
            raise ModelError(f"row {label_of(bad)!r} has bounds [{lower[bad]}, {upper[bad]}]")
        return clean_cols, clean_vals, lo_list, hi_list

    def _clean_arrays(
        self,
        indptr: np.ndarray,
        indices: np.ndarray,
        data: np.ndarray,
        lower: np.ndarray,
        upper: np.ndarray,
        label_of: Callable[[int], str],
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Rows in CSR form, checked as :meth:`_clean_lists` checks lists."""
        indptr = np.asarray(indptr, dtype=np.int64)
        indices = np.asarray(indices, dtype=np.int64)
        data = np.asarray(data, dtype=float)
        lower = np.asarray(lower, dtype=float)
        upper = np.asarray(upper, dtype=float)
        k = len(lower)
        if (indptr.shape != (k + 1,) or upper.shape != (k,) or indptr[0] != 0
                or indptr[-1] != len(indices) or len(indices) != len(data)
                or np.any(np.diff(indptr) < 0)):
            raise ModelError("rows: indptr, indices, data, lower and upper do not form CSR rows")
        row_of = np.repeat(np.arange(k), np.diff(indptr))
        bad = np.flatnonzero((indices < 0) | (indices >= self.num_columns))
        if bad.size:
            raise ModelError(f"row {label_of(int(row_of[bad[0]]))!r} refers to a column that "
                             "does not exist")
        bad = np.flatnonzero(~np.isfinite(data))
        if bad.size:
            raise ModelError(f"row {label_of(int(row_of[bad[0]]))!r} has a non-finite "
                             "coefficient")
        bad = np.flatnonzero(~(lower <= upper))  # also true for a NaN side
        if bad.size:
            r = int(bad[0])
            raise ModelError(f"row {label_of(r)!r} has bounds [{lower[r]}, {upper[r]}]")
        zero = data == 0.0
        if zero.any():  # zero coefficients stay out of their rows
            keep = ~zero
            indptr = np.concatenate([[0], np.cumsum(np.bincount(row_of[keep], minlength=k))])
            indices, data = indices[keep], data[keep]
        return indptr, indices, data, lower, upper

    def row(self, label_or_index: str | int) -> Row:
        """A row's record (label, bounds, coefficients, provenance, meta)."""
        i = self.row_index(label_or_index) if isinstance(label_or_index, str) else label_or_index
        if not 0 <= i < self._rows.count:
            raise ModelError(f"no row with index {i}")
        cols, vals, lo, hi = self._rows.numbers(i)
        return Row(
            i,
            self._rows.label(i),
            lo,
            hi,
            dict(zip(cols, vals, strict=True)),
            self._rows.provenance(i),
            self._rows.meta(i),
        )

    def rows(self) -> list[Row]:
        """Every row's record, in index order."""
        return [Row(i, label, lo, hi, dict(zip(cols, vals, strict=True)), provenance, meta)
                for i, (label, provenance, meta, cols, vals, lo, hi)
                in enumerate(self._rows.records())]

    def has_row(self, label: str) -> bool:
        """Whether a row with this label exists."""
        return self._rows.lookup(label) is not None

    def existing_rows(self, labels: Iterable[str]) -> list[str]:
        """Those of ``labels`` that are already row labels, in the order given."""
        lookup = self._rows.lookup
        return [label for label in labels if lookup(label) is not None]

    def taken_rule_row(self, labels: Sequence[str], counts: Sequence[int]) -> str | None:
        """The first row label that rule items ``labels`` of ``counts`` rows would write
        (``f"{L}.r{k}"``, see :meth:`add_rule_rows`) and that exists or repeats, else None."""
        return self._rows.item_clash(labels, counts)

    def row_index(self, label: str) -> int:
        """Row index of a row label."""
        i = self._rows.lookup(label)
        if i is None:
            raise ModelError(f"unknown row {label!r}")
        return i

    def row_provenance(self, index: int) -> str:
        """Provenance of a row index (which rule or equation wrote it)."""
        return self._rows.provenance(index)

    @property
    def row_labels(self) -> list[str]:
        """All row labels, in index order."""
        return list(self._rows.labels())

    # -- objective -----------------------------------------------------------

    def set_objective(
        self,
        expr: ExprLike,
        sense: str = "minimize",
        quadratic: Mapping[tuple[int, int], float] | sp.spmatrix | np.ndarray | None = None,
    ) -> None:
        """Set the objective ``xᵀQx + gᵀx + c₀`` (eq. 9).

        Parameters
        ----------
        expr : LinExpr, Var or number
            The linear part ``gᵀx + c₀``.
        sense : str
            ``"minimize"`` or ``"maximize"``.
        quadratic : mapping, sparse or dense matrix, optional
            Q, as ``{(i, j): q}`` or an n×n matrix. Only its symmetric part
            counts; it must be positive semidefinite for a minimisation
            (negative semidefinite for a maximisation), which the QP
            relaxation checks.
        """
        if sense not in ("minimize", "maximize"):
            raise ModelError(f"objective sense must be 'minimize' or 'maximize', not {sense!r}")
        e = LinExpr.of(expr)
        self._obj = {j: a for j, a in e.terms.items() if a != 0.0}
        self._obj_constant = e.constant
        self.maximize = sense == "maximize"
        self._quad = {}
        if quadratic is not None:
            if isinstance(quadratic, Mapping):
                items = quadratic.items()
            else:
                q = sp.coo_matrix(quadratic)
                items = zip(zip(q.row.tolist(), q.col.tolist(), strict=True), q.data, strict=True)
            for (i, j), v in items:
                if v:
                    self._quad[(int(i), int(j))] = self._quad.get((int(i), int(j)), 0.0) + float(v)
        self._cache = None

    @property
    def objective(self) -> LinExpr:
        """The linear part of the objective."""
        return LinExpr(self._obj, self._obj_constant)

    @property
    def is_quadratic(self) -> bool:
        """Whether the objective has a nonzero Q."""
        return bool(self._quad)

    # -- intervals -----------------------------------------------------------

    def bounds_of(self, expr: ExprLike, *, context: str = "") -> tuple[float, float]:
        """Interval arithmetic: the smallest and largest value of an affine expression.

        Over the box of column bounds. Raises :class:`UnboundedExpressionError`
        naming ``context`` and the column whose infinite bound makes the
        expression unbounded; a big-M rule never falls back to a default M.
        """
        e = LinExpr.of(expr)
        lo = hi = e.constant
        for j, a in e.terms.items():
            if a == 0.0:
                continue  # 0·∞ would be NaN; a zero term contributes nothing
            cl, cu = self._col_lower[j], self._col_upper[j]
            if a > 0:
                lo_t, hi_t = a * cl, a * cu
            else:
                lo_t, hi_t = a * cu, a * cl
            if math.isinf(lo_t) or math.isinf(hi_t):
                where = f" in {context}" if context else ""
                raise UnboundedExpressionError(
                    f"cannot compute m and M{where}: column {self._col_names[j]!r} has bounds "
                    f"[{cl}, {cu}]; give it finite bounds"
                )
            lo += lo_t
            hi += hi_t
        return lo, hi

    # -- exports ---------------------------------------------------------------

    def matrix(self) -> MatrixForm:
        """The model as arrays (cached until the model changes)."""
        if self._cache is not None:
            return self._cache
        n, m = self.num_columns, self.num_rows
        lengths, indices, data, row_lower, row_upper = self._rows.csr()
        indptr = np.zeros(m + 1, dtype=np.int64)
        np.cumsum(lengths, out=indptr[1:])
        A = sp.csr_matrix((data, indices, indptr), shape=(m, n))
        A.sum_duplicates()
        c = np.zeros(n)
        for j, a in self._obj.items():
            c[j] = a
        Q = None
        if self._quad:
            keys = list(self._quad)
            r = np.array([k[0] for k in keys])
            s = np.array([k[1] for k in keys])
            v = np.array([self._quad[k] for k in keys])
            Qraw = sp.coo_matrix((v, (r, s)), shape=(n, n)).tocsr()
            Q = ((Qraw + Qraw.T) * 0.5).tocsr()
        integrality = np.array([k is not Kind.CONTINUOUS for k in self._col_kind], dtype=np.int8)
        self._cache = MatrixForm(
            A=A,
            row_lower=np.array(row_lower, dtype=float),
            row_upper=np.array(row_upper, dtype=float),
            c=c,
            c0=self._obj_constant,
            Q=Q,
            col_lower=np.array(self._col_lower, dtype=float),
            col_upper=np.array(self._col_upper, dtype=float),
            integrality=integrality,
            col_names=list(self._col_names),
            row_names=list(self._rows.labels()),
            maximize=self.maximize,
            priority=(np.array(self._col_priority, dtype=np.int64)
                      if any(self._col_priority) else None),
        )
        return self._cache

    def pure_form(self, include_bounds: bool = False) -> PureForm:
        """The paper's eq. 10, ``A x <= b``: every equality and range as two rows.

        Parameters
        ----------
        include_bounds : bool
            Also write finite column bounds as rows (as the paper's eq. 12 does
            for ``0 <= δ <= 1``).
        """
        mf = self.matrix()
        blocks, rhs, origin = [], [], []
        A = mf.A
        up = np.flatnonzero(np.isfinite(mf.row_upper))
        lo = np.flatnonzero(np.isfinite(mf.row_lower))
        blocks.append(A[up])
        rhs.append(mf.row_upper[up])
        origin += [(int(i), +1) for i in up]
        blocks.append(-A[lo])
        rhs.append(-mf.row_lower[lo])
        origin += [(int(i), -1) for i in lo]
        if include_bounds:
            eye = sp.identity(mf.n, format="csr")
            cu = np.flatnonzero(np.isfinite(mf.col_upper))
            cl = np.flatnonzero(np.isfinite(mf.col_lower))
            blocks += [eye[cu], -eye[cl]]
            rhs += [mf.col_upper[cu], -mf.col_lower[cl]]
            origin += [(-1 - int(j), +1) for j in cu] + [(-1 - int(j), -1) for j in cl]
        # Interleave back to model order so that a row's two halves sit together.
        order = sorted(range(len(origin)), key=lambda k: (origin[k][0] < 0, abs(origin[k][0])))
        Aall = sp.vstack(blocks, format="csr")[order]
        ball = np.concatenate(rhs)[order]
        return PureForm(Aall, ball, [origin[k] for k in order])

    def mixed_form(self) -> MixedForm:
        """``A_ub x <= b_ub`` (from ``<=``, ``>=`` and ranges), ``A_eq x == b_eq``, bounds."""
        mf = self.matrix()
        eq = mf.row_lower == mf.row_upper
        eq_idx = np.flatnonzero(eq)
        up = np.flatnonzero(~eq & np.isfinite(mf.row_upper))
        lo = np.flatnonzero(~eq & np.isfinite(mf.row_lower))
        A_ub = sp.vstack([mf.A[up], -mf.A[lo]], format="csr")
        b_ub = np.concatenate([mf.row_upper[up], -mf.row_lower[lo]])
        ub_origin = [(int(i), +1) for i in up] + [(int(i), -1) for i in lo]
        return MixedForm(
            A_ub=A_ub,
            b_ub=b_ub,
            A_eq=mf.A[eq_idx],
            b_eq=mf.row_lower[eq_idx],
            bounds=np.column_stack([mf.col_lower, mf.col_upper]),
            ub_origin=ub_origin,
            eq_origin=[int(i) for i in eq_idx],
        )

    # -- evaluation --------------------------------------------------------------

    def objective_value(self, x: Sequence[float] | np.ndarray) -> float:
        """The objective ``xᵀQx + gᵀx + c₀`` at ``x`` (in the model's own sense)."""
        mf = self.matrix()
        x = np.asarray(x, dtype=float)
        val = float(mf.c @ x) + mf.c0
        if mf.Q is not None:
            val += float(x @ (mf.Q @ x))
        return val

    def violations(
        self, x: Sequence[float] | np.ndarray, tol: float = FEAS_TOL, int_tol: float = INT_TOL
    ) -> list[tuple[str, float]]:
        """Every violated row, bound and integrality at ``x``, worst first.

        The rule of :mod:`milp.feasibility`: a row ``lo <= a·x <= hi`` counts as violated
        when its activity ``a·x`` leaves ``[lo, hi]`` by more than ``tol`` (absolute, not
        scaled by the bound: on a row of integer columns with a right-hand side of 10⁶ a
        relative allowance would exceed one integer step); a bound likewise; integrality
        when ``|x_j − round(x_j)| > int_tol``. A value that is not a finite number
        violates its bounds.
        """
        mf = self.matrix()
        x = np.asarray(x, dtype=float)
        if x.shape != (mf.n,):
            raise ModelError(f"point has shape {x.shape}, the model has {mf.n} columns")
        out: list[tuple[str, float]] = []
        nonfinite = ~np.isfinite(x)
        rows = row_excess(mf.A, mf.row_lower, mf.row_upper, np.where(nonfinite, 0.0, x))
        for i in np.flatnonzero(rows > tol):
            provenance = self._rows.provenance(i)
            prov = f" ({provenance})" if provenance else ""
            out.append((f"row {self._rows.label(i)}{prov}", float(rows[i])))
        with np.errstate(invalid="ignore"):
            over, under = x - mf.col_upper, mf.col_lower - x
        for arr, word in ((over, "upper"), (under, "lower")):
            for j in np.flatnonzero((arr > tol) | nonfinite):
                amount = float(arr[j]) if np.isfinite(arr[j]) else np.inf
                out.append((f"{word} bound of {self._col_names[j]}", amount))
        frac = fractionality(x)
        for j in np.flatnonzero((mf.integrality == 1) & (frac > int_tol)):
            out.append((f"integrality of {self._col_names[j]}", float(frac[j])))
        out.sort(key=lambda t: -t[1])
        return out

    def check(
        self, x: Sequence[float] | np.ndarray, tol: float = FEAS_TOL, int_tol: float = INT_TOL
    ) -> None:
        """Raise :class:`SolutionViolationError` naming the worst violation at ``x``, if any
        (the rule of :meth:`violations`)."""
        bad = self.violations(x, tol, int_tol)
        if bad:
            what, amount = bad[0]
            more = f" (and {len(bad) - 1} more)" if len(bad) > 1 else ""
            raise SolutionViolationError(
                f"solution violates {what} by {amount:.3g}{more}", what=what, amount=amount
            )

    # -- audit helpers -------------------------------------------------------------

    def big_m_values(self) -> list[tuple[str, str, float]]:
        """Every big-M constant the rules recorded: ``(row label, provenance, value)``."""
        out = []
        for label, provenance, meta in self._rows.words(own_meta=False):
            for key in ("M", "m", "M_tilde", "m_tilde"):
                if key in meta and meta[key] is not None:
                    out.append((label, provenance, float(meta[key])))
        return out

    def __repr__(self) -> str:
        mf = self.matrix()
        return (
            f"Model({self.name!r}, columns={mf.n}, rows={mf.m}, "
            f"integers={int(mf.integrality.sum())}, nonzeros={mf.A.nnz})"
        )
