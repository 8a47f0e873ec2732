"""The big-M rules: the set their rows allow equals the logical statement, and nothing else.

Method. Each rule is written once into a small model. Then, for every boolean
point δ ∈ {0,1}ⁿ and for sampled x (the bounds, the zero crossing of f and
random points), δ and x are fixed through their column bounds and an LP
(``scipy.optimize.linprog``, HiGHS) is solved twice, minimising and maximising
the product column z: both must equal the logical value of z. For the
implications (rules 19a/19b, the conditional equality) the LP's feasibility
at the fixed point must equal the truth of the implication. Because m and M
were computed when the rows were written, fixing columns afterwards does not
change them: the test checks the rows as a solver sees them.

f ranges over every sign pattern: m < 0 < M, both positive, both negative,
touching zero, and constant (m = M).
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from scipy.optimize import Bounds, LinearConstraint, linprog, milp

from milp import INF, LinExpr, Model, ModelError, UnboundedExpressionError, rules
from milp.bnb import solve
from milp.rules import (
    EPS_ABSOLUTE,
    EPS_RELATIVE,
    conditional_equalities,
    conditional_equality,
    default_eps,
    nonnegative_implies_off,
    nonpositive_implies_off,
    piecewise_linear,
    product,
    product_all,
    product_alls,
)

ATOL = 1e-7  # comparisons of LP optima: HiGHS's primal feasibility tolerance

# f(x) = a·x + c with x ∈ [lo, hi], one case per sign pattern of (m, M).
F_CASES = {
    "mixed": (2.0, -1.0, -1.0, 2.0),  # [-3, 3]
    "positive": (3.0, 2.0, 0.5, 2.0),  # [3.5, 8]
    "negative": (-1.0, -1.0, 1.0, 3.0),  # [-4, -2]
    "touches_zero_below": (1.0, 0.0, 0.0, 2.0),  # [0, 2]
    "touches_zero_above": (-1.0, 0.0, 0.0, 2.0),  # [-2, 0]
    "constant_column": (2.0, -1.0, 1.0, 1.0),  # x fixed: [1, 1]
    "constant_positive": (0.0, 1.5, 0.0, 1.0),  # no column: [1.5, 1.5]
    "constant_negative": (0.0, -2.0, 0.0, 1.0),  # no column: [-2, -2]
    "constant_zero": (0.0, 0.0, 0.0, 1.0),  # no column: [0, 0]
}


def f_range(case: str) -> tuple[float, float]:
    a, c, lo, hi = F_CASES[case]
    return min(a * lo + c, a * hi + c), max(a * lo + c, a * hi + c)


def sample_x(case: str, seed: int = 0, n_random: int = 2) -> list[float]:
    """The bounds, the zero crossing of f (if inside), the middle and random points."""
    a, c, lo, hi = F_CASES[case]
    xs = [lo, hi, 0.5 * (lo + hi)]
    if a != 0.0 and lo <= -c / a <= hi:
        xs.append(-c / a)
    rng = np.random.default_rng(seed)
    xs += list(rng.uniform(lo, hi, n_random))
    return xs


def base_model(case: str):
    """A model with x ∈ [lo, hi], a free z, and the expression f = a·x + c."""
    a, c, lo, hi = F_CASES[case]
    model = Model(case)
    x = model.add_column("x", lo, hi)
    z = model.add_column("z", -INF, INF)
    f = a * x + c
    return model, x, z, f, (lambda t: a * t + c)


def _lp(model: Model, c: np.ndarray):
    mf = model.mixed_form()
    kwargs = {}
    if mf.A_ub.shape[0]:
        kwargs.update(A_ub=mf.A_ub, b_ub=mf.b_ub)
    if mf.A_eq.shape[0]:
        kwargs.update(A_eq=mf.A_eq, b_eq=mf.b_eq)
    res = linprog(c, bounds=mf.bounds, method="highs", **kwargs)
    assert res.status in (0, 2), res.message
    return res


def lp_range(model: Model, var) -> tuple[float, float] | None:
    """(min, max) of a column over the rows and bounds, or None if infeasible."""
    c = np.zeros(model.num_columns)
    c[var.index] = 1.0
    lo = _lp(model, c)
    if lo.status == 2:
        return None
    hi = _lp(model, -c)
    assert hi.status == 0, hi.message
    return lo.fun, -hi.fun


def is_feasible(model: Model) -> bool:
    return _lp(model, np.zeros(model.num_columns)).status == 0


def fix(model: Model, var, value: float) -> None:
    model.set_bounds(var, value, value)


def deltas_for(model: Model, n: int):
    return [model.add_binary(f"d{i + 1}") for i in range(n)]


# ----------------------------------------------------------------------------
# Rule 1
# ----------------------------------------------------------------------------


@pytest.mark.parametrize("case", F_CASES)
def test_rule1_allows_exactly_the_product(case):
    model, x, z, f, fval = base_model(case)
    (d,) = deltas_for(model, 1)
    rr = product(model, z, d, f, label="p", provenance="test")
    assert (rr.m, rr.M) == pytest.approx(f_range(case))
    for dv in (0, 1):
        for xv in sample_x(case, seed=1):
            fix(model, d, dv)
            fix(model, x, xv)
            rng = lp_range(model, z)
            assert rng is not None, f"δ={dv}, x={xv}: infeasible"
            want = dv * fval(xv)
            assert rng == pytest.approx((want, want), abs=ATOL), f"δ={dv}, x={xv}"


def test_rule1_rows_are_the_papers_four_inequalities():
    model, x, z, f, _ = base_model("mixed")  # f = 2x − 1 on [−1, 2]: m = −3, M = 3
    (d,) = deltas_for(model, 1)
    rr = product(model, z, d, f, label="p")
    A = model.matrix().A.toarray()[rr.rows][:, [d.index, z.index, x.index]]
    b = model.matrix().row_upper[rr.rows]
    # −Mδ + z ≤ 0;  mδ − z ≤ 0;  −mδ + z − f ≤ −m;  Mδ − z + f ≤ M  (f = 2x − 1)
    np.testing.assert_allclose(A, [[-3, 1, 0], [-3, -1, 0], [3, 1, -2], [3, -1, 2]])
    np.testing.assert_allclose(b, [0, 0, 3 - 1, 3 + 1])


# ----------------------------------------------------------------------------
# Rule 4
# ----------------------------------------------------------------------------


@pytest.mark.parametrize("tighten", [False, True])
@pytest.mark.parametrize("n", [1, 2, 3])
@pytest.mark.parametrize("case", F_CASES)
def test_rule4_allows_exactly_the_product_of_the_conjunction(case, n, tighten):
    model, x, z, f, fval = base_model(case)
    ds = deltas_for(model, n)
    rr = product_all(model, z, ds, f, label="p", tighten=tighten)
    m, M = f_range(case)
    assert rr.meta["M_tilde"] == pytest.approx(max(0.0, -m))
    assert rr.meta["m_tilde"] == pytest.approx(min(0.0, -M))
    extra = n + 1 if tighten and (m > 0 or M < 0) else 0
    assert len(rr.rows) == 4 + 2 * n + extra
    for point in itertools.product((0, 1), repeat=n):
        for d, v in zip(ds, point, strict=True):
            fix(model, d, v)
        for xv in sample_x(case, seed=2, n_random=1):
            fix(model, x, xv)
            rng = lp_range(model, z)
            assert rng is not None, f"δ={point}, x={xv}: infeasible"
            want = fval(xv) if all(point) else 0.0
            assert rng == pytest.approx((want, want), abs=ATOL), f"δ={point}, x={xv}"


def _relaxed_z_range(rule: str, case: str, delta_value: float, x_value: float):
    """z's range at a fractional δ: the LP relaxation of rule 1 or rule 4 (n = 1)."""
    model, x, z, f, _ = base_model(case)
    (d,) = deltas_for(model, 1)
    if rule == "rule 1":
        product(model, z, d, f, label="p")
    else:
        product_all(model, z, [d], f, label="p", tighten=(rule == "rule 4 tightened"))
    fix(model, d, delta_value)
    fix(model, x, x_value)
    return lp_range(model, z)


