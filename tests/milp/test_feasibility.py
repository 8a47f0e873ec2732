"""Feasibility that means what it says, and integer rows the engine can read.

- the absolute rule of :mod:`milp.feasibility` in ``Model.violations`` / ``check`` and in the
  search's acceptance of incumbents;
- the two models of issue 14 that the engine used to call optimal: infeasible;
- a seeded family of large-rhs integer models against an independent highspy solve;
- integer-infeasible equality systems ended fast by the presolve's lattice reasoning
  (a node limit, not a clock, makes a regression show);
- the lattice reasoning removes no integer point (enumeration over small boxes).
"""

from __future__ import annotations

import itertools
import json
import math
import subprocess
import sys
from collections import Counter

import numpy as np
import pytest

from milp import LinExpr, Model, SolutionViolationError
from milp.bnb import solve
from milp.bnb.lattice import integer_rows
from milp.bnb.problem import build_problem
from milp.feasibility import FEAS_TOL, INT_TOL, fractionality, row_excess
from milp.mps import write_mps

# -- the two models of the issue ---------------------------------------------------------


def half_rhs() -> Model:
    """min x + 2y s.t. x + y = 2000000.5, x, y integer in [0, 1e7]: no integer point."""
    m = Model("half_rhs")
    x = m.add_column("x", 0, 1e7, kind="integer")
    y = m.add_column("y", 0, 1e7, kind="integer")
    m.add_row(x + y, "==", 2000000.5, label="sum")
    m.set_objective(x + 2 * y)
    return m


def odd_rhs() -> Model:
    """min x + 3y s.t. 2x + 2y = 3000001, x <= 1e6, integers: no integer point."""
    m = Model("odd_rhs")
    x = m.add_column("x", 0, 1e6, kind="integer")
    y = m.add_column("y", 0, math.inf, kind="integer")
    m.add_row(2 * x + 2 * y, "==", 3000001, label="even")
    m.set_objective(x + 3 * y)
    return m


@pytest.mark.parametrize("build", [half_rhs, odd_rhs])
@pytest.mark.parametrize("options", [{}, {"heuristics": False}, {"cuts": False}])
def test_the_issue_models_are_infeasible(build, options):
    r = solve(build(), node_limit=100, **options)
    assert r.status == "infeasible", r.message
    assert r.x is None and r.bound == math.inf


