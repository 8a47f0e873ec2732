"""The branch-and-bound on small hand-made MILPs and MIQPs, with answers known by hand
or by enumeration, plus its options, limits, event log and checks."""

import io
import itertools
import math

import numpy as np
import pytest

from milp import LinExpr, Model, ModelError, SolutionViolationError
from milp.bnb import BnbOptions, read_event_log, solve
from milp.bnb import search as search_module
from milp.bnb.cuts import add_root_cuts, lifting_coefficients
from milp.bnb.problem import build_problem
from milp.bnb.propagate import Propagator
from milp.oracle import solve as oracle_solve
from milp.relax import HighsBackend, LinprogBackend, LPData

ALL_OPTIONS = [
    dict(node_selection=ns, branching=br, one_hot=oh, heuristics=h, backend=be)
    for ns in ("best-bound", "depth-first", "hybrid")
    for br in ("most-fractional", "pseudo-cost")
    for oh in (True, False)
    for h in (True, False)
    for be in ("linprog", "highspy")
]
ALL_OPTIONS += [dict(opts, propagate=False) for opts in ALL_OPTIONS[::5]]


def knapsack(values, weights, capacity) -> Model:
    m = Model("knapsack")
    xs = [m.add_binary(f"x{i}") for i in range(len(values))]
    m.add_row(
        LinExpr.sum(w * x for w, x in zip(weights, xs, strict=True)),
        "<=",
        capacity,
        label="capacity",
    )
    m.set_objective(LinExpr.sum(v * x for v, x in zip(values, xs, strict=True)), "maximize")
    return m


def brute_force_knapsack(values, weights, capacity) -> float:
    best = 0.0
    for pick in itertools.product((0, 1), repeat=len(values)):
        if np.dot(pick, weights) <= capacity:
            best = max(best, float(np.dot(pick, values)))
    return best


KNAP = ([10, 13, 7, 8, 9, 4, 11, 6], [3, 4, 2, 3, 3, 1, 5, 2], 11)


@pytest.mark.parametrize("opts", ALL_OPTIONS, ids=lambda o: "-".join(str(v) for v in o.values()))
def test_knapsack_every_option_combination(opts):
    r = solve(knapsack(*KNAP), **opts)
    assert r.status == "optimal"
    assert r.objective == pytest.approx(brute_force_knapsack(*KNAP), abs=1e-9)
    assert r.bound == pytest.approx(r.objective, abs=1e-9)  # an upper bound (maximising)
    assert r.gap == pytest.approx(0.0, abs=1e-12)
    assert r.solver == "bnb" and r.nodes >= 1 and r.lp_solves >= 1


def test_maximisation_reports_in_the_models_sense_with_constant():
    m = Model("max")
    x = m.add_column("x", 0, 10, kind="integer")
    y = m.add_column("y", 0, 10)
    m.add_row(2 * x + 3 * y, "<=", 12.5, label="r1")
    m.add_row(x - y, "<=", 2.2, label="r2")
    m.set_objective(3 * x + 2 * y + 100, "maximize")
    r = solve(m)
    # x integer: for x = 3, y <= 6.5/3 and y >= 0.8 → 9 + 2·6.5/3 + 100 = 113.333...
    best = max(
        3 * xv + 2 * min((12.5 - 2 * xv) / 3, 10) + 100
        for xv in range(0, 11)
        if (12.5 - 2 * xv) / 3 >= max(0, xv - 2.2)
    )
    assert r.status == "optimal"
    assert r.objective == pytest.approx(best, rel=1e-9)
    assert r.bound >= r.objective - 1e-9
    assert m.objective_value(r.x) == pytest.approx(r.objective, rel=1e-12)


def test_integer_infeasible_although_the_lp_is_feasible():
    m = Model("parity")
    x = m.add_column("x", 0, 10, kind="integer")
    y = m.add_column("y", 0, 10, kind="integer")
    m.add_row(2 * x + 2 * y, "==", 7, label="odd")
    m.set_objective(x + y)
    r = solve(m)
    assert r.status == "infeasible" and r.x is None
    assert math.isnan(r.objective) and r.bound == math.inf


def test_root_lp_infeasible():
    m = Model("empty")
    x = m.add_column("x", 0, 1)
    d = m.add_binary("d")
    m.add_row(x + d, ">=", 3, label="too_much")
    m.set_objective(x)
    r = solve(m)
    assert r.status == "infeasible" and r.nodes == 1


def test_integer_bounds_with_no_integer_inside_are_infeasible():
    m = Model("gap")
    m.add_column("k", 0.2, 0.8, kind="integer")
    r = solve(m)
    assert r.status == "infeasible"


def test_unbounded_with_a_feasible_integer_point():
    m = Model("ray")
    x = m.add_column("x", 0, math.inf, kind="integer")
    y = m.add_column("y", 0, math.inf, kind="integer")
    m.add_row(x - y, "<=", 0.5, label="follow")
    m.add_row(x + y, ">=", 3, label="start")
    m.set_objective(-x - y)
    r = solve(m)
    assert r.status == "unbounded"
    assert r.objective == -math.inf
    m.check(r.x)  # the witness is integer-feasible


