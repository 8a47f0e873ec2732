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
yet). A :class:`Table` then does two things with its rows:

- :meth:`Table.forms` prints them (``"−m·δ + z ≤ f(x) − m"``), for ``explain`` and audits;
- :meth:`Table.block` writes them for k applications of the rule at once: the slots get
  columns (arrays with one entry per application) and the constants get numbers, and
  the rows come out as CSR arrays, every application's rows in table order.

Every form of a rule (one application, a batch of them, the regions of a piecewise-linear
approximation) goes through :meth:`Table.block`, so a rule's rows are spelled once.

Moving terms over. A row is stored as ``lower ≤ Σ aⱼ xⱼ ≤ upper``: the slots of the right
side move to the left with their sign flipped, the constants of both sides go to the bound
(``bound = right − left``), and an affine slot f(x) = Σ aⱼ xⱼ + c contributes its terms to
the left and c·(its coefficient) to its side's constant. The arithmetic is the one the table
spells, term by term in the order written, so the numbers are those of the formula (no
reassociation).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

_INF = np.inf

# ----------------------------------------------------------------------------
# The notation: expressions of slots and constants
# ----------------------------------------------------------------------------

Operand = "Expr | float | int"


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

# A coefficient: an expression of constants and numbers only (or None: absent).
Coefficient = Expr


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


def _constant(e: Expr) -> Expr | None:
    """The part of ``e`` without a slot (None if there is none)."""
    return _split(e)[1]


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


@dataclass
class _Compiled:
    """A row ready to be written: every slot's coefficient as it stands on the left side,
    and the constants of each side (the bound is right − left)."""

    row: Row
    terms: list[tuple[Slot, Callable[[dict[str, Any]], Any]]]
    left: list[tuple[Slot | None, Callable[[dict[str, Any]], Any]]]
    right: list[tuple[Slot | None, Callable[[dict[str, Any]], Any]]]
    each: Slot | None

    @staticmethod
    def of(row: Row) -> _Compiled:
        left, left_c = _split(row.left)
        right, right_c = _split(row.right)
        terms = [(s, c) for s, c in left] + [(s, _neg(c)) for s, c in right]
        names = [s.name for s, _ in terms]
        if len(set(names)) != len(names):
            raise TypeError(f"{row.text()}: a slot stands on both sides")
        each = [s for s, _ in terms if s.kind == "each"]
        if len(each) > 1:
            raise TypeError(f"{row.text()}: at most one 'each' slot per row")

        def side(slots: list[tuple[Slot, Expr]], const: Expr | None
                 ) -> list[tuple[Slot | None, Callable[[dict[str, Any]], Any]]]:
            # the constant first, then each affine slot's constant times its coefficient
            out: list[tuple[Slot | None, Callable[[dict[str, Any]], Any]]] = []
            if const is not None:
                out.append((None, _evaluator(const)))
            out += [(s, _evaluator(c)) for s, c in slots if s.kind == "affine"]
            return out

        return _Compiled(row, [(s, _evaluator(c)) for s, c in terms], side(left, left_c),
                         side(right, right_c), each[0] if each else None)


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
    """

    rule: str
    meaning: str
    rows: Sequence[Row]
    _compiled: list[_Compiled] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self.rows = list(self.rows)
        self._compiled = [_Compiled.of(r) for r in self.rows]

    def forms(self) -> list[str]:
        """Each row in the paper's notation, as the table writes it."""
        return [r.text() for r in self.rows]

    def count(self, n_each: int = 1) -> int:
        """The number of rows one application writes when its ``each`` list has n_each columns."""
        return sum(n_each if c.each is not None else 1 for c in self._compiled)

    def block(self, items: Items) -> Block:
        """The rows of k applications with the same shape, application by application.

        Zero coefficients are kept (the model leaves them out of the rows it stores).
        """
        k = items.k
        cols: list[np.ndarray] = []
        vals: list[np.ndarray] = []
        bounds: list[tuple[np.ndarray | None, np.ndarray | None]] = []
        for compiled in self._compiled:
            n_each = items.columns[compiled.each.name].shape[1] if compiled.each else 1
            for i in range(n_each):
                c, v, lower, upper = self._row(compiled, items, i)
                cols.append(c)
                vals.append(v)
                bounds.append((lower, upper))
        per_row = np.array([c.shape[1] for c in cols], dtype=np.int64)
        lengths = np.tile(per_row, k)
        indptr = np.zeros(len(lengths) + 1, dtype=np.int64)
        np.cumsum(lengths, out=indptr[1:])
        indices = np.concatenate(cols, axis=1).ravel() if cols else np.zeros(0, np.int64)
        data = np.concatenate(vals, axis=1).ravel() if vals else np.zeros(0)
        lower = np.stack([np.broadcast_to(lo, (k,)) for lo, _ in bounds], axis=1).ravel()
        upper = np.stack([np.broadcast_to(hi, (k,)) for _, hi in bounds], axis=1).ravel()
        return Block(indptr, indices.astype(np.int64, copy=False), data.astype(float, copy=False),
                     lower.astype(float), upper.astype(float), [len(cols)] * k)

    def _row(self, compiled: _Compiled, items: Items, i: int
             ) -> tuple[np.ndarray, np.ndarray, Any, Any]:
        k, consts = items.k, items.constants
        cols: list[np.ndarray] = []
        vals: list[np.ndarray] = []
        for slot, coefficient in compiled.terms:
            a = np.asarray(coefficient(consts), dtype=float)
            if slot.kind == "affine":
                fc, fv, _ = items.affine[slot.name]
                cols.append(fc)
                vals.append(a[:, None] * fv if a.ndim else a * fv)
                continue
            c = items.columns[slot.name]
            if slot.kind == "column":
                c = c[:, None]
            elif slot.kind == "each":
                c = c[:, i:i + 1]
            cols.append(c)
            vals.append(np.broadcast_to(a[:, None] if a.ndim else a, c.shape))
        if not cols:
            cols, vals = [np.zeros((k, 0), np.int64)], [np.zeros((k, 0))]
        bound = _bound(compiled, items)
        lower, upper = {"<=": (-_INF, bound), ">=": (bound, _INF),
                        "==": (bound, bound)}[compiled.row.sense]
        return np.concatenate(cols, axis=1), np.concatenate(vals, axis=1), lower, upper


