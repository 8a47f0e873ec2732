r"""CPLEX LP format output: the model as algebra a person can read.

:func:`write_lp` writes the sections ``Minimize``/``Maximize`` (the objective),
``Subject To`` (one labeled row per line, continued on indented lines when
long), ``Bounds`` (every column, so that a column in no row still exists),
``Generals``, ``Binaries`` and ``End``. Every row is preceded by a ``\``
comment with its provenance, and a comment block before ``Subject To``
describes every column (the model's descriptions and groups), so the file
is its own audit trail.

Conventions (checked against HiGHS 1.16's reader in ``tests/milp/test_lpformat.py``)
--------------------------------------------------------------------------------------
- Names. CPLEX LP names may hold letters, digits and ``! " # $ % & ( ) , . ;
  ? @ _ ' { } ~``; they must not start with a digit or a period, nor look
  like an exponent (``e9``, ``E-2``, ``eels``). A name that breaks a rule is
  rewritten: ``[`` → ``(``, ``]`` → ``)``, any other bad character → ``_``,
  and a leading ``_`` is added where the start is illegal; a clash gets a
  ``~k`` suffix. A rewritten row name is given in its provenance comment
  (``\ name eq20[p1].r3; eq. 20–21: …``), a rewritten column name in the
  column comments (``\   x(1) (name x[1]): …``), so the original can be
  recovered.
  The objective is named ``obj`` (``obj1`` … if a row already is).
- Numbers are written exactly (Python's shortest round-trip ``repr``);
  infinite bounds as ``-inf``/``+inf``.
- A two-sided row ``lo <= a·x <= hi`` (``lo < hi`` finite) has no portable
  single-row form (HiGHS rejects ``lo <= expr <= hi``), so it is written as
  two rows ``<name>.lo: a·x >= lo`` and ``<name>.hi: a·x <= hi``, with a
  comment saying so. A row with neither side finite is written ``>= -inf``.
- Binaries are columns of kind binary with bounds [0, 1]; a binary column
  with other bounds (e.g. fixed to 0) is written under ``Generals`` with
  its bounds, which means the same and does not depend on how a reader
  lets ``Binaries`` interact with ``Bounds``.
- The objective constant is written as a constant term (HiGHS, Gurobi and
  CPLEX ≥ 12.6 read it). A quadratic objective ``xᵀQx`` (the model has no
  ½) is written ``[ … ] / 2`` with doubled coefficients.
- Lines stay below 100 characters where a single term allows (CPLEX limits
  a line to 560), so long rows wrap onto indented continuation lines.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np

from .atomic import write_bytes
from .model import Column, Kind, MatrixForm, Model, Row

__all__ = ["format_lp", "lp_name", "write_lp"]

_WIDTH = 96
_ALLOWED = re.compile(r"[A-Za-z0-9!\"#$%&(),.;?@_'{}~]")
# A name the reader could take for a number's exponent: e or E alone, or followed
# by a digit, a sign or another e (CPLEX warns even against "eels").
_EXPONENT_LIKE = re.compile(r"^[eE]($|[0-9eE+\-])")


def lp_name(name: str) -> str:
    """The CPLEX-LP-legal spelling of a name (before any clash suffix).

    Parameters
    ----------
    name : str
        A column or row name of a :class:`~milp.model.Model`.

    Returns
    -------
    str
        ``name`` itself if legal; otherwise ``[``/``]`` become ``(``/``)``, any
        other illegal character ``_``, and ``_`` is put in front of a name that
        starts with a digit or a period or looks like an exponent.
    """
    out = name.replace("[", "(").replace("]", ")")
    out = "".join(ch if _ALLOWED.fullmatch(ch) else "_" for ch in out)
    if not out or out[0].isdigit() or out[0] == "." or _EXPONENT_LIKE.match(out):
        out = "_" + out
    return out[:255]


def _num(v: float) -> str:
    if math.isinf(v):
        return "+inf" if v > 0 else "-inf"
    s = repr(float(v))
    return s[:-2] if s.endswith(".0") else s


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


class _Names:
    """Unique LP names for one namespace, remembering which were rewritten."""

    def __init__(self, taken: set[str] | None = None):
        self.taken: set[str] = set(taken or ())
        self.renamed: list[tuple[str, str]] = []

    def add(self, name: str) -> str:
        base = lp_name(name)
        out, k = base, 1
        while out in self.taken:
            out, k = f"{base}~{k}", k + 1
        self.taken.add(out)
        if out != name:
            self.renamed.append((out, name))
        return out


def _terms(coefs: list[tuple[float, str]]) -> list[str]:
    """``["2 x1", "- x2", "+ 1.5 x3"]``: a sign on every term but a leading '+'."""
    out = []
    for k, (a, name) in enumerate(coefs):
        sign = "-" if a < 0 else "+"
        mag = abs(a)
        body = name if mag == 1.0 else f"{_num(mag)} {name}"
        if k == 0:
            out.append(f"- {body}" if sign == "-" else body)
        else:
            out.append(f"{sign} {body}")
    return out


def _wrap(head: str, pieces: list[str], tail: str = "") -> list[str]:
    """Lay out ``head piece piece … tail`` over lines of at most about ``_WIDTH`` characters."""
    lines, cur = [], head
    for p in [*pieces, tail] if tail else pieces:
        if len(cur) + 1 + len(p) > _WIDTH and cur.strip():
            lines.append(cur)
            cur = "   " + p
        else:
            cur = f"{cur} {p}" if cur else p
    lines.append(cur)
    return lines


def format_lp(model: Model) -> str:
    """The CPLEX LP text of a model (see the module docstring for the conventions).

    Parameters
    ----------
    model : Model
        The model; descriptions, groups and provenance become ``\\`` comments.

    Returns
    -------
    str
    """
    mf = model.matrix()
    columns = model.columns()
    rows = model.rows()
    cols, labels, obj = _lp_names(columns, rows)
    out: list[str] = [
        f"\\ {model.name}: written by milp.lpformat (CPLEX LP format)",
        f"\\ {mf.n} columns ({int(mf.integrality.sum())} integer), {mf.m} rows, "
        f"{mf.A.nnz} nonzeros",
    ]
    out += _column_comments(columns, cols)
    out.append("Maximize" if mf.maximize else "Minimize")
    out += _wrap(f" {obj}:", _objective_pieces(mf, cols))
    out.append("Subject To")
    for r, label in zip(rows, labels, strict=True):
        out += _row_lines(r, label, cols)
    out.append("Bounds")
    bounds, generals, binaries = _bound_lines(columns, cols)
    out += bounds
    if generals:
        out.append("Generals")
        out += _wrap("", generals)
    if binaries:
        out.append("Binaries")
        out += _wrap("", binaries)
    out.append("End")
    return "\n".join(out) + "\n"


def _lp_names(columns: list[Column], rows: list[Row]) -> tuple[list[str], list[str], str]:
    """The LP names of the columns, of the rows and of the objective."""
    col_names = _Names()
    cols = [col_names.add(c.name) for c in columns]
    row_names = _Names()
    labels = []
    for r in rows:
        if r.sense == "range":  # written as two rows <base>.lo and <base>.hi
            labels.append(_range_base(row_names, r.label))
        else:
            labels.append(row_names.add(r.label))
    obj, k = "obj", 1
    while obj in row_names.taken:
        obj, k = f"obj{k}", k + 1
    return cols, labels, obj


def _range_base(row_names: _Names, label: str) -> str:
    """The base name of a range row, written as the two rows ``<base>.lo`` and ``<base>.hi``:
    none of the three names taken before."""
    base = row_names.add(label)
    k = 1
    while {f"{base}.lo", f"{base}.hi"} & row_names.taken:
        base, k = f"{lp_name(label)}~{k}", k + 1
    row_names.taken.update({base, f"{base}.lo", f"{base}.hi"})
    if base != label and (base, label) not in row_names.renamed:
        row_names.renamed.append((base, label))
    return base


def _column_comments(columns: list[Column], cols: list[str]) -> list[str]:
    """The comment block on the columns with a description, a group or a new name."""
    described = [(name, c) for name, c in zip(cols, columns, strict=True)
                 if c.description or c.group or name != c.name]
    if not described:
        return []
    out = ["\\ Columns (name: description [group]):"]
    for name, c in described:
        group = f" [{_one_line(c.group)}]" if c.group else ""
        original = f" (name {c.name})" if name != c.name else ""
        out.append(f"\\   {name}{original}: {_one_line(c.description)}{group}")
    return out


def _objective_pieces(mf: MatrixForm, cols: list[str]) -> list[str]:
    """The objective's terms: linear, the constant, then ``[ quadratic ] / 2``."""
    obj_terms = [(float(mf.c[j]), cols[j]) for j in np.flatnonzero(mf.c)]
    pieces = _terms(obj_terms)
    if mf.c0 != 0.0:
        pieces.append(f"{'-' if mf.c0 < 0 else '+'} {_num(abs(mf.c0))}")
    if mf.Q is not None:
        Q = mf.Q.tocoo()
        quad = []
        for i, j, v in sorted(zip(Q.row.tolist(), Q.col.tolist(), Q.data.tolist(),
                                  strict=True)):
            if i == j:
                quad.append((2.0 * v, f"{cols[i]} ^ 2"))
            elif i < j:
                quad.append((4.0 * v, f"{cols[i]} * {cols[j]}"))
        if quad:
            pieces += ["+ [" if pieces else "[", *_terms(quad), "] / 2"]
    if not pieces:
        pieces = [f"0 {cols[0]}"] if cols else []
    return pieces


