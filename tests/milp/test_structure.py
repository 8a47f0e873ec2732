"""Structure from the rows alone (milp/bnb/structure.py): implications by probing, group
priorities, and the propagation that applies them.

An MPS file carries no branching priorities and no piecewise-linear records. The tests
check that the probes find what those hints say (a region boolean at 1 puts x in its
interval; the component groups are branched on first), that every implication and every
member fixed to 0 holds for every integer point (by enumeration), and that a model read
back from its MPS file solves to the hinted model's optimum.
"""

import itertools
import math

import numpy as np
import pytest
from scipy.optimize import linprog

from milp import LinExpr, Model
from milp.bnb import solve
from milp.bnb.problem import ImpliedBounds, build_problem
from milp.bnb.propagate import Propagator
from milp.bnb.structure import (
    PRIORITY_GROUP_MAX,
    _Rows,
    detect,
    group_priorities,
    implications,
    probe_ones,
)
from milp.mps import read_mps, write_mps
from milp.rules import piecewise_linear

FEAS_TOL = 1e-6
INT_TOL = 1e-6
N_REGIONS = 20  # more than PRIORITY_GROUP_MAX: a region group, not a choice


def components_model(name: str = "toy") -> tuple[Model, dict]:
    """A toy of the paper's shape: three sizes (group A), two weights (group B), a cost that
    is a piecewise-linear y ≈ s² of the chosen size, with priorities on A and B (the hints).

    The optimum needs both choices: the size's square against a reward for size, the
    weight's cost against a reward that grows with size (w ≥ 0.3·s - 1 with the light
    weight ruled out above size 2.5).
    """
    m = Model(name)
    sizes = [1.0, 2.0, 3.0]
    weights = [1.0, 4.0]
    a = [m.add_column(f"a{i}", 0, 1, "binary", priority=2) for i in range(3)]
    b = [m.add_column(f"b{i}", 0, 1, "binary", priority=1) for i in range(2)]
    s = m.add_column("s", 0, 4)
    w = m.add_column("w", 0, 5)
    y = m.add_column("y", 0, 16)
    m.add_row(LinExpr.sum(a), "==", 1, label="pick_a")
    m.add_row(LinExpr.sum(b), "==", 1, label="pick_b")
    m.add_row(s - LinExpr.sum(v * d for v, d in zip(sizes, a, strict=True)), "==", 0,
              label="size")
    m.add_row(w - LinExpr.sum(v * d for v, d in zip(weights, b, strict=True)), "==", 0,
              label="weight")
    m.add_row(w - 0.3 * s, ">=", -0.2, label="strength")
    m.add_row(s + 2 * b[0], "<=", 4.5, label="light_small")
    pwl = piecewise_linear(m, s, y, lambda v: v * v, 4.0, N_REGIONS, name="sq",
                           g_inverse=math.sqrt)
    m.set_objective(y + 0.8 * w - 5.0 * s)
    return m, {"a": a, "b": b, "s": s, "w": w, "y": y, "pwl": pwl}


def from_file(model: Model, tmp_path) -> Model:
    """The model written as MPS and read back: the rows alone."""
    path = tmp_path / f"{model.name}.mps"
    write_mps(model, path)
    return read_mps(path)


def test_an_mps_file_carries_no_hints(tmp_path):
    model, _ = components_model()
    assert model.matrix().priority is not None and model.structures
    back = from_file(model, tmp_path)
    assert back.matrix().priority is None
    assert back.structures == []


def test_one_hot_groups_are_found_in_the_rows(tmp_path):
    model, cols = components_model()
    p = build_problem(from_file(model, tmp_path), INT_TOL)
    groups = {g.label: sorted(p.names[j] for j in g.members) for g in p.groups}
    assert groups["pick_a"] == ["a0", "a1", "a2"]
    assert groups["pick_b"] == ["b0", "b1"]
    region_names = sorted(d.name for d in cols["pwl"].deltas)
    assert sorted(next(v for k, v in groups.items() if k.startswith("sq."))) == region_names


