"""MPS input and output: fixed and free format, ``.mps.gz``, quadratic objectives.

Reading follows the conventions of HiGHS 1.16 wherever the MPS "standard"
leaves room (checked against ``highspy`` on small files and on every MIPLIB 3
instance, see ``tests/milp/test_mps.py``); where this reader differs from
HiGHS it says so below.

Sections
--------
``NAME``
    The model name (the rest of the line). Optional.
``OBJSENSE``
    ``MAX``/``MAXIMIZE``/``MAXIMISE`` or ``MIN``/``MINIMIZE``/``MINIMISE``, either
    on the next (indented) line or on the header line itself
    (``OBJSENSE MAX``). Note: HiGHS 1.16 reads the one-line form only with
    ``MAX``/``MIN`` and silently minimises ``OBJSENSE MAXIMIZE``; this reader
    accepts every spelling in both forms, and the writer uses the two-line
    form, which every reader understands.
``OBJNAME``
    Which ``N`` row is the objective (one-line or two-line form). Optional. A name that
    is no ``N`` row of ``ROWS`` is an error (HiGHS would minimise 0: the objective lost).
``ROWS``
    Types ``N``, ``L`` (``≤``), ``G`` (``≥``), ``E`` (``=``). The first ``N``
    row (or the one named by ``OBJNAME``) is the objective. **Other ``N`` rows
    are kept** as free rows (``-inf <= a·x <= inf``) so that no data is lost;
    HiGHS drops them. An RHS or RANGES entry on a free row is ignored with
    an :class:`MpsWarning`.
``COLUMNS``
    ``column row value [row value]``; ``MARKER 'MARKER' 'INTORG'`` /
    ``'INTEND'`` delimit integer columns (an ``INTORG`` without its ``INTEND`` is an
    error: where the integers end is unknown). A column's entries must be
    contiguous; an explicit zero is accepted and dropped (the model stores no
    zeros).
``RHS``
    An entry on the objective row is **minus the objective constant**: the
    objective row reads ``g·x - rhs``, so ``c₀ = -rhs`` (as HiGHS, CPLEX and
    Gurobi do). Only the first RHS set is used; entries of any other set are
    ignored with a warning (likewise for RANGES and BOUNDS).
``RANGES``
    With ``R`` the range value and ``rhs`` the row's right-hand side:
    ``L`` rows become ``[rhs - |R|, rhs]``, ``G`` rows ``[rhs, rhs + |R|]``,
    ``E`` rows ``[rhs, rhs + R]`` for ``R > 0`` and ``[rhs + R, rhs]`` for
    ``R < 0`` (``R = 0`` keeps the equality).
``BOUNDS``
    ``UP LO FX FR MI PL BV LI UI``. ``MI`` sets only the lower bound to
    ``-inf``; ``BV`` makes a binary column; ``LI``/``UI`` make the column
    integer. Values with ``|v| >= 1e20`` (in bounds, RHS and RANGES) mean
    infinity, as in HiGHS. ``SC`` (semi-continuous) is rejected. An infinity pointing
    the wrong way is an error naming its line: ``UP``/``UI`` of ``-inf``, ``LO``/``LI`` of
    ``+inf``, an ``RHS`` of ``+inf`` on a ``G`` row or ``-inf`` on an ``L`` row (or any
    infinite ``RHS`` on an ``E`` row): no value meets them.
``QUADOBJ`` / ``QMATRIX`` / ``QSECTION <objective row>``
    The MPS quadratic objective is ``½ xᵀPx + gᵀx``. ``QUADOBJ`` lists one
    triangle of the symmetric P (either triangle may be used; an entry and
    its mirror may not both appear); ``QMATRIX`` and ``QSECTION`` list all
    of P. :class:`~milp.model.Model` stores ``xᵀQx`` without the ½, so the
    reader sets ``Q = P / 2`` and the writer writes ``P = 2 Q`` (lower
    triangle, ``QUADOBJ``).
``ENDATA``
    Required: a file that ends without it is reported as truncated.

``SOS``, ``QCMATRIX``, ``INDICATORS``, ``LAZYCONS``, ``USERCUTS`` and the
like are rejected with an :class:`~milp.errors.MpsFormatError`, never skipped.

Bound conventions
-----------------
- An integer column inside a ``MARKER`` block that gets **no bound at all**
  is binary, ``[0, 1]`` (HiGHS's rule; MIPLIB 3 relies on it). As soon as
  any bound line names the column, the default upper bound is ``+inf``: an
  integer with only ``LO 0`` (or ``PL``) is ``[0, inf)``, with only ``MI`` it
  is ``(-inf, inf)``, again as in HiGHS. Such a column's kind is
  :attr:`~milp.model.Kind.BINARY` when it came from the no-bound default or
  from ``BV``, :attr:`~milp.model.Kind.INTEGER` otherwise. The writer always
  writes an integer column's bounds explicitly (``BV``, ``UP``, ``PL``, ...),
  so its files do not depend on this convention.
- **A negative UP (or UI) bound on a column whose lower bound is still the
  default 0** sets the lower bound to ``-inf`` and emits an
  :class:`MpsWarning` (the classic rule of CPLEX, Gurobi, SCIP). HiGHS 1.16
  instead keeps the lower bound 0 and reports inconsistent bounds (an
  infeasible column); :class:`~milp.model.Model` cannot hold ``lower >
  upper``, so the classic rule is the only reading that keeps the file
  usable. If the lower bound was set explicitly, ``lower > upper`` is an
  error.
- A later bound line on the same column overrides an earlier one of the
  same side.

Fixed and free format
---------------------
*Free* format splits each line at whitespace; names cannot contain spaces.
In ``RHS`` and ``RANGES`` a line with an even number of fields has no set
name; in ``BOUNDS`` the set name is optional and recognised by the column
names. *Fixed* format takes fields by column position (1-based): 2-3,
5-12, 15-22, 25-36, 40-47, 50-61; text in the gaps between the fields or
beyond column 61 is an error, and names may contain spaces (``MARKER`` lines
are recognised by their words wherever they stand, as MIPLIB writes them).
``fmt="auto"`` reads the file as free format and, only if that fails, as
fixed format; if both fail it reports the error of the reading that got
further into the file. (A fixed-format file whose names have no spaces reads
the same either way: all 36 MIPLIB 3 files do.)

Names
-----
:class:`~milp.model.Model` needs names without whitespace. A fixed-format
name with inner spaces has each run of whitespace replaced by ``_``; if that
collides with another name, ``_2``, ``_3``, ... is appended until unique
(rows and columns separately). Such renaming emits an :class:`MpsWarning`.

Self-explaining comments
------------------------
The writer puts the model's own explanations into ``*`` comment lines, which
every MPS reader skips: row provenance before ``ROWS``, column descriptions
(and groups) before ``COLUMNS``::

    * Row provenance (label: provenance):
    *   x_off_when_d0: rule 1, row 3 of 4
    * Column descriptions (name: description):
    *   x49: time constant of (prop 1, motor 1, battery 1) [s]

The reader recognises exactly these blocks and restores descriptions,
groups and provenance from them. Row ``meta`` (big-M records) is not written.

Writing
-------
Free format writes every number as Python's shortest exact representation,
so a round trip reproduces every float exactly, with one exception that the
format imposes: a range row ``lo <= a·x <= hi`` is written as ``rhs`` and
``R`` and read back as ``rhs ± R`` in floating point. The writer searches an
``R`` for which that sum is exactly the far side; for rare pairs none exists
(e.g. ``lo = -488509``, ``hi = 560067.3424716162``), and the far side then
reads back within 2 ulps, with an :class:`MpsWarning`. Fixed format needs names of
at most 8 characters (longer ones raise :class:`~milp.errors.ModelError`)
and numbers of at most 12 characters: a number whose exact representation
is longer is rounded to 12 characters, with one :class:`MpsWarning` that
says how many numbers lost precision and the largest relative change.
"""