@pytest.mark.parametrize("case", ["mixed", "positive", "negative"])
def test_rule4_relaxation_against_rule1(case):
    """With n = 1 the paper's rule 4 relaxes like rule 1 when m < 0 < M, and weaker otherwise.

    ``tighten=True`` restores rule 1's relaxation.
    """
    _, _, lo, hi = F_CASES[case]
    xv = lo + 0.3 * (hi - lo)
    r1 = _relaxed_z_range("rule 1", case, 0.5, xv)
    r4 = _relaxed_z_range("rule 4", case, 0.5, xv)
    r4t = _relaxed_z_range("rule 4 tightened", case, 0.5, xv)
    assert r4t == pytest.approx(r1, abs=ATOL)
    if case == "mixed":
        assert r4 == pytest.approx(r1, abs=ATOL)
    else:
        width1, width4 = r1[1] - r1[0], r4[1] - r4[0]
        assert r4[0] <= r1[0] + ATOL and r4[1] >= r1[1] - ATOL
        assert width4 > width1 + 0.1


def test_rule4_duplicate_rows_when_f_is_positive():
    """m > 0 makes M̃ = 0: the paper's rows 1 and 2 coincide, rows 5+n … are n copies of z ≥ 0."""
    model, x, z, f, _ = base_model("positive")
    ds = deltas_for(model, 3)
    rr = product_all(model, z, ds, f, label="p")
    rows = [model.row(i) for i in rr.rows]
    assert rows[0].coefficients == rows[1].coefficients
    assert rows[0].upper == rows[1].upper == pytest.approx(2.0)  # z − (3x + 2) ≤ 0
    for row in rows[7:10]:
        assert row.coefficients == {z.index: -1.0} and row.upper == 0.0


# ----------------------------------------------------------------------------
# Rules 19a and 19b
# ----------------------------------------------------------------------------


def _implication_points(case: str, eps: float) -> list[float]:
    """Sampled x plus the x where f = ±ε, ±ε/2 (inside the bounds)."""
    a, c, lo, hi = F_CASES[case]
    xs = sample_x(case, seed=3)
    if a != 0.0:
        for target in (eps, -eps, 0.5 * eps, -0.5 * eps, 2 * eps, -2 * eps):
            t = (target - c) / a
            if lo <= t <= hi:
                xs.append(t)
    return xs


@pytest.mark.parametrize("eps", [None, 1e-3])
@pytest.mark.parametrize("case", F_CASES)
def test_rule19a_forbids_delta_exactly_where_f_is_below_eps(case, eps):
    model, x, _, f, fval = base_model(case)
    (d,) = deltas_for(model, 1)
    rr = nonpositive_implies_off(model, d, f, label="a", eps=eps)
    m, M = f_range(case)
    used = rr.meta["eps"]
    assert used == (default_eps(m, M) if eps is None else eps)
    for xv in _implication_points(case, used):
        for dv in (0, 1):
            fix(model, d, dv)
            fix(model, x, xv)
            # [f ≤ 0] → [δ = 0], with "f > 0" read as f ≥ ε.
            allowed = dv == 0 or fval(xv) >= used * (1 - 1e-9)
            assert is_feasible(model) == allowed, f"δ={dv}, f={fval(xv)}"


@pytest.mark.parametrize("eps", [None, 1e-3])
@pytest.mark.parametrize("case", F_CASES)
def test_rule19b_forbids_delta_exactly_where_f_is_above_minus_eps(case, eps):
    model, x, _, f, fval = base_model(case)
    (d,) = deltas_for(model, 1)
    rr = nonnegative_implies_off(model, d, f, label="b", eps=eps)
    used = rr.meta["eps"]
    for xv in _implication_points(case, used):
        for dv in (0, 1):
            fix(model, d, dv)
            fix(model, x, xv)
            # [f ≥ 0] → [δ = 0], with "f < 0" read as f ≤ −ε.
            allowed = dv == 0 or fval(xv) <= -used * (1 - 1e-9)
            assert is_feasible(model) == allowed, f"δ={dv}, f={fval(xv)}"


def test_rule19_rows_in_the_papers_form():
    model, x, _, f, _ = base_model("mixed")  # m = −3, M = 3
    (d,) = deltas_for(model, 1)
    ra = nonpositive_implies_off(model, d, f, label="a", eps=0.01)
    rb = nonnegative_implies_off(model, d, f, label="b", eps=0.01)
    A = model.matrix().A.toarray()[:, [d.index, x.index]]
    ub = model.matrix().row_upper
    # 19a: −f + (ε − m)δ ≤ −m  →  −2x + 3.01δ ≤ 3 − 1;  19b: f + (M + ε)δ ≤ M → 2x + 3.01δ ≤ 3 + 1
    np.testing.assert_allclose(A[ra.rows[0]], [3.01, -2])
    np.testing.assert_allclose(ub[ra.rows[0]], 2)
    np.testing.assert_allclose(A[rb.rows[0]], [3.01, 2])
    np.testing.assert_allclose(ub[rb.rows[0]], 4)


