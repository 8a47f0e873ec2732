"""c-MIR cuts (milp/bnb/mir.py): a flow cover found through variable bounds, validity of
every cut on small random models by enumeration, and the optimum unchanged in the search."""

import itertools

import numpy as np
import pytest
from scipy.optimize import linprog

from milp import LinExpr, Model
from milp.bnb import solve
from milp.bnb.mir import MirSeparator
from milp.bnb.problem import build_problem
from milp.oracle import solve as oracle_solve
from milp.relax import make_lp_backend

INT_TOL = 1e-6


def separator(p):
    is_int = np.zeros(p.n, dtype=bool)
    is_int[p.int_idx] = True
    return MirSeparator(p.data.A, p.data.row_lower, p.data.row_upper, p.lower, p.upper, is_int)


def fixed_charge_model() -> Model:
    """Demand 5 met by two arcs of capacity 4, each opened at cost 1: the LP opens 1.25 arcs
    in all (y = 5/4 split), the integer optimum opens 2."""
    m = Model("fixed_charge")
    x = [m.add_column(f"x{i}", 0, 10) for i in range(2)]
    y = [m.add_binary(f"y{i}") for i in range(2)]
    m.add_row(x[0] + x[1], ">=", 5, label="demand")
    for i in range(2):
        m.add_row(x[i] - 4 * y[i], "<=", 0, label=f"open{i}")
    m.set_objective(y[0] + y[1])
    return m


def test_a_flow_cover_comes_from_the_variable_bounds():
    p = build_problem(fixed_charge_model(), INT_TOL)
    sep = separator(p)
    assert sorted(sep.vb_col.tolist()) == [0, 1] and np.all(sep.vb_upper)
    assert np.allclose(sep.vb_v, 4.0) and np.allclose(sep.vb_d, 0.0)
    lp = make_lp_backend("highspy", p.data)
    r = lp.solve(p.lower, p.upper)
    assert r.objective == pytest.approx(1.25)
    cuts = sep.separate(r.x, 10)
    assert cuts
    cols, coefs, rhs = cuts[0]
    assert float(coefs @ r.x[cols]) > rhs + 1e-4  # it cuts the LP point off
    # With the cut, the LP bound is the integer optimum.
    A = np.zeros((1, p.n))
    A[0, cols] = coefs
    rows = p.data.A.toarray()  # demand (>= 5), then the two capacity rows (<= 0)
    with_cut = linprog(p.data.cost, A_ub=np.vstack([rows[1:], -rows[:1], A]),
                       b_ub=np.r_[p.data.row_upper[1:], -p.data.row_lower[:1], rhs],
                       bounds=list(zip(p.lower, p.upper, strict=True)), method="highs")
    assert with_cut.fun == pytest.approx(2.0, abs=1e-6)


def test_the_search_proves_the_fixed_charge_optimum_at_the_root():
    r = solve(fixed_charge_model(), progress_interval=None, gomory_cuts=False)
    assert r.status == "optimal" and r.objective == pytest.approx(2.0)
    assert r.stats["mir_cuts"] >= 1 and r.nodes == 1


def random_flow_model(seed: int) -> Model:
    """Arcs with capacities switched on by binaries, a few demand rows over them, one
    general integer in a side row: small enough to enumerate."""
    rng = np.random.default_rng(seed)
    m = Model(f"flow{seed}")
    k = int(rng.integers(3, 5))
    x = [m.add_column(f"x{i}", 0, float(rng.integers(5, 15))) for i in range(k)]
    y = [m.add_binary(f"y{i}") for i in range(k)]
    w = m.add_column("w", 0, 3, kind="integer")
    for i in range(k):
        cap = float(rng.integers(2, 9))
        m.add_row(x[i] - cap * y[i], "<=", 0, label=f"cap{i}")
    for r in range(2):
        sel = rng.choice(k, size=int(rng.integers(2, k + 1)), replace=False)
        demand = float(np.round(rng.uniform(2, 9), 1))
        m.add_row(LinExpr.sum(x[int(i)] for i in sel) + 0.5 * w, ">=", demand,
                  label=f"demand{r}")
    m.add_row(w + y[0] + y[1], "<=", 3, label="side")
    m.set_objective(LinExpr.sum(float(rng.integers(2, 9)) * v for v in y)
                    + LinExpr.sum(float(rng.uniform(0.1, 1)) * v for v in x) + 1.5 * w)
    return m


@pytest.mark.parametrize("seed", range(10))
def test_every_cut_holds_for_every_integer_point(seed):
    """The cuts of the root LP point, checked against each integer assignment's continuous
    region: the cut's largest left-hand side there is at most its right-hand side."""
    p = build_problem(random_flow_model(seed), INT_TOL)
    lp = make_lp_backend("highspy", p.data)
    r = lp.solve(p.lower, p.upper)
    if r.status != "optimal":
        pytest.skip("root LP not optimal")
    cuts = separator(p).separate(r.x, 50)
    A = p.data.A.toarray()
    rl, ru = p.data.row_lower, p.data.row_upper
    A_ub = np.vstack([A[np.isfinite(ru)], -A[np.isfinite(rl)]])
    b_ub = np.concatenate([ru[np.isfinite(ru)], -rl[np.isfinite(rl)]])
    ranges = [range(int(p.lower[j]), int(p.upper[j]) + 1) for j in p.int_idx]
    feasible = 0
    for point in itertools.product(*ranges):
        lo, hi = p.lower.copy(), p.upper.copy()
        lo[p.int_idx] = hi[p.int_idx] = point
        for cols, coefs, rhs in cuts:
            c = np.zeros(p.n)
            c[cols] = -coefs  # maximise the cut's left-hand side
            res = linprog(c, A_ub=A_ub, b_ub=b_ub, bounds=list(zip(lo, hi, strict=True)),
                          method="highs")
            if res.status == 2:
                break  # no continuous completion: not a feasible point
            assert res.status == 0
            assert -res.fun <= rhs + 1e-7 * max(1.0, abs(rhs)), (seed, point)
        else:
            feasible += 1
    if not cuts:
        pytest.skip("no cut at this root")
    assert feasible > 0


@pytest.mark.parametrize("seed", range(10))
def test_the_optimum_is_the_same_with_and_without(seed):
    model = random_flow_model(seed)
    on = solve(model, progress_interval=None)
    off = solve(model, progress_interval=None, mir_cuts=False)
    oracle = oracle_solve(model)
    assert on.status == off.status == oracle.status
    if oracle.status == "optimal":
        assert on.objective == pytest.approx(oracle.objective, rel=1e-7, abs=1e-7)
        assert off.objective == pytest.approx(oracle.objective, rel=1e-7, abs=1e-7)