def test_probing_finds_the_region_rule_of_the_piecewise_linear_record(tmp_path):
    """What the record's breakpoints say (δᵢ = 1 → x in [x_{i-1}, x_i]) the probes find."""
    model, cols = components_model()
    p = build_problem(from_file(model, tmp_path), INT_TOL)
    root = Propagator(p, FEAS_TOL).run(p.lower, p.upper)
    lo, hi = root.box
    implied, fixed, probes = implications(p, FEAS_TOL, lo, hi)
    assert probes > 0
    s = p.names.index("s")
    xs = cols["pwl"].breakpoints_x
    found = 0
    for i, d in enumerate(cols["pwl"].deltas):
        j = p.names.index(d.name)
        if j in fixed:
            # Ruled out at the root: its interval misses the sizes' range [1, 3].
            assert xs[i + 1] < lo[s] - 1e-9 or xs[i] > hi[s] + 1e-9
            continue
        on_s = (implied.delta == j) & (implied.column == s)
        assert np.count_nonzero(on_s) == 1, d.name
        k = int(np.flatnonzero(on_s)[0])
        assert implied.lower[k] == pytest.approx(max(xs[i], lo[s]), abs=1e-6)
        assert implied.upper[k] == pytest.approx(min(xs[i + 1], hi[s]), abs=1e-6)
        found += 1
    assert found >= 5


def test_the_component_groups_get_the_priorities(tmp_path):
    """The groups of at most PRIORITY_GROUP_MAX members are ranked; A's members fix region
    booleans (so A first), B's fix nothing outside B; the region group gets none."""
    model, _ = components_model()
    p, found = detect(build_problem(from_file(model, tmp_path), INT_TOL), FEAS_TOL)
    assert found.priority_groups == 2
    pr = {name: int(p.priority[j]) for j, name in enumerate(p.names)}
    assert pr["a0"] == pr["a1"] == pr["a2"] > pr["b0"] == pr["b1"] > 0
    assert all(pr[name] == 0 for name in p.names if name.startswith("sq_delta"))
    assert N_REGIONS > PRIORITY_GROUP_MAX


def test_the_modellers_priorities_are_kept():
    model, _ = components_model()
    p, _ = detect(build_problem(model, INT_TOL), FEAS_TOL)
    assert np.array_equal(p.priority, model.matrix().priority)


def test_from_the_file_the_optimum_of_the_hinted_model(tmp_path):
    model, _ = components_model()
    hinted = solve(model, progress_interval=None)
    plain = solve(from_file(model, tmp_path), progress_interval=None, node_limit=200)
    without = solve(model, progress_interval=None, node_limit=200, hints=False)
    assert hinted.status == plain.status == without.status == "optimal"
    assert plain.objective == pytest.approx(hinted.objective, rel=1e-9)
    assert without.objective == pytest.approx(hinted.objective, rel=1e-9)
    assert plain.stats["structure_probes"] > 0
    assert "structure_probes" not in hinted.stats  # the hints are used, nothing probed
    assert without.stats["structure_probes"] == plain.stats["structure_probes"]


def test_detection_can_be_forced_or_refused(tmp_path):
    model, _ = components_model()
    forced = solve(model, progress_interval=None, detect_structure=True)
    refused = solve(from_file(model, tmp_path), progress_interval=None,
                    detect_structure=False)
    assert forced.stats["structure_probes"] > 0
    assert "structure_probes" not in refused.stats
    assert forced.objective == pytest.approx(refused.objective, rel=1e-9)


# -- soundness on small random models, by enumeration ---------------------------------


def random_model(seed: int) -> Model:
    """Binaries in one or two one-hot groups, one general integer, two continuous columns
    (big-M linked to binaries), random rows; small enough to enumerate."""
    rng = np.random.default_rng(seed)
    m = Model(f"rand{seed}")
    d = [m.add_binary(f"d{i}") for i in range(int(rng.integers(5, 8)))]
    k = m.add_column("k", -1, int(rng.integers(1, 3)), kind="integer")
    x = [m.add_column(f"x{i}", 0, float(rng.integers(4, 20))) for i in range(2)]
    cut = int(rng.integers(2, len(d) - 2))
    m.add_row(LinExpr.sum(d[:cut]), "==", 1, label="g0")
    if rng.random() < 0.6:
        m.add_row(LinExpr.sum(d[cut:]), "==", 1, label="g1")
    for i, xi in enumerate(x):
        ub = m.bounds(xi)[1]
        m.add_row(xi - ub * d[int(rng.integers(0, len(d)))], "<=", 0, label=f"on{i}")
        m.add_row(xi - 0.5 * ub * d[int(rng.integers(0, len(d)))], ">=", 0, label=f"min{i}")
    cols = d + [k] + x
    for r in range(int(rng.integers(2, 5))):
        sel = rng.choice(len(cols), size=4, replace=False)
        w = rng.integers(-5, 6, sel.size).astype(float) + np.round(rng.uniform(-.5, .5, 4), 2)
        bnds = [m.bounds(int(j)) for j in sel]
        lo_act = sum(min(v * lo, v * hi) for v, (lo, hi) in zip(w, bnds, strict=True))
        hi_act = sum(max(v * lo, v * hi) for v, (lo, hi) in zip(w, bnds, strict=True))
        sense = "<=" if rng.random() < 0.6 else ">="
        share = rng.uniform(0.5, 0.9) if sense == "<=" else rng.uniform(0.1, 0.5)
        rhs = float(lo_act + share * (hi_act - lo_act))
        expr = LinExpr({int(j): float(v) for j, v in zip(sel, w, strict=True)})
        m.add_row(expr, sense, rhs, label=f"r{r}")
    m.set_objective(LinExpr({j: float(c) for j, c in enumerate(rng.uniform(-3, 3, len(cols)))}))
    return m


