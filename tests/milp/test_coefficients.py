"""Coefficient tightening (milp.bnb.coefficients, the presolve's step 4).

- the tightened row has the same integer points as the old one within the box, by brute
  force over 3,000 random rows (binaries, general integers and columns on a grid);
- a big-M row ``x − M·y <= 0`` with x bounded by U becomes ``x − U·y <= 0``;
- the box a tightened row relies on becomes the problem's own bounds (a random model whose
  propagated bound came from the tightened row itself once lost that bound, and with it
  its answer);
- MIPLIB fixnet6's root LP bound, with the capacities a hundred times the flow: 1,201
  before, at least 3,000 after.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
import scipy.sparse as sp
from conftest import miplib3_folder
from test_random_suite import random_milp

from milp import Model
from milp.bnb import solve
from milp.bnb.coefficients import tighten_coefficients
from milp.bnb.presolve import presolve
from milp.bnb.problem import build_problem


def test_tightened_rows_keep_their_points_in_the_box():
    rng = np.random.default_rng(1)
    moved = 0
    for _ in range(3000):
        n = int(rng.integers(2, 5))
        binary = rng.random(n) < 0.6
        if not binary.any():
            binary[0] = True
        lo = np.where(binary, 0, rng.integers(-3, 2, n)).astype(float)
        hi = np.where(binary, 1, lo + rng.integers(0, 4, n)).astype(float)
        a = rng.integers(-9, 10, n).astype(float)
        a[a == 0] = 1
        b = float(rng.integers(-5, 15))
        upper_side = rng.random() < 0.5
        rl = np.array([-np.inf if upper_side else b])
        ru = np.array([b if upper_side else np.inf])
        A2, rl2, ru2, count, cols = tighten_coefficients(
            sp.csr_matrix(a.reshape(1, -1)), rl, ru, lo, hi, binary, 1e-6)
        moved += count
        a2 = A2.toarray()[0]
        if count:
            assert cols.tolist() == np.flatnonzero(a).tolist()
            # never a row that holds over the whole box (a redundant row is left alone)
            side = 1.0 if upper_side else -1.0
            assert (np.maximum(side * a * lo, side * a * hi).sum()
                    > (b if upper_side else -b))
        for x in itertools.product(*[np.arange(lo[j], hi[j] + 1) for j in range(n)]):
            x = np.array(x)
            before = rl[0] - 1e-9 <= a @ x <= ru[0] + 1e-9
            after = rl2[0] - 1e-9 <= a2 @ x <= ru2[0] + 1e-9
            assert before == after, (a, b, upper_side, a2, rl2, ru2, x)
    # the rule is at work, not only present (608 coefficients move here; 2,032 did before
    # redundant rows were left alone, most of them on rows no binary could violate)
    assert moved > 500


def test_a_big_m_comes_down_to_the_bound():
    A = sp.csr_matrix(np.array([[1.0, -1000.0]]))  # x − 1000·y <= 0, x in [0, 7]
    A2, rl, ru, count, _ = tighten_coefficients(
        A, np.array([-np.inf]), np.array([0.0]), np.array([0.0, 0.0]), np.array([7.0, 1.0]),
        np.array([False, True]), 1e-6)
    assert count == 1 and ru[0] == 0.0
    assert A2.toarray()[0, 1] == pytest.approx(-7.0, abs=1e-4)


def test_only_rows_with_a_continuous_column_are_tightened_when_the_mask_is_given():
    # 3·y1 + 9·y2 <= 6 (a knapsack whose y2 can shrink to 6 − 3) beside x − 1000·y4 <= 0
    # (a big-M row, x in [0, 7]); with the mask only the big-M row moves
    A = sp.csr_matrix(np.array([[0.0, 3.0, 9.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0, -1000.0]]))
    rl, ru = np.array([-np.inf, -np.inf]), np.array([6.0, 0.0])
    lo, hi = np.zeros(5), np.array([7.0, 1.0, 1.0, 1.0, 1.0])
    binary = np.array([False, True, True, True, True])
    _, _, _, every_row, _ = tighten_coefficients(A, rl, ru, lo, hi, binary, 1e-6)
    A2, _, _, mixed_only, _ = tighten_coefficients(A, rl, ru, lo, hi, binary, 1e-6,
                                                   continuous=~binary)
    assert every_row > mixed_only == 1
    assert A2.toarray()[0].tolist() == [0.0, 3.0, 9.0, 0.0, 0.0]  # the knapsack as it was
    assert A2.toarray()[1, 4] == pytest.approx(-7.0, abs=1e-4)


def test_a_row_the_box_satisfies_is_left_alone():
    # y + x <= 13 with x in [0, 5]: slack by 7 even at y = 1 (MIPLIB bell5's rows 84 and 85)
    A = sp.csr_matrix(np.array([[1.0, 1.0]]))
    _, _, ru, count, cols = tighten_coefficients(
        A, np.array([-np.inf]), np.array([13.0]), np.zeros(2), np.array([1.0, 5.0]),
        np.array([True, False]), 1e-6)
    assert count == 0 and ru[0] == 13.0 and cols.size == 0
    # at x <= 12.5 the row binds at y = 1 and y's coefficient comes down to 0.5
    A2, _, ru, count, _ = tighten_coefficients(
        A, np.array([-np.inf]), np.array([13.0]), np.zeros(2), np.array([1.0, 12.5]),
        np.array([True, False]), 1e-6)
    assert count == 1 and A2.toarray()[0, 0] == pytest.approx(0.5, abs=1e-4)


def test_the_box_a_tightened_row_relies_on_becomes_the_problems_own():
    # random_milp(115): a general integer in [-3, 3] that propagation puts in [0, 1] by
    # the very row that is tightened as if it were binary; without its bound the row
    # admitted x2 = -3, which the old row forbids
    m = random_milp(115)
    p = build_problem(m, 1e-6)
    red = presolve(p, 1e-6)
    assert red is not None and red.coefficients_tightened > 0
    r = solve(m, progress_interval=None)  # the final check raises on a violated row
    off = solve(m, progress_interval=None, presolve=False)
    assert r.status == off.status == "optimal"
    assert r.objective == pytest.approx(off.objective)


def test_a_fixed_charge_arc_model_gets_a_tighter_relaxation():
    m = Model("arcs")
    flows = [m.add_column(f"x{k}", 0, 1000) for k in range(3)]
    opens = [m.add_binary(f"y{k}") for k in range(3)]
    for x, y in zip(flows, opens, strict=True):
        m.add_row(x - 1000 * y, "<=", 0, label=f"cap_{x.name}")
    m.add_row(flows[0] + flows[1] + flows[2], "==", 10, label="demand")
    m.add_row(flows[0] + flows[1] + flows[2], "<=", 10, label="supply")
    m.set_objective(flows[0] + 2 * flows[1] + 3 * flows[2]
                    + 50 * opens[0] + 20 * opens[1] + 40 * opens[2])
    r = solve(m, progress_interval=None, cuts=False)
    assert r.status == "optimal" and r.objective == pytest.approx(40.0)  # arc 1 alone
    assert r.stats["presolve_coefficients_tightened"] == 3


@pytest.mark.skipif(not (miplib3_folder() / "fixnet6.mps.gz").is_file(),
                    reason="MIPLIB 3 is absent")
def test_fixnet6s_root_bound():
    from milp.mps import read_mps

    r = solve(read_mps(miplib3_folder() / "fixnet6.mps.gz"), node_limit=1, cuts=False,
              progress_interval=None)
    assert r.stats["presolve_coefficients_tightened"] > 300
    assert r.bound >= 3000  # the root LP's bound (no cuts): 1,201 without step 4
