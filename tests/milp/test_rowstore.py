"""Rule rows kept in blocks and named on demand (milp.rowstore via Model.add_rule_rows).

The words a row is read back with (label, provenance, meta) must be the same whichever way
the rows were written: one at a time with their own words, or as rule items, with the
numbers in lists or CSR arrays; labels must stay unique across both kinds.
"""

import numpy as np
import pytest

from milp import Model, ModelError
from milp.rowstore import split_item_row


def three_columns() -> Model:
    m = Model("store")
    m.add_column("x", 0, 5)
    m.add_column("y", 0, 5)
    m.add_binary("d")
    return m


def csr(rows: list[tuple[list[int], list[float], float, float]]) -> tuple[np.ndarray, ...]:
    lengths = [len(c) for c, _, _, _ in rows]
    indptr = np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64)
    cols = np.array([j for c, _, _, _ in rows for j in c], dtype=np.int64)
    vals = np.array([a for _, v, _, _ in rows for a in v], dtype=float)
    return (indptr, cols, vals, np.array([r[2] for r in rows]), np.array([r[3] for r in rows]))


ROWS = [([0, 2], [1.0, -5.0], -np.inf, 0.0), ([1, 2], [1.0, 0.0], -np.inf, 3.0),
        ([0, 1, 2], [2.0, 1.0, 1.0], 1.0, 1.0)]


@pytest.mark.parametrize("form", ["lists", "arrays"])
def test_rule_items_read_back_with_labels_provenance_and_meta(form):
    m = three_columns()
    m.add_row(m.var("x"), "<=", 4, label="cap", provenance="eq. 1")
    numbers = (csr(ROWS) if form == "arrays"
               else tuple(list(f) for f in zip(*[(list(c), list(v), lo, hi)
                                                 for c, v, lo, hi in ROWS], strict=True)))
    first = m.add_rule_rows(["rule 1", "rule 19a"], ["a", "b"], [2, 1], ["eq. 7", ""],
                            [{"m": -1.0, "M": 2.0}, {"eps": 0.0}], numbers)
    assert first == 1 and m.num_rows == 4
    assert m.row_labels == ["cap", "a.r1", "a.r2", "b.r1"]
    assert [m.row_index(lab) for lab in ("a.r1", "a.r2", "b.r1")] == [1, 2, 3]
    r = m.row("a.r2")
    assert r.provenance == "eq. 7; rule 1, row 2 of 2"
    assert r.meta == {"rule": "rule 1", "row": "2 of 2", "m": -1.0, "M": 2.0}
    assert r.coefficients == {1: 1.0}  # the zero coefficient stays out
    assert (r.lower, r.upper) == (-np.inf, 3.0)
    assert m.row("b.r1").provenance == "rule 19a, row 1 of 1"
    assert m.row("b.r1").meta == {"rule": "rule 19a", "row": "1 of 1", "eps": 0.0}
    np.testing.assert_array_equal(m.matrix().A.toarray(),
                                  [[1, 0, 0], [1, 0, -5], [0, 1, 0], [2, 1, 1]])
    assert m.matrix().row_names == m.row_labels
    assert [lab for lab, _, _ in m.big_m_values()] == ["a.r1", "a.r1", "a.r2", "a.r2"]


def test_words_given_as_functions_are_made_when_read():
    m = three_columns()
    asked: list[int] = []

    def head(i: int) -> str:
        asked.append(i)
        return f"item {i}"

    m.add_rule_rows(["rule 1"] * 3, ["p", "q", "s"], [1, 1, 1], head,
                    lambda i: {"M": float(i)}, csr(ROWS))
    assert asked == []
    assert m.row("q.r1").provenance == "item 1; rule 1, row 1 of 1"
    assert m.row("s.r1").meta == {"rule": "rule 1", "row": "1 of 1", "M": 2.0}
    assert asked == [1, 2]  # each row read asks for its own item only


@pytest.mark.parametrize("taken", ["a.r1", "a.r2"])
def test_a_plain_label_and_a_rule_item_cannot_share_a_row_label(taken):
    m = three_columns()
    m.add_rule_rows(["rule 1"], ["a"], [2], [""], [{}], csr(ROWS[:2]))
    with pytest.raises(ModelError, match=f"duplicate row label '{taken}'"):
        m.add_row(m.var("x"), "<=", 1, label=taken)
    m.add_row(m.var("x"), "<=", 1, label="a.r3")  # item a has two rows only
    m.add_row(m.var("x"), "<=", 1, label="a.r01")  # not row 1's spelling
    m.add_row(m.var("x"), "<=", 1, label="a")
    with pytest.raises(ModelError, match="duplicate row label 'a.r1'"):
        m.add_rule_rows(["rule 1"], ["a"], [1], [""], [{}], csr(ROWS[:1]))


def test_an_item_clashing_with_a_plain_label_writes_nothing():
    m = three_columns()
    m.add_row(m.var("x"), "<=", 1, label="b.r2")
    with pytest.raises(ModelError, match="duplicate row label 'b.r2'"):
        m.add_rule_rows(["rule 1"], ["b"], [2], [""], [{}], csr(ROWS[:2]))
    assert m.num_rows == 1 and m.taken_rule_row(["b"], [2]) == "b.r2"
    assert m.taken_rule_row(["b"], [1]) is None
    m.add_rule_rows(["rule 1"], ["b"], [1], [""], [{}], csr(ROWS[:1]))
    assert m.row_labels == ["b.r2", "b.r1"] and m.row_index("b.r1") == 1