def integer_points(p):
    """Every assignment of the integer columns within their bounds that no row rules out
    whatever the continuous columns do (the others need an LP to settle)."""
    ranges = [range(int(p.lower[j]), int(p.upper[j]) + 1) for j in p.int_idx]
    points = np.array(list(itertools.product(*ranges)), dtype=float)
    A = p.data.A.toarray()
    cont = np.setdiff1d(np.arange(p.n), p.int_idx)
    Ac = A[:, cont]
    least = np.minimum(Ac * p.lower[cont], Ac * p.upper[cont]).sum(axis=1)
    most = np.maximum(Ac * p.lower[cont], Ac * p.upper[cont]).sum(axis=1)
    act = points @ A[:, p.int_idx].T
    ok = np.all((act + least <= p.data.row_upper + 1e-9)
                & (act + most >= p.data.row_lower - 1e-9), axis=1)
    yield from (tuple(pt) for pt in points[ok])


def continuous_range(p, assignment, j):
    """min and max of column j over the rows with the integers fixed (None: infeasible)."""
    lo, hi = p.lower.copy(), p.upper.copy()
    lo[p.int_idx] = hi[p.int_idx] = assignment
    A = p.data.A.toarray()
    rl, ru = p.data.row_lower, p.data.row_upper
    A_ub = np.vstack([A[np.isfinite(ru)], -A[np.isfinite(rl)]])
    b_ub = np.concatenate([ru[np.isfinite(ru)], -rl[np.isfinite(rl)]])
    out = []
    for sign in (1.0, -1.0):
        c = np.zeros(p.n)
        c[j] = sign
        r = linprog(c, A_ub=A_ub, b_ub=b_ub, bounds=list(zip(lo, hi, strict=True)),
                    method="highs")
        if r.status == 2:
            return None
        assert r.status == 0
        out.append(sign * r.fun)
    return out[0], out[1]


@pytest.mark.parametrize("seed", range(12))
def test_probes_keep_every_integer_point(seed):
    """A member the probes fix to 0 has no feasible point with it at 1, and every feasible
    point with a member at 1 lies in that member's probed box (and so meets every
    implication recorded for it)."""
    p = build_problem(random_model(seed), INT_TOL)
    root = Propagator(p, FEAS_TOL).run(p.lower, p.upper)
    if root.infeasible:
        pytest.skip("the root is infeasible by propagation")
    lo, hi = root.box
    members = np.unique(np.concatenate([g.members for g in p.groups]))
    members = members[(hi[members] > 0.5) & (lo[members] < 0.5)]
    out = probe_ones(_Rows(p, FEAS_TOL), lo, hi, members, np.full(members.size, -1),
                     rounds=4)
    implied, fixed, _ = implications(p, FEAS_TOL, lo, hi)
    cont = np.setdiff1d(np.arange(p.n), p.int_idx)
    checked = 0
    for point in integer_points(p):
        ranges = {j: continuous_range(p, point, j) for j in cont}
        if any(r is None for r in ranges.values()):
            continue  # no continuous completion: not a feasible point
        x_lo = np.zeros(p.n)
        x_hi = np.zeros(p.n)
        x_lo[p.int_idx] = x_hi[p.int_idx] = point
        for j, (a, b) in ranges.items():
            x_lo[j], x_hi[j] = a, b
        for s, j in enumerate(members):
            if x_lo[j] != 1.0:
                continue
            checked += 1
            assert not out.infeasible[s], f"member {p.names[j]} has a feasible point"
            assert j not in fixed
            tol = 1e-6 * np.maximum(1.0, np.abs(x_hi))
            assert np.all(x_lo >= out.lower[s] - tol) and np.all(x_hi <= out.upper[s] + tol)
            mine = implied.delta == j
            cols = implied.column[mine]
            assert np.all(x_lo[cols] >= implied.lower[mine] - tol[cols])
            assert np.all(x_hi[cols] <= implied.upper[mine] + tol[cols])
    if checked == 0:
        pytest.skip("no feasible point has a member at 1")