def _side(parts: list[tuple[Slot | None, Callable[[dict[str, Any]], Any]]], items: Items
          ) -> Any:
    """A side's constant: its own, then c·coefficient of each affine slot, added in order."""
    total = None
    for slot, coefficient in parts:
        value = coefficient(items.constants)
        if slot is not None:
            value = value * items.affine[slot.name][2]
        total = value if total is None else total + value
    return total


def _bound(compiled: _Compiled, items: Items) -> Any:
    """right − left, the constants moved over (as written: no 0 added where a side has none)."""
    left, right = _side(compiled.left, items), _side(compiled.right, items)
    if left is None:
        return 0.0 if right is None else right
    return -left if right is None else right - left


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


def interleave(blocks: Sequence[Block]) -> Block:
    """Blocks of k applications each, taken application by application: the first of each
    block, then the second of each, … (as a piecewise-linear approximation writes each
    region's two exclusions). Within a block every application has the same row count."""
    k = len(blocks[0].counts)
    per = [b.counts[0] if b.counts else 0 for b in blocks]
    if any(len(b.counts) != k or set(b.counts) - {n} for b, n in zip(blocks, per, strict=True)):
        raise ValueError("interleave: blocks of equal length, each with one row count")
    # The global row index of row r of application j of block q, ordered (j, q, r).
    base = np.cumsum([0] + [len(b.lower) for b in blocks[:-1]])
    pick = np.hstack([b0 + np.arange(k * n).reshape(k, n)
                      for b0, n in zip(base, per, strict=True)]).ravel()
    lengths = np.concatenate([np.diff(b.indptr) for b in blocks])[pick]
    starts = np.concatenate([b.indptr[:-1] + s for b, s in zip(
        blocks, np.cumsum([0] + [int(b.indptr[-1]) for b in blocks[:-1]]), strict=True)])[pick]
    indptr = np.zeros(len(pick) + 1, dtype=np.int64)
    np.cumsum(lengths, out=indptr[1:])
    # element e of output row r comes from starts[r] + (e − indptr[r])
    take = np.repeat(starts - indptr[:-1], lengths) + np.arange(int(indptr[-1]))
    return Block(indptr, np.concatenate([b.indices for b in blocks])[take],
                 np.concatenate([b.data for b in blocks])[take],
                 np.concatenate([b.lower for b in blocks])[pick],
                 np.concatenate([b.upper for b in blocks])[pick],
                 [n for _ in range(k) for n in per])
