r"""A rule's rows as a table in the paper's notation, and the one writer that writes them.

Each big-M rule of :mod:`milp.rules` is a short table of rows over a few *slots* (the
product column z, the boolean δ, the affine f(x), …) with coefficients made of the rule's
constants (m, M, ε, …). Rule 1, for example, is written in :mod:`milp.rules.rule1` as

.. code-block:: python

    TABLE = Table("rule 1", "z = δ·f(x), the product of a boolean and an affine function", [
        -M * delta + z <= 0,
        m * delta - z <= 0,
        -m * delta + z <= f - m,
        M * delta - z <= -f + M,
    ])

which is the paper's table, read as Python: the slots and constants below overload ``+``,
``−``, ``·`` and the comparisons, so each line builds a :class:`Row` (nothing is computed
yet). A :class:`Table` then does three things with its rows:

- :meth:`Table.forms` prints them (``"−m·δ + z ≤ f(x) − m"``), for ``explain`` and audits;
- :meth:`Table.block` writes them for k applications of the rule at once: the slots get
  columns (arrays with one entry per application) and the constants get numbers, and
  the rows come out as CSR arrays, every application's rows in table order (the form for
  hundreds of applications: a piecewise-linear approximation's regions);
- :meth:`Table.rows_for` writes them for one application as plain lists, by a small Python
  function the table generates from its rows when it is made (:attr:`Table.source` shows
  it, and a traceback from inside it shows the generated line: the source is registered
  with :mod:`linecache` as ``<table of rule 1>``): cheaper than arrays for a handful of rows.

Every form of a rule (one application, a batch of them, the regions of a piecewise-linear
approximation) goes through one of the two, both read off the same rows, so a rule's rows
are spelled once (the tests check that the two write the same numbers to the last bit).
Where a rule writes its applications (:func:`milp.rules.common.write`), :meth:`Table.rows_of`
picks one of the two by their number (:attr:`Table.SMALL_BATCH`).

Moving terms over. A row is stored as ``lower ≤ Σ aⱼ xⱼ ≤ upper``: the slots of the right
side move to the left with their sign flipped, the constants of both sides go to the bound
(``bound = right − left``), and an affine slot f(x) = Σ aⱼ xⱼ + c contributes its terms to
the left and c·(its coefficient) to its side's constant. The arithmetic is the one the table
spells, term by term in the order written, so the numbers are those of the formula (no
reassociation).
"""

from __future__ import annotations

import linecache
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

_INF = float(np.inf)

# ----------------------------------------------------------------------------
# The notation: expressions of slots and constants
# ----------------------------------------------------------------------------

#: What an affine slot is filled with: anything with ``terms`` (column → coefficient) and
#: ``constant``, such as a :class:`milp.model.LinExpr`.
LinExprLike = Any

#: One application of a table: anything with ``columns`` (slot name → a column index or a list
#: of them), ``affine`` (slot name → a :data:`LinExprLike`) and ``constants`` (constant name →
#: float), such as a :class:`milp.rules.common.Application`.
ApplicationLike = Any


class Expr:
    """A term of a rule's table: a slot, a constant, a number, or an operation on them.

    Expressions are built with ``+``, ``-``, ``*`` and unary ``-``; ``<=``, ``>=`` and
    ``==`` between two of them make a :class:`Row`.
    """

    __hash__ = None  # type: ignore[assignment]  # ``==`` makes a row, not a truth value

    def __add__(self, other: Any) -> Expr:
        return _Op("+", self, _wrap(other))

    def __radd__(self, other: Any) -> Expr:
        return _Op("+", _wrap(other), self)

    def __sub__(self, other: Any) -> Expr:
        return _Op("-", self, _wrap(other))

    def __rsub__(self, other: Any) -> Expr:
        return _Op("-", _wrap(other), self)

    def __mul__(self, other: Any) -> Expr:
        return _Op("*", self, _wrap(other))

    def __rmul__(self, other: Any) -> Expr:
        return _Op("*", _wrap(other), self)

    def __neg__(self) -> Expr:
        return _Neg(self)

    def __le__(self, other: Any) -> Row:  # type: ignore[override]
        return Row(self, "<=", _wrap(other))

    def __ge__(self, other: Any) -> Row:  # type: ignore[override]
        return Row(self, ">=", _wrap(other))

    def __eq__(self, other: Any) -> Row:  # type: ignore[override]
        return Row(self, "==", _wrap(other))

    def text(self) -> str:
        """The expression in the paper's notation (``"(ε − m)·δ"``)."""
        raise NotImplementedError