def test_default_eps_scales_with_f_and_has_a_floor():
    assert default_eps(-3.0, 3.0) == pytest.approx(3 * EPS_RELATIVE)
    assert default_eps(-1e4, 5.0) == pytest.approx(1e4 * EPS_RELATIVE)
    assert default_eps(0.0, 1e-3) == EPS_ABSOLUTE
    # Above HiGHS's feasibility tolerance, so that the strict inequality is enforced.
    assert default_eps(0.0, 0.0) >= 10 * ATOL


@pytest.mark.parametrize("eps", [0.0, -1e-3, math.nan, math.inf])
def test_rule19_rejects_a_bad_eps(eps):
    model, x, _, f, _ = base_model("mixed")
    (d,) = deltas_for(model, 1)
    with pytest.raises(ModelError, match="eps"):
        nonpositive_implies_off(model, d, f, label="a", eps=eps)
    assert model.num_rows == 0


# ----------------------------------------------------------------------------
# Conditional equality
# ----------------------------------------------------------------------------

# (lhs column bounds, f case): d = lhs − f with every sign pattern.
EQ_CASES = {
    "mixed": ((-2.0, 3.0), "mixed"),
    "never_equal_below": ((-6.0, -5.0), "positive"),  # d ∈ [−14, −8.5]: M < 0
    "never_equal_above": ((5.0, 6.0), "negative"),  # d ∈ [7, 10]: m > 0
    "touching": ((0.0, 2.0), "touches_zero_below"),  # d ∈ [−2, 2]
    "constant_equal": ((1.5, 1.5), "constant_positive"),  # d ≡ 0
    "constant_unequal": ((1.0, 1.0), "constant_positive"),  # d ≡ −0.5
}


@pytest.mark.parametrize("n", [1, 2, 3])
@pytest.mark.parametrize("case", EQ_CASES)
def test_conditional_equality_allows_exactly_the_implication(case, n):
    (wl, wu), fcase = EQ_CASES[case]
    model, x, _, f, fval = base_model(fcase)
    w = model.add_column("w", wl, wu)
    ds = deltas_for(model, n)
    rr = conditional_equality(model, w, f, ds, label="eq")
    assert len(rr.rows) == 2
    for point in itertools.product((0, 1), repeat=n):
        for d, v in zip(ds, point, strict=True):
            fix(model, d, v)
        for xv in sample_x(fcase, seed=4, n_random=1):
            fix(model, x, xv)
            rng = lp_range(model, w)
            if all(point):
                # lhs = f(x), if w's bounds allow it.
                if wl - ATOL <= fval(xv) <= wu + ATOL:
                    assert rng == pytest.approx((fval(xv),) * 2, abs=ATOL), f"δ={point}"
                else:
                    assert rng is None, f"δ={point}, x={xv}"
            else:
                # Nothing is implied: w keeps its full range.
                assert rng == pytest.approx((wl, wu), abs=ATOL), f"δ={point}, x={xv}"


def test_conditional_equality_records_clamped_constants():
    model, x, _, f, _ = base_model("positive")
    w = model.add_column("w", -6.0, -5.0)
    ds = deltas_for(model, 2)
    rr = conditional_equality(model, w, f, ds, label="eq")
    assert (rr.m, rr.M) == pytest.approx((-14.0, -8.5))
    assert rr.meta["M_plus"] == 0.0 and rr.meta["m_minus"] == pytest.approx(-14.0)


def test_conditional_equalities_write_what_one_call_per_item_writes():
    def items(model):
        x = model.add_column("x", -1.0, 2.0)
        ws = [model.add_column(f"w{i}", lo, hi) for i, (lo, hi) in
              enumerate([(-2.0, 3.0), (-6.0, -5.0), (5.0, 6.0)])]
        ds = deltas_for(model, 3)
        return [(ws[0], 2.0 * x - 1.0, ds[:2]), (ws[1], 3.0 * x + 2.0, ds[1:]),
                (ws[2], -x - 1.0, ds[:1])]

    single, batch = Model(), Model()
    one_by_one = [conditional_equality(single, lhs, f, ds, label=f"c{i}", provenance=f"eq. {i}")
                  for i, (lhs, f, ds) in enumerate(items(single))]
    together = conditional_equalities(batch, items(batch), labels=["c0", "c1", "c2"],
                                      provenances=["eq. 0", "eq. 1", "eq. 2"])
    assert batch.rows() == single.rows()
    assert [(r.rule, r.rows, r.m, r.M, r.sources, r.meta) for r in together] == \
        [(r.rule, r.rows, r.m, r.M, r.sources, r.meta) for r in one_by_one]
    m = Model()
    good = items(m)
    with pytest.raises(ModelError, match=r"deltas\[0\] 'w2' must be a binary column"):
        # the second item's "delta" is a continuous column: nothing is written
        conditional_equalities(m, [good[0], (good[1][0], good[1][1], [good[2][0]])],
                               labels=["a", "b"], provenances=["", ""])
    assert m.num_rows == 0
    with pytest.raises(ModelError, match="one entry each"):
        conditional_equalities(m, good, labels=["a"], provenances=[""])


def test_product_alls_write_what_one_call_per_item_writes():
    def items(model):
        x = model.add_column("x", -1.0, 2.0)
        zs = [model.add_column(f"z{i}", -10.0, 10.0) for i in range(3)]
        ds = deltas_for(model, 3)
        return [(zs[0], ds[:2], 2.0 * x - 1.0), (zs[1], ds, 3.0 * x + 2.0),
                (zs[2], ds[:1], 4.0)]

    bounds = [None, (-1.0, 8.0), None]
    single, batch = Model(), Model()
    one_by_one = [product_all(single, z, ds, f, label=f"p{i}", provenance=f"eq. {i}",
                              bounds=b)
                  for i, ((z, ds, f), b) in enumerate(zip(items(single), bounds, strict=True))]
    together = product_alls(batch, items(batch), labels=["p0", "p1", "p2"],
                            provenances=["eq. 0", "eq. 1", "eq. 2"], bounds=bounds)
    assert batch.rows() == single.rows()
    assert [(r.rule, r.rows, r.m, r.M, r.sources, r.meta) for r in together] == \
        [(r.rule, r.rows, r.m, r.M, r.sources, r.meta) for r in one_by_one]
    m = Model()
    good = items(m)
    with pytest.raises(ModelError, match="f must not contain the column 'z2'"):
        # the second item's f is its own z: nothing is written
        product_alls(m, [good[1], (good[2][0], good[2][1], 2.0 * good[2][0])],
                     labels=["a", "b"], provenances=["", ""])
    assert m.num_rows == 0
    with pytest.raises(ModelError, match="one entry each"):
        product_alls(m, good, labels=["a"], provenances=[""])


