"""The oracle (scipy.optimize.milp) on problems with answers known by hand."""

import math

import pytest

from milp import LinExpr, Model, ModelError
from milp.oracle import solve


def knapsack() -> Model:
    m = Model("knapsack")
    v, w = [10, 13, 7, 8], [3, 4, 2, 3]
    xs = [m.add_binary(f"x{i}") for i in range(4)]
    m.add_row(LinExpr.sum(a * x for a, x in zip(w, xs, strict=True)), "<=", 7, label="cap")
    m.set_objective(LinExpr.sum(a * x for a, x in zip(v, xs, strict=True)) + 1, "maximize")
    return m


def test_maximisation_in_the_models_sense():
    r = solve(knapsack())
    # best: items 1 and 3 (weight 7, value 23) or items 0, 2 (value 17) → 23 + constant 1
    assert r.status == "optimal" and r.objective == pytest.approx(24.0)
    assert r.bound == pytest.approx(24.0) and r.gap == pytest.approx(0.0)
    assert r.solver == "oracle"


def test_infeasible():
    m = Model("parity")
    x = m.add_column("x", 0, 10, kind="integer")
    m.add_row(2 * x, "==", 3, label="odd")
    r = solve(m)
    assert r.status == "infeasible" and r.x is None


def test_unbounded_is_settled_with_a_feasible_point():
    m = Model("ray")
    x = m.add_column("x", 0, math.inf, kind="integer")
    y = m.add_column("y", 0, math.inf)
    m.add_row(x - y, "<=", 0.5, label="follow")
    m.set_objective(-x - y)
    r = solve(m)
    assert r.status == "unbounded" and r.objective == -math.inf
    m.check(r.x)


def test_unbounded_relaxation_without_an_integer_point_is_infeasible():
    m = Model("ray_no_int")
    a = m.add_column("a", 0, 50, kind="integer")
    b = m.add_column("b", 0, math.inf, kind="integer")
    c = m.add_column("c", 0, math.inf)
    m.add_row(2 * a - 2 * b, "==", 1, label="odd")
    m.set_objective(-c)
    r = solve(m)
    assert r.status == "infeasible"


def test_quadratic_objective_is_refused():
    m = Model("qp")
    m.add_column("x", 0, 1)
    m.set_objective(LinExpr(), quadratic={(0, 0): 1.0})
    with pytest.raises(ModelError, match="quadratic"):
        solve(m)


def test_time_limit_is_passed_on():
    m = Model("tiny")
    m.add_column("x", 0, 3, kind="integer")
    r = solve(m, time_limit=10.0)
    assert r.status == "optimal" and r.objective == 0.0


# -- the oracle is not ground truth: settling a disagreement ------------------------------

SCRIPT_WITH_NOISY_HIGHS = r"""
import ctypes, os, sys
import milp.oracle as oracle
real = oracle.milp
def noisy(*args, **kwargs):
    # What HiGHS's C++ code does: C stdio on file descriptor 1 (buffered in a pipe), and
    # a raw write; both must miss stdout.
    ctypes.CDLL(None).printf(
        b"HighsMipSolverData::transformNewIntegerFeasibleSolution tmpSolver.run();\n")
    os.write(1, b"a raw line on file descriptor 1\n")
    return real(*args, **kwargs)
oracle.milp = noisy
from milp.cli import main
sys.exit(main(sys.argv[1:]))
"""