@dataclass(eq=False)
class _Num(Expr):
    value: float

    def text(self) -> str:
        return f"{self.value:g}".replace("-", "−")


@dataclass(eq=False)
class Constant(Expr):
    """A number of the rule (m, M, ε, n …), given per application when the rows are written.

    ``name`` is the key under which the writer looks the value up; ``symbol`` is how the
    table prints it.
    """

    name: str
    symbol: str

    def text(self) -> str:
        return self.symbol


@dataclass(eq=False)
class Slot(Expr):
    """A place in a row that a column (or columns, or an affine expression) fills.

    Attributes
    ----------
    name : str
        The key under which the writer finds the columns.
    symbol : str
        How the table prints it.
    kind : str
        ``"column"`` (one column, as z or δ), ``"sum"`` (a list of columns with one
        coefficient, as Σδᵢ), ``"each"`` (the row is written once per column of the list,
        as the rows z + m̃·δᵢ ≤ 0 of rule 4) or ``"affine"`` (an affine expression
        Σ aⱼ xⱼ + c, as f(x)).
    """

    name: str
    symbol: str
    kind: str = "column"

    def text(self) -> str:
        return self.symbol

    @property
    def each(self) -> Slot:
        """The same list of columns, one row per column (``δᵢ`` for ``Σδᵢ``)."""
        if self.kind != "sum":
            raise TypeError(f"{self.symbol}: only a sum of columns has an 'each' form")
        return Slot(self.name, _EACH_SYMBOL.get(self.symbol, self.symbol), "each")


_EACH_SYMBOL = {"Σδᵢ": "δᵢ"}


@dataclass(eq=False)
class _Neg(Expr):
    arg: Expr

    def text(self) -> str:
        return "−" + _text(self.arg, tight=True)


@dataclass(eq=False)
class _Op(Expr):
    op: str
    left: Expr
    right: Expr

    def text(self) -> str:
        if self.op == "*":
            return f"{_text(self.left, tight=True)}·{_text(self.right, tight=True)}"
        if self.op == "+" and isinstance(self.right, _Neg):
            return f"{self.left.text()} − {_text(self.right.arg, tight=True)}"
        sign = "+" if self.op == "+" else "−"
        return f"{self.left.text()} {sign} {_text(self.right, tight=self.op == '-')}"


def _wrap(value: Any) -> Expr:
    if isinstance(value, Expr):
        return value
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return _Num(float(value))
    raise TypeError(f"a rule's row takes slots, constants and numbers, not {value!r}")


def _text(e: Expr, tight: bool) -> str:
    """An operand's text, in parentheses where a sum would otherwise bind wrongly."""
    if tight and isinstance(e, _Op) and e.op in "+-":
        return f"({e.text()})"
    return e.text()


@dataclass(eq=False)
class Row:
    """One row of a rule's table: ``left <sense> right`` as written."""

    left: Expr
    sense: str
    right: Expr

    def text(self) -> str:
        """The row in the paper's notation (``"−m·δ + z ≤ f(x) − m"``)."""
        sign = {"<=": "≤", ">=": "≥", "==": "="}[self.sense]
        out = f"{self.left.text()} {sign} {self.right.text()}"
        each = [s for s, _ in _linear(self.left) + _linear(self.right) if s.kind == "each"]
        return out + (f" (one per {each[0].symbol})" if each else "")