from __future__ import annotations

import gzip
import math
import re
import warnings
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar

from .atomic import write_bytes
from .errors import ModelError, MpsFormatError
from .model import INF, Column, Kind, LinExpr, MatrixForm, Model

__all__ = [
    "INFINITE_BOUND",
    "MpsWarning",
    "format_mps",
    "parse_mps",
    "read_mps",
    "write_mps",
]

INFINITE_BOUND = 1e20
"""Bounds, RHS and RANGES values with at least this magnitude mean infinity (as in HiGHS)."""

FORMATS = ("auto", "free", "fixed")


class MpsWarning(UserWarning):
    """Something in an MPS file was read by a convention or ignored (never silently)."""


# Field positions of fixed format, 0-based half-open slices of columns 2-3, 5-12, 15-22,
# 25-36, 40-47, 50-61.
_FIXED_FIELDS = ((1, 3), (4, 12), (14, 22), (24, 36), (39, 47), (49, 61))
_FIXED_GAPS = (3, 12, 13, 22, 23, 36, 37, 38, 47, 48)

_SECTIONS = {
    "NAME",
    "OBJSENSE",
    "OBJSENS",
    "OBJNAME",
    "ROWS",
    "COLUMNS",
    "RHS",
    "RANGES",
    "BOUNDS",
    "QUADOBJ",
    "QMATRIX",
    "QSECTION",
    "ENDATA",
}
_UNSUPPORTED = {
    "SOS",
    "QCMATRIX",
    "INDICATORS",
    "LAZYCONS",
    "USERCUTS",
    "CSECTION",
    "GENCONS",
    "PWLOBJ",
    "PWLNAM",
    "PWLCON",
    "SCENARIOS",
}
# The section that must come before each of these, and the sections that must precede COLUMNS.
_NEEDS_BEFORE = {"COLUMNS": "ROWS", "RHS": "COLUMNS", "RANGES": "COLUMNS", "BOUNDS": "COLUMNS",
                 "QUADOBJ": "COLUMNS", "QMATRIX": "COLUMNS", "QSECTION": "COLUMNS"}
_BEFORE_COLUMNS = ("ROWS", "OBJSENSE", "OBJNAME", "NAME")
_MAX_WORDS = {"MAX", "MAXIMIZE", "MAXIMISE"}
_MIN_WORDS = {"MIN", "MINIMIZE", "MINIMISE"}
_BOUND_TYPES = {"UP", "LO", "FX", "FR", "MI", "PL", "BV", "LI", "UI"}
_VALUE_BOUNDS = {"UP", "LO", "FX", "LI", "UI"}

_ROW_BLOCK = "Row provenance (label: provenance):"
_COL_BLOCK = "Column descriptions (name: description):"
_GROUP_BLOCK = "Column groups (name: group):"
_BLOCK_ITEM = re.compile(r"^\*   (\S+): (.*)$")


# ----------------------------------------------------------------------------
# Reading
# ----------------------------------------------------------------------------


def read_mps(path: str | Path, *, fmt: str = "auto") -> Model:
    """Read an MPS file (``.mps`` or gzip-compressed ``.mps.gz``) into a model.

    Parameters
    ----------
    path : str or Path
        The file. Gzip compression is recognised by its magic bytes, whatever
        the suffix.
    fmt : {"auto", "free", "fixed"}
        The MPS dialect; ``"auto"`` tries free, then fixed (see the module
        docstring).

    Returns
    -------
    Model
        Named after the ``NAME`` line (or the file's stem if there is none).

    Raises
    ------
    MpsFormatError
        For a malformed file, with the file name and line number.
    OSError
        If the file cannot be opened.
    """
    path = Path(path)
    raw = path.read_bytes()
    if raw[:2] == b"\x1f\x8b":
        try:
            raw = gzip.decompress(raw)
        except (EOFError, gzip.BadGzipFile, OSError) as exc:
            raise MpsFormatError(str(path), None, f"cannot decompress: {exc}") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        text = raw.decode("latin-1")
    stem = path.name.removesuffix(".gz").removesuffix(".mps").removesuffix(".MPS")
    return _parse(text, str(path), fmt, default_name=stem or "model")


def parse_mps(text: str, *, name: str = "<string>", fmt: str = "auto") -> Model:
    """Parse MPS text into a model.

    Parameters
    ----------
    text : str
        The file's content.
    name : str
        What error messages call the file.
    fmt : {"auto", "free", "fixed"}
        The MPS dialect (see the module docstring).

    Raises
    ------
    MpsFormatError
        For malformed text, with ``name`` and the line number.
    """
    return _parse(text, name, fmt, default_name="model")


def _parse(text: str, path: str, fmt: str, default_name: str) -> Model:
    if fmt not in FORMATS:
        raise ValueError(f"fmt must be one of {FORMATS}, not {fmt!r}")
    lines = text.splitlines()
    if fmt != "auto":
        return _Reader(lines, path, fixed=fmt == "fixed", default_name=default_name).run()
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            model = _Reader(lines, path, fixed=False, default_name=default_name).run()
    except MpsFormatError as free_error:
        try:
            return _Reader(lines, path, fixed=True, default_name=default_name).run()
        except MpsFormatError as fixed_error:
            # A reading that failed only once the whole file was read (line None) got furthest.
            def progress(e: MpsFormatError) -> float:
                return math.inf if e.reached is None else e.reached

            further = progress(fixed_error) > progress(free_error)
            raise (fixed_error if further else free_error) from None
    for w in caught:  # replay the free reading's warnings only once it is the one kept
        warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    return model