def test_products_write_what_one_call_per_item_writes():
    def items(model):
        x = model.add_column("x", -1.0, 2.0)
        zs = [model.add_column(f"z{i}", -10.0, 10.0) for i in range(3)]
        ds = deltas_for(model, 3)
        return [(zs[0], ds[0], 2.0 * x - 1.0), (zs[1], ds[1], 4.0), (zs[2], ds[2], -x)]

    bounds = [None, None, (-3.0, 1.0)]
    single, batch = Model(), Model()
    one_by_one = [product(single, z, d, f, label=f"p{i}", provenance=f"eq. {i}", bounds=b,
                          meta={"equations": (str(i),)})
                  for i, ((z, d, f), b) in enumerate(zip(items(single), bounds, strict=True))]
    together = rules.products(batch, items(batch), labels=["p0", "p1", "p2"],
                              provenances=["eq. 0", "eq. 1", "eq. 2"], bounds=bounds,
                              meta={"equations": ("0",)})
    assert [(r.lower, r.upper, list(r.coefficients.items())) for r in batch.rows()] == \
        [(r.lower, r.upper, list(r.coefficients.items())) for r in single.rows()]
    assert [r.meta["equations"] for r in single.rows()][:4] == [("0",)] * 4
    assert {r.meta["equations"] for r in batch.rows()} == {("0",)}
    assert [(r.rule, r.rows, r.m, r.M, r.sources, r.meta) for r in together] == \
        [(r.rule, r.rows, r.m, r.M, r.sources, r.meta) for r in one_by_one]
    with pytest.raises(ModelError, match="one entry each"):
        rules.products(Model(), [], labels=["a"], provenances=[""])


def test_large_batches_write_what_one_call_per_item_writes():
    """Beyond a few items a batch is written as arrays (Table.block), one call per item as lists
    (Table.rows_for): the same rows to the last bit, for items of several shapes in a row."""
    lows = np.random.default_rng(7).uniform(-2, 1, 4)

    def columns(model):
        xs = [model.add_column(f"x{i}", float(lo), float(lo) + 2.0) for i, lo in enumerate(lows)]
        zs = [model.add_column(f"z{i}", -50.0, 50.0) for i in range(30)]
        return xs, zs, deltas_for(model, 4)

    def f(xs, i):
        return (i % 3) * xs[i % 4] - 0.5 * xs[(i + 1) % 4] + 0.25 * i - 1.0

    single, batch = Model(), Model()
    for model, one in ((single, True), (batch, False)):
        xs, zs, ds = columns(model)
        prods = [(zs[i], ds[i % 4], f(xs, i)) for i in range(20)]
        alls = [(zs[i], ds[: 1 + i % 3], f(xs, i)) for i in range(20)]
        conds = [(xs[i % 4] + zs[i], f(xs, i), ds[i % 2: 2 + i % 2]) for i in range(20)]
        labels = [f"{i}" for i in range(20)]
        if one:
            for i, (z, d, g) in enumerate(prods):
                product(model, z, d, g, label=f"p{i}", provenance="p")
            for i, (z, d, g) in enumerate(alls):
                product_all(model, z, d, g, label=f"a{i}", provenance="a")
            for i, (lhs, g, d) in enumerate(conds):
                conditional_equality(model, lhs, g, d, label=f"c{i}", provenance="c")
        else:
            rules.products(model, prods, labels=[f"p{k}" for k in labels],
                           provenances=["p"] * 20)
            product_alls(model, alls, labels=[f"a{k}" for k in labels], provenances=["a"] * 20)
            conditional_equalities(model, conds, labels=[f"c{k}" for k in labels],
                                   provenances=["c"] * 20)
    assert batch.num_rows == single.num_rows > 200
    assert batch.rows() == single.rows()
    for a, b in zip(batch.rows(), single.rows(), strict=True):  # signed zeros too
        assert (math.copysign(1.0, a.upper), list(a.coefficients.items())) == \
            (math.copysign(1.0, b.upper), list(b.coefficients.items()))


def test_each_table_prints_the_rows_it_writes():
    """A table's printed forms are its rows: rule 1 as the paper writes it, and the row an
    application writes is the form with the numbers put in."""
    assert rules.TABLES["rule 1"].forms() == [
        "−M·δ + z ≤ 0", "m·δ − z ≤ 0", "−m·δ + z ≤ f(x) − m", "M·δ − z ≤ −f(x) + M"]
    assert rules.TABLES["rule 4"].forms()[4] == "z + m̃·δᵢ ≤ 0 (one per δᵢ)"
    assert rules.TABLES["rule 19a"].forms() == ["−f(x) + (ε − m)·δ ≤ −m"]
    assert rules.TABLES["conditional equality"].forms() == [
        "lhs − f(x) ≤ M⁺·(n − Σδᵢ)", "lhs − f(x) ≥ m⁻·(n − Σδᵢ)"]
    assert set(rules.TABLES) == {"rule 1", "rule 4", "rule 19a", "rule 19b",
                                 "conditional equality", "one-hot", "sum of regions", "tangent",
                                 "forbidden combination"}
    # every row a rule writes records a rule that has a table
    model = Model()
    x = model.add_column("x", 0.0, 2.0)
    y = model.add_column("y", -INF, INF)
    piecewise_linear(model, x, y, cube, 2.0, 3, name="g")
    rules.tangent_envelope(model, x, model.add_column("w", -INF, INF), cube,
                           lambda v: 3 * v * v, [1.0], name="t")
    assert {r.meta["rule"] for r in model.rows()} <= set(rules.TABLES)


# ----------------------------------------------------------------------------
# m and M: interval arithmetic, caller bounds, errors, and the audit record
# ----------------------------------------------------------------------------


def test_m_and_M_by_interval_arithmetic_over_several_columns():
    model = Model()
    x1 = model.add_column("x1", 0.0, 1.0)
    x2 = model.add_column("x2", -1.0, 2.0)
    z = model.add_column("z", -INF, INF)
    d = model.add_binary("d")
    rr = product(model, z, d, 2 * x1 - 3 * x2 + 1, label="p")
    assert (rr.m, rr.M) == (2 * 0 - 3 * 2 + 1, 2 * 1 - 3 * -1 + 1)
    assert rr.sources == {"x1": (0.0, 1.0), "x2": (-1.0, 2.0)}
    assert rr.meta["bounds_from"] == "interval arithmetic"