@pytest.mark.parametrize("seed", range(12))
def test_detection_keeps_the_optimum_of_random_models(seed):
    model = random_model(seed)
    plain = solve(model, progress_interval=None, detect_structure=False)
    found = solve(model, progress_interval=None, detect_structure=True)
    assert found.status == plain.status
    if plain.status == "optimal":
        assert found.objective == pytest.approx(plain.objective, rel=1e-9, abs=1e-9)


# -- propagation with implications ----------------------------------------------------------


def implication_model() -> Model:
    m = Model("imp")
    d = m.add_binary("d")
    m.add_binary("e")
    m.add_column("x", 0, 10)
    m.add_row(LinExpr.of(d), "<=", 1, label="keep")
    return m


def test_propagation_applies_an_implication_when_the_box_misses_it():
    p = build_problem(implication_model(), INT_TOL)
    # d = 1 -> 2 <= x <= 3, written as a probe would have found it.
    implied = ImpliedBounds(p.n, np.array([0]), np.array([2]), np.array([2.0]), np.array([3.0]))
    q = p.__class__(**{**p.__dict__, "implied": implied})
    prop = Propagator(q, FEAS_TOL)
    lo, hi = q.lower.copy(), q.upper.copy()
    hi[2] = 1.5  # x <= 1.5 misses [2, 3]: d must be 0
    out = prop.run(lo, hi)
    assert not out.infeasible and out.upper[0] == 0.0
    hi[2] = 2.0  # touches the interval: d stays free
    assert prop.run(lo, hi).upper[0] == 1.0
    lo[0] = 1.0  # d = 1 with x <= 1.5: the node is infeasible
    hi[2] = 1.5
    assert prop.run(lo, hi).infeasible
    # From a parent's box: the moved column's implications are checked
    parent = prop.run(q.lower, q.upper)
    lo2, hi2 = q.lower.copy(), q.upper.copy()
    hi2[2] = 1.0
    assert prop.run(lo2, hi2, start=parent.box).upper[0] == 0.0


def test_implications_are_remapped_and_a_stale_map_is_refused():
    p = build_problem(implication_model(), INT_TOL)
    implied = ImpliedBounds(p.n, np.array([0, 1]), np.array([2, 2]), np.array([2.0, 0.0]),
                            np.array([3.0, 1.0]))
    new_index = np.array([0, -1, 1])  # e removed; d and x kept as columns 0 and 1
    moved = implied.remapped(new_index, 2)
    assert moved.n == 2 and moved.delta.tolist() == [0] and moved.column.tolist() == [1]
    stale = p.__class__(**{**p.__dict__, "implied": moved})
    with pytest.raises(ValueError, match="remap"):
        Propagator(stale, FEAS_TOL)


def test_priorities_need_a_few_small_groups():
    """Dozens of one-hot rows are a model's fabric, not a few choices: no priorities."""
    m = Model("many")
    for g in range(40):
        ds = [m.add_binary(f"d{g}_{i}") for i in range(3)]
        m.add_row(LinExpr.sum(ds), "==", 1, label=f"g{g}")
    m.set_objective(LinExpr.sum(m.var(f"d{g}_0") for g in range(40)))
    p = build_problem(m, INT_TOL)
    assert group_priorities(p, FEAS_TOL, p.lower, p.upper) is None


def test_the_derived_priorities_decide_the_components_first(tmp_path):
    """From the file, the search branches on pick_a (the group whose members fix region
    booleans) before pick_b, one child per member, as with the modeller's priorities."""
    import io

    from milp.bnb import read_event_log

    model, _ = components_model()
    buf = io.StringIO()
    r = solve(from_file(model, tmp_path), progress_interval=None, log=buf, heuristics=False,
              cuts=False)
    assert r.status == "optimal"
    branched = [e["variable"] for e in read_event_log(buf.getvalue())
                if e["event"] == "branched"]
    assert branched and branched[0] == "pick_a"
    groups = [v for v in branched if v in ("pick_a", "pick_b")]
    assert groups == sorted(groups)  # every pick_a split comes before any pick_b split
    members = [e["change"] for e in read_event_log(buf.getvalue()) if e["node"] != "0"]
    assert any(c.endswith("=1 (pick_a)") for c in members)