def test_unbounded_maximisation_reports_plus_infinity():
    m = Model("ray_max")
    x = m.add_column("x", 0, math.inf, kind="integer")
    m.add_column("y", -math.inf, math.inf)
    m.set_objective(2 * x, "maximize")
    r = solve(m)
    assert r.status == "unbounded" and r.objective == math.inf


def test_unbounded_relaxation_but_no_integer_point_is_infeasible():
    # 2a − 2b = 1 has no integer solution; the LP relaxation is an unbounded ray.
    m = Model("ray_no_int")
    a = m.add_column("a", 0, math.inf, kind="integer")
    b = m.add_column("b", 0, math.inf, kind="integer")
    m.add_row(2 * a - 2 * b, "==", 1, label="odd")
    m.set_objective(-a)
    r = solve(m, node_limit=200)
    # The feasibility search cannot exhaust an unbounded integer lattice, so it
    # may stop at the node limit; it must never claim a point or unboundedness.
    assert r.status in ("infeasible", "node_limit")
    assert r.x is None


def test_equality_constrained_mixed_problem():
    m = Model("eq")
    x = [m.add_column(f"x{i}", 0, 9, kind="integer") for i in range(3)]
    z = m.add_column("z", -5, 5)
    m.add_row(x[0] + x[1] + x[2] + z, "==", 7.5, label="total")
    m.add_row(x[0] - x[1], "==", 1, label="diff")
    m.add_row(3 * x[2] - 2 * z, ">=", 4, label="link")
    m.set_objective(2 * x[0] + 3 * x[1] + x[2] + 4 * z)
    best = math.inf
    for a, b, c in itertools.product(range(10), repeat=3):
        zz = 7.5 - a - b - c
        if a - b == 1 and -5 <= zz <= 5 and 3 * c - 2 * zz >= 4:
            best = min(best, 2 * a + 3 * b + c + 4 * zz)
    r = solve(m)
    assert r.status == "optimal"
    assert r.objective == pytest.approx(best, rel=1e-9)


def test_general_integers_with_negative_bounds():
    m = Model("gen")
    x = m.add_column("x", -7, 7, kind="integer")
    y = m.add_column("y", -7, 7, kind="integer")
    m.add_row(3 * x + 5 * y, "<=", 4.5, label="a")
    m.add_row(-4 * x + 3 * y, "<=", 6.2, label="b")
    m.add_row(x + y, ">=", -8.5, label="c")
    m.set_objective(-2 * x - 3 * y)
    best = min(
        -2 * a - 3 * b
        for a in range(-7, 8)
        for b in range(-7, 8)
        if 3 * a + 5 * b <= 4.5 and -4 * a + 3 * b <= 6.2 and a + b >= -8.5
    )
    r = solve(m)
    assert r.status == "optimal" and r.objective == pytest.approx(best)


def test_model_without_rows():
    m = Model("box")
    x = m.add_column("x", -3.5, 4.2, kind="integer")
    y = m.add_column("y", 0, 2)
    m.set_objective(-x + y)
    r = solve(m)
    assert r.status == "optimal" and r.objective == pytest.approx(-4.0)