@pytest.mark.parametrize(
    "write",
    [
        lambda m, z, ds, f: product(m, z, ds[0], f, label="r"),
        lambda m, z, ds, f: product_all(m, z, ds, f, label="r"),
        lambda m, z, ds, f: nonpositive_implies_off(m, ds[0], f, label="r"),
        lambda m, z, ds, f: nonnegative_implies_off(m, ds[0], f, label="r"),
        lambda m, z, ds, f: conditional_equality(m, z, f, ds, label="r"),
    ],
    ids=["rule1", "rule4", "rule19a", "rule19b", "conditional_equality"],
)
def test_unbounded_expression_raises_naming_the_column(write):
    model = Model()
    x = model.add_column("x", 0.0, 1.0)
    thrust = model.add_column("thrust_N", 0.0, INF)
    z = model.add_column("z", -1.0, 1.0)
    ds = deltas_for(model, 2)
    with pytest.raises(UnboundedExpressionError, match="'thrust_N'"):
        write(model, z, ds, x + 2 * thrust)
    assert model.num_rows == 0


def test_caller_bounds_are_used_and_recorded():
    model, x, z, f, _ = base_model("mixed")
    (d,) = deltas_for(model, 1)
    rr = product(model, z, d, f, label="p", bounds=(-1.0, 2.0))
    assert (rr.m, rr.M) == (-1.0, 2.0)
    meta = model.row(rr.rows[0]).meta
    assert meta["bounds_from"] == "caller" and (meta["m"], meta["M"]) == (-1.0, 2.0)
    assert meta["sources"] == {"x": (-1.0, 2.0)}


@pytest.mark.parametrize("bounds", [(1.0, 0.0), (0.0, INF), (-INF, 0.0), (math.nan, 1.0), (1,)])
def test_caller_bounds_must_be_finite_and_ordered(bounds):
    model, x, z, f, _ = base_model("mixed")
    (d,) = deltas_for(model, 1)
    with pytest.raises(ModelError, match="bounds"):
        product(model, z, d, f, label="p", bounds=bounds)
    assert model.num_rows == 0


def test_meta_and_provenance_record_every_big_m():
    model, x, z, f, _ = base_model("mixed")
    ds = deltas_for(model, 2)
    z2 = model.add_column("z2", -INF, INF)
    r1 = product(model, z, ds[0], f, label="p1", provenance="eq. 35")
    r4 = product_all(model, z2, ds, f, label="p4")
    r19 = nonpositive_implies_off(model, ds[1], f, label="a")
    row = model.row(r1.rows[1])
    assert row.label == "p1.r2"
    assert row.provenance == "eq. 35; rule 1, row 2 of 4"
    assert row.meta["rule"] == "rule 1" and row.meta["row"] == "2 of 4"
    assert (row.meta["m"], row.meta["M"]) == (-3.0, 3.0)
    assert row.meta["sources"] == {"x": (-1.0, 2.0)}
    row4 = model.row(r4.rows[-1])
    assert row4.provenance == "rule 4, row 8 of 8"
    assert (row4.meta["M_tilde"], row4.meta["m_tilde"]) == (3.0, -3.0)
    assert model.row(r19.rows[0]).meta["eps"] == default_eps(-3.0, 3.0)
    listed = model.big_m_values()
    assert ("p1.r1", "eq. 35; rule 1, row 1 of 4", 3.0) in listed
    assert ("p4.r8", "rule 4, row 8 of 8", 3.0) in listed  # M_tilde
    # Every rule row is listed with both m and M (rule 4 also with M̃ and m̃).
    assert len(listed) == 2 * 4 + 4 * 8 + 2 * 1


def test_labels_must_be_clean_and_unique_and_a_failure_writes_nothing():
    model, x, z, f, _ = base_model("mixed")
    (d,) = deltas_for(model, 1)
    with pytest.raises(ModelError, match="whitespace"):
        product(model, z, d, f, label="my rule")
    product(model, z, d, f, label="p")
    before = model.num_rows
    with pytest.raises(ModelError, match="already exists"):
        product(model, z, d, f, label="p")
    assert model.num_rows == before


def test_bad_arguments_are_named():
    model, x, z, f, _ = base_model("mixed")
    (d,) = deltas_for(model, 1)
    with pytest.raises(ModelError, match="delta 'x' must be a binary column"):
        product(model, z, x, f, label="p")
    with pytest.raises(ModelError, match="f must not contain the column 'z'"):
        product(model, z, d, f + z, label="p")
    with pytest.raises(ModelError, match="same column twice"):
        product_all(model, z, [d, d], f, label="p")
    with pytest.raises(ModelError, match="at least one"):
        conditional_equality(model, z, f, [], label="p")
    assert model.num_rows == 0


# ----------------------------------------------------------------------------
# The piecewise-linear approximation (Fig. 3)
# ----------------------------------------------------------------------------


def cube(t: float) -> float:
    return t**3


def pwl_model(g, x_max: float, n: int, **kwargs):
    model = Model("pwl")
    x = model.add_column("x", 0.0, x_max)
    y = model.add_column("y", -INF, INF)
    pw = piecewise_linear(model, x, y, g, x_max, n, name="g", provenance="test", **kwargs)
    return model, x, y, pw


def solve_milp(model: Model, objective_var, sense: int):
    """scipy's MILP on the model, minimising sense·objective_var (sense = ±1)."""
    mf = model.matrix()
    c = np.zeros(mf.n)
    c[objective_var.index] = sense
    return milp(
        c,
        constraints=LinearConstraint(mf.A, mf.row_lower, mf.row_upper),
        bounds=Bounds(mf.col_lower, mf.col_upper),
        integrality=mf.integrality,
        options={"mip_rel_gap": 0.0},
    )


def test_breakpoints_equally_spaced_on_the_y_axis():
    _, _, _, pw = pwl_model(cube, 2.0, 4)
    np.testing.assert_allclose(pw.breakpoints_y, [0, 2, 4, 6, 8])
    np.testing.assert_allclose(pw.breakpoints_x, np.cbrt([0, 2, 4, 6, 8]), rtol=1e-13)
    for i in range(4):
        x0, x1 = pw.breakpoints_x[i : i + 2]
        y0, y1 = pw.breakpoints_y[i : i + 2]
        assert pw.slopes[i] * x0 + pw.intercepts[i] == pytest.approx(y0, abs=1e-12)
        assert pw.slopes[i] * x1 + pw.intercepts[i] == pytest.approx(y1, abs=1e-12)
    _, _, _, exact = pwl_model(cube, 2.0, 4, g_inverse=np.cbrt)
    np.testing.assert_allclose(exact.breakpoints_x, pw.breakpoints_x, rtol=1e-13)