# ----------------------------------------------------------------------------
# Reading a row: its slots with their coefficients, and its constants
# ----------------------------------------------------------------------------

def _is_number(e: Expr, value: float) -> bool:
    return isinstance(e, _Num) and e.value == value


def _neg(e: Expr) -> Expr:
    if isinstance(e, _Num):
        return _Num(-e.value)
    if isinstance(e, _Neg):
        return e.arg
    return _Neg(e)


def _mul(a: Expr, b: Expr) -> Expr:
    # ×1 and ×(−1) are exact in floating point, so they are left out.
    for one, other in ((a, b), (b, a)):
        if _is_number(one, 1.0):
            return other
        if _is_number(one, -1.0):
            return _neg(other)
    return _Op("*", a, b)


def _add(a: Expr | None, b: Expr | None) -> Expr | None:
    if a is None:
        return b
    if b is None:
        return a
    return _Op("+", a, b)


def _linear(e: Expr) -> list[tuple[Slot, Expr]]:
    """The slots of ``e`` with their coefficients, in the order they are written."""
    return _split(e)[0]


def _split(e: Expr) -> tuple[list[tuple[Slot, Expr]], Expr | None]:
    if isinstance(e, Slot):
        return [(e, _Num(1.0))], None
    if isinstance(e, (Constant, _Num)):
        return [], e
    if isinstance(e, _Neg):
        terms, const = _split(e.arg)
        return [(s, _neg(c)) for s, c in terms], None if const is None else _neg(const)
    assert isinstance(e, _Op)
    left, left_c = _split(e.left)
    right, right_c = _split(e.right)
    if e.op == "+":
        return _merge(left, right), _add(left_c, right_c)
    if e.op == "-":
        return (_merge(left, [(s, _neg(c)) for s, c in right]),
                _add(left_c, None if right_c is None else _neg(right_c)))
    # a product: one side must be a constant expression
    if left and right:
        raise TypeError(f"{e.text()}: a row must be linear in its slots")
    factor, (terms, const) = (e.left, (right, right_c)) if not left else (e.right, (left, left_c))
    return ([(s, _mul(factor, c)) for s, c in terms],
            None if const is None else _mul(factor, const))


def _merge(a: list[tuple[Slot, Expr]], b: list[tuple[Slot, Expr]]) -> list[tuple[Slot, Expr]]:
    names = {s.name for s, _ in a}
    for s, _ in b:
        if s.name in names:
            raise TypeError(f"slot {s.symbol} appears twice in one side of a row")
    return a + b


def _evaluator(e: Expr) -> Callable[[dict[str, Any]], Any]:
    """A function of the constants' values (floats or arrays) that computes ``e`` as written."""
    if isinstance(e, _Num):
        v = e.value
        return lambda k: v
    if isinstance(e, Constant):
        name = e.name
        return lambda k: k[name]
    if isinstance(e, _Neg):
        f = _evaluator(e.arg)
        return lambda k: -f(k)
    if isinstance(e, _Op):
        f, g = _evaluator(e.left), _evaluator(e.right)
        if e.op == "+":
            return lambda k: f(k) + g(k)
        if e.op == "-":
            return lambda k: f(k) - g(k)
        return lambda k: f(k) * g(k)
    raise TypeError(f"{e.text()}: a coefficient is made of constants and numbers only")


# A coefficient ready to use: a number, the name of a constant, or a function of the
# constants (for an expression such as ε − m).
_Ready = float | str | Callable[[dict[str, Any]], Any]


def _ready(e: Expr) -> _Ready:
    if isinstance(e, _Num):
        return float(e.value)
    if isinstance(e, Constant):
        return e.name
    return _evaluator(e)


def _value(coefficient: _Ready, constants: dict[str, Any]) -> Any:
    """A ready coefficient's value (a float, or an array over the applications)."""
    kind = type(coefficient)
    if kind is float:
        return coefficient
    if kind is str:
        return constants[coefficient]  # type: ignore[index]
    return coefficient(constants)  # type: ignore[operator]