@dataclass
class _Col:
    raw: str
    name: str
    integer: bool
    rows: dict[int, float] = field(default_factory=dict)
    objective: float = 0.0
    objective_seen: bool = False
    lower: float = 0.0
    upper: float = INF
    lower_set: bool = False
    bound_lines: int = 0
    last_bound_line: int = 0
    binary: bool = False  # the last bound that touched it was BV


class _Reader:
    """One pass over the lines of an MPS file, in one dialect."""

    def __init__(self, lines: list[str], path: str, *, fixed: bool, default_name: str):
        self.lines = lines
        self.path = path
        self.fixed = fixed
        self.model_name = default_name
        self.maximize: bool | None = None
        self.objname: str | None = None
        self.objname_line: int | None = None
        self.obj_row: str | None = None  # raw name of the objective row
        self.marker_line: int | None = None  # where the open INTORG block began
        self.row_raw: dict[str, int] = {}  # raw name -> row index (objective not included)
        self.row_names: list[str] = []
        self.row_types: list[str] = []
        self.rhs: dict[int, float] = {}
        self.ranges: dict[int, float] = {}
        self.obj_rhs: float | None = None
        self.cols: list[_Col] = []
        self.col_raw: dict[str, int] = {}
        self.quad: dict[tuple[int, int], float] = {}
        self.quad_kind = ""
        self.quad_lines: dict[tuple[int, int], int] = {}
        self.sets: dict[str, str | None] = {}
        self.ignored_sets: set[tuple[str, str]] = set()
        self.seen: set[str] = set()
        self.section = ""
        self.in_marker = False
        self.lineno = 0
        self.row_used: set[str] = set()
        self.col_used: set[str] = set()
        self.comments: dict[str, dict[str, str]] = {"rows": {}, "columns": {}, "groups": {}}
        self.comment_block: str | None = None

    # -- helpers -------------------------------------------------------------

    def error(self, message: str, line: int | None = -1) -> MpsFormatError:
        return MpsFormatError(self.path, self.lineno if line == -1 else line, message,
                              reached=None if line is None else self.lineno)

    def warn(self, message: str, line: int | None = -1) -> None:
        where = self.lineno if line == -1 else line
        loc = f"{self.path}:{where}" if where is not None else self.path
        warnings.warn(f"{loc}: {message}", MpsWarning, stacklevel=5)

    def number(self, text: str, what: str, *, bound: bool = False) -> float:
        try:
            v = float(text)
        except ValueError:
            try:  # Fortran exponents (1.5D+03) appear in old files
                v = float(text.replace("D", "e").replace("d", "e"))
            except ValueError:
                raise self.error(f"bad number {text!r} for {what}") from None
        if math.isnan(v):
            raise self.error(f"bad number {text!r} for {what}")
        if bound:
            if v >= INFINITE_BOUND:
                return INF
            if v <= -INFINITE_BOUND:
                return -INF
        elif math.isinf(v):
            raise self.error(f"infinite value {text!r} for {what}")
        return v

    def clean(self, raw: str, used: set[str], what: str) -> str:
        """A whitespace-free, unique model name for a raw (fixed-format) name."""
        if not raw:
            raise self.error(f"missing {what} name")
        name = re.sub(r"\s+", "_", raw) if any(ch.isspace() for ch in raw) else raw
        if name in used:
            k = 2
            while f"{name}_{k}" in used:
                k += 1
            name = f"{name}_{k}"
        if name != raw:
            self.warn(f"{what} name {raw!r} renamed {name!r} (model names have no spaces)")
        used.add(name)
        return name

    def fields(self, line: str) -> list[str]:
        """The six fixed-format fields of a data line (stripped, '' when blank)."""
        if "\t" in line:
            raise self.error("tab character in a fixed-format line")
        for k in _FIXED_GAPS:
            if k < len(line) and not line[k].isspace():
                raise self.error(
                    f"text at column {k + 1}, outside the fixed-format fields "
                    "(2-3, 5-12, 15-22, 25-36, 40-47, 50-61)"
                )
        if len(line) > 61 and line[61:].strip():
            raise self.error("text beyond column 61 in a fixed-format line")
        return [line[a:b].strip() for a, b in _FIXED_FIELDS]

    def active_set(self, section: str, name: str | None) -> bool:
        """Whether an RHS/RANGES/BOUNDS entry belongs to the set in use (the first one)."""
        if name is None:
            return True
        if section not in self.sets or self.sets[section] is None:
            self.sets[section] = name
            return True
        if self.sets[section] == name:
            return True
        if (section, name) not in self.ignored_sets:
            self.ignored_sets.add((section, name))
            self.warn(
                f"{section} set {name!r} ignored: only the first set "
                f"({self.sets[section]!r}) is used"
            )
        return False

    # -- the pass ------------------------------------------------------------

    def run(self) -> Model:
        ended = False
        for lineno, text in enumerate(self.lines, start=1):
            self.lineno = lineno
            line = text.rstrip("\r\n")
            if not line.strip():
                continue
            if line.startswith("*"):
                self.comment(line)
                continue
            self.comment_block = None
            if not line[0].isspace():
                if self.header(line):
                    ended = True
                    break
                continue
            self.data(line)
        if not ended:
            raise self.error("no ENDATA line: the file is truncated", len(self.lines))
        return self.build()

    def comment(self, line: str) -> None:
        text = line[1:].strip()
        if text == _ROW_BLOCK:
            self.comment_block = "rows"
        elif text == _COL_BLOCK:
            self.comment_block = "columns"
        elif text == _GROUP_BLOCK:
            self.comment_block = "groups"
        elif self.comment_block is not None:
            m = _BLOCK_ITEM.match(line)
            if m:
                self.comments[self.comment_block][m.group(1)] = m.group(2)
            else:
                self.comment_block = None

    def header(self, line: str) -> bool:
        """Handle a section line; return True at ENDATA."""
        tokens = line.split()
        key = self.section_key(tokens[0])
        self.check_order(key)
        self.close_section(key)
        self.section = key
        if key == "ENDATA":
            return True
        opener = self._OPENERS.get(key)
        if opener is not None:
            opener(self, key, line, tokens)
        elif len(tokens) > 1:
            raise self.error(f"unexpected text after {key}: {' '.join(tokens[1:])!r}")
        return False

    def section_key(self, word: str) -> str:
        """The section a header line opens, by its canonical name (``OBJSENS`` is ``OBJSENSE``)."""
        key = word.upper()
        if key in _UNSUPPORTED:
            raise self.error(f"section {word} is not supported")
        if key not in _SECTIONS:
            raise self.error(f"unknown section {word!r} (data lines must start with a space)")
        return "OBJSENSE" if key == "OBJSENS" else key

    def check_order(self, key: str) -> None:
        """Refuse a section seen before, or out of order; record it as seen."""
        if key in self.seen and key != "ENDATA":
            raise self.error(f"section {key} appears twice")
        self.seen.add(key)
        before = _NEEDS_BEFORE.get(key)
        if before is not None and before not in self.seen:
            raise self.error(f"section {key} before {before}")
        if key in _BEFORE_COLUMNS and "COLUMNS" in self.seen:
            raise self.error(f"section {key} after COLUMNS")

    def close_section(self, key: str) -> None:
        """Check what the section being left must have completed before ``key`` opens."""
        if self.section == "COLUMNS" and self.in_marker:
            raise self.error(f"the integer block opened by the INTORG marker of line "
                             f"{self.marker_line} has no INTEND marker before {key}")
        if self.section == "ROWS" and self.objname is not None and self.obj_row is None:
            kind = (f"an {self.row_types[self.row_raw[self.objname]]} row"
                    if self.objname in self.row_raw else "no row at all")
            raise self.error(f"OBJNAME {self.objname!r} names no N row of ROWS (it is "
                             f"{kind}): the objective would be lost", self.objname_line)

    def open_name(self, key: str, line: str, tokens: list[str]) -> None:
        """``NAME``: the rest of the line, if any, names the model."""
        rest = line[4:].strip()
        if rest:
            self.model_name = rest

    def open_one_value(self, key: str, line: str, tokens: list[str]) -> None:
        """``OBJSENSE``/``OBJNAME``: the value may stand on the header line itself."""
        if len(tokens) > 2:
            raise self.error(f"{key} takes one value")
        if len(tokens) == 2:
            self.section_value(key, tokens[1])
            self.section = key + ":done"

    def open_qsection(self, key: str, line: str, tokens: list[str]) -> None:
        """``QSECTION row``: all of P, for the objective row only."""
        if len(tokens) != 2:
            raise self.error("QSECTION needs the objective row's name")
        if tokens[1] != self.obj_row:
            raise self.error(
                f"QSECTION {tokens[1]}: quadratic constraints are not supported "
                f"(only the objective row {self.obj_row!r})"
            )
        self.quad_kind = "QMATRIX"

    def open_quadratic(self, key: str, line: str, tokens: list[str]) -> None:
        """``QUADOBJ``/``QMATRIX``: one quadratic section per file."""
        if self.quad_kind:
            raise self.error(f"{key} after {self.quad_kind}: one quadratic section only")
        self.quad_kind = key

    _OPENERS: ClassVar[dict[str, Callable[[_Reader, str, str, list[str]], None]]] = {
        "NAME": open_name, "OBJSENSE": open_one_value, "OBJNAME": open_one_value,
        "QSECTION": open_qsection, "QUADOBJ": open_quadratic, "QMATRIX": open_quadratic,
    }

    def section_value(self, key: str, value: str) -> None:
        if key == "OBJSENSE":
            word = value.upper()
            if word in _MAX_WORDS:
                self.maximize = True
            elif word in _MIN_WORDS:
                self.maximize = False
            else:
                raise self.error(f"OBJSENSE {value!r}: expected MAX or MIN")
        else:
            self.objname = value
            self.objname_line = self.lineno

    def data(self, line: str) -> None:
        s = self.section
        if s in ("", "NAME"):
            raise self.error("data line outside any section")
        if s.endswith(":done"):
            raise self.error(f"a second value for {s[:-5]}")
        if s in ("OBJSENSE", "OBJNAME"):
            tokens = line.split()
            if len(tokens) != 1:
                raise self.error(f"{s} takes one value")
            self.section_value(s, tokens[0])
            self.section = s + ":done"
        elif s == "ROWS":
            self.row_line(line)
        elif s == "COLUMNS":
            self.column_line(line)
        elif s in ("RHS", "RANGES"):
            self.rhs_line(line)
        elif s == "BOUNDS":
            self.bound_line(line)
        else:  # QUADOBJ, QMATRIX, QSECTION
            self.quad_line(line)

    # -- sections ------------------------------------------------------------

    def row_line(self, line: str) -> None:
        if self.fixed:
            f = self.fields(line)
            if any(f[2:]):
                raise self.error("ROWS line with more than a type and a name")
            rtype, raw = f[0], f[1]
        else:
            tokens = line.split()
            if len(tokens) != 2:
                raise self.error(f"ROWS line needs a type and a name, got {len(tokens)} fields")
            rtype, raw = tokens
        rtype = rtype.upper()
        if rtype not in ("N", "L", "G", "E"):
            raise self.error(f"unknown row type {rtype!r} (expected N, L, G or E)")
        if not raw:
            raise self.error("missing row name")
        if raw in self.row_raw or raw == self.obj_row:
            raise self.error(f"duplicate row {raw!r}")
        if rtype == "N" and self.obj_row is None and self.objname in (None, raw):
            self.obj_row = raw
            return
        self.row_raw[raw] = len(self.row_names)
        self.row_names.append(self.clean(raw, self.row_used, "row"))
        self.row_types.append(rtype)

    def pairs(self, items: list[str], what: str) -> Iterable[tuple[str, str]]:
        if not items or len(items) % 2:
            raise self.error(f"{what} line needs name/value pairs")
        for k in range(0, len(items), 2):
            if not items[k]:
                raise self.error(f"missing row name in {what}")
            if not items[k + 1]:
                raise self.error(f"missing value for row {items[k]!r} in {what}")
            yield items[k], items[k + 1]

    def column_line(self, line: str) -> None:
        tokens = line.split()
        if len(tokens) >= 2 and tokens[1].strip("'").upper() == "MARKER":
            self.marker(tokens)
            return
        raw, items = self.column_fields(line, tokens)
        col = self.column(raw)
        for row, text in self.pairs(items, "COLUMNS"):
            self.column_entry(col, row, self.number(text, f"column {raw!r}, row {row!r}"))

    def marker(self, tokens: list[str]) -> None:
        """A ``MARKER`` line: open (``INTORG``) or close (``INTEND``) a block of integers."""
        kind = tokens[2].strip("'").upper() if len(tokens) >= 3 else ""
        if kind == "INTORG":
            self.in_marker, self.marker_line = True, self.lineno
        elif kind == "INTEND":
            self.in_marker = False
        else:
            raise self.error(f"unknown MARKER {kind or '(none)'!r} (expected INTORG or INTEND)")

    def column_fields(self, line: str, tokens: list[str]) -> tuple[str, list[str]]:
        """The column's raw name and the ``row value`` items of a COLUMNS line."""
        if self.fixed:
            f = self.fields(line)
            if f[0]:
                raise self.error("COLUMNS line with text in field 1 (columns 2-3)")
            raw, items = f[1], (f[2:6] if (f[4] or f[5]) else f[2:4])
        else:
            if len(tokens) not in (3, 5):
                raise self.error(
                    f"COLUMNS line needs 'column row value [row value]', got {len(tokens)} fields"
                )
            raw, items = tokens[0], tokens[1:]
        if not raw:
            raise self.error("missing column name")
        return raw, items

    def column(self, raw: str) -> _Col:
        """The column a COLUMNS line is about: the current one, or a new one after it."""
        if not self.cols or self.cols[-1].raw != raw:
            if raw in self.col_raw:
                raise self.error(
                    f"column {raw!r} appears again after other columns "
                    "(a column's entries must be contiguous)"
                )
            self.col_raw[raw] = len(self.cols)
            self.cols.append(_Col(raw, self.clean(raw, self.col_used, "column"), self.in_marker))
        return self.cols[-1]

    def column_entry(self, col: _Col, row: str, value: float) -> None:
        """One ``row value`` of a column: its objective coefficient or a matrix entry."""
        if row == self.obj_row:
            if col.objective_seen:
                raise self.error(f"duplicate entry for column {col.raw!r} in the objective")
            col.objective, col.objective_seen = value, True
            return
        i = self.row_raw.get(row)
        if i is None:
            raise self.error(f"column {col.raw!r} refers to unknown row {row!r}")
        if i in col.rows:
            raise self.error(f"duplicate entry for column {col.raw!r} in row {row!r}")
        col.rows[i] = value

    def rhs_line(self, line: str) -> None:
        s = self.section
        set_name, items = self.rhs_fields(line)
        if not self.active_set(s, set_name):
            return
        for row, text in self.pairs(items, s):
            value = self.number(text, f"{s} of row {row!r}", bound=True)
            if row == self.obj_row:
                self.objective_rhs(row, value)
            else:
                self.row_rhs(row, text, value)

    def rhs_fields(self, line: str) -> tuple[str | None, list[str]]:
        """The set name (None if the line has none) and the ``row value`` items of an RHS or
        RANGES line."""
        s = self.section
        if self.fixed:
            f = self.fields(line)
            if f[0]:
                raise self.error(f"{s} line with text in field 1 (columns 2-3)")
            return f[1] or None, (f[2:6] if (f[4] or f[5]) else f[2:4])
        tokens = line.split()
        if len(tokens) not in (2, 3, 4, 5):
            raise self.error(f"{s} line needs '[set] row value [row value]'")
        set_name = tokens[0] if len(tokens) % 2 else None
        items = tokens[1:] if len(tokens) % 2 else tokens
        rows = self.row_raw.keys() | {self.obj_row}
        if set_name is None and tokens[0] not in rows and tokens[1] in rows:
            raise self.error(f"{s} line: {tokens[0]!r} is no row, and read as the set "
                             f"name it leaves row {tokens[-1]!r} without a value")
        return set_name, items

    def objective_rhs(self, row: str, value: float) -> None:
        """An RHS (minus the objective constant) or RANGES entry on the objective row."""
        if self.section == "RANGES":
            self.warn(f"RANGES entry on the objective row {row!r} ignored")
            return
        if self.obj_rhs is not None:
            raise self.error(f"duplicate RHS for the objective row {row!r}")
        if math.isinf(value):
            raise self.error(f"infinite RHS on the objective row {row!r}")
        self.obj_rhs = value

    def row_rhs(self, row: str, text: str, value: float) -> None:
        """An RHS or RANGES entry on a row other than the objective."""
        s = self.section
        target = self.rhs if s == "RHS" else self.ranges
        i = self.row_raw.get(row)
        if i is None:
            raise self.error(f"{s} refers to unknown row {row!r}")
        if i in target:
            raise self.error(f"duplicate {s} entry for row {row!r}")
        rtype = self.row_types[i]
        if rtype == "N":
            self.warn(f"{s} entry on the free row {row!r} ignored")
            return
        if s == "RHS" and math.isinf(value) and (rtype == "E" or (value > 0) == (rtype == "G")):
            raise self.error(f"RHS {text} of the {rtype} row {row!r}: no "
                             f"activity meets a side of {value:g}")
        target[i] = value

    def bound_line(self, line: str) -> None:
        if self.fixed:
            btype, set_name, raw, text = self.fixed_bound_fields(line)
        else:
            btype, set_name, raw, text = self.free_bound_fields(line.split())
        if btype == "SC":
            raise self.error("semi-continuous bounds (SC) are not supported")
        if btype not in _BOUND_TYPES:
            raise self.error(
                f"unknown bound type {btype!r} (expected one of {' '.join(sorted(_BOUND_TYPES))})"
            )
        if not self.active_set("BOUNDS", set_name):
            return
        j = self.col_raw.get(raw)
        if j is None:
            raise self.error(f"bound on unknown column {raw!r}" if raw else "missing column name")
        if btype in _VALUE_BOUNDS and text is None:
            raise self.error(f"{btype} bound on column {raw!r} needs a value")
        col = self.cols[j]
        col.bound_lines += 1
        col.last_bound_line = self.lineno
        col.binary = False
        if btype in _VALUE_BOUNDS and text is not None:
            self.value_bound(col, btype, text)
        else:
            self.flag_bound(col, btype)
        if btype in ("BV", "LI", "UI"):
            col.integer = True

    def fixed_bound_fields(self, line: str) -> tuple[str, str | None, str, str | None]:
        """``(type, set, column, value)`` of a fixed-format BOUNDS line (None when blank)."""
        f = self.fields(line)
        if f[4] or f[5]:
            raise self.error("BOUNDS line with text beyond field 4 (column 36)")
        btype, set_name, raw, text = f[0].upper(), f[1] or None, f[2], f[3] or None
        if not btype:
            raise self.error("missing bound type")
        return btype, set_name, raw, text

    def free_bound_fields(self, tokens: list[str]) -> tuple[str, str | None, str, str | None]:
        """``(type, set, column, value)`` of a free-format BOUNDS line: the set name is
        optional, and told from the column by the column names."""
        btype, rest = tokens[0].upper(), tokens[1:]
        if btype in _VALUE_BOUNDS:
            if len(rest) == 3:
                return btype, rest[0], rest[1], rest[2]
            if len(rest) == 2 and rest[1] in self.col_raw and rest[0] not in self.col_raw:
                raise self.error(f"{btype} bound on column {rest[1]!r} needs a value")
            if len(rest) == 2:
                return btype, None, rest[0], rest[1]
            raise self.error(f"{btype} bound needs '[set] column value'")
        if len(rest) == 1:
            return btype, None, rest[0], None
        if len(rest) == 2:  # "set column" or "column value": the column names decide
            if rest[1] in self.col_raw:
                return btype, rest[0], rest[1], None
            return btype, None, rest[0], rest[1]
        if len(rest) == 3:
            return btype, rest[0], rest[1], rest[2]
        raise self.error(f"{btype} bound needs '[set] column'")

    def value_bound(self, col: _Col, btype: str, text: str) -> None:
        """A bound with a value: ``UP``, ``UI``, ``LO``, ``LI`` or ``FX``."""
        raw = col.raw
        v = self.number(text, f"{btype} bound of column {raw!r}", bound=True)
        upper = btype in ("UP", "UI")
        if (upper and v == -INF) or (btype in ("LO", "LI") and v == INF):
            side = "upper" if upper else "lower"
            raise self.error(f"{btype} bound {text} on column {raw!r}: an infinite {side} "
                             f"bound of that sign ({v:g}) leaves the column no value")
        if upper:
            if v < 0 and col.lower == 0.0 and not col.lower_set:
                self.warn(
                    f"negative {btype} bound {v:g} on column {raw!r} with the default lower "
                    "bound 0: lower bound set to -inf (the classic MPS rule; HiGHS keeps 0)"
                )
                col.lower = -INF
            col.upper = v
        elif btype == "FX":
            if math.isinf(v):
                raise self.error(f"infinite FX bound on column {raw!r}")
            col.lower, col.upper, col.lower_set = v, v, True
        else:
            col.lower, col.lower_set = v, True

    @staticmethod
    def flag_bound(col: _Col, btype: str) -> None:
        """A bound without a value: ``FR``, ``MI``, ``PL`` or ``BV``."""
        if btype == "FR":
            col.lower, col.upper, col.lower_set = -INF, INF, True
        elif btype == "MI":
            col.lower, col.lower_set = -INF, True
        elif btype == "PL":
            col.upper = INF
        else:  # BV
            col.lower, col.upper, col.lower_set, col.binary = 0.0, 1.0, True, True

    def quad_line(self, line: str) -> None:
        if self.fixed:
            f = self.fields(line)
            if f[0] or f[4] or f[5]:
                raise self.error(f"{self.section} line needs 'column column value' in fields 2-4")
            a, b, text = f[1], f[2], f[3]
        else:
            tokens = line.split()
            if len(tokens) != 3:
                raise self.error(f"{self.section} line needs 'column column value'")
            a, b, text = tokens
        ia, ib = self.col_raw.get(a), self.col_raw.get(b)
        for raw, idx in ((a, ia), (b, ib)):
            if idx is None:
                raise self.error(f"{self.section} refers to unknown column {raw!r}")
        assert ia is not None and ib is not None
        value = self.number(text, f"{self.section} entry ({a}, {b})")
        key = (min(ia, ib), max(ia, ib)) if self.quad_kind == "QUADOBJ" else (ia, ib)
        if key in self.quad:
            raise self.error(f"duplicate {self.section} entry for ({a}, {b})")
        self.quad[key] = value
        self.quad_lines[key] = self.lineno

    # -- the model -----------------------------------------------------------

    def build(self) -> Model:
        self.check_complete()
        quadratic = self.quadratic_terms()
        model = Model(self.model_name)
        try:
            objective, row_terms = self.add_columns(model)
            self.add_rows(model, row_terms)
            c0 = -self.obj_rhs if self.obj_rhs is not None else 0.0
            model.set_objective(
                LinExpr(objective, c0),
                "maximize" if self.maximize else "minimize",
                quadratic=quadratic or None,
            )
        except ModelError as exc:
            raise self.error(str(exc), None) from None
        return model

    def check_complete(self) -> None:
        """Refuse a file without ROWS or COLUMNS, or whose OBJNAME named no objective."""
        if "ROWS" not in self.seen or "COLUMNS" not in self.seen:
            raise self.error("no ROWS or COLUMNS section", None)
        if self.objname is not None and self.obj_row != self.objname:
            raise self.error(f"OBJNAME {self.objname!r} names no N row read as the objective "
                             "(it must come before ROWS)", self.objname_line)

    def quadratic_terms(self) -> dict[tuple[int, int], float]:
        """The model's Q (of ``xᵀQx``) from the file's P (of ``½ xᵀPx``)."""
        quadratic: dict[tuple[int, int], float] = {}
        if self.quad_kind == "QUADOBJ":
            for (i, j), v in self.quad.items():
                # ½ xᵀPx with P[i,j] = P[j,i] = v: the model's xᵀQx needs Q = P / 2.
                quadratic[(i, j)] = v / 2 if i == j else v
        elif self.quad_kind:
            for (i, j), v in self.quad.items():
                if self.quad.get((j, i)) != v:
                    a, b = self.cols[i].raw, self.cols[j].raw
                    raise self.error(
                        f"{self.quad_kind} is not symmetric: ({a}, {b}) is {v:g}, "
                        f"({b}, {a}) is {self.quad.get((j, i), 0.0):g}",
                        self.quad_lines[(i, j)],
                    )
                quadratic[(i, j)] = v / 2
        return quadratic

    def add_columns(self, model: Model) -> tuple[dict[int, float], list[dict[int, float]]]:
        """Add the columns to ``model``; return the objective and each row's terms."""
        descriptions, groups = self.comments["columns"], self.comments["groups"]
        objective: dict[int, float] = {}
        row_terms: list[dict[int, float]] = [{} for _ in self.row_names]
        for j, col in enumerate(self.cols):
            kind, lower, upper = self.column_bounds(col)
            model.add_column(
                col.name,
                lower,
                upper,
                kind,
                description=descriptions.get(col.name, ""),
                group=groups.get(col.name),
            )
            if col.objective:
                objective[j] = col.objective
            for i, v in col.rows.items():
                row_terms[i][j] = v
        return objective, row_terms

    def column_bounds(self, col: _Col) -> tuple[Kind, float, float]:
        """A column's kind and bounds: an integer column that no bound names is binary."""
        kind = Kind.INTEGER if col.integer else Kind.CONTINUOUS
        lower, upper = col.lower, col.upper
        if col.integer and (col.binary or col.bound_lines == 0):
            kind = Kind.BINARY
            if col.bound_lines == 0:
                lower, upper = 0.0, 1.0
        if lower > upper:
            raise self.error(
                f"column {col.raw!r}: lower bound {lower:g} above upper bound {upper:g}",
                col.last_bound_line,
            )
        return kind, lower, upper

    def add_rows(self, model: Model, row_terms: list[dict[int, float]]) -> None:
        """Add the rows (all but the objective) to ``model``, with their provenance."""
        provenance = self.comments["rows"]
        for i, label in enumerate(self.row_names):
            lo, hi = self.row_bounds(i)
            model.add_range(
                LinExpr(row_terms[i]), lo, hi, label=label, provenance=provenance.get(label, "")
            )

    def row_bounds(self, i: int) -> tuple[float, float]:
        rtype = self.row_types[i]
        if rtype == "N":
            return -INF, INF
        rhs = self.rhs.get(i, 0.0)
        if math.isinf(rhs) and rtype == "E":
            raise self.error(f"infinite RHS on the equality row {self.row_names[i]!r}", None)
        r = self.ranges.get(i)
        if rtype == "L":
            return (-INF if r is None else rhs - abs(r)), rhs
        if rtype == "G":
            return rhs, (INF if r is None else rhs + abs(r))
        if r is None or r == 0:
            return rhs, rhs
        return (rhs, rhs + r) if r > 0 else (rhs + r, rhs)