def test_columns_rows_and_z_bounds():
    model, x, y, pw = pwl_model(cube, 2.0, 3)
    names = model.column_names
    assert names[2:] == ["g_delta1", "g_delta2", "g_delta3", "g_z1", "g_z2", "g_z3"]
    assert model.num_rows == 6 * 3 + 2 == len(pw.rows)
    for i, z in enumerate(pw.zs):
        lo = pw.intercepts[i]  # secant at x = 0
        hi = pw.slopes[i] * 2.0 + pw.intercepts[i]  # at x = x_max
        assert model.bounds(z) == pytest.approx((min(0.0, lo), max(0.0, hi)))
    labels = model.row_labels
    assert labels[:4] == ["g.z1.r1", "g.z1.r2", "g.z1.r3", "g.z1.r4"]
    assert labels[12:14] == ["g.lo1.r1", "g.hi1.r1"] and labels[-2:] == ["g.onehot", "g.sum"]
    assert [r.rule for r in pw.lower_exclusions] == ["rule 19a"] * 3
    assert [r.rule for r in pw.upper_exclusions] == ["rule 19b"] * 3
    assert model.row("g.lo2.r1").provenance == (
        "test; nonlinear function approximation g, [z2 <= y1] -> [δ2 = 0]; rule 19a, row 1 of 1"
    )


def _expected(g_inv, g_max: float, n: int, xv: float) -> tuple[int, float]:
    """Region and secant value of the paper's construction, computed independently."""
    ys = [g_max * k / n for k in range(n + 1)]
    xs = [g_inv(yk) for yk in ys]
    for i in range(1, n + 1):
        if xs[i - 1] < xv < xs[i]:
            slope = (ys[i] - ys[i - 1]) / (xs[i] - xs[i - 1])
            return i, ys[i - 1] + slope * (xv - xs[i - 1])
    raise AssertionError(f"{xv} is a breakpoint")


@pytest.mark.parametrize(
    "g, g_inv, x_max, n",
    [(cube, np.cbrt, 2.0, 5), (math.sqrt, lambda v: v * v, 4.0, 4), (cube, np.cbrt, 3.0, 1)],
    ids=["cube_convex", "sqrt_concave", "one_region"],
)
def test_milp_picks_the_region_and_the_secant_value(g, g_inv, x_max, n):
    model, x, y, pw = pwl_model(g, x_max, n)
    rng = np.random.default_rng(5)
    xs = list(rng.uniform(0.0, x_max, 5))
    xs += [0.5 * (a + b) for a, b in zip(pw.breakpoints_x[:-1], pw.breakpoints_x[1:], strict=True)]
    for xv in xs:
        fix(model, x, xv)
        region, want = _expected(g_inv, g(x_max), n, xv)
        assert pw.region_of(xv) == region and pw.value(xv) == pytest.approx(want, rel=1e-12)
        for sense in (1, -1):  # min y and max y: y is pinned to one value
            res = solve_milp(model, y, sense)
            assert res.status == 0, f"x={xv}: {res.message}"
            assert res.x[y.index] == pytest.approx(want, abs=1e-6), f"x={xv}, sense={sense}"
            on = [i + 1 for i, d in enumerate(pw.deltas) if res.x[d.index] > 0.5]
            assert on == [region], f"x={xv}"


@pytest.mark.parametrize("eps", [0.01, 0.1])
def test_piecewise_rows_are_those_of_product_and_the_exclusion_rules(eps):
    """piecewise_linear writes its rule 1, 19a and 19b rows for every region at once, through
    the same tables as product(), nonpositive_implies_off() and nonnegative_implies_off(): with
    the same m and M they must write the same rows, to the last bit. (The single rules want
    ε > 0; piecewise_linear's default ε = 0 only drops the ε terms.)"""
    model = Model("pwl")
    x = model.add_column("x", 0.5, 2.0)  # x's lower bound off 0: rule 1's m is not 0
    y = model.add_column("y", -INF, INF)
    pw = piecewise_linear(model, x, y, cube, 2.0, 4, name="g", eps=eps)
    twin = Model("twin")  # the same columns and bounds, rows written by the single rules
    for col in model.columns():
        twin.add_column(col.name, col.lower, col.upper, kind=col.kind)

    def rows_of(m: Model, indices: list[int]) -> list[tuple[float, float, list]]:
        return [(m.row(i).lower, m.row(i).upper, list(m.row(i).coefficients.items()))
                for i in indices]

    tx = twin.var("x")
    for i in range(4):
        d, z = twin.var(pw.deltas[i].name), twin.var(pw.zs[i].name)
        secant = float(pw.slopes[i]) * tx + float(pw.intercepts[i])
        single = product(twin, z, d, secant, label=f"p{i}")
        assert rows_of(model, pw.products[i].rows) == rows_of(twin, single.rows)
        assert (pw.products[i].m, pw.products[i].M) == (single.m, single.M)
        # the approximation cleans the round-off out of its exclusions' m and M: the same
        # constants go to the single rules
        low_pw, high_pw = pw.lower_exclusions[i], pw.upper_exclusions[i]
        low = nonpositive_implies_off(twin, d, z - float(pw.breakpoints_y[i]), label=f"lo{i}",
                                      eps=eps, bounds=(low_pw.m, low_pw.M))
        assert rows_of(model, low_pw.rows) == rows_of(twin, low.rows)
        high = nonnegative_implies_off(twin, d, z - float(pw.breakpoints_y[i + 1]),
                                       label=f"hi{i}", eps=eps, bounds=(high_pw.m, high_pw.M))
        assert rows_of(model, high_pw.rows) == rows_of(twin, high.rows)


def test_breakpoints_belong_to_both_neighbouring_regions_by_default():
    """ε = 0 (the default): regions are closed, a breakpoint is feasible in either region and
    both give the same y; the domain's ends are feasible too."""
    model, x, y, pw = pwl_model(cube, 2.0, 3)
    assert pw.eps == 0.0
    for k in range(4):
        fix(model, x, pw.breakpoints_x[k])
        for region in {max(k, 1), min(k + 1, 3)}:
            for d in pw.deltas:
                model.set_bounds(d, 0.0, 1.0)
            model.set_bounds(pw.deltas[region - 1], 1.0, 1.0)
            res = solve_milp(model, y, 1)
            assert res.status == 0, f"breakpoint {k}, region {region}: {res.message}"
            assert res.x[y.index] == pytest.approx(pw.breakpoints_y[k], abs=1e-6)