@dataclass
class _Compiled:
    """A row ready to be written: each slot's (kind, name, coefficient) as it stands on the
    left side, and each side's constants (the bound is right − left): the side's own
    constant, then each affine slot's constant times its coefficient, in the order written
    (an entry (None, c) is a constant, (name, c) an affine slot's). The coefficients are
    expressions (``*_expr``) and ready to evaluate."""

    row: Row
    terms_expr: list[tuple[str, str, Expr]]
    left_expr: list[tuple[str | None, Expr]]
    right_expr: list[tuple[str | None, Expr]]
    each: str | None
    terms: list[tuple[str, str, _Ready]] = field(init=False)
    left: list[tuple[str | None, _Ready]] = field(init=False)
    right: list[tuple[str | None, _Ready]] = field(init=False)

    def __post_init__(self) -> None:
        self.terms = [(kind, name, _ready(c)) for kind, name, c in self.terms_expr]
        self.left = [(name, _ready(c)) for name, c in self.left_expr]
        self.right = [(name, _ready(c)) for name, c in self.right_expr]

    @staticmethod
    def of(row: Row) -> _Compiled:
        left, left_c = _split(row.left)
        right, right_c = _split(row.right)
        terms = [(s, c) for s, c in left] + [(s, _neg(c)) for s, c in right]
        names = [s.name for s, _ in terms]
        if len(set(names)) != len(names):
            raise TypeError(f"{row.text()}: a slot stands on both sides")
        each = [s.name for s, _ in terms if s.kind == "each"]
        if len(each) > 1:
            raise TypeError(f"{row.text()}: at most one 'each' slot per row")

        def side(slots: list[tuple[Slot, Expr]], const: Expr | None
                 ) -> list[tuple[str | None, Expr]]:
            out: list[tuple[str | None, Expr]] = [] if const is None else [(None, const)]
            return out + [(s.name, c) for s, c in slots if s.kind == "affine"]

        return _Compiled(row, [(s.kind, s.name, c) for s, c in terms], side(left, left_c),
                         side(right, right_c), each[0] if each else None)

    def bound(self, constants: dict[str, Any], affine_constant: Callable[[str], Any]) -> Any:
        """right − left, the constants moved over (no 0 added where a side has none)."""
        sides = []
        for parts in (self.left, self.right):
            total = None
            for name, coefficient in parts:
                value = _value(coefficient, constants)
                if name is not None:
                    value = value * affine_constant(name)
                total = value if total is None else total + value
            sides.append(total)
        left, right = sides
        if left is None:
            return 0.0 if right is None else right
        return -left if right is None else right - left

    def sides(self, constants: dict[str, Any], affine_constant: Callable[[str], Any]
              ) -> tuple[Any, Any]:
        """(lower, upper) of the row."""
        bound = self.bound(constants, affine_constant)
        sense = self.row.sense
        if sense == "<=":
            return -_INF, bound
        if sense == ">=":
            return bound, _INF
        return bound, bound


def _python(e: Expr) -> str:
    """A coefficient as Python source over the constants ``k_<name>``, operation by
    operation as written (so it computes what the closures of :func:`_evaluator` compute)."""
    if isinstance(e, _Num):
        return repr(float(e.value))
    if isinstance(e, Constant):
        return f"k_{e.name}"
    if isinstance(e, _Neg):
        return f"(-{_python(e.arg)})"
    assert isinstance(e, _Op)
    return f"({_python(e.left)} {e.op} {_python(e.right)})"


def _constant_names(e: Expr) -> set[str]:
    if isinstance(e, Constant):
        return {e.name}
    if isinstance(e, _Neg):
        return _constant_names(e.arg)
    if isinstance(e, _Op):
        return _constant_names(e.left) | _constant_names(e.right)
    return set()


