"""Gomory mixed-integer cuts (milp/bnb/gomory.py) and the tableau they are read from."""

import itertools
from pathlib import Path

import numpy as np
import pytest

from milp import LinExpr, Model
from milp.bnb import solve
from milp.bnb.cuts import add_root_cuts
from milp.bnb.problem import build_problem
from milp.mps import read_mps
from milp.oracle import solve as oracle_solve
from milp.relax import HighsBackend, Tableau

MIPLIB = Path(__file__).resolve().parents[3] / "shared" / "miplib3"


def random_integer_model(seed: int, n: int = 5, rows: int = 3, upper: int = 3, mixed: bool = False):
    """Integer columns in [0, upper], ``rows`` random rows; with ``mixed`` two continuous
    columns in [0, 4] join the rows."""
    rng = np.random.default_rng(seed)
    m = Model(f"int_{seed}")
    xs = [m.add_column(f"x{j}", 0, upper, kind="integer") for j in range(n)]
    zs = [m.add_column(f"z{j}", 0, 4) for j in range(2)] if mixed else []
    cols = xs + zs
    for i in range(rows):
        w = rng.integers(-5, 9, len(cols)).astype(float) + rng.uniform(-0.5, 0.5, len(cols))
        expr = LinExpr({j: float(w[j]) for j in range(len(cols))})
        m.add_row(expr, "<=", float(np.abs(w).sum() * rng.uniform(0.3, 0.6)), label=f"r{i}")
    c = rng.integers(1, 10, len(cols)).astype(float) + rng.uniform(0, 1, len(cols))
    m.set_objective(LinExpr.sum(-float(c[j]) * cols[j] for j in range(len(cols))))
    return m


def cut_rows(m: Model, rc):
    d = rc.problem.data
    return d.A[m.num_rows :], d.row_upper[m.num_rows :]


def test_tableau_rows_vanish_on_every_point_and_pick_out_their_basic_variable():
    m = random_integer_model(3, n=6, rows=4)
    p = build_problem(m, 1e-6)
    be = HighsBackend(p.data)
    r = be.solve(p.lower, p.upper)
    assert r.status == "optimal"
    tab = be.tableau()
    assert tab is not None and tab.basic.size == p.data.m
    rng = np.random.default_rng(0)
    points = rng.normal(size=(5, p.n))
    for position, k in enumerate(tab.basic.tolist()):
        alpha = tab.row(position)
        var = k if k >= 0 else p.n + (-1 - k)
        assert alpha[var] == pytest.approx(1.0 if k >= 0 else -1.0)
        others = np.array([j if j >= 0 else p.n + (-1 - j) for j in tab.basic if j != k])
        assert np.allclose(alpha[others], 0.0, atol=1e-9)
        assert tab.status[var] == Tableau.BASIC
        for x in points:  # alpha·(x, A x) = 0 for every x, not only the LP optimum
            assert alpha @ np.concatenate([x, p.data.A @ x]) == pytest.approx(0.0, abs=1e-9)



def test_tableau_statuses_are_highs_own_basis_statuses():
    import highspy

    ours = {highspy.HighsBasisStatus.kLower: Tableau.AT_LOWER,
            highspy.HighsBasisStatus.kUpper: Tableau.AT_UPPER,
            highspy.HighsBasisStatus.kBasic: Tableau.BASIC}
    kinds = set()
    for seed in range(6):
        p = build_problem(random_integer_model(seed, n=6, rows=4, mixed=True), 1e-6)
        be = HighsBackend(p.data)
        # Some columns at their upper bounds: a negative cost pushes them there.
        assert be.solve(p.lower, p.upper).status == "optimal"
        tab = be.tableau()
        basis = be._h.getBasis()
        want = [ours.get(s, Tableau.OTHER) for s in list(basis.col_status) + list(basis.row_status)]
        assert tab.status.tolist() == want
        kinds |= set(want)
    assert {Tableau.AT_LOWER, Tableau.AT_UPPER, Tableau.BASIC} <= kinds  # each kind was seen