def hard_knapsack(n=30, seed=1) -> Model:
    rng = np.random.default_rng(seed)
    w = rng.integers(20, 60, n)
    v = w + rng.integers(-3, 4, n)
    return knapsack(v.tolist(), w.tolist(), int(w.sum() // 2) + 0.5)


def test_node_limit_status_and_honest_bound():
    m = hard_knapsack()
    # GMI and c-MIR cuts and the lattice presolve's rounding close this knapsack at the root;
    # the test needs a tree.
    tree = {"gomory_cuts": False, "mir_cuts": False, "presolve": False}
    full = solve(m, **tree)
    assert full.status == "optimal" and full.nodes > 5
    r = solve(m, node_limit=3, **tree)
    assert r.status == "node_limit" and r.nodes == 3
    assert r.bound >= full.objective - 1e-9  # a valid upper bound (maximising)
    if r.x is not None:
        assert r.objective <= full.objective + 1e-9
        m.check(r.x)


def test_time_limit_status():
    r = solve(hard_knapsack(), time_limit=0.0)
    assert r.status == "time_limit" and r.nodes == 0


def test_relative_gap_stops_early_with_a_valid_bound():
    m = hard_knapsack(40, seed=3)
    full = solve(m)
    r = solve(m, rel_gap=0.05)
    assert r.status == "optimal"
    assert r.gap <= 0.05 + 1e-12
    assert r.bound >= full.objective - 1e-9 and r.objective <= full.objective + 1e-9


def test_event_log_describes_a_tree(tmp_path):
    path = tmp_path / "tree.tsv"
    m = hard_knapsack(12, seed=2)
    r = solve(m, log=path, heuristics=False, node_selection="best-bound", gomory_cuts=False,
              mir_cuts=False, presolve=False)
    text = path.read_text()
    assert text.startswith("# milp.bnb node-event log")
    events = read_event_log(text)
    kinds = {e["event"] for e in events}
    assert kinds <= {"branched", "integer", "infeasible", "pruned", "heuristic"}
    assert "branched" in kinds and "integer" in kinds
    root = events[0]
    assert root["node"] == "0" and root["parent"] == "-1" and root["change"] == "-"
    branched = set()
    names = set(m.column_names)
    for e in events:
        if e["node"] != "0":
            assert e["parent"] in branched  # a child appears after its parent was split
            assert e["change"] != "-"
        if e["event"] == "branched":
            assert e["variable"] in names
            branched.add(e["node"])
    leaves = [e for e in events if e["event"] in ("integer", "infeasible", "pruned")]
    processed = {e["node"] for e in events if e["event"] != "pruned"}
    assert len(processed) <= r.nodes
    # Every branched node has exactly two children in the log, each logged once as a leaf
    # or branched itself; the tree is complete when the search ends.
    children = {}
    for e in events:
        if e["event"] != "heuristic" and e["node"] != "0":
            children.setdefault(e["parent"], set()).add(e["node"])
    assert all(len(children.get(b, ())) == 2 for b in branched)
    assert len(leaves) == len(branched) + 1


def test_event_log_to_an_open_stream_and_heuristic_events():
    buf = io.StringIO()
    solve(hard_knapsack(12, seed=2), log=buf, heuristics=True)
    events = read_event_log(buf.getvalue())
    heur = [e for e in events if e["event"] == "heuristic"]
    for e in heur:
        assert e["variable"] in ("rounding", "diving", "fix")
        assert e["objective"] != "-"


def one_hot_model() -> Model:
    """Choose one of 4 components per slot, with costs and a coupling capacity."""
    m = Model("onehot")
    cost = [[5, 3, 8, 4], [2, 7, 6, 1], [4, 4, 2, 9]]
    mass = [[2, 4, 1, 3], [3, 1, 2, 5], [1, 2, 4, 2]]
    ds = []
    for s in range(3):
        row = [m.add_binary(f"d{s}_{k}") for k in range(4)]
        m.add_row(LinExpr.sum(row), "==", 1, label=f"one_of_4_slot{s}")
        ds.append(row)
    m.add_row(
        LinExpr.sum(mass[s][k] * ds[s][k] for s in range(3) for k in range(4)),
        "<=",
        6.5,
        label="mass",
    )
    m.set_objective(LinExpr.sum(cost[s][k] * ds[s][k] for s in range(3) for k in range(4)))
    best = min(
        sum(cost[s][k] for s, k in enumerate(pick))
        for pick in itertools.product(range(4), repeat=3)
        if sum(mass[s][k] for s, k in enumerate(pick)) <= 6.5
    )
    return m, best


@pytest.mark.parametrize("one_hot", [True, False])
def test_one_hot_group_branching(one_hot):
    m, best = one_hot_model()
    r = solve(m, one_hot=one_hot, heuristics=False, node_selection="depth-first")
    assert r.status == "optimal" and r.objective == pytest.approx(best)
    assert r.stats["one_hot_groups"] == 3
    if one_hot:
        assert r.stats["column_branches"] == 0
    else:
        assert r.stats["group_branches"] == 0


def test_one_hot_log_names_the_group_row():
    m, _ = one_hot_model()
    buf = io.StringIO()
    # A tree: no cuts, no presolve (it rounds the mass row to 6, which makes the root
    # relaxation integral) and no derived priorities, so the groups are split in halves.
    solve(m, one_hot=True, heuristics=False, log=buf, gomory_cuts=False, mir_cuts=False,
          presolve=False, detect_structure=False)
    events = read_event_log(buf.getvalue())
    split = [e for e in events if e["event"] == "branched"]
    assert split and all(e["variable"].startswith("one_of_4_slot") for e in split)
    assert all(e["change"].endswith("=0") for e in events if e["node"] != "0")


def test_progress_lines():
    buf = io.StringIO()
    solve(hard_knapsack(), progress_interval=1e-9, progress_stream=buf)
    lines = buf.getvalue().splitlines()
    assert lines[0].split() == ["time_s", "nodes", "open", "lp_solves", "incumbent", "bound", "gap"]
    assert len(lines) >= 3 and lines[-1].split()[-1] == "0.000%"


def test_short_solves_print_nothing(capsys):
    solve(knapsack(*KNAP))
    assert capsys.readouterr().err == ""


def test_bad_options_name_the_option():
    with pytest.raises(ValueError, match="node_selection"):
        BnbOptions(node_selection="widest")
    with pytest.raises(ValueError, match="backend"):
        solve(knapsack(*KNAP), backend="cplex")
    with pytest.raises(ValueError, match="unknown option.*colour"):
        solve(knapsack(*KNAP), colour="red")
    with pytest.raises(ValueError, match="rel_gap"):
        BnbOptions(rel_gap=-1)


def test_a_violating_point_fails_loudly_naming_the_row(monkeypatch):
    """Whatever the search returns is checked against the original rows."""
    m = knapsack(*KNAP)
    real_run = search_module.Search.run

    def broken_run(self):
        out = real_run(self)
        out.x = np.ones_like(out.x)  # every item: over capacity
        return out

    monkeypatch.setattr(search_module.Search, "run", broken_run)
    with pytest.raises(SolutionViolationError, match="row capacity"):
        solve(m)


# -- bound propagation ---------------------------------------------------------------


def test_propagation_fixes_a_region_boolean_outside_its_interval():
    # δ = 1 only if x <= 3 (x − 3 <= 10·(1 − δ)); the node has x >= 5, so δ must be 0.
    m = Model("region")
    x = m.add_column("x", 0, 10)
    d = m.add_binary("d")
    k = m.add_column("k", 0, 20, kind="integer")
    m.add_row(x + 10 * d, "<=", 13, label="region_upper")
    m.add_row(2 * k - x, "<=", 1, label="k_follows_x")
    p = build_problem(m, 1e-6)
    prop = Propagator(p, 1e-6)
    lower, upper = p.lower.copy(), p.upper.copy()
    lower[0] = 5.0
    upper[0] = 8.0
    r = prop.run(lower, upper)
    assert not r.infeasible
    assert r.upper[1] == 0.0  # δ fixed to 0
    assert r.upper[2] == 4.0  # 2k <= 1 + 8 → k <= 4
    assert r.lower[0] == 5.0 and r.upper[0] == 8.0  # continuous bounds are not handed on
    assert set(r.cols.tolist()) == {1, 2}


def test_propagation_proves_infeasibility():
    m = Model("clash")
    a = m.add_binary("a")
    b = m.add_binary("b")
    m.add_row(a + b, ">=", 2, label="both")
    m.add_row(a + b, "<=", 1, label="at_most_one")
    p = build_problem(m, 1e-6)
    assert Propagator(p, 1e-6).run(p.lower, p.upper).infeasible
    r = solve(m, cuts=False)
    assert r.status == "infeasible" and r.stats["propagation_infeasible"] == 1
    assert r.lp_solves == 0


# -- cover cuts ----------------------------------------------------------------------


def random_binary_model(seed: int) -> Model:
    rng = np.random.default_rng(500 + seed)
    n = 9
    m = Model(f"binary_{seed}")
    xs = [m.add_binary(f"x{j}") for j in range(n)]
    z = m.add_column("z", 0, 3)  # a bounded continuous column in one row
    for i in range(3):
        w = rng.integers(-4, 12, n).astype(float)
        expr = LinExpr({j: float(w[j]) for j in range(n) if w[j]})
        if i == 0:
            expr = expr + 2 * z
        m.add_row(expr, "<=", float(np.abs(w).sum() * rng.uniform(0.2, 0.5)), label=f"k{i}")
    m.add_row(LinExpr.sum(xs[:4]), ">=", 1, label="cover_me")
    m.set_objective(
        LinExpr.sum(-float(v) * x for v, x in zip(rng.integers(1, 20, n), xs, strict=True)) - z
    )
    return m


def test_cover_cuts_keep_every_integer_feasible_point():
    total = 0
    for seed in range(12):
        m = random_binary_model(seed)
        p = build_problem(m, 1e-6)
        rc = add_root_cuts(p, "highspy", None, 1e-6)
        d = rc.problem.data
        cuts = d.A[m.num_rows :]
        rhs = d.row_upper[m.num_rows :]
        assert cuts.shape[0] == rc.cuts
        total += rc.cuts
        mf = m.matrix()
        for bits in itertools.product((0.0, 1.0), repeat=9):
            for zval in (0.0, 1.5, 3.0):
                x = np.array([*bits, zval])
                ax = mf.A @ x
                if np.all(ax <= mf.row_upper + 1e-9) and np.all(ax >= mf.row_lower - 1e-9):
                    assert np.all(cuts @ x <= rhs + 1e-9), (seed, bits, zval)
        if rc.cuts:
            assert rc.bound_after >= rc.bound_before - 1e-9
    assert total >= 12  # the test means something only if cuts were made


def test_a_lifted_cover_counts_a_heavy_item_twice():
    # 5y0 + 5y1 + 5y2 + 9y3 <= 10: the cover {0, 1, 2} caps at 10/3 (sums 3.3, 6.7, 10);
    # y3 = 1 leaves room for none of them, so it counts 2 where the extended cover says 1.
    w = np.array([5.0, 5.0, 5.0, 9.0])
    alpha = lifting_coefficients(w, np.array([0, 1, 2]), 10.0, 1e-9)
    assert alpha.tolist() == [1.0, 1.0, 1.0, 2.0]


@pytest.mark.parametrize("integral_weights", [True, False])
def test_lifted_covers_keep_every_knapsack_point_and_hold_the_extended_cover(
    integral_weights,
):
    rng = np.random.default_rng(77 + integral_weights)
    stronger = 0
    for _ in range(400):
        n = int(rng.integers(2, 10))
        w = (rng.integers(1, 30, n).astype(float) if integral_weights
             else rng.uniform(0.1, 20.0, n))
        beta = float(rng.uniform(0.2, 0.9) * w.sum())
        order = rng.permutation(n)
        reach = np.flatnonzero(np.cumsum(w[order]) > beta)
        if reach.size == 0:
            continue
        cover = order[: reach[0] + 1]  # a cover, not always minimal
        alpha = lifting_coefficients(w, cover, beta, 1e-9 * beta)
        extended = np.zeros(n)
        extended[cover] = 1.0
        extended[w >= w[cover].max()] = 1.0
        assert np.all(alpha >= extended)
        stronger += bool(np.any(alpha > extended))
        points = np.array(list(itertools.product((0.0, 1.0), repeat=n)))
        fits = points @ w <= beta
        assert np.all(points[fits] @ alpha <= cover.size - 1 + 1e-12)
    assert stronger >= 50  # lifting does more than the extended cover


def test_cover_cuts_tighten_the_root_of_a_knapsack():
    r_with = solve(hard_knapsack(30, seed=5), cuts=True)
    r_without = solve(hard_knapsack(30, seed=5), cuts=False)
    assert r_with.objective == pytest.approx(r_without.objective)
    assert r_with.stats["cover_cuts"] > 0
    # maximising: the root bound after cuts is no higher than the plain LP bound
    assert r_with.stats["root_bound_after_cuts"] <= r_with.stats["root_lp_bound"] + 1e-9


# -- RENS at the root ------------------------------------------------------------------


def _rens_search(m: Model):
    from milp.relax import LPRelaxation, make_lp_backend

    p = build_problem(m, 1e-6)
    relax = LPRelaxation(make_lp_backend("highspy", p.data))
    return p, search_module.Search(p, relax, BnbOptions(progress_interval=None),
                                   nested_solve=solve)


def test_rens_searches_around_the_lp_point_and_returns_a_point_of_the_model():
    found = 0
    for seed in range(8):
        m = random_binary_model(seed)
        p, search = _rens_search(m)
        lp = search.relax.solve(p.lower, p.upper)
        ints = p.int_idx
        # A point of which most integers are integral: the LP's, with a few rounded.
        x = lp.x.copy()
        x[ints[:6]] = np.round(x[ints[:6]])
        got = search._rens(x, p.lower.copy(), p.upper.copy())
        if got is None:
            continue
        assert p.feasible(got, 1e-6, 1e-6)
        assert search.stats["rens_nodes"] >= 1
        found += 1
    assert found >= 4  # the test means something only if points were found


def test_rens_halves_its_fixing_rate_where_the_neighbourhood_is_empty():
    # x + y + z = 2 over binaries. At (1, 1, 0.5) the fixing dive fixes x = y = 1 and the
    # sub-MILP finds z = 0. At (0, 0, 0.5) fixing x = y = 0 leaves no point; with half the
    # rate it fixes x = 0 alone, the LP moves to y = z = 1, and that is the point.
    m = Model("rens")
    x, y, z = (m.add_binary(n) for n in "xyz")
    m.add_row(x + y + z, "==", 2, label="two")
    m.set_objective(x + 2 * y + 3 * z)
    p, search = _rens_search(m)
    got = search._rens(np.array([1.0, 1.0, 0.5]), p.lower.copy(), p.upper.copy())
    assert got is not None and got.tolist() == [1.0, 1.0, 0.0]
    got = search._rens(np.array([0.0, 0.0, 0.5]), p.lower.copy(), p.upper.copy())
    assert got is not None and got.tolist() == [0.0, 1.0, 1.0]


def test_rens_finds_nothing_in_a_model_without_points():
    m = Model("none")
    x, y, z = (m.add_binary(n) for n in "xyz")
    m.add_row(2 * x + 2 * y + 2 * z, "==", 3, label="odd")
    m.set_objective(x + y + z)
    p, search = _rens_search(m)
    assert search._rens(np.array([0.5, 1.0, 0.0]), p.lower.copy(), p.upper.copy()) is None


def test_rins_searches_where_the_incumbent_and_the_lp_agree():
    found = 0
    for seed in range(8):
        m = random_binary_model(seed)
        p, search = _rens_search(m)
        lp = search.relax.solve(p.lower, p.upper)
        ints = p.int_idx
        best = solve(m, progress_interval=None)
        if best.x is None:
            continue
        search.inc_x, search.inc_value = best.x, p.objective(best.x)
        x = lp.x.copy()
        x[ints[:6]] = np.round(x[ints[:6]])  # most integers integral
        got = search._rins(x, p.lower.copy(), p.upper.copy())
        agree = (np.abs(x[ints] - np.round(x[ints])) <= 1e-6) & (
            best.x[ints] == np.round(x[ints]))
        if got is None:
            continue
        assert p.feasible(got, 1e-6, 1e-6)
        assert np.array_equal(got[ints[agree]], best.x[ints[agree]])  # the fixed ones kept
        assert search.stats["rins_nodes"] >= 1
        found += 1
    assert found >= 4


def equality_model(seed: int) -> Model:
    """Rows through a random integer point (60 % equalities): dives often fail on them."""
    rng = np.random.default_rng(900 + seed)
    n = int(rng.integers(15, 30))
    m = Model(f"equalities_{seed}")
    xs, x0 = [], []
    for j in range(n):
        if rng.random() < 0.7:
            xs.append(m.add_binary(f"b{j}"))
            x0.append(float(rng.integers(0, 2)))
        else:
            u = int(rng.integers(1, 6))
            xs.append(m.add_column(f"i{j}", 0, u, kind="integer"))
            x0.append(float(rng.integers(0, u + 1)))
    for i in range(int(rng.integers(3, 9))):
        w = rng.integers(1, 9, n).astype(float) * (rng.random(n) < 0.35)
        if w.any():
            m.add_row(LinExpr({j: float(w[j]) for j in range(n) if w[j]}),
                      "==" if rng.random() < 0.6 else "<=", float(w @ np.array(x0)),
                      label=f"r{i}")
    m.set_objective(LinExpr.sum(float(v) * x for v, x in zip(rng.integers(-10, 30, n), xs,
                                                              strict=True)))
    return m


def test_equality_models_agree_with_highspy_where_rens_and_covers_work():
    from milp.oracle import solve_highspy

    rens = covers = 0
    for seed in range(30):
        m = equality_model(seed)
        # without the lattice search, which proves most of these at the root (its own tests
        # are in test_reformulation.py)
        ours, theirs = solve(m, progress_interval=None, lattice=False), solve_highspy(m)
        assert ours.status == theirs.status == "optimal", seed
        assert ours.objective == pytest.approx(theirs.objective, rel=1e-9, abs=1e-9), seed
        m.check(ours.x)
        rens += ours.stats["rens_nodes"] > 0
        covers += ours.stats["cover_cuts"] > 0
    assert rens >= 3 and covers >= 10  # the two are exercised, not only present


# -- MIQP -------------------------------------------------------------------------


def small_miqp(seed: int):
    rng = np.random.default_rng(seed)
    n = 3
    B = rng.normal(size=(2, n))
    Q = B.T @ B  # PSD, rank 2
    g = rng.normal(size=n) * 3
    m = Model("miqp")
    xs = [m.add_column(f"x{i}", -2, 3, kind="integer") for i in range(n)]
    m.add_row(LinExpr.sum(xs), "<=", 2, label="sum")
    m.set_objective(LinExpr.sum(float(g[i]) * xs[i] for i in range(n)), quadratic=Q)
    pts = np.array(list(itertools.product(range(-2, 4), repeat=n)), dtype=float)
    ok = pts.sum(axis=1) <= 2
    vals = np.einsum("ki,ij,kj->k", pts, Q, pts) + pts @ g
    return m, float(vals[ok].min())


@pytest.mark.parametrize("seed", range(4))
def test_pure_integer_miqp_matches_enumeration(seed):
    m, best = small_miqp(seed)
    r = solve(m)
    assert r.status == "optimal"
    assert r.objective == pytest.approx(best, rel=1e-6, abs=1e-6)
    assert r.bound <= r.objective + 1e-9


def test_miqp_maximisation_of_a_concave_objective():
    m = Model("concave")
    x = m.add_column("x", -5, 5, kind="integer")
    m.set_objective(3.3 * x, "maximize", quadratic={(0, 0): -1.0})  # −x² + 3.3x, best at x = 2
    r = solve(m)
    assert r.status == "optimal" and r.x[0] == 2 and r.objective == pytest.approx(2.6)


def test_non_convex_objective_is_refused():
    m = Model("nonconvex")
    m.add_column("x", -1, 1, kind="integer")
    m.add_column("y", -1, 1)
    m.set_objective(LinExpr(), quadratic={(0, 1): 1.0})  # xy: indefinite
    with pytest.raises(ModelError, match="not positive semidefinite"):
        solve(m)


# -- backends -----------------------------------------------------------------------


def test_lp_backends_agree_on_random_boxes():
    rng = np.random.default_rng(7)
    import scipy.sparse as sp

    for _ in range(20):
        mrows, n = 6, 8
        A = sp.csr_matrix(rng.integers(-4, 5, (mrows, n)).astype(float))
        rl = np.where(rng.random(mrows) < 0.5, -np.inf, -rng.random(mrows) * 10)
        ru = rl + np.where(rng.random(mrows) < 0.3, 0.0, rng.random(mrows) * 20 + 1)
        ru[np.isinf(rl)] = rng.random(int(np.isinf(rl).sum())) * 10
        data = LPData(A, rl, ru, rng.normal(size=n), np.full(n, -5.0), np.full(n, 5.0))
        a, b = LinprogBackend(data), HighsBackend(data)
        for _ in range(5):
            lo = data.col_lower + rng.integers(0, 4, n)
            hi = np.maximum(lo, data.col_upper - rng.integers(0, 4, n))
            ra, rb = a.solve(lo, hi), b.solve(lo, hi)
            assert ra.status == rb.status
            if ra.status == "optimal":
                assert ra.objective == pytest.approx(rb.objective, rel=1e-7, abs=1e-7)


class _CountingHighs:
    """Delegates to a highspy object and counts its clearSolver calls (cold solves)."""

    def __init__(self, h):
        self._inner = h
        self.cleared = 0

    def clearSolver(self):  # noqa: N802 - highspy's name
        self.cleared += 1
        return self._inner.clearSolver()

    def __getattr__(self, name):
        return getattr(self._inner, name)


def _cold_start_cases(mrows: int):
    """A random LP of 60 columns and ``mrows`` rows on a counting highspy backend, its root
    solve, and two child boxes: one that fixes COLD_START_STALE_MIN basic columns of the
    root's basis with a quarter of all columns, one that fixes a single basic column."""
    import scipy.sparse as sp

    from milp import relax

    rng = np.random.default_rng(11)
    n = 60
    A = sp.csr_matrix(rng.random((mrows, n)) * (rng.random((mrows, n)) < 0.05))
    data = LPData(A, np.full(mrows, -np.inf), np.full(mrows, 10.0), -rng.random(n),
                  np.zeros(n), np.full(n, 100.0))
    backend = HighsBackend(data)
    counting = _CountingHighs(backend._h)
    backend._h = counting
    parent = backend.solve(data.col_lower, data.col_upper)
    basic = parent.warm.basic_columns(backend._hs)
    assert basic.size >= relax.COLD_START_STALE_MIN
    hi = data.col_upper.copy()
    nonbasic = np.setdiff1d(np.arange(n), basic)
    stale = basic[: relax.COLD_START_STALE_MIN]
    assert stale.size <= relax.COLD_START_SHARE * (n + mrows)
    hi[stale] = 0.0
    hi[nonbasic[: int(relax.COLD_START_FIXED_SHARE * n)]] = 0.0
    one = data.col_upper.copy()
    one[basic[0]] = 0.0
    return data, backend, counting, parent, hi, one


def _solve_child(data, backend, counting, parent, hi) -> bool:
    """Solve the child box from the parent's basis; whether it went cold. Checks the optimum
    against a fresh backend."""
    backend.solve(data.col_lower, data.col_upper)  # hold another basis than the parent's
    before = counting.cleared
    child = backend.solve(data.col_lower, hi, warm=parent.warm)
    fresh = HighsBackend(data).solve(data.col_lower, hi)
    assert child.status == fresh.status == "optimal"
    assert child.objective == pytest.approx(fresh.objective, rel=1e-9, abs=1e-9)
    return counting.cleared > before


def test_highspy_node_that_fixes_much_of_its_warm_basis_is_solved_cold_to_the_same_optimum():
    """A child box that fixes >= COLD_START_STALE_MIN basic columns of the parent's basis while
    a quarter of all columns are fixed goes cold (through HiGHS's presolve); one that fixes
    few stays warm; both agree with a fresh backend."""
    pytest.importorskip("highspy")
    # Many rows, so that the stale count stays under COLD_START_SHARE of columns + rows and
    # only the fixed-share rule can send the child cold.
    data, backend, counting, parent, many, one = _cold_start_cases(600)
    assert _solve_child(data, backend, counting, parent, many)
    assert not _solve_child(data, backend, counting, parent, one)


def test_solution_pool_returns_every_tied_optimum():
    """pool_rel_tol: all three optimal assignments of a one-of-four choice come back, the
    worse one does not, and the optimum is unchanged."""
    from milp import Model

    m = Model("ties")
    d = [m.add_binary(f"d{i}") for i in range(4)]
    m.add_row(d[0] + d[1] + d[2] + d[3], "==", 1, label="one")
    x = m.add_column("x", 0, 10)
    m.add_row(x - 2 * d[0] - 2 * d[1] - 2 * d[2] - 3 * d[3], ">=", 0, label="cost")
    m.set_objective(x)
    plain = solve(m, progress_interval=None)
    res = solve(m, progress_interval=None, pool_rel_tol=1e-6)
    assert res.objective == pytest.approx(plain.objective) == pytest.approx(2.0)
    picks = {int(np.argmax(p[:4])) for p in res.stats["pool"]}
    assert picks == {0, 1, 2}
    assert "pool" not in plain.stats
    with pytest.raises(ValueError, match="pool_rel_tol"):
        solve(m, pool_rel_tol=-1.0)


# -- secant cuts of convex piecewise-linear approximations ------------------------------------


def convex_pwl_model(seed: int, shape: str = "convex", cuts: bool = True) -> tuple[Model, object]:
    """min y + c·x over a few choices that set x, with y ≈ g(x) convex (x²) or concave (√x)."""
    from milp.rules import piecewise_linear

    rng = np.random.default_rng(900 + seed)
    m = Model(f"pwl_{shape}_{seed}")
    picks = [m.add_binary(f"pick{i}") for i in range(4)]
    x = m.add_column("x", 0, 10)
    y = m.add_column("y", 0, 100 if shape == "convex" else math.sqrt(10))
    where = rng.uniform(0.5, 9.5, 4)
    m.add_row(x - LinExpr.sum(float(w) * p for w, p in zip(where, picks, strict=True)), "==", 0,
              label="x_is_the_pick")
    m.add_row(LinExpr.sum(picks), "==", 1, label="one_pick")
    def square(v: float) -> float:
        return v * v

    g, g_inv = (square, math.sqrt) if shape == "convex" else (math.sqrt, square)
    pwl = piecewise_linear(m, x, y, g, 10.0, 12, name="g", g_inverse=g_inv, secant_cuts=cuts)
    sign = 1.0 if shape == "convex" else -1.0  # a concave y is worth maximising
    m.set_objective(sign * y + LinExpr.sum(float(c) * p for c, p in
                                           zip(rng.uniform(0, 30, 4), picks, strict=True)))
    return m, pwl


@pytest.mark.parametrize("shape", ["convex", "concave"])
def test_secant_cuts_keep_every_feasible_point_and_the_optimum(shape):
    from milp.bnb.cuts import SecantCuts

    for seed in range(6):
        m, pwl = convex_pwl_model(seed, shape)
        assert m.structures[0]["shape"] == shape and m.structures[0]["secant_cuts"]
        p = build_problem(m, 1e-6)
        sep = SecantCuts(p, 1e-7)
        # every piece, cut or not, holds at every point of the approximation
        for xv in np.linspace(0.0, 10.0, 41):
            yv = pwl.value(xv)
            pt = np.zeros(p.n)
            pt[pwl.x.index], pt[pwl.y.index] = xv, yv
            assert sep.separate(pt) is None, (seed, xv)
        ours = solve(m)
        assert ours.status == "optimal"
        # exact: each pick fixes x, and y is the approximation's value there
        xs, cs = m.row("x_is_the_pick").coefficients, m.objective.terms
        sign = 1.0 if shape == "convex" else -1.0
        exact = min(sign * pwl.value(-xs[j]) + cs[j] for j in range(4))
        assert ours.objective == pytest.approx(exact, rel=1e-9)
        assert oracle_solve(m).objective == pytest.approx(exact, rel=1e-6)


def test_secant_cuts_cut_a_point_below_the_curve_and_tighten_the_root():
    from milp.bnb.cuts import SecantCuts

    m, pwl = convex_pwl_model(0)
    p = build_problem(m, 1e-6)
    sep = SecantCuts(p, 1e-7)
    pt = np.zeros(p.n)
    pt[pwl.x.index], pt[pwl.y.index] = 5.0, 1.0  # x² = 25: far below the curve
    rows, lo, hi = sep.separate(pt)
    assert rows.shape[0] == 1 and np.isinf(hi[0])
    assert (rows @ pt)[0] < lo[0]  # violated ...
    assert sep.separate(pt) is None  # ... and each piece is added once
    with_cuts = solve(m, secant_cuts=True)
    without = solve(m, secant_cuts=False)
    assert with_cuts.objective == pytest.approx(without.objective, rel=1e-9)
    unflagged, _ = convex_pwl_model(0, cuts=False)
    assert not SecantCuts(build_problem(unflagged, 1e-6), 1e-7)  # only where asked for


@pytest.mark.parametrize("backend", [HighsBackend, LinprogBackend])
def test_lp_backends_add_rows_and_keep_old_warm_starts(backend):
    import scipy.sparse as sp

    A = sp.csr_matrix(np.array([[1.0, 1.0]]))
    data = LPData(A, np.array([-np.inf]), np.array([4.0]), np.array([-1.0, -2.0]),
                  np.zeros(2), np.full(2, 3.0))
    lp = backend(data)
    first = lp.solve(data.col_lower, data.col_upper)
    assert first.objective == pytest.approx(-7.0)  # x = (1, 3)
    lp.add_rows(sp.csr_matrix(np.array([[0.0, 1.0]])), np.array([-np.inf]), np.array([2.0]))
    again = lp.solve(data.col_lower, data.col_upper, warm=first.warm)
    assert again.status == "optimal" and again.objective == pytest.approx(-6.0)  # x = (2, 2)


def test_secant_pre_separation_gives_the_pieces_a_narrow_box_leaves():
    from milp.bnb.cuts import SecantCuts

    m, pwl = convex_pwl_model(1)
    p = build_problem(m, 1e-6)
    sep = SecantCuts(p, 1e-7)
    lo, hi = p.lower.copy(), p.upper.copy()
    assert sep.pre_separate(lo, hi) is None  # x free over all 12 regions: nothing yet
    bx = pwl.breakpoints_x
    lo[pwl.x.index], hi[pwl.x.index] = bx[4] + 1e-3, bx[5] + 1e-3  # regions 5 and 6
    rows, rl, ru = sep.pre_separate(lo, hi)
    assert rows.shape[0] == 2 and np.all(np.isinf(ru))
    for xv in np.linspace(0.0, 10.0, 41):  # valid: every point of the approximation obeys them
        pt = np.zeros(p.n)
        pt[pwl.x.index], pt[pwl.y.index] = xv, pwl.value(xv)
        assert np.all(rows @ pt >= rl - 1e-9)
    assert sep.pre_separate(lo, hi) is None  # each piece once


def test_rins_waits_for_the_tree_and_for_a_new_incumbent():
    m = random_binary_model(0)
    p, search = _rens_search(m)
    best = solve(m, progress_interval=None)
    search.inc_x, search.inc_value = best.x, p.objective(best.x)
    assert not search._rins_wanted()  # not at the root, with an incumbent at hand
    search.nodes = search_module.RINS_EVERY_NODES - 1
    assert not search._rins_wanted()
    search.nodes = search_module.RINS_EVERY_NODES
    assert search._rins_wanted()
    search._rins_runs, search._rins_at, search._rins_for = 1, search.nodes, search.inc_value
    search.nodes += search_module.RINS_EVERY_NODES
    assert not search._rins_wanted()  # no new incumbent
    search.inc_value -= 1.0
    assert search._rins_wanted()