def _source(compiled_rows: list[_Compiled], rule: str) -> str:
    """The Python function that writes one application's rows as lists (see
    :meth:`Table.rows_for`), generated from the table: its reads of the slots and constants,
    then each row's lines in table order."""
    lines = _preamble_source(compiled_rows, rule)
    for number, c in enumerate(compiled_rows, start=1):
        lines += _row_source(number, c)
    lines.append("    return rows")
    return "\n".join(lines) + "\n"


def _preamble_source(compiled_rows: list[_Compiled], rule: str) -> list[str]:
    """The function's head: each slot's columns (an affine slot's as two lists) and each
    constant read into a local once, in name order, and the empty list of rows."""
    slots = {name: kind for c in compiled_rows for kind, name, _ in c.terms_expr}
    exprs = [e for c in compiled_rows for e in [x for *_, x in c.terms_expr]
             + [x for _, x in c.left_expr + c.right_expr]]
    constants = sorted({name for e in exprs for name in _constant_names(e)})
    lines = ["def rows_for(columns, affine, constants):",
             f'    """The rows of one application of {rule}, generated from its table."""']
    for name, kind in sorted(slots.items()):
        if kind == "affine":
            lines.append(f"    f_{name} = affine[{name!r}]")
            lines.append(f"    cols_{name}, vals_{name} = list(f_{name}.terms), "
                         f"list(f_{name}.terms.values())")
        else:
            lines.append(f"    col_{name} = columns[{name!r}]")
    lines += [f"    k_{name} = constants[{name!r}]" for name in constants]
    lines.append("    rows = []")
    return lines


def _row_source(number: int, c: _Compiled) -> list[str]:
    """One row's lines: the row as printed, its bound, each term's coefficient ``a<t>``, and
    the statement that appends the row (once per column of its ``each`` list, if it has one)."""
    lower, upper = {"<=": ("-inf", "bound"), ">=": ("bound", "inf"),
                    "==": ("bound", "bound")}[c.row.sense]
    lines = [f"    # row {number}: {c.row.text()}", f"    bound = {_bound_source(c)}"]
    cols, vals = [], []
    for t, (kind, name, e) in enumerate(c.terms_expr):
        lines.append(f"    a{t} = {_python(e)}")
        col, val = _TERM_SOURCE[kind]
        cols.append(col.format(name=name, t=t))
        vals.append(val.format(name=name, t=t))
    row = f"([{', '.join(cols)}], [{', '.join(vals)}], {lower}, {upper})"
    if c.each is None:
        lines.append(f"    rows.append({row})")
    else:
        lines.append(f"    rows += [{row} for each in col_{c.each}]")
    return lines


#: Slot kind → how a term of that kind enters the row's columns and values, for slot
#: ``{name}`` with coefficient ``a{t}``: one column; the column of the ``each`` loop; every
#: column of a list with the one coefficient; every term of an affine slot, times its value.
_TERM_SOURCE = {
    "column": ("col_{name}", "a{t}"),
    "each": ("each", "a{t}"),
    "sum": ("*col_{name}", "*([a{t}] * len(col_{name}))"),
    "affine": ("*cols_{name}", "*[a{t} * v for v in vals_{name}]"),
}


def _bound_source(c: _Compiled) -> str:
    """The row's bound as source: right − left, each side the sum of its constants in the
    order written (no 0 added where a side has none, as :meth:`_Compiled.bound`)."""
    left, right = _side_source(c.left_expr), _side_source(c.right_expr)
    if left is None:
        return "0.0" if right is None else right
    return f"(-{left})" if right is None else f"({right} - {left})"


def _side_source(parts: list[tuple[str | None, Expr]]) -> str | None:
    """One side's constants as source, summed left to right (an affine slot's constant times
    its coefficient); None for a side without any."""
    total = None
    for name, e in parts:
        term = _python(e) if name is None else f"({_python(e)} * f_{name}.constant)"
        total = term if total is None else f"({total} + {term})"
    return total


