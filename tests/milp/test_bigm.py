"""milp.bigm and the numerics of milp.stats: the tightest M by probing, coefficient ranges,
coefficients outside [1e-5, 1e5], trickle flow."""

import itertools

import numpy as np
import pytest

from milp import Model, rules
from milp.bigm import root_lp_bound, switched_function, tighten_big_m
from milp.stats import coefficient_ranges, coefficients_outside, trickle_flow


def _model() -> Model:
    """z = δ·x with x ∈ [0, 10], and δ = 1 forces x ≤ 2 (x + 8δ ≤ 10): max z is 2."""
    m = Model("probe")
    x = m.add_column("x", 0.0, 10.0)
    d = m.add_binary("d")
    z = m.add_column("z", 0.0, 10.0)
    rules.product(m, z, d, x, label="p")
    m.add_row(x + 8 * d, "<=", 10, label="cap")
    m.set_objective(z, "maximize")
    return m


def test_probing_tightens_the_constants_and_the_root_bound():
    m = _model()
    t = tighten_big_m(m)
    (app,) = t.applications
    assert (app.rule, app.delta, app.m, app.M) == ("rule 1", "d", 0.0, 10.0)
    assert app.M_on == pytest.approx(2.0)  # δ = 1: x ≤ 2
    assert app.M_off == 10.0 and app.m_off == 0.0  # δ = 0: x free in [0, 10]
    assert t.changed_rows == 1  # only r1 (−M·δ + z ≤ 0) uses M_on
    paper = root_lp_bound(m.matrix())["bound"]
    tight = root_lp_bound(t.form)["bound"]
    assert paper == pytest.approx(50 / 9)  # z = 10·δ = x = 10 − 8·δ at δ = 5/9
    assert tight == pytest.approx(2.0)  # the MILP's optimum: the relaxation is exact now
    # The tightened rows keep every integer point of the original: check on a grid.
    mf, tf = m.matrix(), t.form
    def inside(f, point):
        return bool(np.all(f.A @ point <= f.row_upper + 1e-9)
                    and np.all(f.A @ point >= f.row_lower - 1e-9))

    for xv, dv in itertools.product(np.linspace(0, 10, 41), (0.0, 1.0)):
        point = np.array([xv, dv, dv * xv])
        assert inside(mf, point) == inside(tf, point)


def test_switched_function_reads_f_back():
    m = Model("f")
    x = m.add_column("x", 1.0, 3.0)
    y = m.add_column("y", -2.0, 2.0)
    d = m.add_binary("d")
    z = m.add_column("z", -20.0, 20.0)
    rules.product(m, z, d, 2 * x - y + 5, label="p")
    rules.nonpositive_implies_off(m, d, x - 2, label="a", eps=0.1)
    rules.nonnegative_implies_off(m, d, y + 1, label="b", eps=0.1)
    rows = m.rows()
    names = m.matrix().col_names
    by_stem: dict[str, list] = {}
    for r in rows:
        by_stem.setdefault(r.label.rsplit(".", 1)[0], []).append(r)
    expected = {"p": ({"x": 2.0, "y": -1.0}, 5.0), "a": ({"x": 1.0}, -2.0),
                "b": ({"y": 1.0}, 1.0)}
    for stem, (terms, const) in expected.items():
        rs = by_stem[stem]
        f = switched_function(rs[0].meta["rule"], rs[0].meta,
                              [(r.coefficients, r.upper) for r in rs],
                              {n: j for j, n in enumerate(names)})
        assert {names[j]: a for j, a in f.terms.items()} == pytest.approx(terms)
        assert f.constant == pytest.approx(const)


def test_ranges_outside_and_trickle():
    m = Model("ranges")
    x = m.add_column("x", 0.0, 1e6)
    d = m.add_binary("d")
    m.add_row(x - 2e6 * d, "<=", 0, label="big")
    m.add_row(3e-6 * x + d, "<=", 4, label="small")
    m.set_objective(x, "maximize")
    mf = m.matrix()
    r = coefficient_ranges(mf)
    assert (r.matrix.min_abs, r.matrix.max_abs) == (3e-6, 2e6)
    assert (r.rhs.min_abs, r.rhs.max_abs) == (4.0, 4.0)
    only_big = coefficient_ranges(mf, rows=np.array([0]))
    assert (only_big.matrix.min_abs, only_big.matrix.max_abs) == (1.0, 2e6)
    assert only_big.rhs.count == 0  # 0 is not a magnitude
    outside = coefficients_outside(mf)
    assert [(o.row, o.column, o.value) for o in outside] == [(0, 1, -2e6), (1, 0, 3e-6)]
    # δ off by 1e-6 lets x reach 2e6·1e-6 = 2 in row "big", and 1e-6 / 3e-6 in row "small".
    t = trickle_flow(mf, 1e-6, np.array([1.0, np.nan]))
    assert [(tr.row, tr.integer_column, tr.column) for tr in t] == [(0, 1, 0), (1, 1, 0)]
    assert t[0].trickle == pytest.approx(2.0) and t[0].ratio == pytest.approx(2.0)
    assert t[1].trickle == pytest.approx(1 / 3)
    # Judged only where told, on the columns told: row "small" alone.
    only = trickle_flow(mf, 1e-6, np.array([1.0, np.nan]), {1: [0]})
    assert [(tr.row, tr.column) for tr in only] == [(1, 0)]
    with pytest.raises(ValueError, match="one resolution per column"):
        trickle_flow(mf, 1e-6, np.ones(3))


def test_conditional_equality_is_tightened_by_its_booleans():
    """[a ∧ b] → [y = x]: with a = 0, y ≤ 1 (a row), so M⁺ of d = y − x falls from 10 to 1."""
    m = Model("cond")
    x = m.add_column("x", 0.0, 0.0)
    y = m.add_column("y", 0.0, 10.0)
    a, b = m.add_binary("a"), m.add_binary("b")
    rules.conditional_equality(m, y, x, [a, b], label="c")
    m.add_row(y - 9 * a, "<=", 1, label="cap")  # a = 0 → y ≤ 1
    m.add_row(y - 9 * b, "<=", 1, label="cap_b")  # b = 0 → y ≤ 1
    m.set_objective(y, "maximize")
    t = tighten_big_m(m)
    (app,) = t.applications
    assert app.rule == "conditional equality" and app.delta == "a ∧ b"
    assert (app.M, app.M_off) == (10.0, pytest.approx(1.0))
    assert root_lp_bound(t.form)["bound"] <= root_lp_bound(m.matrix())["bound"] + 1e-9