def test_gomory_cuts_keep_every_integer_point_of_small_pure_integer_problems():
    total = 0
    for seed in range(10):
        m = random_integer_model(seed)
        p = build_problem(m, 1e-6)
        rc = add_root_cuts(p, "highspy", None, 1e-6)
        total += rc.gomory
        cuts, rhs = cut_rows(m, rc)
        mf = m.matrix()
        for point in itertools.product(range(4), repeat=5):
            x = np.array(point, dtype=float)
            if np.all(mf.A @ x <= mf.row_upper + 1e-9):
                assert np.all(cuts @ x <= rhs + 1e-9), (seed, point)
        if rc.cuts:
            assert rc.bound_after >= rc.bound_before - 1e-9
    assert total >= 10  # the test means something only if cuts were made


def test_gomory_cuts_keep_the_mixed_integer_optima_of_many_objectives():
    total = 0
    for seed in range(6):
        m = random_integer_model(seed, mixed=True)
        p = build_problem(m, 1e-6)
        rc = add_root_cuts(p, "highspy", None, 1e-6)
        total += rc.gomory
        cuts, rhs = cut_rows(m, rc)
        rng = np.random.default_rng(seed)
        for _ in range(15):
            c = rng.normal(size=p.n)
            m.set_objective(LinExpr({j: float(c[j]) for j in range(p.n)}))
            r = oracle_solve(m)
            assert r.status == "optimal"
            # every mixed-integer optimum, of any objective, is a point the cuts must keep
            assert np.all(cuts @ r.x <= rhs + 1e-7 * np.maximum(1.0, np.abs(rhs))), seed
    assert total >= 6


def test_gomory_cuts_can_be_turned_off_and_are_skipped_with_linprog():
    m = random_integer_model(1, n=6, rows=4)
    on = solve(m)
    off = solve(m, gomory_cuts=False)
    lin = solve(m, backend="linprog")
    assert on.objective == pytest.approx(off.objective) == pytest.approx(lin.objective)
    assert on.stats["gomory_cuts"] > 0
    assert off.stats["gomory_cuts"] == 0 and lin.stats["gomory_cuts"] == 0


@pytest.mark.skipif(not MIPLIB.is_dir(), reason="../shared/miplib3 is absent")
@pytest.mark.parametrize("name", ["p0033", "flugpl", "egout", "bell5", "vpm1", "p0201"])
def test_gomory_cuts_keep_the_miplib_optimum(name):
    m = read_mps(MIPLIB / f"{name}.mps.gz")
    p = build_problem(m, 1e-6)
    rc = add_root_cuts(p, "highspy", None, 1e-6)
    cuts, rhs = cut_rows(m, rc)
    r = oracle_solve(m)
    assert r.status == "optimal"
    assert rc.gomory > 0
    slack = rhs - cuts @ r.x
    assert np.all(slack >= -1e-6 * np.maximum(1.0, np.abs(rhs))), (name, slack.min())
    assert rc.bound_after > rc.bound_before


def test_a_trial_round_that_does_not_move_the_bound_leaves_no_gomory_row(monkeypatch):
    import milp.bnb.cuts as cuts_module

    m = random_integer_model(1, n=6, rows=4)
    p = build_problem(m, 1e-6)
    assert add_root_cuts(p, "highspy", None, 1e-6).gomory > 0
    # No gain is enough: the first GMI round is a failed trial, and is taken back out.
    monkeypatch.setattr(cuts_module, "GOMORY_MIN_GAIN", np.inf)
    rc = add_root_cuts(p, "highspy", None, 1e-6)
    assert rc.gomory == 0 and rc.gomory_dropped > 0
    assert rc.problem.data.m == m.num_rows + rc.cuts  # covers only
    assert rc.backend is not None and rc.backend.data.m == rc.problem.data.m
    r = rc.backend.solve(p.lower, p.upper)
    assert r.objective == pytest.approx(rc.bound_after)
    assert solve(m).objective == pytest.approx(oracle_solve(m).objective)


def test_truncating_rows_restores_the_basis_from_before_them():
    m = random_integer_model(2, n=6, rows=4)
    p = build_problem(m, 1e-6)
    be = HighsBackend(p.data)
    before = be.solve(p.lower, p.upper)
    rows = np.ones((1, p.n))
    be.add_rows(rows, np.array([-np.inf]), 0.5 * (rows @ before.x))
    cut = be.solve(p.lower, p.upper)
    assert cut.objective > before.objective + 1e-9  # the row bites
    be.truncate_rows(p.data.m, before.warm)
    again = be.solve(p.lower, p.upper)
    assert be.data.m == p.data.m
    assert again.objective == pytest.approx(before.objective)
    assert again.iterations == 0