def test_breakpoints_are_excluded_up_to_a_positive_eps():
    """With ε > 0: at x_k exactly no region is allowed; at x_k ∓ 3ε/a the neighbouring one is."""
    model, x, y, pw = pwl_model(cube, 2.0, 3, eps=0.01)
    for k in range(4):
        fix(model, x, pw.breakpoints_x[k])
        assert solve_milp(model, y, 1).status == 2, f"breakpoint {k} should be infeasible"
    for k in range(1, 3):
        left = pw.breakpoints_x[k] - 3 * pw.eps / pw.slopes[k - 1]
        right = pw.breakpoints_x[k] + 3 * pw.eps / pw.slopes[k]
        for xv, region in ((left, k), (right, k + 1)):
            fix(model, x, xv)
            res = solve_milp(model, y, 1)
            assert res.status == 0
            assert res.x[pw.deltas[region - 1].index] == pytest.approx(1.0)
            assert res.x[y.index] == pytest.approx(pw.value(xv), abs=1e-6)


def test_max_error_shrinks_as_n_grows_and_matches_a_dense_sample():
    errors = []
    for n in (1, 2, 4, 8, 16):
        _, _, _, pw = pwl_model(cube, 2.0, n)
        err = pw.max_error()
        grid = np.linspace(0.0, 2.0, 20001)
        dense = max(abs(cube(t) - pw.value(t)) for t in grid)
        assert dense <= err <= dense * (1 + 1e-4) + 1e-12
        errors.append(err)
    assert all(b < a for a, b in zip(errors, errors[1:], strict=False)), errors
    # N = 1: the chord 4x through (0, 0) and (2, 8); error max at x = 2/√3.
    assert errors[0] == pytest.approx(4 * 2 / math.sqrt(3) - (2 / math.sqrt(3)) ** 3, rel=1e-9)


def test_g_with_positive_value_at_zero_starts_the_y_grid_there():
    _, _, _, pw = pwl_model(math.exp, 1.0, 4, g_inverse=math.log)
    np.testing.assert_allclose(pw.breakpoints_y, 1 + (math.e - 1) * np.arange(5) / 4)


def test_premade_columns_are_used_and_bounded():
    model = Model()
    x = model.add_column("x", 0.0, 2.0)
    y = model.add_column("y", 0.0, 8.0)
    ds = [model.add_binary(f"delta{12 + i}") for i in range(3)]
    zs = [model.add_column(f"x{40 + i}", 0.0, INF) for i in range(3)]
    pw = piecewise_linear(model, x, y, cube, 2.0, 3, name="n3", deltas=ds, zs=zs)
    assert pw.deltas == ds and pw.zs == zs and model.num_columns == 8
    for i, z in enumerate(zs):
        assert model.bounds(z) == pytest.approx(
            (min(0.0, pw.intercepts[i]), max(0.0, pw.slopes[i] * 2 + pw.intercepts[i]))
        )


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"g": lambda t: 1 - t}, "strictly increasing"),
        ({"g": lambda t: (t - 1) ** 2}, "strictly increasing"),
        ({"n_regions": 0}, "at least 1"),
        ({"x_max": -1.0}, "x_max"),
        ({"eps": 2.0}, "eps"),
        ({"g_inverse": lambda v: v}, "g_inverse"),
        ({"deltas": []}, "deltas given"),
    ],
)
def test_piecewise_linear_rejects_bad_input(kwargs, match):
    model = Model()
    x = model.add_column("x", 0.0, 2.0)
    y = model.add_column("y", 0.0, 8.0)
    args = {"g": cube, "x_max": 2.0, "n_regions": 3, **kwargs}
    with pytest.raises(ModelError, match=match):
        piecewise_linear(model, x, y, name="g", **args)
    assert model.num_rows == 0


def test_piecewise_linear_needs_a_bounded_x():
    model = Model()
    x = model.add_column("speed_x", 0.0, INF)
    y = model.add_column("y", 0.0, 8.0)
    with pytest.raises(UnboundedExpressionError, match="'speed_x'"):
        piecewise_linear(model, x, y, cube, 2.0, 3, name="g")
    assert model.num_rows == 0 and model.num_columns == 2


# --- approximations exact at given points (tangents), and forbidden combinations -------------


def _pow15(v):
    return v**1.5


def _pow15_slope(v):
    return 1.5 * v**0.5


def test_tangent_breakpoints_envelope_is_exact_at_the_points_and_below_g_elsewhere():
    points = np.array([3.0, 7.5, 8.0, 20.0])
    xs, ys = rules.tangent_breakpoints(points, 25.0, 9, _pow15, _pow15_slope)
    assert len(xs) == len(ys) == 10 and xs[0] == 0.0 and xs[-1] == 25.0
    assert np.all(np.diff(xs) > 0) and np.all(np.diff(ys) > 0)
    m = Model("t")
    x = m.add_column("x", 0.0, 25.0)
    y = m.add_column("y", -100.0, 200.0)
    pwl = rules.piecewise_linear(m, x, y, _pow15, 25.0, 9, name="g", breakpoints=xs,
                                 breakpoint_values=ys)
    for a in points:  # exact at each given point, which lies inside a region
        assert pwl.value(a) == pytest.approx(a**1.5, rel=1e-12)
        assert not np.any(np.isclose(xs, a, rtol=1e-9, atol=0))
    grid = np.linspace(0.0, 25.0, 2001)
    assert all(pwl.value(t) <= t**1.5 + 1e-9 for t in grid)  # a relaxation
    # The model agrees with the approximation at a fixed x: minimise and maximise y.
    for a in points:
        m.set_bounds(x, a, a)
        for sense in ("minimize", "maximize"):
            m.set_objective(y, sense)
            res = solve(m)
            assert res.status == "optimal" and res.objective == pytest.approx(a**1.5, rel=1e-7)


def test_tangent_breakpoints_refuse_too_many_points_and_bad_order():
    with pytest.raises(ModelError, match="tangent points for 2 regions"):
        rules.tangent_breakpoints([1.0, 2.0, 3.0], 5.0, 2, _pow15, _pow15_slope)
    with pytest.raises(ModelError, match="increase strictly"):
        rules.tangent_breakpoints([2.0, 1.0], 5.0, 2, _pow15, _pow15_slope)


def test_tangent_points_merge_close_values_and_check_the_domain():
    pts = rules.tangent_points([5.0, 1.0, 1.0 + 1e-9, 3.0, 3.0])
    assert pts.tolist() == [1.0, 3.0, 5.0]
    with pytest.raises(ModelError, match="must lie in"):
        rules.tangent_points([0.0, 1.0])
    with pytest.raises(ModelError, match="must lie in"):
        rules.tangent_points([2.0], 1.0)