def _registered(source: str, name: str) -> str:
    """Enter ``source`` in :mod:`linecache` under ``name`` and return the name: ``name``
    itself, or ``name`` with ``#2``, ``#3`` … when another table's source holds it (three
    tables are called "rule 4"). A traceback, pdb and :func:`inspect.getsource` read the
    generated lines from there. (The entry has no modification time, so
    :func:`linecache.checkcache` keeps it.)"""
    filename, number = name, 1
    while True:
        entry = (len(source), None, source.splitlines(keepends=True), filename)
        if linecache.cache.setdefault(filename, entry) == entry:
            return filename
        number += 1
        filename = f"{name[:-1]} #{number}>"


def _writer(source: str, name: str) -> Callable[..., list[tuple[list[int], list[float], float,
                                                             float]]]:
    """The function ``rows_for`` that ``source`` defines, compiled under a file name of its own
    (:func:`_registered`), so that an error inside it shows the generated line."""
    filename = _registered(source, name)
    namespace: dict[str, Any] = {"inf": _INF}
    exec(compile(source, filename, "exec"), namespace)
    return namespace["rows_for"]


# ----------------------------------------------------------------------------
# The applications of a rule, as arrays, and the rows they make
# ----------------------------------------------------------------------------


@dataclass
class Items:
    """k applications of one rule, one entry per application in each array.

    Attributes
    ----------
    columns : dict
        Slot name → integer array: shape (k,) for a ``"column"`` slot, (k, n) for a
        ``"sum"`` or ``"each"`` slot (the same n for every application).
    affine : dict
        Slot name → ``(cols, vals, const)``: arrays of shape (k, t), (k, t) and (k,) for
        f(x) = Σ vals·x[cols] + const (the same t for every application; a zero in vals
        is a term left out).
    constants : dict
        Constant name → float array of shape (k,) (or one float for all).
    """

    k: int
    columns: dict[str, np.ndarray] = field(default_factory=dict)
    affine: dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]] = field(default_factory=dict)
    constants: dict[str, Any] = field(default_factory=dict)