@pytest.mark.parametrize("build", [half_rhs, odd_rhs])
def test_the_issue_models_are_infeasible_from_the_command_line(build, tmp_path):
    path = tmp_path / "model.mps"
    write_mps(build(), path)
    proc = subprocess.run([sys.executable, "-m", "milp", "solve", str(path), "--json",
                           "--node-limit", "100"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    data = json.loads(proc.stdout)
    assert data["status"] == "infeasible"
    assert data["objective"] is None and data["x"] is None


def test_violations_measure_the_activity_absolutely():
    m = half_rhs()
    # The points the old relative allowance (1e-6 · 2000000.5 ≈ 2) let through.
    for point in ((1999999.0, 0.0), (1999990.0, 10.0), (2000000.0, 0.0), (2000001.0, 0.0)):
        bad = m.violations(np.array(point))
        assert bad and bad[0][0].startswith("row sum"), point
        assert bad[0][1] == pytest.approx(abs(sum(point) - 2000000.5))
    # Within the absolute allowance, and just beyond it (x continuous for the occasion).
    c = Model("continuous")
    x = c.add_column("x", 0, 1e7)
    c.add_row(LinExpr.of(x), "==", 2000000.5, label="sum")
    assert not c.violations(np.array([2000000.5 + 0.9 * FEAS_TOL]))
    assert c.violations(np.array([2000000.5 + 3 * FEAS_TOL]))
    with pytest.raises(SolutionViolationError, match="row sum"):
        c.check(np.array([2000000.5 + 3 * FEAS_TOL]))
    # Bounds too, and a value that is not a number.
    b = Model("bounds")
    b.add_column("x", 0, 1e7)
    assert not b.violations(np.array([1e7 + 0.5 * FEAS_TOL]))
    assert b.violations(np.array([1e7 + 3 * FEAS_TOL]))[0][0] == "upper bound of x"
    assert b.violations(np.array([math.nan]))


def test_the_search_accepts_no_point_the_model_rejects():
    """Every incumbent goes through Problem.feasible: absolute, integral."""
    m = half_rhs()
    p = build_problem(m, INT_TOL)
    assert not p.feasible(np.array([1999990.0, 10.0]), FEAS_TOL)
    assert not p.feasible(np.array([1999999.5, 1.0]), FEAS_TOL)  # not integral
    c = odd_rhs()
    q = build_problem(c, INT_TOL)
    assert not q.feasible(np.array([1000000.0, 500000.0]), FEAS_TOL)  # off by 1 of 3000001
    assert q.feasible(np.array([1000000.0, 500000.5]), FEAS_TOL, int_tol=0.5)


def test_a_large_integral_optimum_is_not_pruned_by_round_off():
    """With an integral objective near 5e7, a node whose bound is one below the incumbent
    was pruned (1 − 1e-9 of slack rounds to 1 there); the point one better is found."""
    m = Model("large_integral_objective")
    ub = [1e8, 1e8, 1e7, 1e8]
    xs = [m.add_column(f"x{j}", 0, ub[j], kind="integer") for j in range(4)]
    rows = [([19, 2, 9, 12], "<=", 283202155), ([12, 4, 13, 17], "<=", 219732480),
            ([2, 10, 18, 9], ">=", 139530678)]
    for i, (a, sense, b) in enumerate(rows):
        m.add_row(LinExpr.sum(a[j] * xs[j] for j in range(4)), sense, b, label=f"r{i}")
    m.set_objective(LinExpr.sum(c * x for c, x in zip([9, 4, 7, 9], xs, strict=True)))
    witness = np.array([0.0, 6.0, 7751701.0, 0.0])  # a point of the model, checked here
    assert not m.violations(witness)
    r = solve(m, node_limit=1000)
    assert r.status == "optimal"
    assert r.objective <= m.objective_value(witness)
    assert not m.violations(r.x)


# -- a seeded family of large-rhs integer models, against highspy ------------------------

FAMILY_SEEDS = range(50)


def large_rhs_model(seed: int) -> tuple[Model, list[float]]:
    """2–4 integer columns with ranges 1e5–1e7 (some free below), 1–3 rows (equalities,
    ``<=``, ``>=``) with integer coefficients sharing a factor of 1, 2, 3 or 6 and right-hand
    sides from 1e5 to 1e9: from an integer point (feasible), that point's activity plus one
    (off the lattice when the factor is > 1), plus one half, or at random. Returns the model
    and its right-hand sides."""
    rng = np.random.default_rng(7_000 + seed)
    n = int(rng.integers(2, 5))
    m = Model(f"large_rhs_{seed}")
    hi = [float(10 ** rng.integers(5, 8)) for _ in range(n)]
    lo = [0.0 if rng.random() < 0.7 else -h for h in hi]
    for j in range(n):
        m.add_column(f"x{j}", lo[j], hi[j], kind="integer")
    point = np.array([float(rng.integers(lo[j] // 3, hi[j] // 3 + 1)) for j in range(n)])
    factor = int(rng.choice([1, 1, 2, 3, 6]))
    sides = []
    for i in range(int(rng.integers(1, 4))):
        a = (factor * rng.integers(1, 12, n) * rng.choice([-1, 1, 1], n)).astype(float)
        a[rng.random(n) < 0.2] = 0.0
        if not a.any():
            a[0] = float(factor)
        how = rng.choice(["point", "point", "off", "half", "random"])
        rhs = {"point": 0.0, "off": 1.0, "half": 0.5, "random": 0.0}[str(how)] + float(a @ point)
        if how == "random":
            rhs = float(rng.integers(10**5, 10**9)) * float(rng.choice([-1, 1]))
        if abs(rhs) < 1e5:
            rhs += math.copysign(1e5 * factor, rhs if rhs else 1.0)
        sides.append(rhs)
        sense = str(rng.choice(["==", "==", "<=", ">="]))
        m.add_row(LinExpr({j: float(a[j]) for j in range(n) if a[j]}), sense, rhs,
                  label=f"r{i}")
    c = rng.integers(-9, 10, n).astype(float)
    m.set_objective(LinExpr({j: float(c[j]) for j in range(n) if c[j]}),
                    "maximize" if rng.random() < 0.3 else "minimize")
    return m, sides


def test_large_rhs_family_agrees_with_an_independent_highspy_solve():
    pytest.importorskip("highspy")
    from milp.oracle import solve_highspy

    statuses: Counter[str] = Counter()
    sides, senses = [], Counter()
    wrong = []
    for seed in FAMILY_SEEDS:
        model, rhs = large_rhs_model(seed)
        sides += rhs
        senses.update(r.sense for r in model.rows())
        ours = solve(model, node_limit=2000, progress_interval=None)
        ref = solve_highspy(model)
        statuses[ref.status] += 1
        if ours.status != ref.status:
            wrong.append((seed, ours.status, ref.status, ours.message))
            continue
        if ref.status == "optimal":
            if abs(ours.objective - ref.objective) > 1e-9 * max(1.0, abs(ref.objective)):
                wrong.append((seed, ours.objective, ref.objective))
            mf = model.matrix()
            excess = row_excess(mf.A, mf.row_lower, mf.row_upper, ours.x)
            assert excess.max(initial=0.0) <= FEAS_TOL, seed
            assert fractionality(ours.x).max() <= INT_TOL, seed
    assert not wrong, wrong
    # The family means something: both verdicts, every sense, the whole range of sides.
    assert statuses["optimal"] >= 15 and statuses["infeasible"] >= 15, statuses
    assert min(senses.values()) >= 10 and len(senses) == 3, senses
    magnitudes = np.abs(sides)
    assert magnitudes.min() >= 1e5 and magnitudes.max() <= 1e9
    assert np.count_nonzero(magnitudes >= 1e8) >= 5 and np.count_nonzero(magnitudes < 1e6) >= 5


# -- integer-infeasible equality systems: proven, not searched ---------------------------


def wide_equalities(seed: int) -> Model:
    """3–6 integer columns in ranges of 1e6–1e9, 1–3 equalities whose coefficients share a
    factor 2–7 that one right-hand side lacks (the issue's four random models)."""
    rng = np.random.default_rng(300 + seed)
    n = int(rng.integers(3, 7))
    m = Model(f"wide_{seed}")
    xs = [m.add_column(f"x{j}", -float(10 ** rng.integers(6, 10)),
                       float(10 ** rng.integers(6, 10)), kind="integer") for j in range(n)]
    factor = int(rng.integers(2, 8))
    rows = int(rng.integers(1, 4))
    for i in range(rows):
        a = factor * rng.integers(1, 30, n) * rng.choice([-1, 1], n)
        rhs = factor * int(rng.integers(10**5, 10**8))
        if i == rows - 1:
            rhs += int(rng.integers(1, factor))  # off the lattice
        m.add_row(LinExpr({j: float(a[j]) for j in range(n)}), "==", float(rhs), label=f"e{i}")
    m.set_objective(LinExpr.sum(float(rng.integers(-5, 6)) * x for x in xs))
    return m


def sum_and_difference() -> Model:
    """x + y + 2z = 2000001 and x − y + 2w = 0: each has integer points, both together
    none (their sum 2x + 2z + 2w is even)."""
    m = Model("sum_and_difference")
    x, y, z, w = (m.add_column(v, -1e9, 1e9, kind="integer") for v in "xyzw")
    m.add_row(x + y + 2 * z, "==", 2000001, label="sum")
    m.add_row(x - y + 2 * w, "==", 0, label="difference")
    m.set_objective(x + y + z + w)
    return m


def shared_continuous() -> Model:
    """−18y + 1.5z = 1383640 and 36x − 24y + 1.5z = 7420929692.5 over integers x, y and a
    continuous z: their difference 36x − 6y = 7419546052.5 has no integer point."""
    m = Model("shared_continuous")
    x = m.add_column("x", 0, 1e9, kind="integer")
    y = m.add_column("y", 0, 1e9, kind="integer")
    z = m.add_column("z", 0, 1e8)
    m.add_row(-18 * y + 1.5 * z, "==", 1383640, label="first")
    m.add_row(36 * x - 24 * y + 1.5 * z, "==", 7420929692.5, label="second")
    m.set_objective(-2 * x - y + 5 * z)
    return m


def clashing_congruences() -> Model:
    """2x + 4y = 6000002 needs x odd, x + 2u = 4000000 needs x even: no integer x, though
    each row has integer points (and the two rows share only x)."""
    m = Model("clashing_congruences")
    x, y, u = (m.add_column(v, 0, 1e8, kind="integer") for v in "xyu")
    m.add_row(2 * x + 4 * y, "==", 6000002, label="odd_x")
    m.add_row(x + 2 * u, "==", 4000000, label="even_x")
    m.set_objective(x + y + u)
    return m


@pytest.mark.parametrize("seed", range(4))
def test_wide_equalities_without_integer_points_end_infeasible(seed):
    model = wide_equalities(seed)
    r = solve(model, node_limit=50, progress_interval=None)
    assert r.status == "infeasible", r.message


@pytest.mark.parametrize("build", [sum_and_difference, shared_continuous, clashing_congruences])
def test_equality_systems_without_integer_points_end_infeasible(build):
    r = solve(build(), node_limit=50, progress_interval=None)
    assert r.status == "infeasible", r.message
    assert r.nodes == 0  # proven by the presolve, before any node


def test_highspy_agrees_that_they_are_infeasible():
    pytest.importorskip("highspy")
    from milp.oracle import solve_highspy

    for model in [wide_equalities(s) for s in range(4)] + [
            sum_and_difference(), shared_continuous(), clashing_congruences()]:
        assert solve_highspy(model).status == "infeasible", model.name


def test_a_congruence_closes_a_branch_at_once():
    """4x + 4y + 12z + 7w = 482769685 makes w ≡ 3 (mod 4); without it the search branches
    on x, y, z, w for ever (2,000 nodes did not find a point)."""
    m = Model("congruence")
    ub = [1e6, 1e8, 1e8, 1e5]
    xs = [m.add_column(v, 0, ub[j], kind="integer") for j, v in enumerate("xyzw")]
    m.add_row(4 * xs[0] + 4 * xs[1] + 12 * xs[2] + 7 * xs[3], "==", 482769685, label="eq")
    m.set_objective(6 * xs[0] + 2 * xs[1] + 2 * xs[2] + 9 * xs[3])
    lattice = integer_rows(build_problem(m, INT_TOL), FEAS_TOL)
    assert lattice.congruences.cols.tolist() == [3]
    assert lattice.congruences.moduli.tolist() == [4.0]
    assert lattice.congruences.residues.tolist() == [3.0]
    r = solve(m, node_limit=200)
    assert r.status == "optimal" and r.x[3] % 4 == 3
    assert not m.violations(r.x)


# -- the lattice reasoning keeps every integer point (enumeration) -----------------------


def random_integer_rows(seed: int) -> Model:
    """3 small integer columns, 1–3 rows with coefficients that are integers or multiples
    of 1/2, 1/4, 1/10, sides on or off their lattice."""
    rng = np.random.default_rng(9_000 + seed)
    m = Model(f"rows_{seed}")
    xs = [m.add_column(f"x{j}", -3, 4, kind="integer") for j in range(3)]
    for i in range(int(rng.integers(1, 4))):
        unit = float(rng.choice([1, 1, 0.5, 0.25, 0.1, 3]))
        a = rng.integers(-4, 5, 3) * unit
        if not a.any():
            a[0] = unit
        b = float(rng.integers(-12, 13)) * unit + float(rng.choice([0, 0, 0.5, 0.05])) * unit
        sense = str(rng.choice(["==", "<=", ">="]))
        m.add_row(LinExpr({j: float(a[j]) for j in range(3) if a[j]}), sense, b, label=f"r{i}")
    m.set_objective(LinExpr.sum(xs))
    return m


def test_rounded_sides_and_congruences_keep_every_integer_point():
    proofs = tightened = congruent = 0
    for seed in range(150):
        m = random_integer_rows(seed)
        p = build_problem(m, INT_TOL)
        lat = integer_rows(p, FEAS_TOL)
        mf = m.matrix()
        points = [np.array(v, float) for v in itertools.product(range(-3, 5), repeat=3)]
        feasible = [x for x in points if not m.violations(x)]
        if lat.infeasible:
            proofs += 1
            assert not feasible, (seed, lat.infeasible)
            continue
        tightened += lat.tightened > 0
        congruent += len(lat.congruences) > 0
        for x in feasible:
            ax = mf.A @ x
            assert np.all(ax <= lat.upper + 1e-9) and np.all(ax >= lat.lower - 1e-9), seed
            c = lat.congruences
            assert np.all(np.mod(x[c.cols] - c.residues, c.moduli) == 0), seed
    assert proofs >= 10 and tightened >= 30 and congruent >= 10, (proofs, tightened, congruent)


def test_every_solve_of_the_enumerated_rows_matches_enumeration():
    for seed in range(60):
        m = random_integer_rows(seed)
        points = [np.array(v, float) for v in itertools.product(range(-3, 5), repeat=3)]
        values = [m.objective_value(x) for x in points if not m.violations(x)]
        r = solve(m, node_limit=500)
        if not values:
            assert r.status == "infeasible", seed
        else:
            assert r.status == "optimal" and r.objective == pytest.approx(min(values)), seed