def test_items_repeated_in_one_batch_are_refused():
    m = three_columns()
    with pytest.raises(ModelError, match="duplicate row label 'a.r1' in the batch"):
        m.add_rule_rows(["rule 1"] * 2, ["a", "a"], [1, 1], ["", ""], [{}, {}], csr(ROWS[:2]))
    assert m.num_rows == 0


@pytest.mark.parametrize("form", ["lists", "arrays"])
@pytest.mark.parametrize("fault, message", [
    ("column", "row 'b.r1' refers to a column that does not exist"),
    ("value", "row 'a.r2' has a non-finite coefficient"),
    ("bounds", "row 'b.r1' has bounds"),
])
def test_bad_rule_rows_name_the_row_and_write_nothing(form, fault, message):
    m = three_columns()
    rows = [list(r) for r in ROWS]
    if fault == "column":
        rows[2][0] = [0, 1, 3]
    elif fault == "value":
        rows[1][1] = [1.0, np.nan]
    else:
        rows[2][2], rows[2][3] = 2.0, 1.0
    rows = [tuple(r) for r in rows]
    numbers = (csr(rows) if form == "arrays"
               else tuple(list(f) for f in zip(*rows, strict=True)))
    with pytest.raises(ModelError, match=message):
        m.add_rule_rows(["rule 1", "rule 4"], ["a", "b"], [2, 1], ["", ""], [{}, {}], numbers)
    assert m.num_rows == 0 and not m.has_row("a.r1")


def test_row_counts_must_match_the_numbers():
    m = three_columns()
    with pytest.raises(ModelError, match="2 rows for 3 counted"):
        m.add_rule_rows(["rule 1"], ["a"], [3], [""], [{}], csr(ROWS[:2]))
    with pytest.raises(ModelError, match="counts must be whole numbers"):
        m.add_rule_rows(["rule 1"] * 2, ["a", "b"], [3, -1], ["", ""], [{}, {}], csr(ROWS[:2]))
    assert m.num_rows == 0


@pytest.mark.parametrize("label, parts", [("a.r1", ("a", 1)), ("a.r1.r12", ("a.r1", 12)),
                                          ("a.r0", None), ("a.r01", None), ("a.rx", None),
                                          ("ar1", None)])
def test_split_item_row(label, parts):
    assert split_item_row(label) == parts


def test_reading_all_rows_at_once_equals_reading_them_one_by_one():
    m = three_columns()
    m.add_row(m.var("x"), "<=", 4, label="cap", provenance="eq. 1", meta={"M": 9.0})
    m.add_rule_rows(["rule 1", "rule 19a"], ["a", "b"], [2, 1], ["eq. 7", ""],
                    [{"m": -1.0, "M": 2.0}, {"eps": 0.0}], csr(ROWS))
    m.add_rule_rows(["rule 4"] * 3, ["p", "q", "s"], [1, 1, 1], lambda i: f"item {i}",
                    lambda i: {"m_tilde": -float(i)}, csr(ROWS))
    m.add_range(m.var("y") - m.var("x"), -1, 1, label="window")
    lists = tuple(list(f) for f in zip(*[(list(c), list(v), lo, hi) for c, v, lo, hi in ROWS],
                                       strict=True))
    m.add_rule_rows(["rule 1"], ["t"], [3], ["eq. 9"], [{"M": 1.0}], lists)
    one_by_one = [m.row(i) for i in range(m.num_rows)]
    assert m.rows() == one_by_one
    assert m.row_labels == [r.label for r in one_by_one]
    expected = [(r.label, r.provenance, float(r.meta[key])) for r in one_by_one
                for key in ("M", "m", "M_tilde", "m_tilde") if r.meta.get(key) is not None]
    assert m.big_m_values() == expected
    assert m.row("s.r1").meta == {"rule": "rule 4", "row": "1 of 1", "m_tilde": -2.0}


def test_words_kept_after_a_full_read_stay_right_as_rows_are_added():
    m = three_columns()
    m.add_rule_rows(["rule 1"], ["a"], [2], ["eq. 7"], [{"M": 2.0}], ([[0], [1]], [[1.0], [1.0]],
                                                                         [0.0, 0.0], [1.0, 1.0]))
    first = m.rows()  # spells the item's words out and keeps them
    first[0].meta["M"] = -1.0  # a reader's change stays in its own record
    assert m.row("a.r1").meta["M"] == 2.0 and m.big_m_values()[0] == ("a.r1", "eq. 7; rule 1, "
                                                                       "row 1 of 2", 2.0)
    m.add_rule_rows(["rule 4"], ["b"], [1], ["eq. 8"], [{"M": 3.0}], ([[2]], [[1.0]], [0.0],
                                                                      [1.0]))
    assert m.rows() == [m.row(i) for i in range(3)]
    assert m.row_labels == ["a.r1", "a.r2", "b.r1"]
    assert m.row("b.r1").provenance == "eq. 8; rule 4, row 1 of 1"
