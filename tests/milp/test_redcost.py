"""Reduced-cost bound tightening (milp.bnb.redcost): the rule by hand, its validity against
enumeration, and the root's duals reused for the whole tree at new incumbents."""

import itertools

import numpy as np
import scipy.sparse as sp

from milp import LinExpr, Model
from milp.bnb import solve
from milp.bnb.redcost import RootDuals, tighten
from milp.relax import HighsBackend, LPData


def test_tighten_by_hand():
    # z = 10, T = 17: 7 units of room. Column 0 at its lower bound 0 with d = 3 may rise 2
    # steps; column 1 at its upper bound 5 with d = −2 may fall 3; column 2 is basic (d = 0)
    # and column 3 is off its bounds: both stay.
    x = np.array([0.0, 5.0, 1.5, 2.5])
    d = np.array([3.0, -2.0, 0.0, 4.0])
    lower, upper = np.zeros(4), np.full(4, 5.0)
    t = tighten(10.0, d, x, lower, upper, np.arange(4), 17.0)
    assert t is not None
    assert list(t.cols) == [0, 1]
    assert list(t.lower) == [0.0, 2.0]
    assert list(t.upper) == [2.0, 5.0]
    # What is cut off: column 0 at 3 (value >= 10 + 3·3 = 19) or column 1 at 1 (>= 18).
    assert t.cut_value == 18.0
    assert tighten(10.0, d, x, lower, upper, np.arange(4), 10.0) is None  # no room


def test_every_better_integer_point_keeps_the_tightened_bounds():
    rng = np.random.default_rng(3)
    checked = moved = 0
    for _ in range(40):
        m, n = 3, 4
        A = sp.csr_matrix(rng.integers(-3, 4, (m, n)).astype(float))
        ru = rng.integers(2, 9, m).astype(float)
        cost = rng.integers(1, 6, n).astype(float) * rng.choice([-1.0, 1.0], n)
        lower, upper = np.zeros(n), np.full(n, 3.0)
        data = LPData(A, np.full(m, -np.inf), ru, cost, lower, upper)
        r = HighsBackend(data).solve(lower, upper)
        if r.status != "optimal":
            continue
        points = [np.array(p, float) for p in itertools.product(range(4), repeat=n)]
        feasible = [p for p in points if np.all(A @ p <= ru + 1e-9)]
        values = sorted({float(cost @ p) for p in feasible})
        for threshold in values[1:4]:
            t = tighten(r.objective, r.reduced_costs, r.x, lower, upper, np.arange(n),
                        threshold)
            if t is None:
                continue
            moved += 1
            for p in feasible:
                if cost @ p < threshold:
                    checked += 1
                    assert np.all(p[t.cols] >= t.lower - 1e-9)
                    assert np.all(p[t.cols] <= t.upper + 1e-9)
                else:
                    # a point cut off is worth at least the reported value
                    off = (p[t.cols] < t.lower) | (p[t.cols] > t.upper)
                    if off.any():
                        assert cost @ p >= t.cut_value - 1e-9
    assert moved > 10 and checked > 50


def test_root_duals_tighten_for_a_new_threshold():
    x = np.array([0.0, 1.0])
    duals = RootDuals(0.0, np.array([2.0, 0.0]), x, np.zeros(2), np.full(2, 9.0))
    # Column 0 at 0 with d = 2: one step under T = 3, two under T = 5; column 1 is basic.
    assert list(duals.tighten(np.arange(2), 3.0).upper) == [1.0]
    assert list(duals.tighten(np.arange(2), 5.0).upper) == [2.0]


def general_integer_knapsacks(seed: int) -> Model:
    """Two knapsack rows over general integers, with a fixed charge: a tree that finds
    better incumbents as it goes, so the root's duals are used more than once."""
    rng = np.random.default_rng(seed)
    m = Model(f"gik{seed}")
    n = 12
    xs = [m.add_column(f"x{i}", 0, 6, "integer") for i in range(n)]
    ys = [m.add_binary(f"y{i}") for i in range(n)]
    for i in range(n):
        m.add_row(xs[i] - 6 * ys[i], "<=", 0, label=f"link{i}")
    for k in range(2):
        w = rng.integers(3, 20, n)
        m.add_row(LinExpr.sum(int(wi) * x for wi, x in zip(w, xs, strict=True)), "<=",
                  int(w.sum()), label=f"cap{k}")
    v = rng.integers(4, 30, n)
    f = rng.integers(5, 40, n)
    m.set_objective(LinExpr.sum(int(vi) * x - int(fi) * y
                                for vi, fi, x, y in zip(v, f, xs, ys, strict=True)),
                    "maximize")
    return m


def test_root_reduced_cost_fixing_keeps_the_optimum():
    from milp.oracle import solve_highspy

    used = 0
    for seed in range(6):
        model = general_integer_knapsacks(seed)
        ours = solve(model, presolve=False, cuts=False)
        ref = solve_highspy(model)
        assert ours.status == ref.status == "optimal"
        assert abs(ours.objective - ref.objective) <= 1e-9 * max(1.0, abs(ref.objective))
        used += ours.stats["root_reduced_cost_fixings"]
    assert used > 0