@dataclass
class Block:
    """Rows in CSR form (``indptr`` from 0), with the number of rows of each application."""

    indptr: np.ndarray
    indices: np.ndarray
    data: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    counts: list[int]

    def csr(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The five arrays :meth:`milp.model.Model.add_rule_rows` takes."""
        return self.indptr, self.indices, self.data, self.lower, self.upper


def _shape(app: ApplicationLike) -> tuple[Any, ...]:
    """What must agree for applications to share one batch: each list's and each f's length."""
    return (tuple(len(c) if isinstance(c, list) else -1 for c in app.columns.values()),
            tuple(len(e.terms) for e in app.affine.values()))


def _runs(applications: Sequence[ApplicationLike]) -> list[Sequence[ApplicationLike]]:
    """The applications cut into runs of one shape, in order."""
    runs, start = [], 0
    for i in range(1, len(applications) + 1):
        if i == len(applications) or _shape(applications[i]) != _shape(applications[start]):
            runs.append(applications[start:i])
            start = i
    return runs


def _items(run: Sequence[ApplicationLike]) -> Items:
    """Applications of one shape as the arrays a table writes from."""
    k, first = len(run), run[0]
    items = Items(k)
    for name, cols in first.columns.items():
        shape = (k, len(cols)) if isinstance(cols, list) else (k,)
        items.columns[name] = np.array([a.columns[name] for a in run],
                                       dtype=np.int64).reshape(shape)
    for name, e in first.affine.items():
        t = len(e.terms)
        exprs = [a.affine[name] for a in run]
        items.affine[name] = (
            np.array([list(x.terms) for x in exprs], dtype=np.int64).reshape(k, t),
            np.array([list(x.terms.values()) for x in exprs], dtype=float).reshape(k, t),
            np.array([x.constant for x in exprs], dtype=float))
    for name in first.constants:
        items.constants[name] = np.array([a.constants[name] for a in run], dtype=float)
    return items


@dataclass
class Table:
    """A rule: its name, what it states, and its rows as written in the paper's notation.

    Attributes
    ----------
    rule : str
        The name every row records as ``meta["rule"]`` (``"rule 1"``).
    meaning : str
        The statement the rows encode (``"z = δ·f(x), …"``).
    rows : list of Row
        The rows, in the order they are written (a row with an ``each`` slot stands for
        one row per column of its list).
    SMALL_BATCH : int
        The choice of writer (:meth:`rows_of`): up to this many applications are written
        one by one from plain numbers (:meth:`rows_for`), more as arrays (:meth:`block`).
    """

    rule: str
    meaning: str
    rows: Sequence[Row]
    SMALL_BATCH: ClassVar[int] = 16
    """Up to this many applications are written from plain numbers (:meth:`rows_for`), more as
    arrays (:meth:`block`): the same rows either way, whichever is cheaper to make. (Two
    writers, not one: arrays cost a setup per batch that a handful of applications does not
    repay, the generated function a cost per application that arrays share over a large
    batch; ``benchmarks/table_writers.py`` builds the models under each choice.)"""
    _compiled: list[_Compiled] = field(init=False, repr=False)
    _source: str = field(init=False, repr=False)
    _rows_for: Callable[..., list[tuple[list[int], list[float], float, float]]] = field(
        init=False, repr=False)

    def __post_init__(self) -> None:
        self.rows = list(self.rows)
        self._compiled = [_Compiled.of(r) for r in self.rows]
        self._source = _source(self._compiled, self.rule)
        self._rows_for = _writer(self._source, f"<table of {self.rule}>")

    def forms(self) -> list[str]:
        """Each row in the paper's notation, as the table writes it."""
        return [r.text() for r in self.rows]

    @property
    def source(self) -> str:
        """The Python function :meth:`rows_for` runs, generated from the table's rows (each
        row's lines under a comment with the row as :meth:`forms` prints it). It is entered in
        :mod:`linecache` as the file ``<table of RULE>``, so that a traceback or pdb inside it
        shows its lines."""
        return self._source

    def rows_for(self, columns: Mapping[str, Any], affine: Mapping[str, LinExprLike],
                 constants: dict[str, Any]) -> list[tuple[list[int], list[float], float, float]]:
        """The rows of one application as lists ``(cols, vals, lower, upper)``: the same rows
        as :meth:`block` writes for it, made by plain Python (cheaper for a few rows).

        ``columns`` maps a slot name to a column index or a list of them, ``affine`` a slot
        name to an expression with ``terms`` (column → coefficient) and ``constant``, and
        ``constants`` a constant's name to a float. The function is generated from the table
        when the table is made (:attr:`source`).
        """
        return self._rows_for(columns, affine, constants)

    def rows_of(self, applications: Sequence[ApplicationLike], then: Sequence[Table] = ()
                ) -> tuple[tuple[Any, ...], list[int]]:
        """The rows of the applications, in order, in the form
        :meth:`milp.model.Model.add_rule_rows` takes, and each application's row count.

        The one place where the writer is chosen: more than :attr:`SMALL_BATCH` applications
        are written as arrays (:meth:`block`, each run of one shape as one batch), fewer one
        by one as lists (:meth:`rows_for`). With ``then``, each application's rows are this
        table's followed by those of each table of ``then`` in turn (as rule 4 writes its
        tightening rows), written as lists.
        """
        if len(applications) > self.SMALL_BATCH and not then:
            block = concatenate([self.block(_items(run)) for run in _runs(applications)])
            return block.csr(), block.counts
        tables = [self, *then]
        per_app = [[row for t in tables for row in t.rows_for(a.columns, a.affine, a.constants)]
                   for a in applications]
        flat = [row for rows in per_app for row in rows]
        return (([r[0] for r in flat], [r[1] for r in flat], [r[2] for r in flat],
                 [r[3] for r in flat]), [len(rows) for rows in per_app])

    def block(self, items: Items) -> Block:
        """The rows of k applications with the same shape, application by application.

        Zero coefficients are kept (the model leaves them out of the rows it stores).
        """
        return side_by_side([(self, items)])

    def _matrix(self, items: Items) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                                              list[int]]:
        """Every application's rows as one column of a matrix: (indices, data) of shape (E, k)
        for the E entries, (lower, upper) of shape (R, k) for the R rows, and each row's
        length. (Entry-major, so that each entry is one contiguous write.)"""
        k = items.k
        entries: list[tuple[Any, Any]] = []  # (column, coefficient) of each entry, all k at once
        lengths: list[int] = []
        bounds: list[tuple[Any, Any]] = []
        for compiled in self._compiled:
            sides = compiled.sides(items.constants, lambda name: items.affine[name][2])
            each = compiled.each
            for i in range(items.columns[each].shape[1] if each else 1):
                row = self._entries(compiled, items, i)
                entries += row
                lengths.append(len(row))
                bounds.append(sides)
        indices = np.empty((len(entries), k), dtype=np.int64)
        data = np.empty((len(entries), k))
        for e, (col, coefficient) in enumerate(entries):
            indices[e] = col
            data[e] = coefficient
        lower, upper = np.empty((len(bounds), k)), np.empty((len(bounds), k))
        for r, (lo, hi) in enumerate(bounds):
            lower[r] = lo
            upper[r] = hi
        return indices, data, lower, upper, lengths

    @staticmethod
    def _entries(compiled: _Compiled, items: Items, i: int) -> list[tuple[Any, Any]]:
        """The (column, coefficient) pairs of one row (column i of its ``each`` list), each an
        array over the k applications or one number for all."""
        out: list[tuple[Any, Any]] = []
        for kind, name, coefficient in compiled.terms:
            a = _value(coefficient, items.constants)
            if kind == "affine":
                fc, fv, _ = items.affine[name]
                out += [(fc[:, t], a * fv[:, t]) for t in range(fc.shape[1])]
            elif kind == "column":
                out.append((items.columns[name], a))
            elif kind == "each":
                out.append((items.columns[name][:, i], a))
            else:
                cols = items.columns[name]
                out += [(cols[:, t], a) for t in range(cols.shape[1])]
        return out