@pytest.mark.parametrize("mode", ["--oracle", "--compare"])
def test_solver_output_never_reaches_stdout(tmp_path, mode):
    import json
    import subprocess
    import sys

    from milp.mps import write_mps

    path = tmp_path / "knapsack.mps"
    write_mps(knapsack(), path)
    proc = subprocess.run([sys.executable, "-c", SCRIPT_WITH_NOISY_HIGHS, "solve", str(path),
                           mode, "--json"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    data = json.loads(proc.stdout)  # stdout is one JSON object and nothing else
    answer = data if mode == "--oracle" else data["oracle"]
    assert answer["status"] == "optimal" and answer["objective"] == pytest.approx(24.0)
    assert "tmpSolver.run();" in proc.stderr
    assert "a raw line on file descriptor 1" in proc.stderr


def wrong(result, **changes):
    import dataclasses

    return dataclasses.replace(result, **changes)


@pytest.mark.parametrize("referee", [True, False])
def test_settle_finds_the_right_answer_by_the_points_and_the_referee(referee):
    from milp.bnb import solve as bnb_solve
    from milp.oracle import settle

    m = knapsack()
    ours, theirs = bnb_solve(m), solve(m)
    assert settle(m, {"bnb": ours, "oracle": theirs}).agree
    if referee:
        pytest.importorskip("highspy")
    # An oracle that calls a worse point optimal: our checked point refutes it.
    worse = wrong(theirs, objective=17.0, x=None)
    s = settle(m, {"bnb": ours, "oracle": worse}, referee=referee)
    assert not s.agree and s.right == ["bnb"] and s.wrong == ["oracle"], s.describe()
    assert (s.referee is not None) == referee
    # An oracle that calls the model infeasible: our checked point refutes it.
    s = settle(m, {"bnb": ours, "oracle": wrong(theirs, status="infeasible", x=None)},
               referee=referee)
    assert s.right == ["bnb"] and s.wrong == ["oracle"], s.describe()
    # An oracle whose point breaks a row: its own check refutes it.
    broken = wrong(theirs, x=m.matrix().col_upper.copy(), objective=39.0)
    s = settle(m, {"bnb": ours, "oracle": broken}, referee=referee)
    assert s.wrong == ["oracle"] and "violates row cap" in s.describe()
    # And the other way round: the checks do not take our side when we are wrong.
    s = settle(m, {"bnb": wrong(ours, status="infeasible", x=None), "oracle": theirs},
               referee=referee)
    assert s.right == ["oracle"] and s.wrong == ["bnb"], s.describe()


def test_settle_without_points_or_referee_is_undecided():
    from milp.oracle import settle

    m = knapsack()
    theirs = solve(m)
    a = wrong(theirs, status="infeasible", x=None)
    b = wrong(theirs, x=None)
    s = settle(m, {"bnb": a, "oracle": b}, referee=False)
    assert not s.agree and not s.settled and s.describe().startswith("undecided")


def test_the_highspy_referee_solves_on_its_own():
    pytest.importorskip("highspy")
    from milp.oracle import solve_highspy

    r = solve_highspy(knapsack())
    assert r.status == "optimal" and r.objective == pytest.approx(24.0)
    assert r.solver == "highspy" and r.stats["violations"] == []
    m = Model("parity")
    x = m.add_column("x", 0, 10, kind="integer")
    m.add_row(2 * x, "==", 3, label="odd")
    assert solve_highspy(m).status == "infeasible"
    ray = Model("ray")
    x = ray.add_column("x", 0, math.inf, kind="integer")
    y = ray.add_column("y", 0, math.inf)
    ray.add_row(x - y, "<=", 0.5, label="follow")
    ray.set_objective(-x - y)
    assert solve_highspy(ray).status == "unbounded"


def test_compare_says_which_answer_is_right(tmp_path, capsys, monkeypatch):
    import milp.oracle as oracle
    from milp.cli import main
    from milp.mps import write_mps

    path = tmp_path / "knapsack.mps"
    write_mps(knapsack(), path)
    assert main(["solve", str(path), "--compare"]) == 0
    assert "verdict    the answers agree" in capsys.readouterr().out
    real = oracle.solve
    monkeypatch.setattr(oracle, "solve", lambda *a, **k: wrong(real(*a, **k), objective=17.0))
    assert main(["solve", str(path), "--compare"]) == 0
    out = capsys.readouterr().out
    assert "verdict    bnb right, oracle wrong" in out