def test_tangent_envelope_is_exact_at_its_points_and_refines():
    m = Model("t")
    x = m.add_column("x", 0.0, 10.0)
    y = m.add_column("y", -50.0, 100.0)
    env = rules.tangent_envelope(m, x, y, _pow15, _pow15_slope, [2.0, 6.0], name="eq60")
    assert m.row_labels[-2:] == ["eq60.t1", "eq60.t2"]
    assert env.is_exact_at(2.0) and env.is_exact_at(6.0) and not env.is_exact_at(4.0)
    m.set_objective(y, "minimize")
    for a, exact in ((2.0, True), (6.0, True), (4.0, False)):
        m.set_bounds(x, a, a)
        res = solve(m)
        assert res.status == "optimal"
        assert res.objective <= a**1.5 + 1e-9  # never above g: a relaxation
        assert (res.objective == pytest.approx(a**1.5, rel=1e-9)) is exact
    env.add_point(m, 4.0)
    assert env.is_exact_at(4.0) and m.row_labels[-1] == "eq60.t3"
    assert solve(m).objective == pytest.approx(8.0, rel=1e-9)
    row = m.row(m.row_labels.index("eq60.t3"))
    assert row.meta["rule"] == "tangent" and row.meta["point"] == 4.0


def test_max_secant_error_bounds_the_error_everywhere():
    m = Model("t")
    x = m.add_column("x", 0.0, 40.0)
    y = m.add_column("y", 0.0, 300.0)
    pwl = rules.piecewise_linear(m, x, y, _pow15, 40.0, 7, name="g",
                                 g_inverse=lambda v: v ** (2 / 3))
    bound = pwl.max_secant_error(lambda s: (s / 1.5) ** 2)
    grid = np.linspace(0.0, 40.0, 20001)
    errors = np.array([pwl.value(t) - t**1.5 for t in grid])
    assert errors.max() <= bound and bound <= errors.max() * (1 + 1e-6) + 1e-9
    part = pwl.max_secant_error(lambda s: (s / 1.5) ** 2, (20.0, 40.0))
    inside = errors[grid >= 20.0].max()
    assert inside <= part < bound


def test_region_errors_are_the_largest_error_of_each_region_on_a_fine_grid():
    m = Model("t")
    x = m.add_column("x", 0.0, 40.0)
    y = m.add_column("y", 0.0, 300.0)
    pwl = rules.piecewise_linear(m, x, y, _pow15, 40.0, 7, name="g",
                                 g_inverse=lambda v: v ** (2 / 3))
    errors = pwl.region_errors(lambda s: (s / 1.5) ** 2)
    for i, claimed in enumerate(errors):
        t = np.linspace(pwl.breakpoints_x[i], pwl.breakpoints_x[i + 1], 4001)
        seen = np.max(np.abs(t**1.5 - pwl.values(t)))
        assert seen <= claimed * (1 + 1e-12) and seen >= claimed * (1 - 1e-6)
    assert errors.max() == pytest.approx(pwl.max_error(), rel=1e-9)


def test_convex_line_errors_for_lines_that_cross_g():
    """A line that is neither secant nor tangent: the error is largest at an end or at the
    deepest point below, whichever is larger."""
    lo, hi = np.array([0.0, 1.0]), np.array([4.0, 9.0])
    slopes, intercepts = np.array([1.0, 3.0]), np.array([0.5, -2.0])
    errors = rules.convex_line_errors(lambda v: v**2, lambda s: s / 2.0, lo, hi, slopes,
                                      intercepts)
    for i in range(2):
        t = np.linspace(lo[i], hi[i], 100001)
        seen = np.max(np.abs(t**2 - (slopes[i] * t + intercepts[i])))
        assert errors[i] == pytest.approx(seen, rel=1e-8)


def test_vector_regions_and_values_agree_with_the_scalar_ones():
    m = Model("t")
    x = m.add_column("x", 0.0, 25.0)
    y = m.add_column("y", 0.0, 200.0)
    pwl = rules.piecewise_linear(m, x, y, _pow15, 25.0, 5, name="g")
    t = np.concatenate((np.linspace(0.0, 25.0, 101), pwl.breakpoints_x))
    assert pwl.regions_of(t).tolist() == [pwl.region_of(v) for v in t]
    assert pwl.values(t).tolist() == [pwl.value(v) for v in t]
    with pytest.raises(ValueError, match="outside the domain"):
        pwl.regions_of(np.array([1.0, 26.0]))


def test_envelope_pieces_are_the_largest_tangent_and_tangent_breakpoints_their_ends():
    m = Model("t")
    x = m.add_column("x", 0.0, 30.0)
    y = m.add_column("y", -50.0, 200.0)
    env = rules.tangent_envelope(m, x, y, _pow15, _pow15_slope, [20.0, 3.0], name="e")
    env.add_point(m, 9.0)
    xs, slopes, intercepts = env.pieces(30.0)
    assert xs[0] == 0.0 and xs[-1] == 30.0 and np.all(np.diff(xs) > 0)
    assert slopes.tolist() == [_pow15_slope(a) for a in (3.0, 9.0, 20.0)]
    t = np.linspace(0.0, 30.0, 3001)
    i = np.clip(np.searchsorted(xs, t, side="right"), 1, 3) - 1
    np.testing.assert_allclose(slopes[i] * t + intercepts[i], [env.value(v) for v in t],
                               rtol=1e-13, atol=1e-12)
    bx, by = rules.tangent_breakpoints([3.0, 9.0, 20.0], 30.0, 3, _pow15, _pow15_slope)
    assert bx.tolist() == xs.tolist()
    assert by[1:].tolist() == (slopes * xs[1:] + intercepts).tolist()


def test_forbid_combination_is_exact_on_one_hot_batteries():
    m = Model("t")
    p = m.add_binary("p")
    q = m.add_binary("q")
    bs = [m.add_binary(f"b{k}") for k in range(3)]
    m.add_row(LinExpr.sum(bs), "==", 1, label="onehot")
    row = rules.forbid_combination(m, [p, q], [bs[0], bs[2]], label="no")
    assert row >= 0 and m.row(row).meta["rule"] == "forbidden combination"
    assert rules.forbid_combination(m, [p, q], [], label="none") == -1
    for bits in itertools.product((0, 1), repeat=2):
        for k in range(3):
            point = np.zeros(m.num_columns)
            point[[p.index, q.index]] = bits
            point[bs[k].index] = 1.0
            allowed = not (all(bits) and k in (0, 2))
            assert (not m.violations(point)) is allowed, (bits, k)
    with pytest.raises(ModelError):
        rules.forbid_combination(m, [p], [p], label="same")