def concatenate(blocks: Sequence[Block]) -> Block:
    """Blocks one after the other (the applications in order)."""
    if len(blocks) == 1:
        return blocks[0]
    shifts = np.cumsum([0] + [int(b.indptr[-1]) for b in blocks[:-1]])
    indptr = np.concatenate([[0]] + [b.indptr[1:] + s for b, s in zip(blocks, shifts,
                                                                        strict=True)])
    return Block(indptr.astype(np.int64), np.concatenate([b.indices for b in blocks]),
                 np.concatenate([b.data for b in blocks]),
                 np.concatenate([b.lower for b in blocks]),
                 np.concatenate([b.upper for b in blocks]),
                 [n for b in blocks for n in b.counts])


def side_by_side(parts: Sequence[tuple[Table, Items]]) -> Block:
    """The rows of k applications of several tables, application by application: for each
    application, its rows of the first table, then of the second, … (as a piecewise-linear
    approximation writes each region's two exclusions). Each (table, items) pair holds the
    same k applications; each table's rows of an application count as one application."""
    k = parts[0][1].k
    if any(items.k != k for _, items in parts):
        raise ValueError("side_by_side: every part needs the same number of applications")
    matrices = [table._matrix(items) for table, items in parts]
    # application-major: application j's entries (rows) are column j of each matrix, in turn
    indices, data, lower, upper = (
        (np.vstack([mx[j] for mx in matrices]) if len(matrices) > 1 else matrices[0][j]).T
        for j in range(4))
    lengths = [n for mx in matrices for n in mx[4]]
    indptr = np.zeros(k * len(lengths) + 1, dtype=np.int64)
    np.cumsum(np.tile(np.array(lengths, dtype=np.int64), k), out=indptr[1:])
    return Block(indptr, indices.ravel(), data.ravel(), lower.ravel(), upper.ravel(),
                 [len(mx[4]) for mx in matrices] * k)