# ----------------------------------------------------------------------------
# Writing
# ----------------------------------------------------------------------------


def write_mps(model: Model, path: str | Path, *, fmt: str = "free") -> None:
    """Write a model as an MPS file, gzip-compressed if ``path`` ends with ``.gz``
    (in any case: ``.GZ`` too); written whole or not at all (:mod:`milp.atomic`).

    Parameters
    ----------
    model : Model
        The model.
    path : str or Path
        The file to write.
    fmt : {"free", "fixed"}
        The dialect (see :func:`format_mps`).
    """
    text = format_mps(model, fmt=fmt)
    path = Path(path)
    data = text.encode("utf-8")
    write_bytes(path, data)  # atomic; gzip-compressed for .gz in any case


def format_mps(model: Model, *, fmt: str = "free") -> str:
    """The MPS text of a model.

    Parameters
    ----------
    model : Model
        The model. Its column descriptions, groups and row provenance go into
        ``*`` comment lines (see the module docstring).
    fmt : {"free", "fixed"}
        Free format writes exact numbers and any name; fixed format needs
        names of at most 8 characters and rounds numbers longer than 12
        characters (with an :class:`MpsWarning`).

    Raises
    ------
    ModelError
        In fixed format, for a name longer than 8 characters.
    """
    if fmt not in ("free", "fixed"):
        raise ValueError(f"fmt must be 'free' or 'fixed', not {fmt!r}")
    return _Writer(model, fixed=fmt == "fixed").run()