def _row_lines(r: Row, label: str, cols: list[str]) -> list[str]:
    """One row under ``Subject To``, after its comment (a new name, the provenance); a range
    row as two rows."""
    out = []
    original = f"name {r.label}" if label != r.label else ""
    comment = "; ".join(t for t in (original, _one_line(r.provenance)) if t)
    if comment:
        out.append(f"\\ {comment}")
    coefs = [(a, cols[j]) for j, a in sorted(r.coefficients.items())]
    pieces = _terms(coefs) if coefs else [f"0 {cols[0]}"]
    if r.sense == "range":
        out.append(f"\\ {label}: the range {_num(r.lower)} <= ... <= {_num(r.upper)} "
                   "as two rows")
        out += _wrap(f" {label}.lo:", pieces, f">= {_num(r.lower)}")
        out += _wrap(f" {label}.hi:", pieces, f"<= {_num(r.upper)}")
        return out
    return out + _wrap(f" {label}:", pieces, _side(r))


def _side(r: Row) -> str:
    """The right-hand side of a one-sided row; ``>= -inf`` for a free row (it binds nothing,
    but the row and its label are kept)."""
    if r.sense == "==":
        return f"= {_num(r.lower)}"
    if r.sense == "<=":
        return f"<= {_num(r.upper)}"
    if r.sense == ">=":
        return f">= {_num(r.lower)}"
    return ">= -inf"


