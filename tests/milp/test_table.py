"""The writer a rule's table generates: its source is registered, so that a student who meets an
error inside it sees the generated line, and above it the row of the table it writes."""

from __future__ import annotations

import inspect
import linecache
import traceback

import pytest

from milp import rules
from milp.rules import rule4
from milp.rules.table import Slot, Table


class _NoConstant:
    """An f(x) with terms but no number for its constant: writing a row with f fails."""

    terms = {3: 2.0}
    constant = None


def test_an_error_in_a_generated_writer_shows_the_generated_line_and_its_row():
    table = rules.TABLES["rule 1"]
    with pytest.raises(TypeError) as caught:
        table.rows_for({"z": 0, "delta": 1}, {"f": _NoConstant()}, {"m": -1.0, "M": 1.0})
    where = traceback.extract_tb(caught.value.__traceback__)[-1]
    assert (where.filename, where.name) == ("<table of rule 1>", "rows_for")
    assert where.line == "bound = ((-k_m) + (1.0 * f_f.constant))"
    shown = "".join(traceback.format_exception(caught.value))
    assert f'File "<table of rule 1>", line {where.lineno}, in rows_for\n' \
           f"    bound = ((-k_m) + (1.0 * f_f.constant))\n" in shown
    # the comment above the failing line (what pdb's `list` shows) is the row, as printed
    above = linecache.getlines(where.filename)[:where.lineno]
    comment = next(line for line in reversed(above) if line.lstrip().startswith("#"))
    assert comment.strip() == f"# row 3: {table.forms()[2]}" == "# row 3: −m·δ + z ≤ f(x) − m"


def test_each_table_registers_its_source_under_a_name_of_its_own():
    tables = [*rules.TABLES.values(), rule4.TIGHTER_IF_POSITIVE, rule4.TIGHTER_IF_NEGATIVE]
    names = [t._rows_for.__code__.co_filename for t in tables]
    assert len(set(names)) == len(tables)
    assert {n for n, t in zip(names, tables, strict=True) if t.rule == "rule 4"} == {
        "<table of rule 4>", "<table of rule 4 #2>", "<table of rule 4 #3>"}
    for name, table in zip(names, tables, strict=True):
        assert "".join(linecache.getlines(name)) == table.source
        assert inspect.getsource(table._rows_for) == table.source
    linecache.checkcache()  # no file behind the names: the entries stay
    assert all(linecache.getlines(name) for name in names)
    # a table made again with the same rows shares its name (the cache does not grow)
    x = Slot("x", "x")
    first, again = (Table("test table", "x is at most 1", [x <= 1.0]) for _ in range(2))
    assert first._rows_for.__code__.co_filename == again._rows_for.__code__.co_filename == \
        "<table of test table>"