def _shortest(v: float) -> str:
    s = repr(float(v))
    return s[:-2] if s.endswith(".0") else s


class _Writer:
    def __init__(self, model: Model, *, fixed: bool):
        self.model = model
        self.fixed = fixed
        self.out: list[str] = []
        self.rounded = 0
        self.worst = 0.0
        self.inexact_ranges = 0

    def text(self, v: float) -> str:
        """How ``v`` is written: exact, or in fixed format the closest 12 characters."""
        s = _shortest(v)
        if not self.fixed or len(s) <= 12:
            return s
        for digits in range(17, 0, -1):
            s = f"{v:.{digits}g}"
            if s.startswith(("0.", "-0.")):
                s = s.replace("0.", ".", 1)  # one more digit in the 12 characters
            if len(s) <= 12:
                return s
        raise AssertionError(f"cannot write {v!r} in 12 characters")  # "-1e-300" always fits

    def num(self, v: float) -> str:
        """The text of ``v``, counting any rounding for the warning."""
        s = self.text(v)
        if float(s) != v:
            self.rounded += 1
            self.worst = max(self.worst, abs(float(s) - v) / abs(v))
        return s

    def name(self, name: str, what: str) -> str:
        if self.fixed and len(name) > 8:
            raise ModelError(
                f"{what} name {name!r} has {len(name)} characters; fixed MPS allows 8 "
                "(write with fmt='free')"
            )
        return name

    def line(self, *fields: str) -> None:
        """A data line: (type, name, name, value, name, value), fixed positions or free."""
        if not self.fixed:
            parts = [f for f in fields if f]
            indent = " " if fields and fields[0] else "    "
            self.out.append(indent + "  ".join(parts))
            return
        text = ""
        for (start, end), f in zip(_FIXED_FIELDS, fields, strict=False):
            text = text.ljust(start)
            text += f.rjust(end - start) if start in (24, 49) and f else f
        self.out.append(text.rstrip())

    def run(self) -> str:
        model, mf = self.model, self.model.matrix()
        for name in mf.col_names:
            self.name(name, "column")
        for label in mf.row_names:
            self.name(label, "row")
        obj = _free_name("obj", set(mf.row_names))
        self.write_head(mf)
        sides = self.write_rows(mf, obj)
        columns = model.columns()
        self.write_column_comments(columns)
        self.write_columns(mf, obj)
        self.write_sides(mf, sides, obj)
        self.write_bounds(mf, columns)
        self.write_quadratic(mf)
        self.out.append("ENDATA")
        self.warn_inexact()
        return "\n".join(self.out) + "\n"

    def write_head(self, mf: MatrixForm) -> None:
        """The two comment lines that say what the file holds, ``NAME`` and ``OBJSENSE``."""
        model, out = self.model, self.out
        out.append(f"* {model.name}: written by milp.mps ({'fixed' if self.fixed else 'free'} MPS)")
        out.append(
            f"* {mf.n} columns ({int(mf.integrality.sum())} integer), {mf.m} rows, "
            f"{mf.A.nnz} nonzeros; objective: {'maximize' if mf.maximize else 'minimize'}"
        )
        model_name = model.name.replace(" ", "_") or "model"
        out.append(f"NAME          {model_name}" if self.fixed else f"NAME {model_name}")
        if mf.maximize:
            out += ["OBJSENSE", "    MAX"]

    def write_rows(self, mf: MatrixForm, obj: str) -> list[tuple[str, float, float | None]]:
        """The row provenance comments and ``ROWS``; return each row's ``(type, rhs, range)``."""
        self.comment_block(_ROW_BLOCK, [(r.label, r.provenance) for r in self.model.rows()])
        self.out.append("ROWS")
        self.line("N", obj)
        sides = [
            self.row_side(float(lo), float(hi))
            for lo, hi in zip(mf.row_lower, mf.row_upper, strict=True)
        ]
        for (t, _, _), label in zip(sides, mf.row_names, strict=True):
            self.line(t, label)
        return sides

    def write_column_comments(self, columns: list[Column]) -> None:
        """The columns' descriptions and groups, as comments before ``COLUMNS``."""
        self.comment_block(_COL_BLOCK, [(c.name, c.description) for c in columns])
        self.comment_block(_GROUP_BLOCK, [(c.name, c.group) for c in columns])

    def comment_block(self, title: str, items: list[tuple[str, str | None]]) -> None:
        """A titled block of ``*   name: text`` comments for the items with a text, if any."""
        given = [(name, text) for name, text in items if text]
        if given:
            self.out.append("* " + title)
            self.out += [f"*   {name}: {_one_line(text)}" for name, text in given]

    def write_columns(self, mf: MatrixForm, obj: str) -> None:
        """``COLUMNS``, column by column, with ``MARKER`` lines around each run of integers."""
        self.out.append("COLUMNS")
        A = mf.A.tocsc()
        in_marker, markers = False, 0
        for j, name in enumerate(mf.col_names):
            integer = bool(mf.integrality[j])
            if integer != in_marker:
                markers += 1
                tag = "'INTORG'" if integer else "'INTEND'"
                self.line("", f"MARKER{markers:02d}", "'MARKER'", "", tag)
                in_marker = integer
            entries = []
            if mf.c[j] != 0.0:
                entries.append((obj, mf.c[j]))
            lo, hi = A.indptr[j], A.indptr[j + 1]
            entries += [
                (mf.row_names[i], v) for i, v in zip(A.indices[lo:hi], A.data[lo:hi], strict=True)
            ]
            if not entries:
                entries.append((obj, 0.0))  # a column must appear to exist
            for row, v in entries:
                self.line("", name, row, self.num(v))
        if in_marker:
            markers += 1
            self.line("", f"MARKER{markers:02d}", "'MARKER'", "", "'INTEND'")

    def write_sides(self, mf: MatrixForm, sides: list[tuple[str, float, float | None]],
                    obj: str) -> None:
        """``RHS`` (with minus the objective constant) and ``RANGES``, each if not empty."""
        labels = mf.row_names
        rhs = [(label, v) for label, (_, v, _) in zip(labels, sides, strict=True) if v]
        ranges = [(label, r) for label, (_, _, r) in zip(labels, sides, strict=True) if r]
        if mf.c0 != 0.0 or rhs:
            self.out.append("RHS")
            if mf.c0 != 0.0:
                self.line("", "RHS", obj, self.num(-mf.c0))
            for label, v in rhs:
                self.line("", "RHS", label, self.num(v))
        if ranges:
            self.out.append("RANGES")
            for label, v in ranges:
                self.line("", "RNG", label, self.num(v))

    def write_bounds(self, mf: MatrixForm, columns: list[Column]) -> None:
        """``BOUNDS``, if any column needs a line."""
        bounds = []
        for col in columns:
            integer = bool(mf.integrality[col.index])
            bounds += self.bounds(col.name, col.lower, col.upper, col.kind, integer)
        if bounds:
            self.out.append("BOUNDS")
            for btype, name, v in bounds:
                self.line(btype, "BND", name, "" if v is None else self.num(v))

    def write_quadratic(self, mf: MatrixForm) -> None:
        """``QUADOBJ``: the lower triangle of P = 2 Q, if Q has an entry."""
        if mf.Q is None:
            return
        P = (2.0 * mf.Q).tocoo()  # MPS means ½ xᵀPx, the model xᵀQx
        entries = sorted(
            (int(j), int(i), float(v))
            for i, j, v in zip(P.row, P.col, P.data, strict=True)
            if i >= j and v
        )
        if entries:
            self.out.append("QUADOBJ")
            names = mf.col_names
            for j, i, v in entries:
                self.line("", names[j], names[i], self.num(v))

    def warn_inexact(self) -> None:
        """One warning for range rows read back off, one for numbers rounded (fixed format)."""
        # stacklevel 4: this method, run, format_mps, and its caller.
        if self.inexact_ranges:
            warnings.warn(
                f"MPS RANGES: {self.inexact_ranges} range rows whose upper side lower + R "
                "cannot be written exactly (they read back a few ulps off)",
                MpsWarning,
                stacklevel=4,
            )
        if self.rounded:
            warnings.warn(
                f"fixed MPS: {self.rounded} numbers rounded to 12 characters "
                f"(largest relative change {self.worst:.2g}); use fmt='free' for exact numbers",
                MpsWarning,
                stacklevel=4,
            )

    def row_side(self, lo: float, hi: float) -> tuple[str, float, float | None]:
        """A row's MPS ``(type, rhs, range)``, chosen so that it reads back exactly."""
        if lo == -INF and hi == INF:
            return "N", 0.0, None
        if lo == -INF:
            return "L", hi, None
        if hi == INF:
            return "G", lo, None
        if lo == hi:
            return "E", lo, None
        return self.range_side(lo, hi)

    def range_side(self, lo: float, hi: float) -> tuple[str, float, float]:
        """The ``(type, rhs, range)`` of a range row ``lo <= a·x <= hi``.

        A range row is ``G`` with ``[rhs, rhs + R]`` or ``L`` with ``[rhs - R, rhs]``;
        the reader computes the far side in floating point, so R is searched
        (``hi - lo``, its neighbouring floats and, in fixed format, its short
        decimal forms) until ``rhs ± R`` gives the far side exactly.
        """
        r = hi - lo
        lo_w, hi_w = float(self.text(lo)), float(self.text(hi))
        for c in self.range_candidates(r):
            c_w = float(self.text(c))
            if c_w <= 0:
                continue
            if lo_w == lo and lo_w + c_w == hi:
                return "G", lo, c_w
            if hi_w == hi and hi_w - c_w == lo:
                return "L", hi, c_w
        # No R reads back exactly: keep the side of smaller magnitude exact, so that the far
        # side, of the magnitude of R, is off by at most 2 ulps.
        self.inexact_ranges += 1
        return ("G", lo, r) if abs(lo) <= abs(hi) else ("L", hi, r)

    def range_candidates(self, r: float) -> list[float]:
        """The R to try for a range of width ``r``: itself, its 4 nearest floats on each side
        and, in fixed format, its decimal forms of 12 down to 1 digits."""
        candidates = [r]
        up = down = r
        for _ in range(4):
            up, down = math.nextafter(up, INF), math.nextafter(down, -INF)
            candidates += [up, down]
        if self.fixed:
            candidates += [float(f"{r:.{d}g}") for d in range(12, 0, -1)]
        return candidates

    def bounds(
        self, name: str, lo: float, hi: float, kind: Kind, integer: bool
    ) -> list[tuple[str, str, float | None]]:
        """BOUNDS lines of one column; integer columns always get explicit bounds."""
        if integer and kind is Kind.BINARY and lo == 0.0 and hi == 1.0:
            return [("BV", name, None)]
        if lo == hi:
            return [("FX", name, lo)]
        if lo == -INF and hi == INF:
            return [("FR", name, None)]
        out: list[tuple[str, str, float | None]] = []
        if lo == -INF:
            out.append(("MI", name, None))
        elif lo != 0.0:
            out.append(("LO", name, lo))
        if hi != INF:
            out.append(("UP", name, hi))
        elif integer:
            out.append(("PL", name, None))  # without it an integer column would read as binary
        return out


def _free_name(name: str, taken: set[str]) -> str:
    """``name``, or the first of ``name1``, ``name2``, ... not in ``taken``."""
    out, k = name, 1
    while out in taken:
        out, k = f"{name}{k}", k + 1
    return out


def _one_line(text: str) -> str:
    return " ".join(str(text).split())