def _bound_lines(columns: list[Column], cols: list[str]) -> tuple[list[str], list[str],
                                                                  list[str]]:
    """The ``Bounds`` lines of every column but the binaries, and the names to list under
    ``Generals`` and ``Binaries``."""
    out, generals, binaries = [], [], []
    for name, c in zip(cols, columns, strict=True):
        lo, hi = c.lower, c.upper
        if c.kind is Kind.BINARY and lo == 0.0 and hi == 1.0:
            binaries.append(name)
            continue
        if c.kind is not Kind.CONTINUOUS:
            generals.append(name)
        if lo == hi:
            out.append(f" {name} = {_num(lo)}")
        elif lo == -math.inf and hi == math.inf:
            out.append(f" {name} free")
        elif hi == math.inf:
            out.append(f" {name} >= {_num(lo)}")
        else:
            out.append(f" {_num(lo)} <= {name} <= {_num(hi)}")
    return out, generals, binaries


def write_lp(model: Model, path: str | Path) -> None:
    """Write a model as a CPLEX LP file, gzip-compressed if ``path`` ends with ``.gz``
    (in any case: ``.GZ`` too); written whole or not at all (:mod:`milp.atomic`).

    Parameters
    ----------
    model : Model
        The model.
    path : str or Path
        The file to write.
    """
    path = Path(path)
    data = format_lp(model).encode("utf-8")
    write_bytes(path, data)  # atomic; gzip-compressed for .gz in any case
