"""Reduced-cost bound tightening (milp.bnb.redcost): the rule by hand and its validity
against enumeration."""

import itertools

import numpy as np
import scipy.sparse as sp

from milp.bnb.redcost import tighten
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
